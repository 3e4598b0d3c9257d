if(NOT IRK_BUILD_APPS)
  message(FATAL_ERROR "IRK_BUILD_TESTS needs IRK_BUILD_APPS=ON: the end-to-end tests run the irk tool")
endif()
find_package(GTest REQUIRED)
find_package(orocos_kdl REQUIRED)  # test-only reference

add_library(irk_test_support STATIC
  support/test_support.cpp
  support/alloc_counter.cpp
  support/run_command.cpp
  support/planar_scene.cpp
  support/log_smoothness.cpp
  support/camera_view_fixture.cpp
)
target_include_directories(irk_test_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
# The fixtures read joint_limits.yaml (irk::scenario) and use the KDL reference and the sample
# configuration (irk_reference): the tests of libirk and geometry link no CLI11.
target_link_libraries(irk_test_support PUBLIC irk::irk GTest::gtest GTest::gmock irk::scenario irk_reference)
target_compile_definitions(irk_test_support PRIVATE IRK_COUNT_ALLOCATIONS=$<NOT:$<BOOL:${IRK_SANITIZE}>>)
target_compile_definitions(irk_test_support PUBLIC
  IRK_SHARED_DIR_DEFAULT="${IRK_SHARED_DIR}"
  IRK_PROJECT_DIR="${PROJECT_SOURCE_DIR}")

include(GoogleTest)

# One <unit>_test.cpp per unit. The tests of libirk and geometry carry the label "core" (the
# sanitizer build of scripts/run-tests.sh runs those and the "fuzz" tests); the others "apps".
set(IRK_CORE_TESTS rotation_test model_test kinematics_test qp_test otmm_test vpcm_test task_test
    limits_test controller_test sim_test paper_examples_test point_cloud_test proximity_test
    closest_points_test voxel_index_test voxel_tree_test fcl_bridge_test proximity_witness_test link_mesh_test
    proximity_cloud_test link_shapes_test convex_parts_test proximity_parts_test)
function(irk_add_test name)
  add_executable(${name} ${name}.cpp)
  target_link_libraries(${name} PRIVATE irk_test_support GTest::gtest_main ${ARGN})
  if(name IN_LIST IRK_CORE_TESTS)
    set(labels core)
  else()
    set(labels "apps")
  endif()
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES LABELS ${labels})
endfunction()

irk_add_test(rotation_test)
irk_add_test(model_test)
irk_add_test(kinematics_test)
irk_add_test(qp_test)
irk_add_test(otmm_test)
irk_add_test(vpcm_test)
irk_add_test(task_test)
irk_add_test(joint_limits_file_test)
irk_add_test(inspect_test)
target_compile_definitions(inspect_test PRIVATE IRK_CLI_PATH="$<TARGET_FILE:irk_cli>")
add_dependencies(inspect_test irk_cli)
find_package(nlohmann_json REQUIRED)
# irk run, tune and soak; irk replay; the golden runs and the jobs' results, through the binary.
foreach(command run_test replay_command_test run_golden_test sweep_test)
  irk_add_test(${command} irk_commands)
  target_compile_definitions(${command} PRIVATE IRK_CLI_PATH="$<TARGET_FILE:irk_cli>")
  add_dependencies(${command} irk_cli)
endforeach()
irk_add_test(self_pairs_test irk::geometry)
target_compile_definitions(self_pairs_test PRIVATE IRK_CLI_PATH="$<TARGET_FILE:irk_cli>")
add_dependencies(self_pairs_test irk_cli)
irk_add_test(output_test irk_commands)
target_compile_definitions(output_test PRIVATE IRK_CLI_PATH="$<TARGET_FILE:irk_cli>")
add_dependencies(output_test irk_cli)
irk_add_test(view_test irk_commands)
target_compile_definitions(view_test PRIVATE IRK_CLI_PATH="$<TARGET_FILE:irk_cli>")
add_dependencies(view_test irk_cli)
# The physics and the depth camera in the page (the camera's frames made by hand; camera_view_page
# writes that page for viewer/tests).
irk_add_test(view_camera_test irk_commands)
target_compile_definitions(view_camera_test PRIVATE IRK_CLI_PATH="$<TARGET_FILE:irk_cli>")
add_dependencies(view_camera_test irk_cli)
add_executable(camera_view_page camera_view_page.cpp)
target_link_libraries(camera_view_page PRIVATE irk_test_support)
irk_add_test(soak_test irk_commands)
irk_add_test(soak_scene_test irk_commands)
irk_add_test(smoothness_test irk::geometry)
target_compile_definitions(smoothness_test PRIVATE IRK_CLI_PATH="$<TARGET_FILE:irk_cli>")
add_dependencies(smoothness_test irk_cli)
irk_add_test(docs_test)
# The probe suite: hostile inputs through the irk binary (support/probe_support.hpp), one file a class.
foreach(probe probe_test probe_misc_test probe_signal_test probe_mesh_test probe_output_test probe_door_test probe_selfcol_test
              probe_leftovers_test
              probe_numbers_test
              probe_robotfiles_test
              probe_solid_test
              probe_camera_test
              probe_shapes_test
              probe_plant_test
              probe_sweep_test
              probe_cloudspeed_test)
  irk_add_test(${probe} irk_commands)
  target_compile_definitions(${probe} PRIVATE IRK_CLI_PATH="$<TARGET_FILE:irk_cli>")
  add_dependencies(${probe} irk_cli)
