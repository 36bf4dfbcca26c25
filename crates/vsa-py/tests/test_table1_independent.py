"""Table I recomputed by a tool that shares no code with the project: `scripts/recompute_table1.py` (numpy and
the standard library only) reads `table1_rows.json` of the quick reproduction's Table I, recomputes every
number from the URDF, the scenario file, q and k, and must agree with the stored rows, table1.json, table1.csv and report.md;
any changed input or stored number must make it fail. Its own kinematics are checked against the Pinocchio
reference files."""

import importlib.util
import json
import os
import shutil
import subprocess
import sys

import numpy as np
import pytest

from conftest import REFERENCE_ROBOTS, ROOT, reference

SCRIPT = ROOT / "scripts" / "recompute_table1.py"
FILES = ("table1_rows.json", "table1.json", "table1.csv", "report.md")
# Run the script with the project's package and Pinocchio made unimportable: it must not need them.
BLOCKED = "import runpy, sys; sys.modules.update(vsa_stiffness=None, pinocchio=None); sys.argv = sys.argv[1:]; " \
          "runpy.run_path(sys.argv[0], run_name='__main__')"


def xtask():
    """The xtask binary (`cargo xtask test` names itself in VSA_XTASK), else cargo builds it."""
    exe = os.environ.get("VSA_XTASK")
    return [exe] if exe else ["cargo", "run", "--quiet", "--release", "-p", "xtask", "--"]


@pytest.fixture(scope="module")
def reproduction(tmp_path_factory):
    out = tmp_path_factory.mktemp("table1")
    r = subprocess.run([*xtask(), "reproduce", "--quick", "--only", "table1", "--out", str(out)], cwd=ROOT,
                       capture_output=True, text=True)
    assert r.returncode == 0, r.stdout + r.stderr
    return out


def recompute(folder, *extra):
    r = subprocess.run([sys.executable, "-c", BLOCKED, str(SCRIPT), str(folder / "table1_rows.json"),
                        "--require-all", *extra], capture_output=True, text=True)
    return r.returncode, r.stdout, r.stderr


def edited_copy(reproduction, tmp_path, name, edit):
    for f in FILES:
        shutil.copy(reproduction / f, tmp_path / f)
    path = tmp_path / name
    text = path.read_text()
    new = edit(text)
    assert new != text, f"the edit of {name} did not apply"
    path.write_text(new)
    return tmp_path


def test_every_table1_number_is_recomputed_from_the_urdf_q_and_k(reproduction):
    code, out, err = recompute(reproduction)
    assert code == 0, out + err
    rows = json.loads((reproduction / "table1_rows.json").read_text())
    assert len(rows) == 4
    for row in rows:
        who = f"{row['system']} / {row['method']}"
        for what in ("K_C of eq. (4)", "rel_t", "axis_r_deg", "coupling", "tool position error"):
            assert any(l.startswith(f"{who}: {what}") and l.endswith(" ok") for l in out.splitlines()), (who, what)
        for where in ("table1.csv", "report.md"):
            assert f"{where} {who}: relative_B" in out
    for key in ("dof7.relative_B", "dof10.relative_B", "dof7.paper_method_relative_B", "dof10.pose_error"):
        assert f"table1.json {key}" in out
    assert ", 0 beyond tolerance" in out


def _row_edit(index, field, change):
    def edit(text):
        rows = json.loads(text)
        change(rows[index], field)
        return json.dumps(rows, indent=2)
    return edit


def _scale_item(i, factor):
    def change(row, field):
        row[field][i] *= factor
    return change


def _scale_key(key, factor):
    def change(row, field):
        row[field][key] *= factor
    return change


ROW10 = '10 DoF,"ours (analytic, screened)"'


def _value_edit(name, delta):
    def edit(text):
        values = json.loads(text)
        next(v for v in values if v["name"] == name)["value"] += delta
        return json.dumps(values, indent=2)
    return edit


