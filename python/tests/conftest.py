"""Shared fixtures of the Python tests. ctest runs them with PYTHONPATH at the build tree's package
and these variables: IRK_PROJECT_DIR (the source tree), IRK_SHARED_DIR_DEFAULT (the build's folder
of the real robots and clouds, may be absent; IRK_SHARED_DIR in the environment overrides it), IRK_CLI (the irk binary), IRK_PYTHON_REFERENCE (the C++ kinematics printer),
IRK_PYTEST_SKIP_CODE (the exit code of a run that passed but skipped some tests, which ctest
reports as skipped)."""

import os
import pathlib
import subprocess

import numpy as np
import pytest

import irk

PROJECT = pathlib.Path(os.environ.get("IRK_PROJECT_DIR", pathlib.Path(__file__).resolve().parents[2]))
# As the C++ tests find it: IRK_SHARED_DIR from the environment, else the build's default.
SHARED = pathlib.Path(os.environ.get("IRK_SHARED_DIR") or os.environ.get("IRK_SHARED_DIR_DEFAULT", PROJECT.parent / "shared"))


_skipped = []


def pytest_runtest_logreport(report):
    if report.skipped:
        _skipped.append(report.nodeid)


def pytest_sessionfinish(session, exitstatus):
    """A run with no failure but some skipped tests exits with IRK_PYTEST_SKIP_CODE (when set), so
    that ctest shows it as skipped, not passed."""
    code = os.environ.get("IRK_PYTEST_SKIP_CODE")
    if code and exitstatus == 0 and _skipped:
        session.exitstatus = int(code)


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
