"""view(): the page of `vsa view` for a posture, a result or a search; its scene, Jupyter display, saving."""

import html
import json
import re

import numpy as np
import pytest

import vsa_stiffness as vsa
from conftest import ROBOTS, TASKS
from test_documents import cli

LWR4 = ROBOTS / "lwr4.urdf"
TASK = TASKS / "lwr4_paper_like.toml"
Q = [0.1, 0.5, -0.2, -1.2, 0.3, 0.8, 0.0]
SCENE_TAG = '<script type="application/json" id="vsa-scene">'


@pytest.fixture(scope="module")
def task():
    return vsa.Task.from_toml(str(TASK))


def page_scene(page):
    """The scene JSON a page carries (what its script draws)."""
    m = re.search(re.escape(SCENE_TAG) + r"(.*?)</script>", page, re.S)
    assert m, "the page has no vsa-scene script"
    return json.loads(m.group(1))


def test_posture_view_shows_the_posture_and_its_best_stiffness(lwr4, task):
    v = vsa.view(lwr4, task, Q)
    scene = page_scene(v.html)
    assert scene == v.scene
    state = scene["states"][scene["initial"]]
    r = vsa.stiffness(lwr4, Q, task)
    assert state["q"] == Q
    assert state["k"] == r.to_dict()["k"]
    assert state["b"] == pytest.approx(r.objective, rel=1e-12)
    np.testing.assert_allclose(state["obtained"]["matrix"], r.cartesian_stiffness, rtol=1e-12, atol=1e-9)
    np.testing.assert_allclose(state["tool"]["position"], lwr4.fk(Q)[:3, 3], atol=1e-15)
    np.testing.assert_allclose(state["tool"]["rotation"], lwr4.fk(Q)[:3, :3], atol=1e-15)
    assert state["errors"]["rel_t"] == pytest.approx(r.errors["rel_t"], rel=1e-9)
    assert scene["robot"]["joint_names"] == lwr4.joint_names and scene["sliders"] == []
    # The same posture through its StiffnessResult gives the same scene.
    assert vsa.view(lwr4, task, r).scene == scene


def test_posture_options_change_the_view(lwr4, task):
    # The stiffness search of a redundant arm: one start against the automatic multi-start.
    one = vsa.view(lwr4, task, Q, starts=1).scene
    auto = vsa.view(lwr4, task, Q).scene
    assert one["states"][0]["k"] == vsa.stiffness(lwr4, Q, task, starts=1).to_dict()["k"]
    assert auto["states"][0]["k"] == vsa.stiffness(lwr4, Q, task).to_dict()["k"]


def test_view_equals_the_page_of_the_cli(lwr4, task, tmp_path):
    out = tmp_path / "cli.html"
    q = ",".join(map(str, Q))
    run = cli("view", "--urdf", str(LWR4), "--tip", "lwr_flange", "--task", str(TASK), "--q", q, "--out", str(out))
    assert run.returncode == 0, run.stderr
    assert page_scene(out.read_text()) == vsa.view(lwr4, task, Q).scene
    out = tmp_path / "search.html"
    run = cli("view", "--urdf", str(LWR4), "--tip", "lwr_flange", "--task", str(TASK), "--representatives", "6",
              "--sweep-samples", "5", "--out", str(out))
    assert run.returncode == 0, run.stderr
    assert page_scene(out.read_text()) == vsa.view(lwr4, task, representatives=6, sweep_samples=5).scene


def test_views_of_a_start_and_of_an_unpickled_result_equal_the_page_of_the_cli(lwr4, task, tmp_path):
    import pickle

    q0 = [0.2, 0.4, -0.1, -1.3, 0.2, 0.9, 0.1]
    out = tmp_path / "start.html"
    run = cli("view", "--urdf", str(LWR4), "--tip", "lwr_flange", "--task", str(TASK), "--representatives", "5",
              "--seed", "3", "--q0", ",".join(map(str, q0)), "--sweep-samples", "3", "--out", str(out))
    assert run.returncode == 0, run.stderr
    page = page_scene(out.read_text())
    assert page == vsa.view(lwr4, task, representatives=5, seed=3, q0=q0, sweep_samples=3).scene
    # The search of an unpickled result is run again by the same function: the same page.
    result = pickle.loads(pickle.dumps(vsa.optimize(lwr4, task, representatives=5, seed=3, q0=q0)))
    assert vsa.view(lwr4, task, result, sweep_samples=3).scene == page


