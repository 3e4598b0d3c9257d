find_package(benchmark REQUIRED)

add_executable(kinematics_bench kinematics_bench.cpp)
target_include_directories(kinematics_bench PRIVATE ${PROJECT_SOURCE_DIR}/tests)
target_link_libraries(kinematics_bench PRIVATE irk::irk irk::scenario irk_reference benchmark::benchmark)
target_compile_definitions(kinematics_bench PRIVATE
  IRK_PROJECT_DIR="${PROJECT_SOURCE_DIR}" IRK_SHARED_DIR_DEFAULT="${IRK_SHARED_DIR}")

add_executable(controller_bench controller_bench.cpp)
target_include_directories(controller_bench PRIVATE ${PROJECT_SOURCE_DIR}/tests)
target_link_libraries(controller_bench PRIVATE irk::irk irk::scenario irk_reference benchmark::benchmark)
target_compile_definitions(controller_bench PRIVATE IRK_PROJECT_DIR="${PROJECT_SOURCE_DIR}")

find_package(octomap REQUIRED)
add_executable(geometry_bench geometry_bench.cpp)
# OctoMap directly too: its own ray casting is the reference of the frame update.
target_include_directories(geometry_bench SYSTEM PRIVATE ${OCTOMAP_INCLUDE_DIRS})
target_include_directories(geometry_bench PRIVATE ${PROJECT_SOURCE_DIR}/geometry/src)
target_link_libraries(geometry_bench PRIVATE irk::geometry irk_reference benchmark::benchmark ${OCTOMAP_LIBRARIES})
target_compile_definitions(geometry_bench PRIVATE
  IRK_PROJECT_DIR="${PROJECT_SOURCE_DIR}" IRK_SHARED_DIR_DEFAULT="${IRK_SHARED_DIR}")

# irk's QP beside DAQP and eiquadprog (qp_bench.cpp), built from the shared folder's peers/ when it
# is there: for this benchmark only, never linked into irk's libraries or the irk tool.
set(IRK_PEERS_DIR "${IRK_SHARED_DIR}/peers")
if(EXISTS "${IRK_PEERS_DIR}/daqp/src/daqp.c" AND EXISTS "${IRK_PEERS_DIR}/eiquadprog/src/eiquadprog-fast.cpp")
  enable_language(C)
  file(GLOB daqp_sources "${IRK_PEERS_DIR}/daqp/src/*.c")
  add_library(irk_peer_daqp STATIC ${daqp_sources})
  target_include_directories(irk_peer_daqp PUBLIC "${IRK_PEERS_DIR}/daqp/include")
  target_compile_options(irk_peer_daqp PRIVATE -O3 -w)
  add_library(irk_peer_eiquadprog STATIC "${IRK_PEERS_DIR}/eiquadprog/src/eiquadprog-fast.cpp")
  target_include_directories(irk_peer_eiquadprog PUBLIC "${IRK_PEERS_DIR}/eiquadprog/include")
  target_link_libraries(irk_peer_eiquadprog PUBLIC Eigen3::Eigen)
  target_compile_options(irk_peer_eiquadprog PRIVATE -O3 -w)
  add_executable(qp_bench qp_bench.cpp)
  target_link_libraries(qp_bench PRIVATE irk::irk irk_peer_daqp irk_peer_eiquadprog benchmark::benchmark)
else()
  message(STATUS "irk: qp_bench is not built: no peer QP solvers at ${IRK_PEERS_DIR} (DAQP, eiquadprog)")
endif()

# A 1 M-triangle link mesh, made at run time: where its load spends time (README, "Link shapes").
add_executable(link_mesh_bench link_mesh_bench.cpp)
target_include_directories(link_mesh_bench PRIVATE ${PROJECT_SOURCE_DIR}/tests)
find_package(fcl REQUIRED)  # its BVH build, measured directly
target_link_libraries(link_mesh_bench PRIVATE irk::geometry fcl benchmark::benchmark)

# The proximity query's cost per cycle along a recorded run (README, "The give-way comparison").
add_executable(proximity_replay proximity_replay.cpp)
target_link_libraries(proximity_replay PRIVATE irk::irk irk::scenario)
