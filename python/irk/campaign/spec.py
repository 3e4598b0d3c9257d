"""The campaign file: read strictly (unknown and duplicate keys are errors naming the file, key and
line), its values checked, its paths made absolute. What an episode's scenario holds (the robot, the
controller, the baselines, the methods, a parameter cell) is checked by irk's own scenario reader when
the first episode of each robot, family and cell is built (episode.py), its errors said in the
campaign file's words."""

from __future__ import annotations

import hashlib
import itertools
import math
import os
from dataclasses import dataclass, field
from typing import Any, Dict, List, Optional, Tuple

import yaml

from .. import InputError

SHAPES = ("sphere", "box", "cylinder", "capsule", "mesh")
DEFAULT_SHAPES = ["sphere", "box", "cylinder", "capsule"]
PLANTS_PASSED = ("kinematic",)  # the default, not written into the scenario; any other is passed on
MAX_EPISODES = 10_000_000


class _Lines:
    """The line of every key of the file, by its dotted path (lists as name[k])."""

    def __init__(self, path: str):
        self.path = path
        self.lines: Dict[str, int] = {}

    def line(self, key: str) -> int:
        while key and key not in self.lines:
            key = key.rsplit(".", 1)[0] if "." in key else ""
        return self.lines.get(key, 1)

    def error(self, key: str, problem: str) -> InputError:
        return InputError(f"{self.path}: {key} (line {self.line(key)}): {problem}")


def _walk(node: yaml.Node, key: str, lines: _Lines) -> None:
    lines.lines.setdefault(key, node.start_mark.line + 1)
    if isinstance(node, yaml.MappingNode):
        seen = set()
        for k, v in node.value:
            if not isinstance(k, yaml.ScalarNode):
                raise InputError(f"{lines.path}: {key or 'file'} (line {k.start_mark.line + 1}): a key must be a text")
            name = f"{key}.{k.value}" if key else k.value
            if k.value in seen:
                raise InputError(f"{lines.path}: {name} (line {k.start_mark.line + 1}): given twice")
            seen.add(k.value)
            lines.lines[name] = k.start_mark.line + 1
            _walk(v, name, lines)
    elif isinstance(node, yaml.SequenceNode):
        for i, v in enumerate(node.value):
            _walk(v, f"{key}[{i}]", lines)


def _read_yaml(path: str, text: Optional[str]) -> Tuple[Any, _Lines, str]:
    if text is None:
        try:
            with open(path, "rb") as f:
                raw = f.read()
        except OSError as e:
            raise InputError(f"{path}: cannot read the campaign file ({e.strerror})") from None
        try:
            text = raw.decode("utf-8")
        except UnicodeDecodeError:
            raise InputError(f"{path}: not a campaign file (not UTF-8 text)") from None
    lines = _Lines(path)
    try:
        node = yaml.compose(text, Loader=yaml.SafeLoader)
        if node is not None:
            _walk(node, "", lines)
        data = yaml.safe_load(text)
    except yaml.YAMLError as e:
        mark = getattr(e, "problem_mark", None)
        where = f" (line {mark.line + 1})" if mark else ""
        raise InputError(f"{path}:{where} not valid YAML: {getattr(e, 'problem', e)}") from None
    if not isinstance(data, dict):
        raise InputError(f"{path}: not a campaign file (expected a mapping of keys, see docs/campaign.md)")
    return data, lines, text