def test_search_view_has_the_optimum_and_its_sliders(lwr4, task):
    result = vsa.optimize(lwr4, task, representatives=8)
    v = vsa.view(lwr4, task, result, sweep_samples=4)
    scene = v.scene
    best = scene["states"][scene["initial"]]
    np.testing.assert_array_equal(best["q"], result.q)
    assert best["b"] == pytest.approx(result.objective, rel=1e-12)
    kinds = {s["kind"]: s for s in scene["sliders"]}
    assert set(kinds) == {"local-optima", "self-motion"}
    optima = [scene["states"][i]["b"] for i in kinds["local-optima"]["states"]]
    assert optima == sorted(optima) and len(optima) == 8
    assert len(kinds["self-motion"]["states"]) <= 2 * 4 + 1
    # A new search with the same options shows the same scene (the search is deterministic).
    assert vsa.view(lwr4, task, representatives=8, sweep_samples=4).scene == scene
    # sweep_samples=0: no self-motion slider; more representatives: more optima on the slider.
    none = vsa.view(lwr4, task, result, sweep_samples=0).scene
    assert [s["kind"] for s in none["sliders"]] == ["local-optima"]
    more = vsa.view(lwr4, task, representatives=12, sweep_samples=0).scene
    assert len(more["sliders"][0]["states"]) == 12
    step = vsa.view(lwr4, task, result, sweep_samples=4, sweep_step=0.1).scene
    assert step != scene


def test_jupyter_display_is_an_iframe_with_the_whole_page(lwr4, task, tmp_path):
    v = vsa.view(lwr4, task, Q)
    shown = v._repr_html_()
    assert isinstance(shown, str) and shown.startswith("<iframe ") and shown.endswith("</iframe>")
    m = re.search(r'srcdoc="([^"]*)"', shown)
    assert m and html.unescape(m.group(1)) == v.html
    assert 'sandbox="allow-scripts"' in shown and "height: 600px" in shown
    assert "height: 300px" in v.iframe(height=300)
    path = tmp_path / "view.html"
    v.save(path)
    assert path.read_text() == v.html
    v.save(str(tmp_path / "again.html"))
    assert "B = " in repr(v)


def test_bad_view_input_raises_vsa_error(lwr4, panda, task, tmp_path):
    def raises(pattern):
        return pytest.raises(vsa.VsaError, match=pattern)

    with raises("q has 6 values"):
        vsa.view(lwr4, task, Q[:6])
    with raises(r"q\[2\] is NaN"):
        vsa.view(lwr4, task, [0, 0, float("nan"), 0, 0, 0, 0])
    with pytest.raises(TypeError, match="unexpected keyword argument 'representative'"):
        vsa.view(lwr4, task, representative=3)
    with raises("starts does not apply to the view of a search"):
        vsa.view(lwr4, task, starts=2)
    with raises("representatives does not apply to the view of a posture"):
        vsa.view(lwr4, task, Q, representatives=3)
    with raises("method 'fast' is not one of analytic, exhaustive, paper"):
        vsa.view(lwr4, task, method="fast")
    with raises("representatives must be a non-negative integer"):
        vsa.view(lwr4, task, representatives=-1)
    with raises("self-motion sweep: step -0.1 rad must be positive"):
        vsa.view(lwr4, task, representatives=4, sweep_step=-0.1)
    with raises("threads must be at least 1"):
        vsa.view(lwr4, task, representatives=4, threads=0)
    with raises("patience = 0: must be at least 1"):
        vsa.view(lwr4, task, representatives=4, patience=0)
    with raises("patience = 2: applies to the analytic search only"):
        vsa.view(lwr4, task, representatives=4, method="paper", patience=2)
    with raises("patience does not apply to the view of a posture"):
        vsa.view(lwr4, task, Q, patience=2)
    planar = vsa.Task(np.diag([100.0, 200.0, 5.0]), task_space=["vx", "vy", "wz"])
    with raises("view needs a spatial"):
        vsa.view(lwr4, planar, Q)
    other = vsa.Task(translational=[1e3, 2e3, 3e3], rotational=[10, 20, 30], axes_rpy_deg=[0, 0, 0])
    r = vsa.stiffness(lwr4, Q, task)
    with raises("computed for another task"):
        vsa.view(lwr4, other, r)
    with raises("is for joints"):
        vsa.view(panda, task, r)
    with raises("cannot write"):
        vsa.view(lwr4, task, Q).save(tmp_path / "no" / "such" / "dir.html")
    no_pose = vsa.Task(translational=[1e3, 2e3, 3e3], rotational=[10, 20, 30], axes_rpy_deg=[0, 0, 0])
    with raises("pose"):
        vsa.view(lwr4, no_pose)


