"""The one table of option ranges (libirk/include/irk/option_ranges.hpp), walked through the Python
door: each end is taken by the setter (or constructor) and the number just past it is refused with
the words the scenario file gives after its key for the same value (tests/option_ranges_test.cpp
walks the C++ API and the file reader)."""

import json
import re

import pytest

import irk
from test_door_validation import PLANAR_Q, ROBOTS, circle, past, python_words

# An entry set by a constructor rather than a setter.
RANGED_CONSTRUCTORS = {
    "CircleTrajectory.radius": lambda v: circle(radius=v),
    "CircleTrajectory.period": lambda v: circle(period=v),
    "OccupancyMapOptions.resolution": lambda v: irk.OccupancyMap(resolution=v),
}


def set_ranged(name, value):
    """Sets the table's entry `name` to value as Python does: its setter, or its constructor."""
    if name in RANGED_CONSTRUCTORS:
        return RANGED_CONSTRUCTORS[name](value)
    cls, field = name.split(".")
    obj = getattr(irk, cls)()
    setattr(obj, field, value)
    assert getattr(obj, field) == value


def range_file_words(tmp_path, entry, value):
    """What a scenario file says after 'FILE: KEY (line N): ' for entry's key set to value."""
    s = {"name": "ranges",
         "robot": {"urdf": str(ROBOTS / "planar4/planar4.urdf"), "tip": "tip", "initial_q": PLANAR_Q},
         "task": {"axes": ["x", "y"], "trajectory": {"type": "circle", "center": [1.8, 0, 0], "radius": 0.6, "period": 12}},
         "obstacles": [{"name": "disc", "shape": "sphere", "radius": 0.1, "pose": {"position": [3.1, -0.65, 0]}}],
         "controller": {"duration": 0.2}, "methods": ["irk", "dls"]}
    *sections, key = entry["file_key"].split(".")
    if sections == ["obstacles[k]"]:
        (tmp_path / "cloud.xyz").write_text("5 5 0\n")
        s["obstacles"].append({"name": "cloud", "shape": "point_cloud", "file": str(tmp_path / "cloud.xyz"), key: value})
        shown = "obstacles[1]." + key
    else:
        if sections[0] in ("camera", "self_filter"):
            # Read with perception: camera (which needs the MuJoCo plant); min_range and max_range
            # with a partner valid at both ends of the other's range.
            s.update({"plant": "mujoco", "perception": "camera", "camera": {"min_range": 0, "max_range": 1000}})
        where = s
        for section in sections:
            where = where.setdefault(section, {})
        where[key] = value
        shown = entry["file_key"]
    path = tmp_path / "ranges.yaml"
    path.write_text(json.dumps(s, indent=1))  # JSON is YAML; repr's digits read back exactly
    with pytest.raises(irk.InputError) as caught:
        irk.Scenario.load(path)
    found = re.match(r"^" + re.escape(f"{path}: {shown}") + r" \(line \d+\): (.*)$", str(caught.value), re.S)
    assert found, str(caught.value)
    return found.group(1)


def test_the_table_of_ranges_is_every_door_s_in_the_file_s_words(tmp_path):
    entries = irk.option_ranges()
    assert len({e["name"] for e in entries}) == len(entries) > 20
    for e in entries:
        for end in (e["lo"], e["hi"]):
            set_ranged(e["name"], end)  # each end is taken
        for value in past(e["lo"], e["hi"]):
            words = python_words(lambda: set_ranged(e["name"], value), e["name"])
            assert words.startswith(f"expected a value in ["), (e, words)
            assert words == range_file_words(tmp_path, e, value), e

