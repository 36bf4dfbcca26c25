"""The stiffness atlas on a Dask cluster: a local one by default, or any scheduler given by its address.

    python examples/python/dask_atlas.py                               # LocalCluster, 2 worker processes
    python examples/python/dask_atlas.py --grid "0.2:0.7:40,-0.4:0.4:40,0.3:0.7:5" --workers 2
    python examples/python/dask_atlas.py --scheduler tcp://10.0.0.5:8786   # a running cluster

Needs `pip install dask distributed` (not a requirement of vsa-stiffness). The points are cut into chunks
at multiples of the continuation block (`vsa.shard`), so the concatenated result is exactly the atlas one
process computes; each worker runs single-threaded (`threads=1`), one process per core. docs/SCALING.md
shows the same with dask-jobqueue's SLURMCluster on a Slurm cluster.
"""

import argparse
import pathlib
import time

import numpy as np

import vsa_stiffness as vsa

ROOT = pathlib.Path(__file__).resolve().parents[2]


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--scheduler", help="address of a running Dask scheduler (default: start a LocalCluster)")
    ap.add_argument("--workers", type=int, default=2, help="worker processes of the LocalCluster")
    ap.add_argument("--urdf", default=str(ROOT / "fixtures" / "robots" / "lwr4.urdf"))
    ap.add_argument("--tip", default="lwr_flange")
    ap.add_argument("--task", default=str(ROOT / "fixtures" / "tasks" / "lwr4_paper_like.toml"))
    ap.add_argument("--grid", default="0.3:0.6:8,-0.2:0.2:8,0.5", help='"x0:x1:nx,y0:y1:ny,z0:z1:nz" (m)')
    ap.add_argument("--representatives", type=int, default=10)
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--block", type=int, default=64, help="continuation block (chunks are whole blocks)")
    ap.add_argument("--chunks", type=int, default=0, help="number of chunks (default: 4 per worker)")
    ap.add_argument("--out", default="atlas.npz", help="the atlas columns (numpy .npz)")
    args = ap.parse_args()
    try:
        from distributed import Client, LocalCluster
    except ImportError:
        print("dask.distributed is not installed: pip install dask distributed")
        return

    robot = vsa.Robot.from_urdf(args.urdf, tip=args.tip)
    task = vsa.Task.from_toml(args.task)
    points = vsa.grid(args.grid)
    cluster = None
    if args.scheduler:
        client = Client(args.scheduler)
    else:
        cluster = LocalCluster(n_workers=args.workers, threads_per_worker=1, dashboard_address=None)
        client = Client(cluster)
    try:
        workers = len(client.scheduler_info()["workers"])
        count = args.chunks or 4 * max(workers, 1)
        bounds = [vsa.shard(len(points), i, count, block=args.block) for i in range(count)]
        chunks = [points[s:e] for s, e in bounds if e > s]
        options = dict(representatives=args.representatives, seed=args.seed, block=args.block, threads=1)
        start = time.perf_counter()
        futures = client.map(vsa.atlas, [robot] * len(chunks), [task] * len(chunks), chunks, pure=False, **options)
        result = vsa.AtlasResult.concatenate(client.gather(futures))
        elapsed = time.perf_counter() - start
    finally:
        client.close()
        if cluster is not None:
            cluster.close()
    columns = {k: v for k, v in result.to_dict().items() if isinstance(v, np.ndarray)}
    np.savez(args.out, joint_names=np.array(result.joint_names), scale=result.scale, **columns)
    rel = result.relative_objective[result.reachable]
    print(f"{len(result)} points in {len(chunks)} chunks on {workers} workers: {elapsed:.2f} s "
          f"({len(result) / elapsed:.0f} points/s), {result.reachable.sum()} reachable")
    if rel.size:
        print(f"B / ||K_CD||_G: min {rel.min():.4f}, median {np.median(rel):.4f}, max {rel.max():.4f}; "
              f"{int((result.minima > 1).sum())} points found more than one local minimum; wrote {args.out}")


if __name__ == "__main__":
    main()