def test_meshes_are_drawn_as_by_the_command(task, tmp_path):
    urdf = ROBOTS / "lwr4_meshes" / "lwr4_meshes.urdf"
    robot = vsa.Robot.from_urdf(str(urdf), tip="lwr_flange")
    assert not vsa.view(robot, task, Q).scene.get("meshes")
    with pytest.warns(UserWarning) as record:
        v = vsa.view(robot, task, Q, meshes=True)
    said = " ".join(str(w.message) for w in record)
    assert "missing.stl" in said and "link5.dae (link lwr_link_5) not drawn: only STL" in said
    links = [m["link"] for m in v.scene["meshes"]]
    assert links == ["lwr_base_link", "lwr_link_2", "lwr_link_4", "lwr_flange"]
    # The same page as `vsa view --meshes`.
    out = tmp_path / "cli.html"
    done = cli("view", "--urdf", str(urdf), "--tip", "lwr_flange", "--task", str(TASK),
               "--q=" + ",".join(map(str, Q)), "--meshes", "--out", str(out))
    assert done.returncode == 0, done.stderr
    assert page_scene(out.read_text())["meshes"] == v.scene["meshes"]
    # A robot built from text has no file: meshes=True says so, the URDF's path works.
    text = vsa.Robot.from_urdf_string(urdf.read_text(), tip="lwr_flange")
    with pytest.raises(vsa.VsaError, match="meshes=True needs a robot read with Robot.from_urdf"):
        vsa.view(text, task, Q, meshes=True)
    with pytest.warns(UserWarning):
        assert vsa.view(text, task, Q, meshes=str(urdf)).scene["meshes"] == v.scene["meshes"]
    # No visual at all: a warning, and the skeleton.
    with pytest.warns(UserWarning, match="No link mesh could be drawn"):
        bare = vsa.view(vsa.Robot.from_urdf(str(LWR4), tip="lwr_flange"), task, Q, meshes=True)
    assert not bare.scene.get("meshes")
    with pytest.raises(vsa.VsaError, match="package_dirs applies only with meshes"):
        vsa.view(robot, task, Q, package_dirs=[str(tmp_path)])
    with pytest.raises(TypeError, match="meshes must be True, False or the URDF file's path, got 3"):
        vsa.view(robot, task, Q, meshes=3)
    with pytest.raises(vsa.VsaError, match="meshes must be True, False or the URDF file's path, got ''"):
        vsa.view(robot, task, Q, meshes="")
    with pytest.raises(vsa.VsaError, match=r"view: meshes from .*panda.urdf: .*lwr_flange.*is it this robot's URDF"):
        vsa.view(robot, task, Q, meshes=str(ROBOTS / "panda.urdf"))
    with pytest.raises(TypeError, match="unexpected keyword argument 'mesh'"):
        vsa.view(robot, task, Q, mesh=True)
    with pytest.raises(vsa.VsaError, match=r"seed must be an integer from 0 to 2\*\*64 - 1, got -3"):
        vsa.view(robot, task, Q, seed=-3)
    # A pickled or copied robot keeps its URDF file, and so its meshes; so does one named relatively.
    import copy
    import os
    import pickle

    for clone in (pickle.loads(pickle.dumps(robot)), copy.deepcopy(robot)):
        with pytest.warns(UserWarning):
            assert vsa.view(clone, task, Q, meshes=True).scene["meshes"] == v.scene["meshes"]
    here = os.getcwd()
    try:
        os.chdir(urdf.parent)
        relative = vsa.Robot.from_urdf(urdf.name, tip="lwr_flange")
        os.chdir(tmp_path)
        with pytest.warns(UserWarning):
            assert vsa.view(relative, task, Q, meshes=True).scene["meshes"] == v.scene["meshes"]
    finally:
        os.chdir(here)


def test_an_unreachable_pose_names_the_task_and_the_position(lwr4):
    far = np.eye(4)
    far[:3, 3] = [3.0, 0.0, 0.5]
    with pytest.raises(vsa.VsaError, match=r"^Task\(\): \[pose\] position \[3.0000, 0.0000, 0.5000\] m"):
        vsa.view(lwr4, vsa.Task(np.eye(6) * 100.0, pose=far), representatives=2)

