"""irk campaign report: per robot and method the rate of each failure with its 95 % Wilson interval,
the distributions of clearance and tracking (the project's line charts, as cumulative fractions), the
worst episodes with the commands that replay them, the parameter cells ranked, on one HTML page;
with a second database, both side by side."""

from __future__ import annotations

import html
import json
import math
import os
from collections import defaultdict
from typing import Dict, List, Optional, Tuple

from .. import InputError, _irk
from . import campaign_of
from .store import Store

MARK = ".irk-campaign-report"  # the folder's mark: irk wrote it, --force may replace it
CLEARANCE_SLACK = 1e-3  # m: a clearance below d_S − 1 mm is a failure
RATIO_SLACK = 1e-6  # a velocity, acceleration or jerk ratio above 1 + this is a limit exceeded
POSITION_SLACK = 1e-9  # rad or m: a joint this far beyond its limit exceeded it (1e-15 is round-off)
FAILURES = ("clearance", "limit", "tracking", "reversal", "any")
WORST = 10


def wilson(k: int, n: int, z: float = 1.959963984540054) -> Tuple[float, float]:
    """The 95 % Wilson score interval of a rate k / n."""
    if n == 0:
        return (0.0, 1.0)
    p = k / n
    centre = (p + z * z / (2 * n)) / (1 + z * z / n)
    half = z * math.sqrt(p * (1 - p) / n + z * z / (4 * n * n)) / (1 + z * z / n)
    return (max(0.0, centre - half), min(1.0, centre + half))


def tracking(row) -> Optional[float]:
    """The tracking error that counts: the largest after settle, else over the whole run (m)."""
    after = row["position_error_max_after_settle"]
    return after if after is not None else row["position_error_max"]


def failures(row, tolerance: float) -> Dict[str, bool]:
    """Which failures a row shows (an episode the scenario reader refused shows none: it is counted apart)."""
    clearance = row["min_clearance"]
    ratios = (row["max_velocity_ratio"], row["max_acceleration_ratio"], row["max_jerk_ratio"])
    out = {
        "clearance": clearance is not None and row["safety_distance"] is not None
        and clearance < row["safety_distance"] - CLEARANCE_SLACK,
        "limit": (row["max_position_violation"] or 0.0) > POSITION_SLACK or any(r is not None and r > 1 + RATIO_SLACK for r in ratios),
        "tracking": (tracking(row) or 0.0) > tolerance,
        "reversal": (row["acceleration_reversals"] or 0) > 0,
    }
    out["any"] = any(out.values())
    return out


class Tally:
    def __init__(self):
        self.n, self.errors = 0, 0
        self.k = dict.fromkeys(FAILURES, 0)

    def add(self, fails: Dict[str, bool]) -> None:
        self.n += 1
        for f in FAILURES:
            self.k[f] += fails[f]

    def rate(self, f: str) -> Tuple[float, float, float]:
        lo, hi = wilson(self.k[f], self.n)
        return (self.k[f] / self.n if self.n else 0.0, lo, hi)


def summarize(database: str) -> dict:
    """Everything the report shows, from one database."""
    store = Store.reader(database)
    try:
        campaign = campaign_of(store)
        rows = store.rows()
    finally:
        store.close()
    tol = campaign.tracking_tolerance
    by_method: Dict[Tuple[str, str], Tally] = defaultdict(Tally)
    by_cell: Dict[Tuple[str, str, int], Tally] = defaultdict(Tally)
    clearance, track = defaultdict(list), defaultdict(list)
    worst = defaultdict(list)
    for row in rows:
        key = (row["robot"], row["method"])
        if row["error"]:
            by_method[key].errors += 1
            continue
        fails = failures(row, tol)
        by_method[key].add(fails)
        by_cell[key + (row["cell"],)].add(fails)
        if row["min_clearance"] is not None:
            clearance[key].append(row["min_clearance"] - row["safety_distance"])
            worst[key].append((row["min_clearance"] - row["safety_distance"], row["episode"]))
        if tracking(row) is not None:
            track[key].append(tracking(row))
    cells = {c: json.dumps(p, sort_keys=True) for c, p in enumerate(campaign.cells)}
    return {"campaign": campaign, "database": os.path.abspath(database), "rows": len(rows), "by_method": dict(by_method),
            "by_cell": dict(by_cell), "clearance": clearance, "tracking": track, "cells": cells,
            "worst": {k: sorted(v)[:WORST] for k, v in worst.items()}, "tolerance": tol,
            "episodes": len({r["episode"] for r in rows})}


