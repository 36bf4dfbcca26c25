"""Speed of the Python package beside Pinocchio's Python binding (measurement only, not a test).

    python benches/python/bench_python.py            # from the repository root

Needs the package built in release mode (`pip install ./crates/vsa-py`) and, for the comparison,
Pinocchio (`pip install pin`). Prints one line per measurement; docs/PERFORMANCE.md (Python section) has the
numbers of the last run and how they were obtained.
"""

import argparse
import json
import os
import pathlib
import subprocess
import sys
import time
import timeit

import numpy as np

import vsa_stiffness as vsa

ROOT = pathlib.Path(__file__).resolve().parents[2]
PANDA = ROOT / "fixtures" / "robots" / "panda.urdf"


def per_call(stmt, number, repeat=7):
    """Best-of-`repeat` time per call of `stmt` (seconds)."""
    return min(timeit.repeat(stmt, number=number, repeat=repeat)) / number


def cpu_per_call(fn, number, repeat=7):
    """Best-of-`repeat` CPU time of this thread per call of `fn` (seconds): on a loaded machine the wall
    time of a long call includes the time slices other processes got; the CPU time does not. Only for work
    that runs on the calling thread (a Python loop, `threads=1`)."""
    best = float("inf")
    for _ in range(repeat):
        t0 = time.thread_time()
        for _ in range(number):
            fn()
        best = min(best, time.thread_time() - t0)
    return best / number


