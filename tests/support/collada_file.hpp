#pragma once
// A small COLLADA file written by the tests: a tetrahedron in the file's units and axes, and camera
// nodes that share one name (as a vendor's DAE had them; assimp's validation refuses those).

#include <Eigen/Core>
#include <string>
#include <vector>

namespace irk::test::collada {

// A COLLADA file of one tetrahedron with `vertices` (in its units), its <up_axis> and <unit>, and
// `cameras` camera nodes all of one id and name (as a vendor's DAE had them).
inline std::string file(const std::string& up_axis, const std::string& meter,
                        const std::vector<Eigen::Vector3d>& vertices, int cameras = 0,
                        const std::string& indices = "0 2 1 0 1 3 0 3 2 1 2 3") {
  std::string points;
  for (const Eigen::Vector3d& v : vertices)
    points += std::to_string(v.x()) + " " + std::to_string(v.y()) + " " + std::to_string(v.z()) + " ";
  std::string library, nodes;
  for (int k = 0; k < cameras; ++k) {
    library += "<camera id=\"cam" + std::to_string(k) +
               "\" name=\"Camera\"><optics><technique_common><perspective><yfov>45</yfov><aspect_ratio>1</aspect_ratio>"
               "<znear>0.1</znear><zfar>100</zfar></perspective></technique_common></optics></camera>\n";
    nodes += "<node id=\"Camera\" name=\"Camera\"><instance_camera url=\"#cam" + std::to_string(k) + "\"/></node>\n";
  }
  return R"(<?xml version="1.0" encoding="utf-8"?>
<COLLADA xmlns="http://www.collada.org/2005/11/COLLADASchema" version="1.4.1">
  <asset><unit name="u" meter=")" +
         meter + R"("/><up_axis>)" + up_axis + R"(</up_axis></asset>
  <library_cameras>)" +
         library + R"(</library_cameras>
  <library_geometries><geometry id="g" name="g"><mesh>
    <source id="p"><float_array id="pa" count="12">)" +
         points + R"(</float_array>
      <technique_common><accessor source="#pa" count="4" stride="3"><param name="X" type="float"/>
      <param name="Y" type="float"/><param name="Z" type="float"/></accessor></technique_common></source>
    <vertices id="v"><input semantic="POSITION" source="#p"/></vertices>
    <triangles count="4"><input semantic="VERTEX" source="#v" offset="0"/><p>)" +
         indices + R"(</p></triangles>
  </mesh></geometry></library_geometries>
  <library_visual_scenes><visual_scene id="s"><node id="n" name="n"><instance_geometry url="#g"/></node>
)" + nodes +
         R"(</visual_scene></library_visual_scenes>
  <scene><instance_visual_scene url="#s"/></scene>
</COLLADA>
)";
}

inline const std::vector<Eigen::Vector3d> kTetrahedron = {{0, 0, 0}, {10, 0, 0}, {0, 20, 0}, {0, 0, 30}};

}  // namespace irk::test::collada
