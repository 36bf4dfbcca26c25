#!/usr/bin/env python3
"""Recompute the reproduction's Table I from the URDF, the scenario file, q and k, with numpy alone.

    python3 scripts/recompute_table1.py target/reproduce/table1_rows.json

For every row of `table1_rows.json` (`cargo xtask reproduce` writes it beside `table1.json`): parse the URDF
with xml.etree, walk the chain from the base (the row's `base` or the root link) to `tip`, compute the forward
kinematics and the Jacobian; check q against the URDF's limits, k against its bounds and the tool against the
target pose of the row's scenario file (the task, K_CD, the bounds and G are rebuilt from that file by
table1_scenario.py and checked against the row); compute eq. (4), K_C = (J diag(1/k) J^T)^-1 in the row's frame (`tool`: tool axes,
`world`: base axes, both at the tool point) against `obtained_stiffness`, the error vector of eq. (11) against
`errors`, and B / ||K_CD||_G with the row's weights G. Then check the Table I numbers made from the rows:
`table1.json` (relative B of both searches, pose error), `table1.csv` and the Table I rows of `report.md`.

Prints every recomputed number beside the stored one; exit status 1 when one is beyond its tolerance, 2 on
unreadable input. Tolerances:
  - matrices: 1e-9 of the largest entry. Both sides invert J C J^T in double precision from the same inputs;
    kinematics rounding (1e-16) grows with cond(J C J^T) (printed; 1.5e3 and 3e3 for the default scenarios):
    they agree to 1e-13, while one k changed by 1e-6 of itself moves K_C by 3e-7.
  - errors and relative B: 1e-6, absolute for degrees and fractions, relative above 1. An axis moves by
    (matrix error) / (eigenvalue gap), an eigenvalue by the matrix error: they agree to 1e-11.
  - pose: the tool within 1e-9 m and rad of the target (what the search guarantees); the stored pose error
    within 1e-9 m. report.md: half a unit of the last printed digit.
Conventions: docs/CONVENTIONS.md (translation first, URDF rpy = Rz Ry Rx) and `error_vector` below.
"""

import argparse
import csv
import json
import math
import pathlib
import sys
import xml.etree.ElementTree as ET

import numpy as np

sys.path.insert(0, str(pathlib.Path(__file__).resolve().parent))  # its companion module below
import table1_scenario  # noqa: E402

MATRIX_RTOL = 1e-9
NUMBER_TOL = 1e-6
POSE_TOL = 1e-9
AXIS_SEPARATION = 1e-6
ROOT = pathlib.Path(__file__).resolve().parents[1]


class Bad(Exception):
    """Unreadable or inconsistent input (exit status 2)."""



def _floats(text, n, what):
    try:
        v = [float(x) for x in text.split()]
    except ValueError:
        v = []
    if len(v) != n:
        raise Bad(f"{what}: expected {n} numbers, got {text!r}")
    return np.array(v)


def rpy_matrix(r, p, y):
    """Rz(y) Ry(p) Rx(r)."""
    cr, sr, cp, sp, cy, sy = math.cos(r), math.sin(r), math.cos(p), math.sin(p), math.cos(y), math.sin(y)
    rx = np.array([[1, 0, 0], [0, cr, -sr], [0, sr, cr]])
    ry = np.array([[cp, 0, sp], [0, 1, 0], [-sp, 0, cp]])
    rz = np.array([[cy, -sy, 0], [sy, cy, 0], [0, 0, 1]])
    return rz @ ry @ rx


def axis_angle(axis, angle):
    """Rodrigues' rotation about a unit axis."""
    k = np.array([[0, -axis[2], axis[1]], [axis[2], 0, -axis[0]], [-axis[1], axis[0], 0]])
    return np.eye(3) + math.sin(angle) * k + (1 - math.cos(angle)) * (k @ k)


