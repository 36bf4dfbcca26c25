"""The atlas on a local Dask cluster (2 worker processes) equals the single-process atlas, bit for bit.

Skipped when dask.distributed is not installed, unless VSA_REQUIRE_DASK is set (`cargo xtask test` installs
dask and distributed and sets it, so that CI cannot skip this test silently).
"""

import os

import numpy as np
import pytest

import vsa_stiffness as vsa
from conftest import TASKS

if os.environ.get("VSA_REQUIRE_DASK"):
    import distributed  # noqa: F401  (fails the run when missing)
else:
    pytest.importorskip("distributed", reason="dask.distributed is not installed (pip install dask distributed)")

from distributed import Client, LocalCluster  # noqa: E402

BLOCK = 8


@pytest.fixture(scope="module")
def client():
    with LocalCluster(n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None) as cluster:
        with Client(cluster) as c:
            yield c


def test_atlas_over_dask_chunks_equals_one_process(client, lwr4):
    task = vsa.Task.from_toml(str(TASKS / "lwr4_paper_like.toml"))
    points = vsa.grid((0.3, 0.6, 8), (-0.2, 0.2, 4), (0.4, 1.3, 2))  # 64 points, some out of reach
    options = dict(representatives=3, block=BLOCK, threads=1)
    single = vsa.atlas(lwr4, task, points, **options)
    parts = [vsa.shard(len(points), i, 4, block=BLOCK) for i in range(4)]
    chunks = [points[s:e] for s, e in parts]
    # Robot, Task and the result travel by pickle; vsa.atlas itself by reference (the workers import it).
    futures = client.map(vsa.atlas, [lwr4] * 4, [task] * 4, chunks, pure=False, **options)
    results = client.gather(futures)
    workers = {w for f in futures for w in client.who_has([f])[f.key]}
    assert len(workers) == 2, "both worker processes should have computed chunks"
    whole = vsa.AtlasResult.concatenate(results)
    assert len(whole) == len(single) and 0 < single.reachable.sum() < len(single)
    for key, value in single.to_dict().items():
        if isinstance(value, np.ndarray):
            np.testing.assert_array_equal(getattr(whole, key), value, err_msg=key)
    assert whole.scale == single.scale and whole.joint_names == single.joint_names


def test_robot_and_task_arrive_intact_on_the_workers(client, lwr4):
    task = vsa.Task.from_toml(str(TASKS / "lwr4_paper_like.toml"))
    q = [0.1, 0.5, -0.2, -1.2, 0.3, 0.8, 0.0]
    np.testing.assert_array_equal(client.submit(vsa.Robot.fk, lwr4, q, pure=False).result(), lwr4.fk(q))
    assert client.submit(vsa.Task.to_toml, task, pure=False).result() == task.to_toml()
