"""Campaign files: strict reading, the episodes' reproducibility, the database's refusals and the
report's intervals (no cluster: the runs are in test_campaign_cluster.py)."""

import json
import os
import sqlite3

import numpy as np
import pytest
import yaml

import irk
from irk.campaign import episode, reporting, spec, store
from campaign_support import campaign_file
from conftest import run_cli


def refusal(path, fragment):
    with pytest.raises(irk.InputError) as e:
        irk.campaign.load(path)
    assert fragment in str(e.value), str(e.value)
    return str(e.value)


def test_unknown_and_duplicate_keys_are_refused_with_their_line(tmp_path):
    good = campaign_file(tmp_path)
    text = open(good).read()
    bad = tmp_path / "bad.yaml"
    bad.write_text(text.replace("episodes: 6", "episodes: 6\nepisode: 3"))
    line = text.split("\n").index("episodes: 6") + 2
    assert refusal(bad, "episode (line") == f"{bad}: episode (line {line}): unknown key (expected one of: " + \
        ", ".join(spec.TOP_KEYS) + ")"
    bad.write_text(text.replace("episodes: 6", "episodes: 6\nepisodes: 7"))
    refusal(bad, f"{bad}: episodes (line {line}): given twice")
    bad.write_text(text.replace("    hold: 0.1", "    hold: 0.1\n    hld: 2"))
    refusal(bad, "families[0].trajectory.hld (line")


def test_a_scenario_value_is_checked_by_irks_reader_in_the_campaigns_words(tmp_path, cli):
    text = open(campaign_file(tmp_path)).read().replace("sigma1: 0.1", "sigma1: -3")
    bad = tmp_path / "bad.yaml"
    bad.write_text(text)
    line = next(i for i, l in enumerate(text.split("\n"), 1) if "sigma1: -3" in l)
    code, out, err = run_cli(cli, "campaign", "run", bad, "-o", tmp_path / "db")
    assert code == 2 and err.count("\n") == 1, err
    assert err.startswith(f"irk: error: {bad}: controller.sigma1 (line {line}): expected a value in [1e-06, 10], got -3"), err
    assert not (tmp_path / "db").exists()


def test_an_episode_is_the_same_scenario_from_its_seed_every_time(tmp_path):
    c = irk.campaign.load(campaign_file(tmp_path, episodes=4))
    texts = [episode.text(c, e) for e in range(4)]
    assert texts == [episode.text(irk.campaign.load(c.file), e) for e in range(4)]
    assert len(set(texts)) == 4
    shapes = {o["shape"] for e in range(4) for o in yaml.safe_load(texts[e]).get("obstacles", [])}
    assert shapes  # obstacles are there, crossing the way
    assert len({episode.seed_of(c, e) for e in range(4)}) == 4


def test_foreign_and_corrupt_databases_are_refused_and_left_unchanged(tmp_path, cli):
    file = campaign_file(tmp_path)
    other = tmp_path / "other.sqlite"
    with sqlite3.connect(other) as db:
        db.execute("CREATE TABLE results(x)")
    text = tmp_path / "notes.txt"
    text.write_text("a user's notes\n" * 20)
    empty = tmp_path / "empty.db"
    empty.write_bytes(b"")
    corrupt = tmp_path / "corrupt.db"
    s = store.Store.writer(str(corrupt), {"digest": irk.campaign.load(file).digest, "name": "small", "file": file})
    s.close()
    raw = bytearray(corrupt.read_bytes())
    raw[100:400] = os.urandom(300)  # the first page's b-tree, after the header
    corrupt.write_bytes(bytes(raw))
    for path, why in ((other, "application_id is not irk's"), (text, "not an SQLite file"),
                      (empty, "not an SQLite file"), (corrupt, "corrupt"), (file, "not an SQLite file")):
        before = path.read_bytes() if hasattr(path, "read_bytes") else open(path, "rb").read()
        for args in (("run", file, "-o", path), ("report", path, "-o", tmp_path / "rep"), ("show", path, "0", "-o", tmp_path / "e.yaml")):
            code, out, err = run_cli(cli, "campaign", *args)
            assert code == 2 and err.count("\n") == 1 and why in err, (path, args, err)
            assert str(path) in err
        assert open(path, "rb").read() == before, path
    assert not (tmp_path / "rep").exists() and not (tmp_path / "e.yaml").exists()