def bench_jacobian(n_batch):
    robot = vsa.Robot.from_urdf(str(PANDA), tip="panda_flange")
    rng = np.random.default_rng(0)
    q = rng.uniform(robot.lower, robot.upper)
    t_vsa = per_call(lambda: robot.jacobian(q), 200_000)
    print(f"vsa robot.jacobian(q), Panda, world-aligned: {t_vsa * 1e6:.3f} us/call")
    t_pin = None
    try:
        import pinocchio as pin
    except ImportError:
        print("pinocchio not installed (pip install pin): no comparison")
    else:
        model = pin.buildModelFromUrdf(str(PANDA))
        data = model.createData()
        fid = model.getFrameId("panda_flange")
        frame = pin.ReferenceFrame.LOCAL_WORLD_ALIGNED
        j_pin = pin.computeFrameJacobian(model, data, q, fid, frame)
        np.testing.assert_allclose(robot.jacobian(q), j_pin, atol=1e-12)
        t_pin = per_call(lambda: pin.computeFrameJacobian(model, data, q, fid, frame), 200_000)
        print(
            f"pinocchio {pin.__version__} computeFrameJacobian(LOCAL_WORLD_ALIGNED), Panda: "
            f"{t_pin * 1e6:.3f} us/call  (vsa / pinocchio = {t_vsa / t_pin:.2f})"
        )
    qs = rng.uniform(robot.lower, robot.upper, size=(n_batch, robot.dof))
    robot.jacobians(qs)  # warm the thread pool
    t_loop = per_call(lambda: [robot.jacobian(q) for q in qs], 1, repeat=5)
    print(
        f"python loop over robot.jacobian, N = {n_batch}: {t_loop * 1e3:.2f} ms = "
        f"{t_loop / n_batch * 1e9:.0f} ns/Jacobian"
    )
    buffer = np.empty((n_batch, 6, robot.dof))
    runs = [
        (None, None, "all cores"),
        (None, buffer, "all cores, out= reused buffer"),
        (1, None, "1 thread"),
        (1, buffer, "1 thread, out= reused buffer"),
    ]
    for threads, out, label in runs:
        t = per_call(lambda: robot.jacobians(qs, threads=threads, out=out), 5, repeat=5)
        line = (
            f"vsa robot.jacobians(Q), N = {n_batch}, {label}: {t * 1e3:.2f} ms = {t / n_batch * 1e9:.0f} ns/Jacobian"
            f"  ({t_loop / t:.1f}x faster than the loop"
        )
        if t_pin is not None:
            line += f", {t_pin / (t / n_batch):.1f}x faster per Jacobian than the pinocchio call"
        print(line + ")")
    c_loop = cpu_per_call(lambda: [robot.jacobian(q) for q in qs], 1, repeat=5)
    c_one = cpu_per_call(lambda: robot.jacobians(qs, threads=1), 5, repeat=5)
    c_out = cpu_per_call(lambda: robot.jacobians(qs, threads=1, out=buffer), 5, repeat=5)
    print(
        f"CPU time of the calling thread, N = {n_batch}: loop {c_loop / n_batch * 1e9:.0f} ns/Jacobian, "
        f"jacobians(Q, threads=1) {c_one / n_batch * 1e9:.0f} ns/Jacobian ({c_loop / c_one:.1f}x), "
        f"with out= {c_out / n_batch * 1e9:.0f} ns/Jacobian ({c_loop / c_out:.1f}x)"
    )
    if t_pin is not None:
        c_pin = cpu_per_call(lambda: pin.computeFrameJacobian(model, data, q, fid, frame), 200_000, repeat=5)
        print(
            f"CPU time: pinocchio call {c_pin * 1e9:.0f} ns, jacobians(Q, threads=1) per Jacobian "
            f"{c_one / n_batch * 1e9:.0f} ns ({c_pin / (c_one / n_batch):.1f}x), with out= "
            f"{c_out / n_batch * 1e9:.0f} ns ({c_pin / (c_out / n_batch):.1f}x)"
        )
    for n_small in (10, 100, 1000, 5000):
        small = qs[:n_small]
        t = per_call(lambda: robot.jacobians(small), max(1, 20_000 // n_small), repeat=5)
        t_l = per_call(lambda: [robot.jacobian(q) for q in small], max(1, 2_000 // n_small), repeat=5)
        print(
            f"  N = {n_small}: jacobians {t / n_small * 1e9:.0f} ns/Jacobian, loop {t_l / n_small * 1e9:.0f} "
            f"ns/Jacobian ({t_l / t:.1f}x)"
        )


def bench_optimize(repeats):
    if not hasattr(vsa, "optimize"):
        print("vsa.optimize not in this build: skipped")
        return
    lwr4 = ROOT / "fixtures" / "robots" / "lwr4.urdf"
    task_file = ROOT / "fixtures" / "tasks" / "lwr4_paper_like.toml"
    robot = vsa.Robot.from_urdf(str(lwr4), tip="lwr_flange")
    task = vsa.Task.from_toml(str(task_file))
    vsa_bin = os.environ.get("VSA_BIN", str(ROOT / "target" / "release" / "vsa"))
    for n in (20, 100):
        py, inner = [], []
        for _ in range(repeats):
            t0 = time.perf_counter()
            r = vsa.optimize(robot, task, representatives=n, threads=1)
            py.append(time.perf_counter() - t0)
            inner.append(r.elapsed_s)  # the Rust search alone, timed inside the call
        d = min(py) - min(inner)
        print(
            f"vsa.optimize LWR4, N = {n}, 1 thread: call {min(py) * 1e3:.2f} ms, Rust search inside it "
            f"{min(inner) * 1e3:.2f} ms, binding overhead {d * 1e6:.0f} us ({d / min(inner) * 100:.2f} %)"
        )
        rust = []
        if pathlib.Path(vsa_bin).exists():
            for _ in range(repeats):
                out = subprocess.run(
                    [vsa_bin, "optimize", "--urdf", str(lwr4), "--tip", "lwr_flange", "--task", str(task_file),
                     "--representatives", str(n), "--threads", "1", "--json"],
                    check=True, capture_output=True, text=True,
                ).stdout
                rust.append(json.loads(out)["elapsed_s"])
        if rust:
            d = min(py) - min(rust)
            print(
                f"  the same search by the vsa command ({vsa_bin}): {min(rust) * 1e3:.2f} ms; "
                f"Python call - command search = {d * 1e6:+.0f} us ({d / min(rust) * 100:+.1f} %)"
            )


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--batch", type=int, default=20_000, help="configurations of the jacobians(Q) run")
    ap.add_argument("--repeats", type=int, default=5, help="runs of each optimize measurement")
    args = ap.parse_args()
    print(f"python {sys.version.split()[0]}, numpy {np.__version__}, vsa_stiffness {vsa.__version__}, {os.cpu_count()} cores")
    bench_jacobian(args.batch)
    bench_optimize(args.repeats)


if __name__ == "__main__":
    main()
