"""Obstacles, clouds and witnesses from Python: a cloud from an array gives the witnesses of its
file, a sphere's witness is its analytic distance, readers return arrays."""

import numpy as np
import pytest

import irk
from conftest import IRK7_Q


def pose(x, y, z):
    X = np.eye(4)
    X[:3, 3] = [x, y, z]
    return X


def witness_key(w):
    return (w.link, w.other_link, w.pair_id, round(w.distance, 12))


def test_a_cloud_from_an_array_gives_the_witnesses_of_its_file(shared, irk7):
    path = shared / "pointclouds/pcl_table_scene_mug_stereo/table_scene_mug_stereo_textured.pcd"
    cloud = irk.read_point_cloud(path)
    points = cloud.points
    assert points.dtype == np.float32 and points.shape[1] == 3 and len(points) == len(cloud)
    # Put the cloud where the arm can reach it.
    place = pose(0.3, -0.2, 0.0)
    from_file = irk.Obstacle.point_cloud("mug", path, resolution=0.02, pose=place)
    from_array = irk.Obstacle.point_cloud("mug", points, resolution=0.02, pose=place)
    from_reader = irk.Obstacle.point_cloud("mug", cloud, resolution=0.02, pose=place)
    assert from_file.cloud.num_occupied == from_array.cloud.num_occupied == from_reader.cloud.num_occupied > 0
    options = irk.ProximityOptions()
    options.query_distance = 1.0
    options.self_collision = False
    for q in (IRK7_Q, np.zeros(7)):
        sets = [sorted(map(witness_key, irk.Proximity(irk7, [o], options).compute(q, 0.0)))
                for o in (from_file, from_array, from_reader)]
        assert sets[0] and sets[0] == sets[1] == sets[2]


def segment_distance(a, b, p):
    """Distance from p to the segment a-b (numpy, independent of irk's closed forms)."""
    ab = b - a
    u = np.clip(np.dot(p - a, ab) / np.dot(ab, ab), 0.0, 1.0)
    return np.linalg.norm(a + u * ab - p)


def test_a_sphere_witness_is_the_analytic_distance(irk7):
    centre = np.array([0.5, 0.3, 0.7])
    sphere = irk.Obstacle.sphere("ball", 0.1, irk.Motion.constant_velocity(pose(*centre), [0.1, 0, 0]))
    options = irk.ProximityOptions()
    options.query_distance = 5.0
    options.self_collision = False
    proximity = irk.Proximity(irk7, [sphere], options)
    t = 0.5
    witnesses = proximity.compute(IRK7_Q, t)
    moved = centre + [0.05, 0, 0]
    # The analytic distance of each link capsule that moves with q: its axis (in the world at q)
    # to the sphere's centre at t, less both radii.
    other_q = IRK7_Q + 0.3
    expected = {}
    for c in proximity.capsules:
        X = irk7.link_pose(IRK7_Q, c.link)
        if np.allclose(X, irk7.link_pose(other_q, c.link)):
            continue  # fixed to the base: no obstacle rows
        a, b = X[:3, :3] @ c.capsule.a + X[:3, 3], X[:3, :3] @ c.capsule.b + X[:3, 3]
        expected[c.link] = segment_distance(a, b, moved) - c.capsule.radius - 0.1
    assert len(expected) >= 6
    assert sorted(w.link for w in witnesses) == sorted(expected)
    for w in witnesses:
        assert abs(w.distance - expected[w.link]) < 1e-9, (w.link, w.distance, expected[w.link])
        # the obstacle point lies on the sphere, the normal points from it to the link point
        assert abs(np.linalg.norm(w.p_obstacle_W - moved) - 0.1) < 1e-9
        d = np.linalg.norm(w.p_link_W - w.p_obstacle_W)
        assert abs(d - w.distance) < 1e-9
        np.testing.assert_allclose(w.normal_W, (w.p_link_W - w.p_obstacle_W) / d, atol=1e-9)
        np.testing.assert_allclose(w.obstacle_velocity_W, [0.1, 0, 0], atol=1e-12)
    # A WitnessList is filled in place.
    out = irk.WitnessList()
    same = proximity.compute(IRK7_Q, t, out=out)
    assert same is out and len(out) == len(witnesses)


