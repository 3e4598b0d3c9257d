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

from .. import InputError, Mesh, Motion, Obstacle, Proximity, Scenario, VpcmOptions, read_point_cloud
from .spec import Campaign, Family, Robot

PI = math.pi


def seed_of(campaign: Campaign, episode: int) -> int:
    """The episode's seed (0 <= seed < 2^63): the campaign's master seed and the episode's number."""
    state = np.random.SeedSequence([campaign.seed, episode]).generate_state(2, dtype=np.uint32)
    return int((int(state[0]) << 31) ^ int(state[1]))


_robots: Dict[Tuple, Tuple[Any, Any]] = {}
_clouds: Dict[str, Tuple[Any, np.ndarray, float]] = {}
_meshes: Dict[str, Any] = {}


def _robot_block(robot: Robot) -> Dict[str, Any]:
    block: Dict[str, Any] = {"urdf": robot.urdf}
    if robot.tip:
        block["tip"] = robot.tip
    if robot.joint_limits:
        block["joint_limits"] = robot.joint_limits
    block.update(robot.extra)
    return block


def _robot(robot: Robot):
    """The robot's model and the proximity options its scenario gets (link geometry and the rest),
    read once per process through a scenario of it."""
    key = (robot.urdf, robot.tip, robot.joint_limits, tuple(sorted(robot.extra.items())))
    if key not in _robots:
        probe = {"robot": _robot_block(robot), "controller": {"duration": 0.01},
                 "task": {"axes": ["x"], "trajectory": {"type": "line", "from": [0, 0, 0], "to": [0, 0, 0]}}}
        loaded = _load(probe, "robot")
        options = loaded.proximity
        options.self_collision = False  # the obstacles alone, as the reader's start check
        _robots[key] = (loaded.model, options)
    return _robots[key]


def _model(robot: Robot):
    return _robot(robot)[0]


def _cloud(path: str) -> Tuple[Any, np.ndarray, float]:
    """A cloud's points, centroid and horizontal radius (the 90th percentile of the points' distances)."""
    if path not in _clouds:
        cloud = read_point_cloud(path)
        p = np.asarray(cloud.points, dtype=float)
        centroid = p.mean(axis=0)
        radius = float(np.percentile(np.linalg.norm((p - centroid)[:, :2], axis=1), 90))
        _clouds[path] = (cloud, centroid, radius)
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


NORMALS = {"xy": np.array([0.0, 0.0, 1.0]), "yz": np.array([1.0, 0.0, 0.0]), "zx": np.array([0.0, 1.0, 0.0])}


def _perpendicular(rng: np.random.Generator, d: np.ndarray, plane: Optional[str] = None) -> np.ndarray:
    """A random unit vector at right angles to the unit vector d; with a plane, one parallel to it
    (at right angles to d's part in it: one of two, or any of the plane's when d is its normal)."""
    if plane is not None:
        n = NORMALS[plane]
        v = np.cross(n, d - d.dot(n) * n)
        if np.linalg.norm(v) < 1e-9:
            v = np.cross(n, rng.normal(size=3))
        return v / np.linalg.norm(v) * (1.0 if rng.uniform() < 0.5 else -1.0)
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


def _toward(model, q0: np.ndarray, q1: np.ndarray, p0: np.ndarray, length: float) -> np.ndarray:
    """The configuration on the joint-space segment from q0 to q1 whose tip is `length` from p0
    (bisection; the tip at q1 is at least that far)."""
    tip = model.tip_link
    a, b = 0.0, 1.0
    for _ in range(40):
        m = (a + b) / 2
        a, b = (m, b) if np.linalg.norm(model.link_pose(q0 + m * (q1 - q0), tip)[:3, 3] - p0) < length else (a, m)
    return q0 + b * (q1 - q0)


