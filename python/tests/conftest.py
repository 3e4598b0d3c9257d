"""Shared fixtures of the Python tests. ctest runs them with PYTHONPATH at the build tree's package
and these variables: IRK_PROJECT_DIR (the source tree), IRK_SHARED_DIR (the real robots and clouds,
may be absent), IRK_CLI (the irk binary), IRK_PYTHON_REFERENCE (the C++ kinematics printer)."""

import os
import pathlib
import subprocess

import numpy as np
import pytest

import irk

PROJECT = pathlib.Path(os.environ.get("IRK_PROJECT_DIR", pathlib.Path(__file__).resolve().parents[2]))
SHARED = pathlib.Path(os.environ.get("IRK_SHARED_DIR", PROJECT.parent / "shared"))


@pytest.fixture
def project():
    return PROJECT


@pytest.fixture
def shared():
    if not (SHARED / "robots").is_dir():
        pytest.skip(f"the real robots and clouds are not at {SHARED} (set IRK_SHARED_DIR)")
    return SHARED


def tool(name):
    path = os.environ.get(name)
    if not path or not os.path.exists(path):
        pytest.skip(f"{name} is not set to a built program (ctest sets it)")
    return path


@pytest.fixture
def cli():
    return tool("IRK_CLI")


@pytest.fixture
def reference_program():
    return tool("IRK_PYTHON_REFERENCE")


def run_cli(cli, *args, cwd=None):
    """Runs the irk tool; returns (exit code, stdout, stderr)."""
    p = subprocess.run([cli, *map(str, args)], capture_output=True, text=True, cwd=cwd, timeout=600)
    return p.returncode, p.stdout, p.stderr


@pytest.fixture
def irk7(project):
    return irk.RobotModel.from_urdf(project / "robots/irk7/irk7.urdf", tip="irk7_tool0",
                                    joint_limits=project / "robots/irk7/joint_limits.yaml")


IRK7_Q = np.array([0.3, -0.6, 0.2, 1.4, -0.3, 0.8, 0.1])
