"""One episode: its seed, the scenario it is (a dict, then YAML text, then irk's own scenario reader),
and its run. Everything an episode is comes from the campaign and its seed: the same text twice."""

from __future__ import annotations

import math
import os
import re
import tempfile
from typing import Any, Dict, List, Optional, Tuple

import numpy as np
import yaml

from .. import InputError, Scenario, read_points
from .spec import Campaign, Family, Robot

PI = math.pi


def seed_of(campaign: Campaign, episode: int) -> int:
    """The episode's seed (0 <= seed < 2^63): the campaign's master seed and the episode's number."""
    state = np.random.SeedSequence([campaign.seed, episode]).generate_state(2, dtype=np.uint32)
    return int((int(state[0]) << 31) ^ int(state[1]))


_models: Dict[Tuple, Any] = {}
_clouds: Dict[str, Tuple[np.ndarray, float]] = {}


def _robot_block(robot: Robot) -> Dict[str, Any]:
    block: Dict[str, Any] = {"urdf": robot.urdf}
    if robot.tip:
        block["tip"] = robot.tip
    if robot.joint_limits:
        block["joint_limits"] = robot.joint_limits
    block.update(robot.extra)
    return block


def _model(robot: Robot):
    """The robot's model, read once per process through a scenario of it."""
    key = (robot.urdf, robot.tip, robot.joint_limits, tuple(sorted(robot.extra.items())))
    if key not in _models:
        probe = {"robot": _robot_block(robot), "controller": {"duration": 0.01},
                 "task": {"axes": ["x"], "trajectory": {"type": "line", "from": [0, 0, 0], "to": [0, 0, 0]}}}
        _models[key] = _load(probe, "robot").model
    return _models[key]


def _cloud(path: str) -> Tuple[np.ndarray, float]:
    """A cloud's centroid and its horizontal radius (the 90th percentile of the points' distances)."""
    if path not in _clouds:
        p = np.asarray(read_points(path), dtype=float)
        p = p[np.all(np.isfinite(p), axis=1)]
        centroid = p.mean(axis=0)
        radius = float(np.percentile(np.linalg.norm((p - centroid)[:, :2], axis=1), 90))
        _clouds[path] = (centroid, radius)
    return _clouds[path]


def _rpy(R: np.ndarray) -> List[float]:
    return [float(math.atan2(R[2, 1], R[2, 2])), float(math.asin(max(-1.0, min(1.0, -R[2, 0])))),
            float(math.atan2(R[1, 0], R[0, 0]))]


def _rotation(rpy) -> np.ndarray:
    r, p, y = rpy
    Rx = np.array([[1, 0, 0], [0, math.cos(r), -math.sin(r)], [0, math.sin(r), math.cos(r)]])
    Ry = np.array([[math.cos(p), 0, math.sin(p)], [0, 1, 0], [-math.sin(p), 0, math.cos(p)]])
    Rz = np.array([[math.cos(y), -math.sin(y), 0], [math.sin(y), math.cos(y), 0], [0, 0, 1]])
    return Rz @ Ry @ Rx


def _uniform(rng: np.random.Generator, interval: Tuple[float, float]) -> float:
    return float(rng.uniform(interval[0], interval[1])) if interval[1] > interval[0] else float(interval[0])


def _perpendicular(rng: np.random.Generator, d: np.ndarray) -> np.ndarray:
    """A random unit vector at right angles to the unit vector d."""
    while True:
        v = rng.normal(size=3)
        v -= v.dot(d) * d
        n = np.linalg.norm(v)
        if n > 1e-6:
            return v / n


def _configuration(rng: np.random.Generator, model) -> np.ndarray:
    """A random configuration in the middle 80 % of each joint's range (±π for a joint without limits)."""
    lo = np.maximum(np.asarray(model.lower_position_limits, dtype=float), -PI)
    hi = np.minimum(np.asarray(model.upper_position_limits, dtype=float), PI)
    mid, half = (lo + hi) / 2, (hi - lo) / 2 * 0.8
    return rng.uniform(mid - half, mid + half)


def _min_jerk_time(u: float) -> float:
    """τ in [0, 1] at which the minimum-jerk fraction 10τ³ − 15τ⁴ + 6τ⁵ is u (bisection)."""
    a, b = 0.0, 1.0
    for _ in range(60):
        m = (a + b) / 2
        a, b = (m, b) if 10 * m**3 - 15 * m**4 + 6 * m**5 < u else (a, m)
    return (a + b) / 2