def test_every_shape_motion_and_map(tmp_path, irk7):
    tetrahedron = np.array([[0, 0, 0], [0.1, 0, 0], [0, 0.1, 0], [0, 0, 0.1]]) + [0.3, 0.3, 0.3]
    obstacles = [
        irk.Obstacle.sphere("s", 0.05, pose(0.4, 0, 0.5)),
        irk.Obstacle.box("b", [0.2, 0.2, 0.02], irk.Motion.fixed(pose(0.0, 0.5, 0.1))),
        irk.Obstacle.cylinder("c", 0.03, 0.4, irk.Motion.waypoints([0, 1], [pose(0, -0.5, 0.5), pose(0.2, -0.5, 0.5)])),
        irk.Obstacle.capsule("k", 0.03, 0.2),
        irk.Obstacle.mesh("m", irk.Mesh(tetrahedron, np.array([[0, 2, 1], [0, 1, 3], [0, 3, 2], [1, 2, 3]]))),
    ]
    assert [o.shape for o in obstacles] == [irk.ObstacleShape.SPHERE, irk.ObstacleShape.BOX, irk.ObstacleShape.CYLINDER,
                                            irk.ObstacleShape.CAPSULE, irk.ObstacleShape.MESH]
    np.testing.assert_allclose(obstacles[2].motion.pose(0.5)[:3, 3], [0.1, -0.5, 0.5])
    prox = irk.Proximity(irk7, obstacles)
    witnesses = prox.compute(IRK7_Q, 0.25)
    # Every pair of a moving link and an obstacle, and every self pair, is either culled by the
    # bounding spheres or measured; the count of each follows from the spheres (the obstacles'
    # bounds about their origins: sphere r, box half diagonal, cylinder hypot(r, l/2), capsule
    # l/2 + r, mesh farthest vertex).
    reach = irk.ProximityOptions().query_distance
    bounds = [0.05, 0.5 * np.linalg.norm([0.2, 0.2, 0.02]), np.hypot(0.03, 0.2), 0.1 + 0.03,
              np.linalg.norm(tetrahedron, axis=1).max()]
    spheres = {}
    for i, c in enumerate(prox.capsules):
        X = irk7.link_pose(IRK7_Q, c.link)
        a, b = X[:3, :3] @ c.capsule.a + X[:3, 3], X[:3, :3] @ c.capsule.b + X[:3, 3]
        spheres[i] = (0.5 * (a + b), 0.5 * np.linalg.norm(b - a) + c.capsule.radius,
                      np.allclose(X, irk7.link_pose(IRK7_Q + 0.3, c.link)))
    tested = culled = 0
    for centre, bound, fixed in spheres.values():
        if fixed:
            continue
        for o, ob in zip(obstacles, bounds):
            apart = np.linalg.norm(centre - o.motion.pose(0.25)[:3, 3]) - bound - ob > reach
            culled, tested = culled + apart, tested + (not apart)
    for i, j in prox.self_pairs:
        apart = np.linalg.norm(spheres[i][0] - spheres[j][0]) - spheres[i][1] - spheres[j][1] > reach
        culled, tested = culled + apart, tested + (not apart)
    assert (prox.stats.pairs_tested, prox.stats.pairs_culled) == (tested, culled)
    assert tested > 0 and culled > 0 and 0 < len(witnesses) <= tested
    # Occupancy maps: points in, a .bt out and back.
    points = np.random.default_rng(1).uniform(-0.2, 0.2, (500, 3))
    grid = irk.OccupancyMap(resolution=0.05, mode=irk.InsertMode.OCCUPIED_ONLY)
    assert grid.insert(points) == 0
    # A point beyond the map's reach is left out and counted; as an obstacle's cloud it is refused.
    assert grid.reach == pytest.approx(0.05 * 32768)
    assert irk.OccupancyMap(resolution=0.05).insert(np.array([[0.1, 0, 0], [2000.0, 0, 0]])) == 1
    with pytest.raises(irk.InputError, match="obstacle 'far': 1 of 2 points lie beyond the map's reach"):
        irk.Obstacle.point_cloud("far", np.array([[0.1, 0, 0], [0, -2000.0, 0]]), resolution=0.05)
    path = tmp_path / "map.bt"
    grid.save(path)
    again = irk.OccupancyMap.load(path)
    assert again.num_occupied == grid.num_occupied > 0
    np.testing.assert_allclose(np.sort(again.occupied_centres(), axis=0), np.sort(grid.occupied_centres(), axis=0))
    assert grid.is_occupied(grid.occupied_centres()[0])
    # A cloud whose points are all NaN is refused, naming it.
    with pytest.raises(irk.InputError, match="nans: no valid point"):
        irk.Obstacle.point_cloud("nans", np.full((4, 3), np.nan))


def test_readers_return_arrays(shared):
    for path in (shared / "pointclouds/pcl_grabber_sequence").glob("*.pcd"):
        cloud = irk.read_pcd(path)
        assert cloud.points.shape == (len(cloud), 3) and cloud.organized
        assert np.all(np.isfinite(cloud.points)) and cloud.dropped > 0
        np.testing.assert_array_equal(irk.read_points(path), cloud.points)
    octomap = irk.OccupancyMap.load(shared / "pointclouds/octomap_fr079/geb079.bt")
    assert octomap.num_occupied > 1000
    obstacle = irk.Obstacle.from_file("fr079", shared / "pointclouds/octomap_fr079/geb079.bt")
    assert obstacle.cloud.num_occupied == octomap.num_occupied
    # point_cloud takes the same file, placed where pose puts it; what a map fixes itself is refused.
    placed = irk.Obstacle.point_cloud("fr079", shared / "pointclouds/octomap_fr079/geb079.bt", pose=pose(1, 2, 3))
    assert placed.cloud.num_occupied == octomap.num_occupied
    np.testing.assert_allclose(placed.motion.pose(0.0)[:3, 3], [1, 2, 3])
    with pytest.raises(irk.InputError, match="fr079: resolution: a map fixes its own resolution"):
        irk.Obstacle.point_cloud("fr079", octomap, resolution=0.05)
    with pytest.raises(irk.InputError, match="m: pose: a moving cloud is placed by its motion"):
        irk.Obstacle.point_cloud("m", np.zeros((3, 3)), pose=pose(1, 0, 0),
                                 motion=irk.Motion.constant_velocity(np.eye(4), [0.1, 0, 0]))
