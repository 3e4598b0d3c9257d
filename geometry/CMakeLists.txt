# irk::geometry: proximity for VPCM. Point clouds (PCD with LZF, PLY, xyz), occupancy maps (OctoMap),
# meshes (assimp), link capsules, obstacles with motion, and distance queries with witnesses
# (closed forms, FCL with libccd, and a voxel index for clouds). No third-party type in its headers.
find_package(fcl REQUIRED)
find_package(octomap REQUIRED)
find_package(assimp REQUIRED)
find_library(IRK_LZF_LIBRARY lzf REQUIRED)
find_library(IRK_QHULL_LIBRARY qhull_r REQUIRED)
find_package(tinyxml2 REQUIRED)

add_library(irk_geometry SHARED
  src/point_cloud.cpp
  src/occupancy_map.cpp
  src/shapes.cpp
  src/mesh_check.cpp
  src/mesh_solid.cpp
  src/mesh_simplify.cpp
  src/link_meshes.cpp
  src/obstacles.cpp
  src/closest_points.cpp
  src/voxel_index.cpp
  src/voxel_tree.cpp
  src/hull_distance.cpp
  src/mesh_grid.cpp
  src/convex_parts.cpp
  src/part_proximity.cpp
  src/support_gjk.cpp
  src/fcl_bridge.cpp
  src/srdf.cpp
  src/self_pairs.cpp
  src/proximity.cpp
  src/proximity_build.cpp
  src/proximity_query.cpp
  src/proximity_cost.cpp
  src/self_filter.cpp
  src/cloud_frames.cpp
)
irk_library(irk_geometry geometry)
set_target_properties(irk_geometry PROPERTIES OUTPUT_NAME irk_geometry)
target_include_directories(irk_geometry SYSTEM PRIVATE ${OCTOMAP_INCLUDE_DIRS})
target_link_libraries(irk_geometry PUBLIC irk::irk
                      PRIVATE fcl ${OCTOMAP_LIBRARIES} assimp::assimp ${IRK_LZF_LIBRARY}
                              ${IRK_QHULL_LIBRARY} tinyxml2::tinyxml2)