def test_a_database_of_another_campaign_is_refused(tmp_path):
    file = campaign_file(tmp_path)
    db = str(tmp_path / "c.db")
    store.Store.writer(db, {"digest": "0" * 64, "name": "other", "file": "/elsewhere.yaml"}).close()
    before = open(db, "rb").read()
    with pytest.raises(irk.InputError, match="not this campaign file's text"):
        store.Store.writer(db, {"digest": irk.campaign.load(file).digest})
    assert open(db, "rb").read() == before


def test_wilson_interval():
    lo, hi = reporting.wilson(0, 10)
    assert lo == 0.0 and abs(hi - 0.2775327998628899) < 1e-12
    lo, hi = reporting.wilson(5, 10)
    assert abs(lo - 0.2365930905) < 1e-9 and abs(hi - 0.7634069095) < 1e-9


def test_the_commands_edges_get_one_line_and_exit_2(tmp_path, cli):
    file = campaign_file(tmp_path)
    folder = tmp_path / "a_folder"
    folder.mkdir()
    db = tmp_path / "made.db"
    c = irk.campaign.load(file)
    store.Store.writer(str(db), {"digest": c.digest, "name": c.name, "file": c.file, "text": c.text}).close()
    for args, text in ((("run", file, "-o", tmp_path / "no" / "c.db"), "no such folder"),
                       (("run", file, "-o", tmp_path / "c.db", "--workers", "0"), f"--workers: expected a whole number in [1, {4 * (os.cpu_count() or 1)}] (4 a core of this machine's {os.cpu_count() or 1}), got 0"),
                       (("run", file, "-o", tmp_path / "c.db", "--workers", str(4 * (os.cpu_count() or 1) + 1)),
                        f"got {4 * (os.cpu_count() or 1) + 1}"),
                       (("run", tmp_path, "-o", tmp_path / "c.db"), "cannot read the campaign file"),
                       (("show", folder, "0", "-o", tmp_path / "e.yaml"), "cannot read the database"),
                       (("show", db, "0", "-o", folder), "a folder; expected the scenario file to write"),
                       (("show", db, "6", "-o", tmp_path / "e.yaml"), "EPISODE: expected an episode in [0, 5]"),
                       (("run", file), "-o/--output"),
                       (("frobnicate",), "invalid choice")):
        code, out, err = run_cli(cli, "campaign", *args)
        assert code == 2 and err.count("\n") == 1 and err.startswith("irk: error: ") and text in err, (args, err)
    assert not (tmp_path / "c.db").exists()


def database_of(tmp_path, name, episodes):
    """A database of the small campaign's first episodes, run here without a cluster."""
    file = campaign_file(tmp_path, episodes=episodes)
    c = irk.campaign.load(file)
    db = str(tmp_path / name)
    s = store.Store.writer(db, {"digest": c.digest, "name": c.name, "file": c.file, "text": c.text})
    s.insert([row for e in range(episodes) for row in episode.run(c, e)], c.cells)
    s.close()
    return db


def test_report_compare_and_a_folder_that_is_not_a_report(tmp_path, cli):
    a = database_of(tmp_path, "a.db", 2)
    mine = tmp_path / "mine"
    mine.mkdir()
    (mine / "notes.txt").write_text("mine")
    code, out, err = run_cli(cli, "campaign", "report", a, "-o", mine, "--force")
    assert code == 2 and "irk campaign report did not write it" in err and os.listdir(mine) == ["notes.txt"]
    code, out, err = run_cli(cli, "campaign", "report", a, "-o", tmp_path / "r", "--compare", a)
    assert code == 0, err
    data = json.load(open(tmp_path / "r" / "report.json"))
    assert data["a"]["rates"] == data["b"]["rates"] and {r["episodes"] for r in data["a"]["rates"]} == {2}
    assert "A against B" in open(tmp_path / "r" / "index.html").read()
    code, out, err = run_cli(cli, "campaign", "report", a, "-o", tmp_path / "r", "--force")
    assert code == 0, err
    assert sorted(os.listdir(tmp_path / "r")) == [".irk-campaign-report", "index.html", "irk7_clearance.png",
                                                  "irk7_tracking.png", "report.json"]