def _joint(path, j):
    """One `<joint>`: name, type, parent link, origin (4 x 4), unit axis, limits (lower, upper) or None."""
    name, kind, parent, child = j.get("name"), j.get("type"), j.find("parent"), j.find("child")
    if parent is None or child is None:
        raise Bad(f"{path}: joint {name!r} without parent or child")
    o, a, lim = j.find("origin"), j.find("axis"), j.find("limit")
    o = {} if o is None else o.attrib
    t = np.eye(4)
    t[:3, :3] = rpy_matrix(*_floats(o.get("rpy", "0 0 0"), 3, f"{path}: joint {name!r} origin rpy"))
    t[:3, 3] = _floats(o.get("xyz", "0 0 0"), 3, f"{path}: joint {name!r} origin xyz")
    axis = _floats("1 0 0" if a is None else a.get("xyz", "1 0 0"), 3, f"{path}: joint {name!r} axis")
    if kind != "fixed" and not np.linalg.norm(axis) > 0:
        raise Bad(f"{path}: joint {name!r} has a zero axis")
    limits = None
    if kind in ("revolute", "prismatic") and lim is not None and lim.get("lower") and lim.get("upper"):
        limits = (float(lim.get("lower")), float(lim.get("upper")))
    axis = axis if kind == "fixed" else axis / np.linalg.norm(axis)
    return child.get("link"), dict(name=name, type=kind, parent=parent.get("link"), origin=t, axis=axis,
                                   limits=limits)


def parse_chain(path, base, tip):
    """The joints (dicts of `_joint`) from `base` (None: the URDF's root link) to `tip`."""
    try:
        robot = ET.parse(path).getroot()
    except (OSError, ET.ParseError) as e:
        raise Bad(f"{path}: {e}") from e
    by_child = dict(_joint(path, j) for j in robot.findall("joint"))
    links = {link.get("name") for link in robot.findall("link")}
    roots = sorted(links - set(by_child))
    if base is None:
        if len(roots) != 1:
            raise Bad(f"{path}: {len(roots)} root links {roots}, name the base")
        base = roots[0]
    for link in (base, tip):
        if link not in links:
            raise Bad(f"{path}: no link {link!r}")
    chain, link = [], tip
    while link != base:
        if link not in by_child:
            raise Bad(f"{path}: link {base!r} is not an ancestor of {tip!r}")
        j = by_child[link]
        if j["type"] not in ("revolute", "continuous", "prismatic", "fixed"):
            raise Bad(f"{path}: joint {j['name']!r} of type {j['type']!r} is not supported")
        chain.append(j)
        link = j["parent"]
    return chain[::-1]


def kinematics(chain, q):
    """Tool pose (4 x 4) and the 6 x n Jacobian with base axes at the tool point, rows [v; w]."""
    movable = [j for j in chain if j["type"] != "fixed"]
    if len(movable) != len(q):
        raise Bad(f"q has {len(q)} values, the chain {len(movable)} joints")
    t, cols, it = np.eye(4), [], iter(q)
    for j in chain:
        t = t @ j["origin"]
        if j["type"] == "fixed":
            continue
        qi, z = next(it), t[:3, :3] @ j["axis"]
        cols.append((j["type"], z, t[:3, 3].copy()))
        m = np.eye(4)
        if j["type"] == "prismatic":
            m[:3, 3] = qi * j["axis"]
        else:
            m[:3, :3] = axis_angle(j["axis"], qi)
        t = t @ m
    p = t[:3, 3]
    jac = np.zeros((6, len(cols)))
    for i, (kind, z, pi) in enumerate(cols):
        jac[:, i] = np.r_[z, 0, 0, 0] if kind == "prismatic" else np.r_[np.cross(z, p - pi), z]
    return t, jac


def rotation_angle(r):
    s = 0.5 * np.array([r[2, 1] - r[1, 2], r[0, 2] - r[2, 0], r[1, 0] - r[0, 1]])
    return math.atan2(np.linalg.norm(s), 0.5 * (np.trace(r) - 1))



def stiffness(jac, k):
    """Eq. (4) and the condition number of J diag(1/k) J^T."""
    cc = jac @ np.diag(1.0 / np.asarray(k)) @ jac.T
    cond = np.linalg.cond(cc)
    if not cond < 1e12:
        raise Bad(f"J diag(1/k) J^T is singular (condition number {cond:.1e}): eq. (4) is undefined")
    kc = np.linalg.inv(cc)
    return 0.5 * (kc + kc.T), cond


def principal(m):
    w, v = np.linalg.eigh(0.5 * (m + m.T))
    if np.linalg.det(v) < 0:
        v[:, 2] = -v[:, 2]
    return w, v


def separated(w):
    scale = max(abs(w[2]), abs(w[0]), sys.float_info.min)
    return w[1] - w[0] > AXIS_SEPARATION * scale, w[2] - w[1] > AXIS_SEPARATION * scale


