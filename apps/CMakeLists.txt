# The irk command line tool: commands/ holds inspect, run, replay, tune, soak, bench and main (CLI11;
# the KDL reference through bench/support). What they read, run and write is the scenario
# library's (scenario/, irk::scenario), which the Python module uses too.
find_package(CLI11 REQUIRED)

add_library(irk_commands STATIC
  commands/inspect.cpp
  commands/interrupt.cpp
  commands/number_options.cpp
  commands/run.cpp
  commands/replay.cpp
  commands/bench.cpp
  commands/campaign.cpp
  commands/growth.cpp
  commands/tune.cpp
  commands/soak.cpp
  commands/soak_scene.cpp
  commands/sweep.cpp
)
target_include_directories(irk_commands PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/commands)
target_link_libraries(irk_commands PUBLIC irk::scenario
                      PRIVATE irk_reference)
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