def test_every_episode_starts_clear_of_d_s_by_irks_own_reader_and_proximity(tmp_path):
    """The scene draw keeps every obstacle d_S from the arm at the start: each episode's scenario file,
    read by irk's reader, measured by irk's proximity at robot.initial_q and t = 0 (the old draw
    started most crossing episodes inside d_S, so every method failed the clearance from step 0)."""
    c = irk.campaign.load(campaign_file(tmp_path, episodes=150))
    d_s = 0.05
    for e in range(c.total):
        s = episode._load({}, "test", episode.text(c, e))
        assert s.obstacles, e
        options = s.proximity
        options.self_collision = False
        options.query_distance = 1.0
        witnesses = irk.Proximity(s.model, s.obstacles, options).compute(s.initial_q, 0.0)
        assert min(w.distance for w in witnesses) >= d_s, (e, min(w.distance for w in witnesses))
        assert s.simulation.safety_distance == d_s


def test_the_way_ends_at_the_tip_of_a_configuration_within_the_limits(tmp_path):
    """The way's end point is reachable: the tip at q_end, a configuration inside the joint limits
    (the old draw went `length` along a direction, out of the workspace when the two tips were closer)."""
    c = irk.campaign.load(campaign_file(tmp_path))
    model = episode._model(c.robots[0])
    rng = np.random.default_rng(1)
    for _ in range(50):
        q0, q_end, p0, to, travel = episode._trajectory(rng, model, c.families[0])
        assert np.all(q_end >= model.lower_position_limits) and np.all(q_end <= model.upper_position_limits)
        assert np.allclose(model.link_pose(q_end, model.tip_link)[:3, 3], to)
        assert 0.1 - 1e-6 <= np.linalg.norm(to - p0) <= 0.12 + 1e-6


def test_a_position_limit_exceeded_by_round_off_is_no_failure():
    """irk's runs of the shipped campaign end 8.9e-16 rad beyond a limit: round-off, not a limit exceeded."""
    row = {"min_clearance": 0.06, "safety_distance": 0.05, "max_velocity_ratio": 1.0, "max_acceleration_ratio": 0.5,
           "max_jerk_ratio": None, "acceleration_reversals": 0, "position_error_max_after_settle": 0.0,
           "position_error_max": 0.0}
    assert not reporting.failures(dict(row, max_position_violation=8.881784197001252e-16), 0.01)["limit"]
    assert reporting.failures(dict(row, max_position_violation=1e-6), 0.01)["limit"]


def test_a_family_with_no_room_clear_of_d_s_is_refused_naming_it(tmp_path, cli):
    """Obstacles too big to leave the arm d_S at its start: no scene in 50 ways, one line naming the
    family's key and line, nothing run, no database."""
    data = yaml.safe_load(open(campaign_file(tmp_path)))
    data["families"][0]["obstacles"].update(size=0.9, offset=0.0)
    bad = tmp_path / "bad.yaml"
    bad.write_text(yaml.safe_dump(data, sort_keys=False))
    line = next(i for i, l in enumerate(bad.read_text().split("\n"), 1) if l.startswith("- name: crossing"))
    code, out, err = run_cli(cli, "campaign", "run", bad, "-o", tmp_path / "db")
    assert code == 2 and err.count("\n") == 1, err
    assert err.startswith(f"irk: error: {bad}: families[0] (line {line}): episode 0 (parameter cell 0): no obstacle of 20 draws on each of "
                          "50 ways left the arm d_S = 0.05 m clear"), err
    assert not (tmp_path / "db").exists()


