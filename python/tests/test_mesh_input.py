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


CAMERAS_DAE = """<?xml version="1.0" encoding="utf-8"?>
<COLLADA xmlns="http://www.collada.org/2005/11/COLLADASchema" version="1.4.1">
  <asset><unit meter="0.01"/><up_axis>Y_UP</up_axis></asset>
  <library_cameras>
    <camera id="c0" name="Camera"><optics><technique_common><perspective><yfov>45</yfov><aspect_ratio>1</aspect_ratio><znear>0.1</znear><zfar>9</zfar></perspective></technique_common></optics></camera>
    <camera id="c1" name="Camera"><optics><technique_common><perspective><yfov>45</yfov><aspect_ratio>1</aspect_ratio><znear>0.1</znear><zfar>9</zfar></perspective></technique_common></optics></camera>
  </library_cameras>
  <library_geometries><geometry id="g"><mesh>
    <source id="p"><float_array id="pa" count="12">0 0 0 10 0 0 0 20 0 0 0 30</float_array>
      <technique_common><accessor source="#pa" count="4" stride="3"><param name="X" type="float"/><param name="Y" type="float"/><param name="Z" type="float"/></accessor></technique_common></source>
    <vertices id="v"><input semantic="POSITION" source="#p"/></vertices>
    <triangles count="4"><input semantic="VERTEX" source="#v" offset="0"/><p>0 2 1 0 1 3 0 3 2 1 2 3</p></triangles>
  </mesh></geometry></library_geometries>
  <library_visual_scenes><visual_scene id="s"><node id="n"><instance_geometry url="#g"/></node>
    <node id="Camera" name="Camera"><instance_camera url="#c0"/></node>
    <node id="Camera" name="Camera"><instance_camera url="#c1"/></node>
  </visual_scene></library_visual_scenes>
  <scene><instance_visual_scene url="#s"/></scene>
</COLLADA>
"""


def test_a_dae_refused_for_its_cameras_loads_with_a_warning_in_its_own_axes(tmp_path):
    # assimp's validation refused two cameras of one name; the meshes are read, one warning names
    # the file. The Y_UP file is in its own axes (as ROS reads it), in metres by its <unit>.
    path = tmp_path / "part.dae"
    path.write_text(CAMERAS_DAE)
    mesh = irk.Mesh.load(path)
    assert len(mesh.warnings) == 1 and mesh.warnings[0].startswith(f"{path}: assimp refused what is not its geometry")
    assert sorted(map(tuple, np.round(mesh.vertices, 6))) == [(0, 0, 0), (0, 0, 0.3), (0, 0.2, 0), (0.1, 0, 0)]
    assert irk.Mesh(TRIANGLE, ONE).warnings == []
