"""Shared fixtures: the bundled test robots (tests/data) and a collision-free Panda state."""

import os
from pathlib import Path

import pytest

import kinsweep

DATA = Path(os.environ.get("KINSWEEP_TEST_DATA", Path(__file__).resolve().parents[2] / "tests" / "data"))
PANDA_URDF = DATA / "panda" / "panda.urdf"
PANDA_SRDF = DATA / "panda" / "panda.srdf"

# Panda's "ready" pose, clear of self-collision; joint 2 moving.
PANDA_READY = {
    "panda_joint1": 0.0,
    "panda_joint2": -0.785,
    "panda_joint3": 0.0,
    "panda_joint4": -2.356,
    "panda_joint5": 0.0,
    "panda_joint6": 1.571,
    "panda_joint7": 0.785,
}


def panda_state(velocity=0.4):
    joints = {name: {"position": q} for name, q in PANDA_READY.items()}
    joints["panda_joint2"]["velocity"] = velocity
    joints["panda_finger_joint1"] = {"interval": [0.0, 0.04]}
    return {"joints": joints}


@pytest.fixture(scope="session")
def panda():
    return kinsweep.load_model(PANDA_URDF, srdf=PANDA_SRDF)


@pytest.fixture()
def monitor(panda):
    return kinsweep.Monitor(panda)