def planar_campaign(project, episodes, **obstacles):
    """The shipped planar4 campaign with fewer episodes (and other obstacle values), read as that text."""
    path = project / "data/campaigns/planar4_random.yaml"
    data = yaml.safe_load(path.read_text())
    data["episodes"] = episodes
    data["families"][0]["obstacles"].update(obstacles)
    return irk.campaign.load(str(path), yaml.safe_dump(data, sort_keys=False))


def test_a_planar_familys_obstacles_lie_and_move_in_the_arms_plane_and_start_clear_of_d_s(project):
    """plane: xy puts every obstacle's centre in the plane of the way (z = 0, the planar arm's) and
    moves it in that plane at right angles to the way (a random 3-D offset put most of them out of
    the plane, where a planar arm never meets them); each starts d_S clear of the arm by irk's reader
    and proximity, and the way's end is the tip of a configuration within the limits."""
    c = planar_campaign(project, 40)
    d_s = c.controller["safety_distance"]
    model = episode._model(c.robots[0])
    for e in range(c.total):
        s = episode.scenario(c, e)
        way = np.subtract(s["task"]["trajectory"]["to"], s["task"]["trajectory"]["from"])
        assert abs(s["task"]["trajectory"]["from"][2]) < 1e-12 and abs(way[2]) < 1e-12, e
        assert s["obstacles"], e
        for o in s["obstacles"]:
            assert abs(o["pose"]["position"][2]) < 1e-12, (e, o)
            if "motion" in o:
                v = np.asarray(o["motion"]["linear"])
                assert abs(v[2]) < 1e-12 and abs(v.dot(way)) < 1e-9 * np.linalg.norm(v) * np.linalg.norm(way), (e, o)
        loaded = episode._load({}, "test", episode.text(c, e))
        options = loaded.proximity
        options.self_collision = False
        options.query_distance = 2.0
        witnesses = irk.Proximity(loaded.model, loaded.obstacles, options).compute(loaded.initial_q, 0.0)
        assert min(w.distance for w in witnesses) >= d_s, e
    rng = np.random.default_rng(3)
    for _ in range(20):
        q0, q_end, p0, to, travel = episode._trajectory(rng, model, c.families[0])
        assert np.all(q_end >= model.lower_position_limits) and np.all(q_end <= model.upper_position_limits)
        assert np.allclose(model.link_pose(q_end, model.tip_link)[:3, 3], to) and abs(to[2]) < 1e-12


def test_a_planar_family_with_no_room_or_a_bad_plane_is_refused_naming_it(project):
    c = planar_campaign(project, 4, size=2.0, offset=0.0)
    with pytest.raises(irk.InputError) as e:
        episode.check(c)
    line = next(i for i, l in enumerate(c.text.split("\n"), 1) if l == "- name: crossing")  # the text as read
    assert str(e.value).startswith(f"{c.file}: families[0] (line {line}): episode 0 (parameter cell 0): no obstacle of 20 "
                                   "draws on each of 50 ways left the arm d_S = 0.2 m clear"), str(e.value)
    path = project / "data/campaigns/planar4_random.yaml"
    text = path.read_text()
    line = next(i for i, l in enumerate(text.split("\n"), 1) if l == "    plane: xy")
    for bad, words in ((text.replace("    plane: xy\n", "    plane: xz\n", 1),
                        f"{path}: families[0].plane (line {line}): expected one of xy, yz, zx, got 'xz'"),
                       (text.replace("    plane: xy\n", "    plane: xy\n    cloud: {files: [../pointclouds/shelf.ply]}\n", 1),
                        f"{path}: families[0].plane (line {line}): a cloud is placed by its horizontal radius, not in a "
                        "plane: give plane or cloud.files, not both")):
        with pytest.raises(irk.InputError) as e:
            irk.campaign.load(str(path), bad)
        assert str(e.value) == words