@pytest.mark.parametrize("name, edit, differs", [
    # One joint stiffness of the 7-DoF row, 1e-6 relative: K_C moves beyond 1e-9.
    ("table1_rows.json", _row_edit(0, "k", _scale_item(2, 1 + 1e-6)), "7 DoF / ours (analytic, screened): K_C"),
    # One joint angle of the 10-DoF row: the tool leaves the target pose.
    ("table1_rows.json", _row_edit(2, "q", _scale_item(4, 1 + 1e-6)), "10 DoF / ours (analytic, screened): tool"),
    ("table1_rows.json", _row_edit(1, "errors", _scale_key("rel_r", 1 + 1e-4)), "7 DoF / ours, paper's FD search: rel_r"),
    # The task the row states must be the scenario file's (K_CD from its axes and eigenvalues, G of eq. 17).
    ("table1_rows.json", _row_edit(3, "desired_stiffness", lambda row, f: row[f][0].__setitem__(0, row[f][0][0] * 1.01)),
     "10 DoF / ours, paper's FD search: kd from"),
    ("table1_rows.json", _row_edit(0, "weights", lambda row, f: row[f][3].__setitem__(3, 1.0)),
     "7 DoF / ours (analytic, screened): g from"),
    ("table1.json", _value_edit("dof10.relative_B", 1e-5), "table1.json dof10.relative_B"),
    # The first number of the 10-DoF analytic row (D_T^Rot) gains a leading digit.
    ("table1.csv", lambda t: t.replace(f"\n{ROW10},", f"\n{ROW10},1"),
     "table1.csv 10 DoF / ours (analytic, screened): axis_t_deg"),
])
def test_a_changed_input_or_stored_number_fails(reproduction, tmp_path, name, edit, differs):
    folder = edited_copy(reproduction, tmp_path, name, edit)
    code, out, err = recompute(folder)
    assert code == 1, out + err
    bad = [l for l in out.splitlines() if l.endswith("DIFFERS")]
    assert any(l.startswith(differs) for l in bad), bad


def test_a_changed_report_cell_fails(reproduction, tmp_path):
    rows = json.loads((reproduction / "table1_rows.json").read_text())
    coupling = rows[0]["errors"]["coupling"]
    printed, moved = f"| {coupling:.3f} |", f"| {coupling + 0.002:.3f} |"
    folder = edited_copy(reproduction, tmp_path, "report.md", lambda t: t.replace(printed, moved, 1))
    code, out, _ = recompute(folder)
    assert code == 1
    assert any(l.startswith("report.md 7 DoF / ours (analytic, screened): coupling") and l.endswith("DIFFERS")
               for l in out.splitlines())


def test_bad_input_is_named(reproduction, tmp_path):
    folder = edited_copy(reproduction, tmp_path, "table1_rows.json",
                         lambda t: t.replace('"tip": "lwr_flange"', '"tip": "lwr_hand"', 1))
    code, out, err = recompute(folder)
    assert code == 2
    assert "lwr_hand" in err and "lwr4" in err


def _script():
    spec = importlib.util.spec_from_file_location("recompute_table1", SCRIPT)
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


@pytest.mark.parametrize("name", REFERENCE_ROBOTS)
def test_the_scripts_kinematics_agree_with_pinocchio(name):
    script, ref = _script(), reference(name)
    chain = script.parse_chain(ROOT / ref["urdf"], None, ref["tip"])
    for case in ref["cases"]:
        t, jac = script.kinematics(chain, case["q"])
        r = t[:3, :3]
        assert np.abs(t[:3, 3] - case["position"]).max() < 1e-12
        assert np.abs(r - np.array(case["rotation"])).max() < 1e-12
        assert np.abs(jac - np.array(case["jacobian"]["world_aligned"])).max() < 1e-12
        tool = np.kron(np.eye(2), r.T) @ jac
        assert np.abs(tool - np.array(case["jacobian"]["tool"])).max() < 1e-12
