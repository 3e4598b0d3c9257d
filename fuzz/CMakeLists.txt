# libFuzzer targets (clang, with ASan + UBSan): configure with -DIRK_FUZZ=ON -DCMAKE_CXX_COMPILER=clang++.
# Each also runs for a few seconds as a ctest test (label "fuzz"); run_fuzz.sh runs one for longer.
add_library(irk_fuzz_input STATIC fuzz_input.cpp)
target_include_directories(irk_fuzz_input PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})

set(IRK_FUZZ_SECONDS 8 CACHE STRING "Seconds per fuzz target in the test suite")

function(irk_fuzz_target name)
  add_executable(fuzz_${name} fuzz_${name}.cpp)
  target_link_libraries(fuzz_${name} PRIVATE irk_fuzz_input ${ARGN})
  target_link_options(fuzz_${name} PRIVATE -fsanitize=fuzzer)
  target_compile_definitions(fuzz_${name} PRIVATE IRK_PROJECT_DIR="${PROJECT_SOURCE_DIR}")
  if(IRK_BUILD_TESTS)
    add_test(NAME fuzz.${name}
             COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/run_fuzz.sh $<TARGET_FILE:fuzz_${name}> ${name} ${IRK_FUZZ_SECONDS})
    set_tests_properties(fuzz.${name} PROPERTIES LABELS fuzz TIMEOUT 300
                         ENVIRONMENT "IRK_SHARED_DIR=${IRK_SHARED_DIR}")
  endif()
endfunction()

irk_fuzz_target(urdf irk::irk)
irk_fuzz_target(point_cloud irk::geometry)
irk_fuzz_target(mesh irk::geometry)
irk_fuzz_target(scenario irk::scenario)
irk_fuzz_target(qp irk::irk)
irk_fuzz_target(controller irk::irk)
