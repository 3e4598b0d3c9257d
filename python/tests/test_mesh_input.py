"""irk.Mesh and Mesh.load run the one C++ check of a mesh (checkMesh, checkMeshScale): NaN or
infinite vertices, meshes with no surface and scales of 0, -1 or inf are the InputError the file
door gives, with the same text."""

import math

import numpy as np
import pytest

import irk

TRIANGLE = np.array([[0, 0, 0], [1, 0, 0], [0, 1, 0]], dtype=float)
ONE = np.array([[0, 1, 2]])


@pytest.mark.parametrize("bad", [math.nan, math.inf, -math.inf])
def test_a_vertex_that_is_not_finite_is_refused_naming_it(bad):
    vertices = TRIANGLE.copy()
    vertices[2, 1] = bad
    with pytest.raises(irk.InputError) as caught:
        irk.Mesh(vertices, ONE)
    text = "nan" if math.isnan(bad) else ("inf" if bad > 0 else "-inf")
    assert str(caught.value) == f"vertex 2 (of 3, counting from 0): expected finite coordinates, got (0, {text}, 0)"


def test_a_mesh_with_no_surface_is_the_same_error_as_its_file(tmp_path):
    line = np.array([[0, 0, 0], [0.3, 0, 0], [0.6, 0, 0]], dtype=float)
    with pytest.raises(irk.InputError) as from_arrays:
        irk.Mesh(line, ONE)
    path = tmp_path / "line.obj"
    path.write_text("v 0 0 0\nv 0.3 0 0\nv 0.6 0 0\nf 1 2 3\n")
    with pytest.raises(irk.InputError) as from_file:
        irk.Mesh.load(path)
    assert "no surface" in str(from_arrays.value)
    assert str(from_file.value) == f"{path}: {from_arrays.value}"
    point = np.array([[0.3, 0, 0]] * 3, dtype=float)
    with pytest.raises(irk.InputError, match="at one point"):
        irk.Mesh(point, ONE)


@pytest.mark.parametrize("scale, axis, got", [((0, 1, 1), "x", "0"), ((1, -1, 1), "y", "-1"),
                                              ((1, 1, math.inf), "z", "inf"), ((1, math.nan, 1), "y", "nan")])
def test_a_scale_that_is_not_finite_and_positive_is_refused(tmp_path, scale, axis, got):
    path = tmp_path / "t.obj"
    path.write_text("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n")
    with pytest.raises(irk.InputError) as caught:
        irk.Mesh.load(path, scale)
    assert str(caught.value) == f"{path}: scale {axis}: expected a finite value > 0, got {got}"


def test_a_mesh_obstacle_file_with_no_surface_is_refused_naming_the_file(tmp_path):
    path = tmp_path / "point.obj"
    path.write_text("v 0.3 0 0\nv 0.3 0 0\nv 0.3 0 0\nf 1 2 3\n")
    with pytest.raises(irk.InputError, match="point.obj: its 1 vertex lies at one point"):
        irk.Obstacle.mesh("m", path)


def test_a_plate_is_accepted_as_a_surface():
    plate = irk.Mesh(TRIANGLE * 0.2, ONE)
    assert plate.vertices.shape == (3, 3)
    obstacle = irk.Obstacle.mesh("plate", plate)
    assert obstacle.name == "plate"
