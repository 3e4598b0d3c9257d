# The irk command line tool and the file readers it uses (yaml-cpp, CLI11 live here, not in libirk).
find_package(yaml-cpp REQUIRED)
find_package(CLI11 REQUIRED)
find_package(nlohmann_json REQUIRED)
find_package(orocos_kdl REQUIRED)  # the reference the bench command measures against
find_package(PNG REQUIRED)         # the figures of `irk run`
find_package(Ceres REQUIRED)       # `irk tune`

add_library(irk_apps STATIC
  src/joint_limits_file.cpp
  src/inspect.cpp
  src/text.cpp
  src/yaml_reader.cpp
  src/scenario.cpp
  src/output.cpp
  src/run.cpp
  src/replay.cpp
  src/kdl_chain.cpp
  src/bench.cpp
  src/raster.cpp
  src/chart.cpp
  src/figures.cpp
  src/params.cpp
  src/tune.cpp
  src/soak.cpp
)
target_include_directories(irk_apps PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/src
                           SYSTEM PUBLIC ${orocos_kdl_INCLUDE_DIRS} ${urdfdom_INCLUDE_DIRS})
target_link_libraries(irk_apps PUBLIC irk::irk irk::geometry PUBLIC ${orocos_kdl_LIBRARIES} ${urdfdom_LIBRARIES}
                      PRIVATE yaml-cpp nlohmann_json::nlohmann_json PNG::PNG Ceres::ceres)
target_compile_options(irk_apps PRIVATE -Wall -Wextra -Wpedantic)
target_compile_definitions(irk_apps PRIVATE IRK_PROJECT_DIR="${PROJECT_SOURCE_DIR}")

add_executable(irk_cli src/main.cpp)
set_target_properties(irk_cli PROPERTIES OUTPUT_NAME irk)
target_link_libraries(irk_cli PRIVATE irk_apps CLI11::CLI11)
target_compile_options(irk_cli PRIVATE -Wall -Wextra)
target_compile_definitions(irk_cli PRIVATE IRK_VERSION="${PROJECT_VERSION}")

if(IRK_INSTALL)
  install(TARGETS irk_cli RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
endif()
