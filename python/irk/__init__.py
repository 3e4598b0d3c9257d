"""irk: inverse redundant kinematics for robot arms, one quadratic program per control cycle.

Load a robot, make a controller and step it in your own loop::

    import numpy as np, irk
    model = irk.RobotModel.from_urdf("panda.urdf", tip="panda_hand")
    controller = irk.Controller(model, irk.ControllerOptions(dt=0.001))
    result = controller.step(q, qdot_prev, irk.TaskReference(pose), witnesses)

or read a scenario file and run its methods::

    run = irk.run_scenario("data/scenarios/irk7_moving_sphere.yaml")
    run.summary["methods"]["irk"]["min_clearance"]

Every error in what you give irk is an irk.InputError (a ValueError) whose message names the file,
the key, the line and the value, exactly as the irk command line prints it.
"""

from __future__ import annotations

import os as _os
from typing import Optional as _Optional, Union as _Union

from . import _irk
from ._irk import *  # noqa: F401,F403  (the compiled API; see __all__)
from ._irk import InputError  # noqa: F401

__version__ = "0.1.0"

__all__ = [name for name in dir(_irk) if not name.startswith("_")] + [
    "read_points",
    "pose",
    "run_scenario",
    "fields",
]


def fields(options) -> dict:
    """The fields of an options object (ControllerOptions, VpcmOptions, ...) as a dict, nested."""
    out = {}
    for name in dir(type(options)):
        if name.startswith("_") or not isinstance(getattr(type(options), name), property):
            continue
        value = getattr(options, name)
        if type(value).__module__.startswith("irk") and hasattr(type(value), "validate"):
            value = fields(value)
        out[name] = value
    return out


def _options_repr(self) -> str:
    items = ", ".join(f"{k}={v!r}" for k, v in fields(self).items())
    return f"{type(self).__name__}({items})"


for _cls in (_irk.TaskOptions, _irk.JointBoundOptions, _irk.OtmmOptions, _irk.VpcmOptions, _irk.QpSettings,
             _irk.ControllerOptions, _irk.BaselineOptions, _irk.ProximityOptions):
    _cls.__repr__ = _options_repr
del _cls


def pose(position=(0.0, 0.0, 0.0), rotation=None):
    """A 4x4 homogeneous transform from a position (3) and a rotation matrix (3x3, default identity)."""
    import numpy as np

    X = np.eye(4)
    X[:3, 3] = position
    if rotation is not None:
        X[:3, :3] = rotation
    return X


def read_points(path: _Union[str, "_os.PathLike[str]"]):
    """The points of a cloud file (.pcd, .ply, .xyz, .txt) as an N x 3 float32 array."""
    return _irk.read_point_cloud(path).points


def run_scenario(path: _Union[str, "_os.PathLike[str]"], output: _Optional[_Union[str, "_os.PathLike[str]"]] = None, *,
                 force: bool = False, methods: _Optional[str] = None, duration: _Optional[float] = None,
                 params: _Optional[_Union[str, "_os.PathLike[str]"]] = None,
                 max_steps: int = _irk.DEFAULT_MAX_STEPS, figures: str = "png") -> "_irk.Run":
    """Reads a scenario file and runs it, as `irk run PATH -o OUTPUT` does (in memory without output).

    methods ("a,b"), duration and params (a parameter file) override the file's, as irk run's
    --methods, --duration and --params do; figures ("png", "svg", "png,svg") as --figures.
    Returns a Run (logs and summary).
    """
    scenario = _irk.Scenario.load(path)
    scenario.override(methods=methods, duration=duration, params=params)
    return scenario.run(output=output, force=force, max_steps=max_steps, figures=figures)
