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
  src/obstacles.cpp
  src/proximity.cpp
)
add_library(irk::geometry ALIAS irk_geometry)
set_target_properties(irk_geometry PROPERTIES OUTPUT_NAME irk_geometry VERSION ${PROJECT_VERSION}
                      SOVERSION ${PROJECT_VERSION_MAJOR}.${PROJECT_VERSION_MINOR} EXPORT_NAME geometry)
target_include_directories(irk_geometry PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_include_directories(irk_geometry SYSTEM PRIVATE ${OCTOMAP_INCLUDE_DIRS})
target_link_libraries(irk_geometry PUBLIC irk::irk
                      PRIVATE fcl ${OCTOMAP_LIBRARIES} assimp::assimp ${IRK_LZF_LIBRARY} ${IRK_QHULL_LIBRARY} tinyxml2::tinyxml2)
target_compile_options(irk_geometry PRIVATE -Wall -Wextra -Wpedantic)

if(IRK_INSTALL)
  install(TARGETS irk_geometry EXPORT irkTargets
          LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
          ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
          RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
  install(DIRECTORY include/irk DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
endif()
