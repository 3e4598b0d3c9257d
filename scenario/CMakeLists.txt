# irk::scenario: what the irk tool and the Python module share. Scenario files, joint_limits.yaml and
# parameter files (strict YAML through yaml-cpp, private), running a scenario's methods in memory or
# into an output folder that is never lost or mis-replaced (CSV, summary.json through nlohmann-json,
# public), the figures (PNG and SVG through cairo, private) and the fit of parameters (Ceres,
# private).
find_package(yaml-cpp REQUIRED)
find_package(nlohmann_json REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(Cairo REQUIRED IMPORTED_TARGET cairo cairo-svg)  # the figures, PNG and SVG
find_package(Ceres REQUIRED)  # the fit of irk tune and irk.tune

add_library(irk_scenario SHARED
  src/yaml_reader.cpp
  src/joint_limits_file.cpp
  src/scenario.cpp
  src/params.cpp
  src/text.cpp
  src/output.cpp
  src/raster.cpp
  src/chart.cpp
  src/figures.cpp
  src/run.cpp
  src/tune.cpp
)
irk_library(irk_scenario scenario)
set_target_properties(irk_scenario PROPERTIES OUTPUT_NAME irk_scenario)
target_link_libraries(irk_scenario PUBLIC irk::irk irk::geometry nlohmann_json::nlohmann_json
                      PRIVATE yaml-cpp PkgConfig::Cairo Ceres::ceres)
