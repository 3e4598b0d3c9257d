# The irk command line tool, in three layers whose folders show them:
#   io/        file formats: strict YAML, joint_limits.yaml, scenarios, parameter files (yaml-cpp)
#   plot/      the PNG figures: our raster and font, charts, the figures of a run (libpng)
#   commands/  inspect, run, replay, tune, soak, bench, how outputs are written, and main (CLI11,
#              Ceres, nlohmann-json; the KDL reference through bench/support)
find_package(yaml-cpp REQUIRED)
find_package(CLI11 REQUIRED)
find_package(nlohmann_json REQUIRED)
find_package(PNG REQUIRED)         # the figures of `irk run`
find_package(Ceres REQUIRED)       # `irk tune`

add_library(irk_io STATIC
  io/yaml_reader.cpp
  io/joint_limits_file.cpp
  io/scenario.cpp
  io/params.cpp
)
target_include_directories(irk_io PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/io)
target_link_libraries(irk_io PUBLIC irk::irk irk::geometry yaml-cpp)
target_compile_options(irk_io PRIVATE -Wall -Wextra -Wpedantic)

add_library(irk_plot STATIC
  plot/raster.cpp
  plot/chart.cpp
  plot/figures.cpp
)
target_include_directories(irk_plot PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/plot)
target_link_libraries(irk_plot PUBLIC irk::irk irk::geometry PRIVATE PNG::PNG)
target_compile_options(irk_plot PRIVATE -Wall -Wextra -Wpedantic)

add_library(irk_commands STATIC
  commands/inspect.cpp
  commands/text.cpp
  commands/output.cpp
  commands/interrupt.cpp
  commands/run.cpp
  commands/replay.cpp
  commands/bench.cpp
  commands/tune.cpp
  commands/soak.cpp
)
target_include_directories(irk_commands PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/commands)
target_link_libraries(irk_commands PUBLIC irk_io irk_plot nlohmann_json::nlohmann_json
                      PRIVATE irk_reference Ceres::ceres)
target_compile_options(irk_commands PRIVATE -Wall -Wextra -Wpedantic)
target_compile_definitions(irk_commands PRIVATE IRK_PROJECT_DIR="${PROJECT_SOURCE_DIR}")

add_executable(irk_cli commands/main.cpp)
set_target_properties(irk_cli PROPERTIES OUTPUT_NAME irk)
target_link_libraries(irk_cli PRIVATE irk_commands CLI11::CLI11)
target_compile_options(irk_cli PRIVATE -Wall -Wextra)
target_compile_definitions(irk_cli PRIVATE IRK_VERSION="${PROJECT_VERSION}")

if(IRK_INSTALL)
  install(TARGETS irk_cli RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
endif()