def axis_error(d, o):
    """(angle in degrees or None, definition) between the principal frames of two 3 x 3 blocks."""
    (wd, pd), (wo, po) = principal(d), principal(o)
    (d01, d12), (o01, o12) = separated(wd), separated(wo)
    s01, s12 = d01 and o01, d12 and o12
    if s01 and s12:
        rel = pd.T @ po
        flips = ([1, 1, 1], [1, -1, -1], [-1, 1, -1], [-1, -1, 1])
        return math.degrees(min(rotation_angle(rel @ np.diag(s)) for s in flips)), "full"
    unique = 0 if s01 and not s12 else 2 if s12 and not s01 else None
    if unique is None:
        return None, "undefined"
    a, b = pd[:, unique], po[:, unique]
    return math.degrees(math.atan2(np.linalg.norm(np.cross(a, b)), min(abs(a @ b), 1.0))), "unique-axis-only"


def relative(d, o):
    wd, wo = principal(d)[0], principal(o)[0]
    return sum(abs(a - b) / (0.5 * (a + b)) if a + b > 0 else 0.0 for a, b in zip(wd, wo)) / 3


def error_vector(kd, ko):
    """Eq. (11), with the keys of `vsa stiffness --json`. Principal axes of the 3 x 3 blocks paired by sorted
    eigenvalue, both frames proper rotations, the smallest angle over the four sign flips that keep them
    proper; eigenvalues closer than 1e-6 of the largest: only the unique axis's angle; the relative error is
    the mean of |l - l~| / ((l + l~) / 2); the coupling the largest entry of the off-diagonal blocks."""
    at, adt = axis_error(kd[:3, :3], ko[:3, :3])
    ar, adr = axis_error(kd[3:, 3:], ko[3:, 3:])
    return dict(axis_t_deg=at, axis_r_deg=ar, axis_t_defined=adt, axis_r_defined=adr,
                rel_t=relative(kd[:3, :3], ko[:3, :3]), rel_r=relative(kd[3:, 3:], ko[3:, 3:]),
                coupling=float(max(np.abs(ko[:3, 3:]).max(), np.abs(ko[3:, :3]).max())))


def weighted_norm(g, a):
    return math.sqrt(float(np.sum(g * a * a)))



class Checks:
    """Every comparison, printed as a table; `failed` counts those beyond their tolerance."""

    def __init__(self):
        self.lines, self.failed = [], 0

    def number(self, what, recomputed, stored, tol, relative=True):
        """|recomputed - stored| <= tol (times max(|stored|, 1) if `relative`); None must match None."""
        if recomputed is None or stored is None:
            both = recomputed is None and stored is None
            ok, diff = both, 0.0 if both else math.inf
        else:
            diff = abs(recomputed - stored)
            ok = diff <= (tol * max(abs(stored), 1.0) if relative else tol)
        self._add(what, recomputed, stored, diff, tol, ok)

    def matrix(self, what, recomputed, stored):
        stored = np.asarray(stored, dtype=float)
        if stored.shape != recomputed.shape:
            raise Bad(f"{what}: shape {stored.shape}, expected {recomputed.shape}")
        scale = np.abs(stored).max()
        diff = np.abs(recomputed - stored).max()
        self._add(f"{what} (|diff| relative)", f"max |entry| {np.abs(recomputed).max():.6g}",
                  f"max |entry| {scale:.6g}", diff / scale, MATRIX_RTOL, diff <= MATRIX_RTOL * scale)

    def claim(self, what, value, ok, required):
        """A recomputed value that must satisfy `required` (a bound, printed in the stored column)."""
        self._add(what, value, required, None, None, ok)

    def _add(self, what, recomputed, stored, diff, tol, ok):
        self.failed += not ok
        self.lines.append((what, _fmt(recomputed), _fmt(stored), "-" if diff is None else f"{diff:.1e}",
                           "-" if tol is None else f"{tol:.0e}", "ok" if ok else "DIFFERS"))

    def print(self):
        heads = ("quantity", "recomputed", "stored", "|diff|", "tol", "")
        widths = [max(len(h), *(len(l[i]) for l in self.lines)) for i, h in enumerate(heads)]
        for line in [heads, *self.lines]:
            print("  ".join(c.ljust(w) for c, w in zip(line, widths)).rstrip())