def _trajectory(rng, model, family: Family):
    """q0, the tip's start p0, the end configuration q_end, its tip (the way's end point) and the time
    to get there: a straight way of the family's length from p0 to the tip of a configuration within
    the limits on the joint-space segment toward a second random one near q0 (the end is reachable)."""
    tip = model.tip_link
    length = _uniform(rng, family.length)
    for _ in range(1000):
        q0 = _configuration(rng, model)
        q1 = np.clip(q0 + rng.normal(0.0, 0.3, q0.size), model.lower_position_limits, model.upper_position_limits)
        p0 = model.link_pose(q0, tip)[:3, 3]
        if np.linalg.norm(model.link_pose(q1, tip)[:3, 3] - p0) >= length:
            break
    else:
        raise InputError(f"the robot's tip moves less than {length} m over 1000 random pairs of configurations: no trajectory")
    q_end = _toward(model, q0, q1, p0, length)
    to = model.link_pose(q_end, tip)[:3, 3]
    return q0, q_end, p0, to, length / _uniform(rng, family.speed)


def _shape(rng, shape: str, size: float, family: Family) -> Dict[str, Any]:
    if shape == "sphere":
        return {"radius": size}
    if shape == "box":
        return {"size": [float(2 * size * rng.uniform(0.5, 1.0)) for _ in range(3)]}
    if shape in ("cylinder", "capsule"):
        return {"radius": size, "length": float(2 * size * rng.uniform(1.0, 3.0))}
    return {"file": family.mesh, "scale": [size] * 3}


def _placed(draw, clear) -> Optional[Dict[str, Any]]:
    """The first of PLACEMENTS draws of an obstacle that clear() accepts, or None."""
    for _ in range(PLACEMENTS):
        item = draw()
        if clear([item])[0]:
            return item
    return None


def _obstacles(rng, family: Family, p0, to, travel: float, clear) -> Optional[List[Dict[str, Any]]]:
    """Obstacles that cross the tip's way: each at a random point of it, offset from it by the family's
    offset, when the tip passes there, moving across the way at the family's speed. Each is the first
    of PLACEMENTS draws that clear() accepts (all drawn first, checked at once); None when one has none."""
    count = int(rng.integers(family.obstacles[0], family.obstacles[1] + 1))
    drawn = [_obstacle(rng, family, p0, to, travel, k) for k in range(count) for _ in range(PLACEMENTS)]
    accepted = clear(drawn) if drawn else []
    out = []
    for k in range(count):
        first = next((i for i in range(k * PLACEMENTS, (k + 1) * PLACEMENTS) if accepted[i]), None)
        if first is None:
            return None
        out.append(drawn[first])
    return out


def _obstacle(rng, family: Family, p0, to, travel: float, k: int) -> Dict[str, Any]:
    """Obstacle k: where the tip passes a random point of the way (20 % to 80 % of it), offset from it."""
    d = (to - p0) / np.linalg.norm(to - p0)
    shape = str(rng.choice(family.shapes))
    size = _uniform(rng, family.size)
    u = float(rng.uniform(0.2, 0.8))
    crossing = p0 + u * (to - p0) + _perpendicular(rng, d, family.plane) * _uniform(rng, family.offset)
    t_cross = _min_jerk_time(u) * travel
    velocity = _perpendicular(rng, d, family.plane) * _uniform(rng, family.obstacle_speed)
    start = crossing - velocity * t_cross
    item: Dict[str, Any] = {"name": f"{shape}{k}", "shape": shape}
    item.update(_shape(rng, shape, size, family))
    item["pose"] = {"position": [float(x) for x in start], "rpy": [float(rng.uniform(-PI, PI)) for _ in range(3)]}
    if np.linalg.norm(velocity) > 0:
        item["motion"] = {"type": "constant_velocity", "linear": [float(x) for x in velocity]}
    return item


def _cloud_obstacle(rng, family: Family, p0, to) -> Dict[str, Any]:
    """One of the family's clouds, its near side at the family's offset from a point of the way."""
    path = family.clouds[int(rng.integers(len(family.clouds)))]
    _, centroid, radius = _cloud(path)
    yaw = float(rng.uniform(-PI, PI))
    angle = float(rng.uniform(-PI, PI))
    target = p0 + float(rng.uniform(0.2, 0.8)) * (to - p0)
    target = target + (radius + _uniform(rng, family.offset)) * np.array([math.cos(angle), math.sin(angle), 0.0])
    position = target - _rotation([0.0, 0.0, yaw]) @ centroid
    return {"name": "cloud", "shape": "point_cloud", "file": path, "resolution": family.resolution,
            "pose": {"position": [float(x) for x in position], "rpy": [0.0, 0.0, yaw]}}


