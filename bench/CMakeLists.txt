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

add_executable(geometry_bench geometry_bench.cpp)
target_link_libraries(geometry_bench PRIVATE irk::geometry irk_reference benchmark::benchmark)
target_compile_definitions(geometry_bench PRIVATE
  IRK_PROJECT_DIR="${PROJECT_SOURCE_DIR}" IRK_SHARED_DIR_DEFAULT="${IRK_SHARED_DIR}")