def _fmt(v):
    return "undefined" if v is None else f"{v:.12g}" if isinstance(v, float) else str(v)


def task_of(row, root, checks, name):
    """The row's task rebuilt from its scenario file (table1_scenario.py), each part checked against what the
    row states; the row's own values only where the scenario cannot be read (Python < 3.11)."""
    stored = {"kd": np.asarray(row["desired_stiffness"], float), "k_min": np.asarray(row["k_min"], float),
              "k_max": np.asarray(row["k_max"], float), "position": np.asarray(row["pose"]["position"], float),
              "rotation": np.asarray(row["pose"]["rotation"], float), "g": np.asarray(row["weights"], float)}
    try:
        rebuilt = table1_scenario.rebuild(root, row, rpy_matrix)
    except (OSError, KeyError, ValueError) as e:
        raise Bad(f"{name}: scenario {row.get('scenario')!r}: {e}") from e
    if rebuilt is None:
        print(f"note: Python {sys.version.split()[0]} has no tomllib: the task of {name} is the row's own")
        return stored
    task = dict(zip(("kd", "k_min", "k_max", "position", "rotation", "g"), rebuilt))
    for key, value in task.items():
        checks.matrix(f"{name}: {key} from {row['scenario']}", np.atleast_2d(value), np.atleast_2d(stored[key]))
    return task


def recompute_row(row, root, checks):
    """Checks one row; returns its recomputed numbers (the errors, relative B, the position error)."""
    name = f"{row['system']} / {row['method']}"
    chain = parse_chain(root / row["robot"], row.get("base"), row["tip"])
    q, k = np.asarray(row["q"], float), np.asarray(row["k"], float)
    movable = [j for j in chain if j["type"] != "fixed"]
    outside = [j["name"] for j, qi in zip(movable, q) if j["limits"] and not j["limits"][0] <= qi <= j["limits"][1]]
    checks.claim(f"{name}: q inside the URDF's joint limits", f"outside: {', '.join(outside) or 'none'}",
                 not outside, f"{len(movable)} joints")
    task = task_of(row, root, checks, name)
    lo, hi = task["k_min"], task["k_max"]
    checks.claim(f"{name}: k in [k_min, k_max]", f"{k.min():.6g} .. {k.max():.6g}",
                 len(k) == len(q) and bool(np.all((lo <= k) & (k <= hi))), f"[{lo.min():g}, {hi.max():g}]")
    t, jac = kinematics(chain, q)
    target_p, target_r = task["position"], task["rotation"]
    pos_err = float(np.linalg.norm(t[:3, 3] - target_p))
    rot_err = rotation_angle(target_r.T @ t[:3, :3])
    checks.claim(f"{name}: tool position error (m)", pos_err, pos_err <= POSE_TOL, f"<= {POSE_TOL:g}")
    checks.claim(f"{name}: tool orientation error (rad)", rot_err, rot_err <= POSE_TOL, f"<= {POSE_TOL:g}")
    if row["frame"] == "tool":
        rt = t[:3, :3].T
        jac = np.block([[rt, np.zeros((3, 3))], [np.zeros((3, 3)), rt]]) @ jac
    elif row["frame"] != "world":
        raise Bad(f"{name}: frame {row['frame']!r} (expected \"tool\" or \"world\")")
    kc, cond = stiffness(jac, k)
    checks.matrix(f"{name}: K_C of eq. (4), cond(J C J^T) {cond:.1e}", kc, row["obtained_stiffness"])
    kd = task["kd"]
    errors = error_vector(kd, kc)
    for key, value in errors.items():
        if key not in row["errors"]:
            raise Bad(f"{name}: errors has no key {key!r}")
        if isinstance(value, str):
            checks.claim(f"{name}: {key}", value, value == row["errors"][key], row["errors"][key])
        else:
            checks.number(f"{name}: {key}", value, row["errors"][key], NUMBER_TOL)
    g = task["g"]
    errors["relative_B"] = weighted_norm(g, kc - kd) / weighted_norm(g, kd)
    errors["pose_error"] = pos_err
    return errors



# The numbers of table1.json each method's row gives (`dofN.` + name).
TABLE1_JSON = {"ours (analytic, screened)": ("relative_B", "pose_error"),
               "ours, paper's FD search": ("paper_method_relative_B",)}