def _trajectory(rng, model, family: Family) -> Tuple[np.ndarray, np.ndarray, np.ndarray, float]:
    """q0, the tip's start p0, its end point and the time to get there: a straight way of the family's
    length from p0 toward the tip at a second random configuration near q0 (both reachable)."""
    tip = model.tip_link
    for _ in range(1000):
        q0 = _configuration(rng, model)
        q1 = np.clip(q0 + rng.normal(0.0, 0.3, q0.size), model.lower_position_limits, model.upper_position_limits)
        p0 = model.link_pose(q0, tip)[:3, 3]
        d = model.link_pose(q1, tip)[:3, 3] - p0
        if np.linalg.norm(d) > 1e-3:
            break
    else:
        raise InputError("the robot's tip does not move over 1000 random configurations: no trajectory")
    length = _uniform(rng, family.length)
    to = p0 + d / np.linalg.norm(d) * length
    return q0, p0, to, length / _uniform(rng, family.speed)


def _shape(rng, shape: str, size: float, family: Family) -> Dict[str, Any]:
    if shape == "sphere":
        return {"radius": size}
    if shape == "box":
        return {"size": [float(2 * size * rng.uniform(0.5, 1.0)) for _ in range(3)]}
    if shape in ("cylinder", "capsule"):
        return {"radius": size, "length": float(2 * size * rng.uniform(1.0, 3.0))}
    return {"file": family.mesh, "scale": [size] * 3}


def _obstacles(rng, family: Family, p0, to, travel: float) -> List[Dict[str, Any]]:
    """Obstacles that cross the tip's way: each at a random point of it, offset from it by the family's
    offset, when the tip passes there, moving across the way at the family's speed."""
    d = (to - p0) / np.linalg.norm(to - p0)
    out = []
    count = int(rng.integers(family.obstacles[0], family.obstacles[1] + 1))
    for k in range(count):
        shape = str(rng.choice(family.shapes))
        size = _uniform(rng, family.size)
        u = float(rng.uniform(0.2, 0.8))
        crossing = p0 + u * (to - p0) + _perpendicular(rng, d) * _uniform(rng, family.offset)
        t_cross = _min_jerk_time(u) * travel
        velocity = _perpendicular(rng, d) * _uniform(rng, family.obstacle_speed)
        start = crossing - velocity * t_cross
        item: Dict[str, Any] = {"name": f"{shape}{k}", "shape": shape}
        item.update(_shape(rng, shape, size, family))
        item["pose"] = {"position": [float(x) for x in start], "rpy": [float(rng.uniform(-PI, PI)) for _ in range(3)]}
        if np.linalg.norm(velocity) > 0:
            item["motion"] = {"type": "constant_velocity", "linear": [float(x) for x in velocity]}
        out.append(item)
    return out


def _cloud_obstacle(rng, family: Family, p0, to) -> Dict[str, Any]:
    """One of the family's clouds, its near side at the family's offset from a point of the way."""
    path = family.clouds[int(rng.integers(len(family.clouds)))]
    centroid, radius = _cloud(path)
    yaw = float(rng.uniform(-PI, PI))
    angle = float(rng.uniform(-PI, PI))
    target = p0 + float(rng.uniform(0.2, 0.8)) * (to - p0)
    target = target + (radius + _uniform(rng, family.offset)) * np.array([math.cos(angle), math.sin(angle), 0.0])
    position = target - _rotation([0.0, 0.0, yaw]) @ centroid
    return {"name": "cloud", "shape": "point_cloud", "file": path, "resolution": family.resolution,
            "pose": {"position": [float(x) for x in position], "rpy": [0.0, 0.0, yaw]}}


MAX_DRAWS = 50  # scenes drawn again when the arm starts inside an obstacle; the last is kept


def _starts_clear(robot: Robot, q0, obstacles) -> bool:
    """Whether irk's reader accepts the start: no obstacle inside a link at initial_q."""
    try:
        _load({"robot": dict(_robot_block(robot), initial_q=[float(x) for x in q0]), "obstacles": obstacles,
               "controller": {"duration": 0.01},
               "task": {"axes": ["x"], "trajectory": {"type": "line", "from": [0, 0, 0], "to": [0, 0, 0]}}}, "start")
    except InputError as e:
        if "is inside link" in str(e):
            return False
    return True


def _lay(scenario: Dict[str, Any], dotted: str, value: Any) -> None:
    section, key = dotted.split(".", 1)
    scenario.setdefault(section, {})[key] = value


