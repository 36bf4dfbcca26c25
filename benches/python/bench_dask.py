"""Dask scaling of the stiffness atlas: 1 and 2 local worker processes against one process (measurement only).

    python benches/python/bench_dask.py [--grid "0.3:0.7:24,-0.4:0.4:24,0.5"] [--representatives 10]

Needs the package (release build) and `pip install dask distributed`. Every worker is one process with one
thread (`threads=1`); the points are cut at whole continuation blocks (`vsa.shard`), so every run gives the
same atlas (checked). Prints wall times, the speedup of 2 workers over 1, the CPU time the workers spent
(from `time.process_time` in each worker) and the machine's load average; docs/SCALING.md ("Dask") has the
numbers of the last run. The default grid (576 points, 18 chunks of 32) gives each of 2 workers 9 chunks; with
fewer chunks (the 256 points of a 16 x 16 grid: 8 chunks) the last chunks leave one worker idle and the
speedup measured on the idle machine drops from 1.72x to 1.67x.
"""

import argparse
import os
import pathlib
import time

import numpy as np

import vsa_stiffness as vsa

ROOT = pathlib.Path(__file__).resolve().parents[2]


def cpu_of_workers(client):
    return sum(client.run(time.process_time).values())


def run_on(client, robot, task, chunks, options):
    cpu0 = cpu_of_workers(client)
    t0 = time.perf_counter()
    futures = client.map(vsa.atlas, [robot] * len(chunks), [task] * len(chunks), chunks, pure=False, **options)
    result = vsa.AtlasResult.concatenate(client.gather(futures))
    return result, time.perf_counter() - t0, cpu_of_workers(client) - cpu0


def main():
    from distributed import Client, LocalCluster

    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--grid", default="0.3:0.7:24,-0.4:0.4:24,0.5")
    ap.add_argument("--representatives", type=int, default=10)
    ap.add_argument("--block", type=int, default=32)
    ap.add_argument("--repeats", type=int, default=2)
    args = ap.parse_args()
    robot = vsa.Robot.from_urdf(str(ROOT / "fixtures" / "robots" / "lwr4.urdf"), tip="lwr_flange")
    task = vsa.Task.from_toml(str(ROOT / "fixtures" / "tasks" / "lwr4_paper_like.toml"))
    points = vsa.grid(args.grid)
    options = dict(representatives=args.representatives, block=args.block, threads=1)
    bounds = [vsa.shard(len(points), i, len(points) // args.block, block=args.block)
              for i in range(len(points) // args.block)]
    chunks = [points[s:e] for s, e in bounds if e > s]
    print(f"{len(points)} points, N = {args.representatives}, {len(chunks)} chunks of {args.block}; "
          f"{os.cpu_count()} cores; load average {os.getloadavg()}")
    t0, c0 = time.perf_counter(), time.process_time()
    single = vsa.atlas(robot, task, points, **options)
    t_single, c_single = time.perf_counter() - t0, time.process_time() - c0
    print(f"one process, threads=1: {t_single:.2f} s wall, {c_single:.2f} s CPU "
          f"({c_single / len(points) * 1e3:.2f} ms CPU per pose)")
    walls = {}
    for workers in (1, 2):
        with LocalCluster(n_workers=workers, threads_per_worker=1, dashboard_address=None) as cluster, \
                Client(cluster) as client:
            run_on(client, robot, task, chunks[:workers], options)  # warm: imports, robot on the workers
            best = None
            for _ in range(args.repeats):
                result, wall, cpu = run_on(client, robot, task, chunks, options)
                for key, value in single.to_dict().items():
                    if isinstance(value, np.ndarray):
                        np.testing.assert_array_equal(getattr(result, key), value, err_msg=key)
                best = min(best or (wall, cpu), (wall, cpu))
            walls[workers] = best[0]
            print(f"dask LocalCluster, {workers} worker(s): {best[0]:.2f} s wall, {best[1]:.2f} s CPU in the "
                  f"workers ({len(points) / best[0]:.0f} poses/s); same atlas as one process: yes; "
                  f"load average {os.getloadavg()}")
    print(f"speedup 2 workers / 1 worker: {walls[1] / walls[2]:.2f}x")


if __name__ == "__main__":
    main()