def check_table1_json(path, rows, recomputed, checks):
    values = {v["name"]: v["value"] for v in json.loads(path.read_text())}
    for row, r in zip(rows, recomputed):
        if row["method"] not in TABLE1_JSON:
            raise Bad(f"{path}: unknown method {row['method']!r} (known: {', '.join(TABLE1_JSON)})")
        for what in TABLE1_JSON[row["method"]]:
            name = f"dof{row['system'].split()[0]}.{what}"
            if name not in values:
                raise Bad(f"{path}: no value {name!r}")
            pose = what == "pose_error"
            checks.number(f"table1.json {name}", r["pose_error" if pose else "relative_B"], values[name],
                          POSE_TOL if pose else NUMBER_TOL, relative=not pose)


CSV_KEYS = ("axis_t_deg", "axis_r_deg", "rel_t", "rel_r", "coupling", "relative_B")


def check_table1_csv(path, rows, recomputed, checks):
    with path.open(newline="") as f:
        table = {(r["dof"], r["method"]): r for r in csv.DictReader(f)}
    for row, r in zip(rows, recomputed):
        stored = table.get((row["system"], row["method"]))
        if stored is None:
            raise Bad(f"{path}: no row {row['system']}, {row['method']}")
        for key in CSV_KEYS:
            value = float(stored[key])
            checks.number(f"table1.csv {row['system']} / {row['method']}: {key}", r[key],
                          None if math.isnan(value) else value, NUMBER_TOL)


def _cell(text):
    """A printed cell of the report's Table I: (value, half a unit of its last digit), the unit stripped; a
    percentage as a fraction."""
    text = text.strip()
    if text == "undefined":
        return None, 0.0
    number, _, unit = text.partition(" ")
    digits = len(number.partition(".")[2])
    half = 0.5 * 10.0 ** -digits
    return (float(number) / 100, half / 100) if unit == "%" else (float(number), half)


def check_report(path, rows, recomputed, checks):
    """The rows of the Table I section of report.md, at their printed precision."""
    text = path.read_text()
    start = text.find("## Table I")
    if start < 0:
        raise Bad(f"{path}: no Table I section")
    end = text.find("\n## ", start + 1)
    section = text[start: end if end > 0 else len(text)]
    for row, r in zip(rows, recomputed):
        prefix = f"| {row['system']} | {row['method']} |"
        line = next((l for l in section.splitlines() if l.startswith(prefix)), None)
        if line is None:
            raise Bad(f"{path}: Table I has no row {prefix}")
        cells = line.strip("|").split("|")[2:8]
        for key, cell in zip(CSV_KEYS, cells):
            value, half = _cell(cell)
            checks.number(f"report.md {row['system']} / {row['method']}: {key}", r[key], value, half + 1e-12,
                          relative=False)


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("rows", type=pathlib.Path, help="table1_rows.json of a reproduction")
    ap.add_argument("--root", type=pathlib.Path, default=ROOT,
                    help="where the rows' robot paths are relative to (default: this repository)")
    ap.add_argument("--require-all", action="store_true",
                    help="fail when table1.json, table1.csv or report.md is not beside the rows (else: skipped)")
    args = ap.parse_args(argv)
    checks = Checks()
    try:
        rows = json.loads(args.rows.read_text())
        if not isinstance(rows, list) or not rows:
            raise Bad(f"{args.rows}: expected a non-empty JSON array of rows")
        recomputed = [recompute_row(row, args.root, checks) for row in rows]
        for name, check in (("table1.json", check_table1_json), ("table1.csv", check_table1_csv),
                            ("report.md", check_report)):
            path = args.rows.with_name(name)
            if path.exists():
                check(path, rows, recomputed, checks)
            elif args.require_all:
                raise Bad(f"{path} not found")
            else:
                print(f"{path} not found: not checked")
    except (Bad, OSError, KeyError, TypeError, ValueError, json.JSONDecodeError) as e:
        kind = f"missing key {e}" if isinstance(e, KeyError) else str(e)
        print(f"recompute_table1: {kind}", file=sys.stderr)
        return 2
    checks.print()
    print(f"{len(checks.lines)} comparisons, {checks.failed} beyond tolerance")
    return 1 if checks.failed else 0


if __name__ == "__main__":
    sys.exit(main())