endforeach()
target_include_directories(probe_leftovers_test PRIVATE ${PROJECT_SOURCE_DIR}/scenario/src)  # output_files.hpp
irk_add_test(figures_test irk::scenario)
irk_add_test(option_ranges_test irk::scenario yaml-cpp)
irk_add_test(paper_examples_test)
irk_add_test(limits_test)
irk_add_test(controller_test)
irk_add_test(sim_test)
irk_add_test(point_cloud_test irk::geometry)
irk_add_test(link_mesh_test irk::geometry)
# The proximity tests, by topic; they reach the kernels through their internal headers (geometry/src).
foreach(topic proximity proximity_cloud link_shapes convex_parts proximity_parts)
  irk_add_test(${topic}_test irk::geometry)
  target_include_directories(${topic}_test PRIVATE ${PROJECT_SOURCE_DIR}/geometry/src)
endforeach()
irk_add_test(proximity_witness_test irk::geometry)
target_include_directories(proximity_witness_test PRIVATE ${PROJECT_SOURCE_DIR}/geometry/src)
# The geometry kernels, tested directly through their internal headers (geometry/src).
find_package(fcl REQUIRED)
foreach(kernel closest_points voxel_index voxel_tree fcl_bridge)
  irk_add_test(${kernel}_test irk::geometry)
  target_include_directories(${kernel}_test PRIVATE ${PROJECT_SOURCE_DIR}/geometry/src)
endforeach()
# FCL's headers only: linking libfcl into the test would let its own instantiation of ~BVHModel
# (built against another allocator) interpose on geometry's, an alloc-dealloc mismatch under ASan.
target_include_directories(fcl_bridge_test SYSTEM PRIVATE $<TARGET_PROPERTY:fcl,INTERFACE_INCLUDE_DIRECTORIES>)
# A pair FCL does not measure needs an FCL geometry made by the test: its own binary, linking FCL
# (not in the sanitizer build, for the reason above).
irk_add_test(fcl_support_test irk::geometry fcl)
target_include_directories(fcl_support_test PRIVATE ${PROJECT_SOURCE_DIR}/geometry/src)

# Packaging: install this build into a scratch prefix, then configure, build and run a consumer
# project that finds irk with find_package(irk).
if(IRK_INSTALL AND NOT IRK_SANITIZE)  # the consumer is an ordinary (uninstrumented) build
  add_test(NAME packaging.find_package_consumer
           COMMAND ${CMAKE_COMMAND}
                   -DIRK_BUILD_DIR=${PROJECT_BINARY_DIR}
                   -DCONSUMER_SOURCE_DIR=${CMAKE_CURRENT_SOURCE_DIR}/packaging/consumer
                   -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/packaging
                   -DROBOT=${PROJECT_SOURCE_DIR}/robots/planar4/planar4.urdf
                   -DEXAMPLE_SOURCE_DIR=${PROJECT_SOURCE_DIR}/examples/cpp
                   "-DPYTHON=$<$<BOOL:${IRK_PYTHON_BUILT}>:${IRK_PYTHON_EXECUTABLE}>"
                   -DPYTHON_SITE=${IRK_PYTHON_SITE_DIR}
                   -P ${CMAKE_CURRENT_SOURCE_DIR}/packaging/run_packaging_test.cmake)
endif()
# The depth camera in a real MuJoCo scene (its private MujocoScene: plant/src) and the self-filter.
find_package(mujoco 2.2 REQUIRED)
irk_add_test(depth_camera_test irk::plant irk::geometry mujoco::mujoco)
target_include_directories(depth_camera_test PRIVATE ${PROJECT_SOURCE_DIR}/plant/src)
irk_add_test(self_filter_test irk::geometry)
# The plant: MuJoCo's model of irk's robots and physics in the loop (the test reads MuJoCo's data).
irk_add_test(plant_test irk::plant irk::scenario mujoco::mujoco)
irk_add_test(camera_run_test irk::plant irk::scenario)