MAX_DRAWS = 50  # ways drawn again while an obstacle finds no place clear of the arm
PLACEMENTS = 20  # draws of one obstacle on a way before the way is drawn again


def _pose(item: Dict[str, Any]) -> np.ndarray:
    X = np.eye(4)
    X[:3, :3] = _rotation(item["pose"]["rpy"])
    X[:3, 3] = item["pose"]["position"]
    return X


def _irk_obstacle(item: Dict[str, Any]):
    """The irk.Obstacle a scenario's obstacle entry (as this module writes them) is."""
    name, shape, X = item["name"], item["shape"], _pose(item)
    motion = (Motion.constant_velocity(X, item["motion"]["linear"]) if "motion" in item else Motion.fixed(X))
    if shape == "sphere":
        return Obstacle.sphere(name, item["radius"], motion)
    if shape == "box":
        return Obstacle.box(name, item["size"], motion)
    if shape in ("cylinder", "capsule"):
        return getattr(Obstacle, shape)(name, item["radius"], item["length"], motion)
    if shape == "mesh":
        if item["file"] not in _meshes:
            _meshes[item["file"]] = Mesh.load(item["file"])
        unit = _meshes[item["file"]]
        return Obstacle.mesh(name, Mesh(np.asarray(unit.vertices) * item["scale"][0], unit.triangles), motion)
    return Obstacle.point_cloud(name, _cloud(item["file"])[0], resolution=item["resolution"], pose=X)


def _safety_distance(campaign: Campaign, cell: Dict[str, Any]) -> float:
    return float(cell.get("controller.safety_distance",
                          campaign.controller.get("safety_distance", VpcmOptions().safety_distance)))


def _obstacle_of(pair_id: int) -> int:
    """The obstacle index of an obstacle witness's pair_id (geometry/src/witness_ids.hpp: a link
    part's id is (link + 1) 10^9 + (obstacle + 1) 10^5 + ..., a link's (link + 1) 10^6 + (obstacle + 1) 100 + ...)."""
    return (pair_id // 100_000 if pair_id >= 1_000_000_000 else pair_id // 100) % 10_000 - 1


def clearances(robot: Robot, obstacles: List[Dict[str, Any]], at: List[Tuple[Any, float]], reach: float):
    """The smallest distance of each obstacle from the arm's links, at each (q, t) of `at`, by irk's own
    proximity (the reader's start check: the obstacles alone); `reach` where it is not nearer."""
    model, options = _robot(robot)
    options.query_distance = reach
    proximity = Proximity(model, [_irk_obstacle(o) for o in obstacles], options)
    out = [[reach] * len(obstacles) for _ in at]
    for row, (q, t) in zip(out, at):
        for w in proximity.compute(np.asarray(q, dtype=float), t):
            k = _obstacle_of(w.pair_id)
            row[k] = min(row[k], w.distance)
    return out


def _clear(robot: Robot, q0, q_end, t_end: float, d_s: float):
    """Which obstacles leave the arm d_S or more at its start (q0, t = 0) and at the end of the way
    (q_end, a configuration within the limits that reaches it, at t_end: the end of the run)."""
    def accepted(items):
        start, end = clearances(robot, items, [(q0, 0.0), (q_end, t_end)], d_s + 0.01)
        return [a >= d_s and b >= d_s for a, b in zip(start, end)]
    return accepted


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
    d_s = _safety_distance(campaign, cell)
    for attempt in range(MAX_DRAWS):
        q0, q_end, p0, to, travel = _trajectory(rng, model, family)
        clear = _clear(robot, q0, q_end, travel + family.hold, d_s)
        obstacles = _obstacles(rng, family, p0, to, travel, clear)
        if obstacles is not None and family.clouds:
            cloud = _placed(lambda: _cloud_obstacle(rng, family, p0, to), clear)
            obstacles = None if cloud is None else obstacles + [cloud]
        if obstacles is not None:
            break
    else:
        raise InputError(f"{campaign.file}: families[{f}] (line {campaign.lines.line(f'families[{f}]')}): "
                         f"episode {episode} (parameter cell {c}): no obstacle of {PLACEMENTS} draws on each of {MAX_DRAWS} ways left "
                         f"the arm d_S = {d_s} m clear at its start and at a configuration that reaches the way's end "
                         "(fewer, smaller or farther obstacles)")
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