class _Reader:
    """Typed reads of a mapping at a dotted key, each refusal naming the key and its line."""

    def __init__(self, lines: _Lines):
        self.lines = lines

    def mapping(self, value: Any, key: str, allowed: Tuple[str, ...], required: Tuple[str, ...] = ()) -> dict:
        if not isinstance(value, dict):
            raise self.lines.error(key, f"expected a mapping, got {value!r}")
        for k in value:
            if k not in allowed:
                raise self.lines.error(f"{key}.{k}" if key else k, f"unknown key (expected one of: {', '.join(allowed)})")
        for k in required:
            if k not in value:
                raise self.lines.error(key or "file", f"{k}: required")
        return value

    def number(self, value: Any, key: str, lo: float, hi: float) -> float:
        if isinstance(value, bool) or not isinstance(value, (int, float)) or not math.isfinite(value):
            raise self.lines.error(key, f"expected a number, got {value!r}")
        if not lo <= value <= hi:
            raise self.lines.error(key, f"expected a value in [{lo:g}, {hi:g}], got {value!r}")
        return float(value)

    def whole(self, value: Any, key: str, lo: int, hi: int) -> int:
        if isinstance(value, bool) or not isinstance(value, int):
            raise self.lines.error(key, f"expected a whole number, got {value!r}")
        if not lo <= value <= hi:
            raise self.lines.error(key, f"expected a value in [{lo}, {hi}], got {value!r}")
        return value

    def text(self, value: Any, key: str, choices: Optional[Tuple[str, ...]] = None) -> str:
        if not isinstance(value, str) or not value:
            raise self.lines.error(key, f"expected a text, got {value!r}")
        if choices is not None and value not in choices:
            raise self.lines.error(key, f"expected one of {', '.join(choices)}, got {value!r}")
        return value

    def interval(self, value: Any, key: str, lo: float, hi: float) -> Tuple[float, float]:
        """[a, b] with lo <= a <= b <= hi, or one number a (= [a, a])."""
        if isinstance(value, list):
            if len(value) != 2:
                raise self.lines.error(key, f"expected [lowest, highest], got {value!r}")
            a, b = (self.number(v, f"{key}[{i}]", lo, hi) for i, v in enumerate(value))
            if a > b:
                raise self.lines.error(key, f"expected lowest <= highest, got {value!r}")
            return a, b
        a = self.number(value, key, lo, hi)
        return a, a

    def file(self, value: Any, key: str, base: str) -> str:
        path = os.path.normpath(os.path.join(base, self.text(value, key)))
        if not os.path.isfile(path):
            raise self.lines.error(key, f"no such file: {path}")
        return path


@dataclass
class Robot:
    name: str
    urdf: str
    tip: Optional[str]
    joint_limits: Optional[str]
    extra: Dict[str, Any]  # other keys of a scenario's robot: base, link_geometry


@dataclass
class Family:
    name: str
    length: Tuple[float, float]  # m, the tip's way
    speed: Tuple[float, float]  # m/s, mean speed along it
    hold: float  # s at the end point
    axes: List[str]
    obstacles: Tuple[int, int]
    shapes: List[str]
    size: Tuple[float, float]  # m: radius, half-extent
    obstacle_speed: Tuple[float, float]  # m/s
    offset: Tuple[float, float]  # m, from the path point crossed
    mesh: Optional[str]  # the mesh of shape mesh, about its origin, scaled by the size
    clouds: List[str]
    resolution: float
    plane: Optional[str] = None  # xy, yz or zx: obstacles offset and moving parallel to it (a planar arm's)


@dataclass
class Campaign:
    file: str
    text: str
    name: str
    seed: int
    episodes: int  # per robot and parameter cell
    batch: int
    plant: str
    robots: List[Robot]
    families: List[Family]
    methods: List[str]
    cells: List[Dict[str, Any]]  # each a mapping "section.key" -> value
    controller: Dict[str, Any]
    baselines: Dict[str, Any]
    tracking_tolerance: float
    lines: _Lines = field(repr=False, default=None)

    @property
    def digest(self) -> str:
        return hashlib.sha256(self.text.encode()).hexdigest()

    @property
    def total(self) -> int:
        return len(self.robots) * len(self.cells) * self.episodes

    def where(self, episode: int) -> Tuple[int, int, int]:
        """The robot, parameter cell and family of an episode (0 <= episode < total)."""
        per_robot = len(self.cells) * self.episodes
        robot, rest = divmod(episode, per_robot)
        cell, k = divmod(rest, self.episodes)
        return robot, cell, k % len(self.families)


TOP_KEYS = ("name", "description", "seed", "episodes", "batch", "plant", "robots", "families", "methods",
            "parameters", "controller", "baselines", "report")
FAMILY_KEYS = ("name", "trajectory", "obstacles", "cloud", "plane")
PLANES = ("xy", "yz", "zx")
CONTROLLER_SET = ("duration",)  # set by the family's length and speed