def _cdf(values: List[float]) -> Tuple[List[float], List[float]]:
    v = sorted(values)
    return v, [(i + 1) / len(v) for i in range(len(v))]


def _figures(s: dict, folder: str, tag: str) -> List[str]:
    """The clearance and tracking distributions of each robot, one chart each (PNG)."""
    names = []
    for robot in sorted({r for r, _ in s["by_method"]}):
        methods = sorted(m for r, m in s["by_method"] if r == robot)
        for what, data, xlabel in (("clearance", s["clearance"], "min clearance - d_S (m)"),
                                   ("tracking", s["tracking"], "largest position error after settle (m)")):
            series = []
            for m in methods:
                if data.get((robot, m)):
                    x, y = _cdf(data[(robot, m)])
                    series.append({"label": m, "x": x, "y": y})
            if not series:
                continue
            name = f"{tag}{robot}_{what}.png"
            _irk.write_chart(os.path.join(folder, name), f"{s['campaign'].name}: {robot}, {what} over the episodes",
                             xlabel, [{"ylabel": "fraction of episodes", "series": series}])
            names.append(name)
    return names


def _rate_cell(rate: Tuple[float, float, float]) -> str:
    return f"{100 * rate[0]:.1f} % <small>[{100 * rate[1]:.1f}, {100 * rate[2]:.1f}]</small>"


def _rates_table(s: dict) -> str:
    head = "".join(f"<th>{f}</th>" for f in FAILURES)
    lines = [f"<table><tr><th>robot</th><th>method</th><th>episodes</th><th>refused</th>{head}</tr>"]
    for (robot, method), t in sorted(s["by_method"].items()):
        cells = "".join(f"<td>{_rate_cell(t.rate(f))}</td>" for f in FAILURES)
        lines.append(f"<tr><td>{html.escape(robot)}</td><td>{html.escape(method)}</td><td>{t.n}</td><td>{t.errors}</td>{cells}</tr>")
    return "\n".join(lines + ["</table>"])


def _worst_table(s: dict) -> str:
    db = s["database"]
    lines = ["<table><tr><th>robot</th><th>method</th><th>episode</th><th>clearance − d_S (m)</th><th>replay</th></tr>"]
    for (robot, method), items in sorted(s["worst"].items()):
        for margin, e in items[:3]:
            cmd = f"irk campaign show {db} {e} -o episode{e}.yaml &amp;&amp; irk run episode{e}.yaml -o episode{e}"
            lines.append(f"<tr><td>{html.escape(robot)}</td><td>{html.escape(method)}</td><td>{e}</td>"
                         f"<td>{margin:.4f}</td><td><code>{cmd}</code></td></tr>")
    return "\n".join(lines + ["</table>"])


def _cells_table(s: dict) -> str:
    lines = ["<table><tr><th>robot</th><th>method</th><th>rank</th><th>parameters</th><th>any failure</th><th>episodes</th></tr>"]
    for robot, method in sorted(s["by_method"]):
        ranked = sorted(((t.rate("any")[0], c, t) for (r, m, c), t in s["by_cell"].items() if (r, m) == (robot, method)),
                        key=lambda x: (x[0], x[1]))
        for rank, (_, c, t) in enumerate(ranked, 1):
            lines.append(f"<tr><td>{html.escape(robot)}</td><td>{html.escape(method)}</td><td>{rank}</td>"
                         f"<td><code>{html.escape(s['cells'][c])}</code></td><td>{_rate_cell(t.rate('any'))}</td><td>{t.n}</td></tr>")
    return "\n".join(lines + ["</table>"])