def scenario(campaign: Campaign, episode: int) -> Dict[str, Any]:
    """The episode as a scenario (a dict of a scenario file's keys)."""
    r, c, f = campaign.where(episode)
    robot, family, cell = campaign.robots[r], campaign.families[f], campaign.cells[c]
    seed = seed_of(campaign, episode)
    rng = np.random.default_rng(seed)
    model = _model(robot)
    for attempt in range(MAX_DRAWS):
        q0, p0, to, travel = _trajectory(rng, model, family)
        obstacles = _obstacles(rng, family, p0, to, travel)
        if family.clouds:
            obstacles.append(_cloud_obstacle(rng, family, p0, to))
        if not obstacles or _starts_clear(robot, q0, obstacles):
            break
    trajectory: Dict[str, Any] = {"type": "line", "from": [float(x) for x in p0], "to": [float(x) for x in to]}
    if family.hold > 0:
        trajectory["hold"] = family.hold
    s: Dict[str, Any] = {
        "name": f"{campaign.name}_{episode}",
        "description": (f"campaign {campaign.name} episode {episode}: robot {robot.name}, family {family.name}, "
                        f"parameter cell {c}, seed {seed}"),
        "robot": dict(_robot_block(robot), initial_q=[float(x) for x in q0]),
        "task": {"axes": list(family.axes), "trajectory": trajectory},
        "controller": dict(campaign.controller, duration=travel + family.hold),
        "methods": list(campaign.methods),
    }
    if obstacles:
        s["obstacles"] = obstacles
    if campaign.baselines:
        s["baselines"] = dict(campaign.baselines)
    for name, value in cell.items():
        _lay(s, name, value)
    if campaign.plant != "kinematic":
        s["plant"] = campaign.plant
    return s


def text(campaign: Campaign, episode: int) -> str:
    header = (f"# Episode {episode} of campaign {campaign.name} ({campaign.file}), seed {seed_of(campaign, episode)}:\n"
              f"# an ordinary scenario file, written by irk campaign show; irk run replays it.\n")
    return header + yaml.safe_dump(scenario(campaign, episode), sort_keys=False, default_flow_style=None, width=120)


def _load(s: Dict[str, Any], label: str, body: Optional[str] = None) -> Scenario:
    body = body if body is not None else yaml.safe_dump(s, sort_keys=False)
    fd, path = tempfile.mkstemp(prefix=f"irk-episode-{label}-", suffix=".yaml")
    try:
        with os.fdopen(fd, "w") as f:
            f.write(body)
        return Scenario.load(path)
    finally:
        os.unlink(path)


_ERROR = re.compile(r"^(?P<file>.*?): (?P<key>[\w.\[\]]+) \(line \d+\): (?P<problem>.*)$", re.S)


def _in_campaign_words(campaign: Campaign, episode: int, error: InputError) -> InputError:
    """A scenario reader's error on an episode, naming the campaign key that put the value there."""
    r, c, f = campaign.where(episode)
    m = _ERROR.match(str(error))
    where = f"episode {episode} (robot {campaign.robots[r].name}, family {campaign.families[f].name}, cell {c})"
    if m:
        key = m["key"]
        if key in campaign.cells[c]:
            ck = next(k for k in (f"parameters.grid.{key}", f"parameters.list[{c}].{key}") if k in campaign.lines.lines)
        elif key.startswith("robot."):
            ck = f"robots[{r}]" + key[len("robot"):]
        elif key.split(".", 1)[0] in ("controller", "baselines", "methods", "plant"):
            ck = key
        else:
            ck = f"families[{f}]"
        return InputError(f"{campaign.file}: {ck} (line {campaign.lines.line(ck)}): {m['problem']} (in {where})")
    return InputError(f"{campaign.file}: {where}: {error}")


def check(campaign: Campaign) -> None:
    """Builds and reads (without running) the first episode of every robot, cell and family."""
    seen = set()
    for e in range(campaign.total):
        r, c, f = campaign.where(e)
        if (r, c, f) in seen:
            continue
        seen.add((r, c, f))
        try:
            _load(scenario(campaign, e), "check")
        except InputError as error:
            raise _in_campaign_words(campaign, e, error) from None
        if len(seen) == len(campaign.robots) * len(campaign.cells) * len(campaign.families):
            return


def run(campaign: Campaign, episode: int) -> List[Dict[str, Any]]:
    """Runs an episode (every method, in memory): one row per method."""
    r, c, f = campaign.where(episode)
    try:
        loaded = _load({}, "run", text(campaign, episode))
        summary = loaded.run().summary
        error = ""
    except InputError as e:
        summary, error = {"methods": {m: {} for m in campaign.methods}}, str(_in_campaign_words(campaign, episode, e))
    d_s = loaded.simulation.safety_distance if not error else float("nan")
    return [{"episode": episode, "method": method, "seed": seed_of(campaign, episode),
             "robot": campaign.robots[r].name, "family": campaign.families[f].name, "cell": c,
             "safety_distance": d_s, "error": error, "metrics": metrics}
            for method, metrics in summary["methods"].items()]