def _robots(r: _Reader, value: Any, base: str) -> List[Robot]:
    if not isinstance(value, list) or not value:
        raise r.lines.error("robots", f"expected a list of robots, got {value!r}")
    out = []
    for i, item in enumerate(value):
        key = f"robots[{i}]"
        m = r.mapping(item, key, ("name", "urdf", "tip", "joint_limits", "base", "link_geometry"), ("urdf",))
        urdf = r.file(m["urdf"], f"{key}.urdf", base)
        limits = r.file(m["joint_limits"], f"{key}.joint_limits", base) if "joint_limits" in m else None
        name = r.text(m.get("name", os.path.splitext(os.path.basename(urdf))[0]), f"{key}.name")
        if any(o.name == name for o in out):
            raise r.lines.error(f"{key}.name", f"{name!r} named twice")
        tip = r.text(m["tip"], f"{key}.tip") if "tip" in m else None
        extra = {k: m[k] for k in ("base", "link_geometry") if k in m}
        out.append(Robot(name, urdf, tip, limits, extra))
    return out


def _family(r: _Reader, item: Any, key: str, base: str) -> Family:
    m = r.mapping(item, key, FAMILY_KEYS, ("name",))
    t = r.mapping(m.get("trajectory", {}), f"{key}.trajectory", ("length", "speed", "hold", "axes"))
    o = r.mapping(m.get("obstacles", {}), f"{key}.obstacles", ("count", "shapes", "size", "speed", "offset", "mesh"))
    c = r.mapping(m.get("cloud", {}), f"{key}.cloud", ("files", "resolution"))
    axes = t.get("axes", ["x", "y", "z"])
    if not isinstance(axes, list) or not axes:
        raise r.lines.error(f"{key}.trajectory.axes", f"expected a list of axes, got {axes!r}")
    for j, a in enumerate(axes):
        r.text(a, f"{key}.trajectory.axes[{j}]", ("x", "y", "z", "rx", "ry", "rz"))
    shapes = o.get("shapes", list(DEFAULT_SHAPES))
    if not isinstance(shapes, list) or not shapes:
        raise r.lines.error(f"{key}.obstacles.shapes", f"expected a list of shapes, got {shapes!r}")
    for j, s in enumerate(shapes):
        r.text(s, f"{key}.obstacles.shapes[{j}]", SHAPES)
    count = r.interval(o.get("count", 0), f"{key}.obstacles.count", 0, 50)
    for j, v in enumerate(count):
        if v != int(v):
            raise r.lines.error(f"{key}.obstacles.count", f"expected whole numbers, got {o['count']!r}")
    files = c.get("files", [])
    if not isinstance(files, list):
        raise r.lines.error(f"{key}.cloud.files", f"expected a list of files, got {files!r}")
    clouds = [r.file(f, f"{key}.cloud.files[{j}]", base) for j, f in enumerate(files)]
    mesh = r.file(o["mesh"], f"{key}.obstacles.mesh", base) if "mesh" in o else None
    if "mesh" in shapes and mesh is None:
        raise r.lines.error(f"{key}.obstacles.shapes", "mesh: needs obstacles.mesh, the mesh file")
    plane = r.text(m["plane"], f"{key}.plane", PLANES) if "plane" in m else None
    if plane and clouds:
        raise r.lines.error(f"{key}.plane", "a cloud is placed by its horizontal radius, not in a plane: "
                            "give plane or cloud.files, not both")
    return Family(
        name=r.text(m["name"], f"{key}.name"),
        length=r.interval(t.get("length", [0.05, 0.3]), f"{key}.trajectory.length", 1e-3, 10.0),
        speed=r.interval(t.get("speed", [0.05, 0.3]), f"{key}.trajectory.speed", 1e-3, 10.0),
        hold=r.number(t.get("hold", 0.2), f"{key}.trajectory.hold", 0.0, 60.0),
        axes=axes,
        obstacles=(int(count[0]), int(count[1])),
        shapes=shapes,
        size=r.interval(o.get("size", [0.03, 0.1]), f"{key}.obstacles.size", 1e-3, 2.0),
        obstacle_speed=r.interval(o.get("speed", [0.0, 0.2]), f"{key}.obstacles.speed", 0.0, 10.0),
        offset=r.interval(o.get("offset", [0.0, 0.15]), f"{key}.obstacles.offset", 0.0, 5.0),
        mesh=mesh,
        clouds=clouds,
        resolution=r.number(c.get("resolution", 0.05), f"{key}.cloud.resolution", 1e-3, 1.0),
        plane=plane,
    )


