"""Shared fixtures of the vsa_stiffness test suite: paths into the repository's fixtures/ folder."""

import json
import os
import pathlib

import pytest
from hypothesis import settings

# The same examples on every run, so that a test run (CI) is reproducible; VSA_HYPOTHESIS_EXPLORE=1 draws new
# ones (what hypothesis does by default) to look for failures, which it then keeps in .hypothesis/.
settings.register_profile("reproducible", derandomize=True)
settings.register_profile("explore", derandomize=False)
settings.load_profile("explore" if os.environ.get("VSA_HYPOTHESIS_EXPLORE") else "reproducible")

import vsa_stiffness as vsa

ROOT = pathlib.Path(__file__).resolve().parents[3]
FIXTURES = ROOT / "fixtures"
REFERENCE = FIXTURES / "reference"
ROBOTS = FIXTURES / "robots"
TASKS = FIXTURES / "tasks"

# The Pinocchio reference files (fixtures/reference/generate_pinocchio.py), one per robot.
REFERENCE_ROBOTS = ["panda", "lwr4", "lwr4_on_base", "ur5", "planar2"]


def reference(name):
    """The parsed fixtures/reference/<name>.json."""
    return json.loads((REFERENCE / f"{name}.json").read_text())


def reference_robot(name):
    """The Robot of a reference file, loaded from the URDF it names."""
    ref = reference(name)
    return vsa.Robot.from_urdf(str(ROOT / ref["urdf"]), tip=ref["tip"]), ref


@pytest.fixture(scope="session")
def panda():
    return vsa.Robot.from_urdf(str(ROBOTS / "panda.urdf"), tip="panda_flange")


@pytest.fixture(scope="session")
def lwr4():
    return vsa.Robot.from_urdf(str(ROBOTS / "lwr4.urdf"), tip="lwr_flange")