def _section(s: dict, figures: List[str]) -> str:
    c = s["campaign"]
    imgs = "\n".join(f'<img src="{f}" alt="{f}">' for f in figures)
    return (f"<h2>{html.escape(c.name)} <small>({html.escape(s['database'])}: {s['episodes']} episodes, {s['rows']} rows)</small></h2>\n"
            f"<p>Failures: clearance below d_S − 1 mm; a limit exceeded (position, or a velocity, acceleration or "
            f"jerk ratio above 1); tracking beyond {s['tolerance']} m after settle; an acceleration reversal. "
            f"Rates with their 95 % Wilson intervals.</p>\n{_rates_table(s)}\n<h3>Distributions</h3>\n{imgs}\n"
            f"<h3>Worst episodes (closest to the obstacles)</h3>\n{_worst_table(s)}\n"
            f"<h3>Parameter cells ranked (fewest failures first)</h3>\n{_cells_table(s)}\n")


def _compare_table(a: dict, b: dict) -> str:
    lines = ["<table><tr><th>robot</th><th>method</th><th>failure</th><th>A</th><th>B</th><th>B − A</th></tr>"]
    for key in sorted(set(a["by_method"]) & set(b["by_method"])):
        for f in FAILURES:
            ra, rb = a["by_method"][key].rate(f), b["by_method"][key].rate(f)
            lines.append(f"<tr><td>{key[0]}</td><td>{key[1]}</td><td>{f}</td><td>{_rate_cell(ra)}</td>"
                         f"<td>{_rate_cell(rb)}</td><td>{100 * (rb[0] - ra[0]):+.1f} %</td></tr>")
    return "\n".join(lines + ["</table>"])


def prepare_folder(folder: str, force: bool, mark: str = MARK, command: str = "irk campaign report") -> None:
    """An output folder: made new, or (with force) one the command wrote (its mark lists the files),
    emptied of its files; any other is never touched."""
    if os.path.exists(folder):
        if not (force and os.path.isfile(os.path.join(folder, mark))):
            raise InputError(f"{folder}: exists; " + ("--force replaces it" if os.path.isfile(os.path.join(folder, mark))
                             else f"{command} did not write it, so it is never replaced"))
        with open(os.path.join(folder, mark)) as f:
            for name in f.read().split("\n"):
                if name and "/" not in name and os.path.isfile(os.path.join(folder, name)):
                    os.unlink(os.path.join(folder, name))
    else:
        try:
            os.makedirs(folder)
        except OSError as e:
            raise InputError(f"{folder}: cannot make the {command.split()[-1]} folder ({e.strerror})") from None


def json_summary(s: dict) -> dict:
    return {"campaign": s["campaign"].name, "database": s["database"], "episodes": s["episodes"],
            "tracking_tolerance": s["tolerance"],
            "rates": [{"robot": r, "method": m, "episodes": t.n, "refused": t.errors,
                       **{f: {"rate": t.rate(f)[0], "low": t.rate(f)[1], "high": t.rate(f)[2], "count": t.k[f]}
                          for f in FAILURES}} for (r, m), t in sorted(s["by_method"].items())]}


def write_report(database: str, folder: str, *, compare: Optional[str] = None, force: bool = False) -> str:
    a = summarize(database)
    b = summarize(compare) if compare else None
    prepare_folder(folder, force)
    written = [MARK, "index.html", "report.json"]
    with open(os.path.join(folder, MARK), "w") as f:  # first: a folder cut short is still irk's
        f.write("\n".join(written) + "\n")
    figures = _figures(a, folder, "a_" if b else "")
    body = _section(a, figures)
    data = {"a": json_summary(a)}
    if b is not None:
        figures_b = _figures(b, folder, "b_")
        figures += figures_b
        body = f"<h2>A against B</h2>\n{_compare_table(a, b)}\n" + body + _section(b, figures_b)
        data["b"] = json_summary(b)
    page = ("<!DOCTYPE html>\n<html><head><meta charset=\"utf-8\"><title>irk campaign report</title><style>"
            "body{font-family:sans-serif;margin:2em}table{border-collapse:collapse;margin:1em 0}"
            "td,th{border:1px solid #ccc;padding:3px 8px;text-align:left}img{max-width:900px;display:block}"
            "</style></head><body>\n<h1>irk campaign report</h1>\n" + body + "</body></html>\n")
    with open(os.path.join(folder, "report.json"), "w") as f:
        json.dump(data, f, indent=1)
    with open(os.path.join(folder, "index.html"), "w") as f:
        f.write(page)
    with open(os.path.join(folder, MARK), "w") as f:
        f.write("\n".join(written + figures) + "\n")
    return os.path.join(folder, "index.html")