def _cells(r: _Reader, value: Any) -> List[Dict[str, Any]]:
    """The parameter cells: a grid (each key a list of values; every combination) or a list of sets."""
    if value is None:
        return [{}]
    m = r.mapping(value, "parameters", ("grid", "list"))
    if len(m) != 1:
        raise r.lines.error("parameters", "expected one of grid or list")
    if "grid" in m:
        grid = r.mapping(m["grid"], "parameters.grid", tuple(m["grid"]) if isinstance(m["grid"], dict) else ())
        names = list(grid)
        for n in names:
            _parameter_name(r, n, f"parameters.grid.{n}")
            if not isinstance(grid[n], list) or not grid[n]:
                raise r.lines.error(f"parameters.grid.{n}", f"expected a list of values, got {grid[n]!r}")
        return [dict(zip(names, combo)) for combo in itertools.product(*(grid[n] for n in names))] or [{}]
    sets = m["list"]
    if not isinstance(sets, list) or not sets:
        raise r.lines.error("parameters.list", f"expected a list of parameter sets, got {sets!r}")
    for i, s in enumerate(sets):
        r.mapping(s, f"parameters.list[{i}]", tuple(s) if isinstance(s, dict) else ())
        for n in s:
            _parameter_name(r, n, f"parameters.list[{i}].{n}")
    return [dict(s) for s in sets]


def _parameter_name(r: _Reader, name: str, key: str) -> None:
    section = name.split(".", 1)[0]
    if "." not in name or section not in ("controller", "baselines", "task"):
        raise r.lines.error(key, f"expected controller.KEY, baselines.KEY or task.KEY, got {name!r}")
    if name in ("controller.duration", "task.trajectory", "task.axes"):
        raise r.lines.error(key, f"{name} is set by the scene family, not a parameter")


def load(path: str, text: Optional[str] = None) -> Campaign:
    """Reads and checks a campaign file (not yet its scenarios: see episode.check); with text, that
    text as if it were the file's (a database's record of it; paths resolve against path's folder)."""
    path = os.path.abspath(path)
    data, lines, text = _read_yaml(path, text)
    r = _Reader(lines)
    base = os.path.dirname(path)
    r.mapping(data, "", TOP_KEYS, ("robots", "families"))
    families = data["families"]
    if not isinstance(families, list) or not families:
        raise lines.error("families", f"expected a list of scene families, got {families!r}")
    fams = [_family(r, f, f"families[{i}]", base) for i, f in enumerate(families)]
    controller = r.mapping(data.get("controller", {}), "controller",
                           tuple(data["controller"]) if isinstance(data.get("controller"), dict) else ())
    for k in CONTROLLER_SET:
        if k in controller:
            raise lines.error(f"controller.{k}", "set by each family's trajectory length, speed and hold")
    baselines = r.mapping(data.get("baselines", {}), "baselines",
                          tuple(data["baselines"]) if isinstance(data.get("baselines"), dict) else ())
    methods = data.get("methods", ["irk"])
    if not isinstance(methods, list) or not methods:
        raise lines.error("methods", f"expected a list of methods, got {methods!r}")
    report = r.mapping(data.get("report", {}), "report", ("tracking_tolerance",))
    name = r.text(data.get("name", os.path.splitext(os.path.basename(path))[0]), "name")
    if "description" in data and not isinstance(data["description"], str):
        raise lines.error("description", f"expected a text, got {data['description']!r}")
    campaign = Campaign(
        file=path, text=text, name=name,
        seed=r.whole(data.get("seed", 1), "seed", 0, 2**63 - 1),
        episodes=r.whole(data.get("episodes", 100), "episodes", 1, MAX_EPISODES),
        batch=r.whole(data.get("batch", 32), "batch", 1, 100_000),
        plant=r.text(data.get("plant", "kinematic"), "plant"),
        robots=_robots(r, data["robots"], base), families=fams, methods=methods,
        cells=_cells(r, data.get("parameters")), controller=dict(controller), baselines=dict(baselines),
        tracking_tolerance=r.number(report.get("tracking_tolerance", 0.01), "report.tracking_tolerance", 0.0, 10.0),
        lines=lines)
    if len({f.name for f in fams}) != len(fams):
        raise lines.error("families", "a family's name is given twice")
    if campaign.total > MAX_EPISODES:
        raise lines.error("episodes", f"{campaign.total} episodes in all (robots x cells x episodes): at most {MAX_EPISODES}")
    return campaign
