# The C++ example: built in irk's tree (and run by its tests), or on its own against an installed
# irk: cmake -S examples/cpp -B build-example -DCMAKE_PREFIX_PATH=<irk's prefix>
cmake_minimum_required(VERSION 3.16)
project(irk_examples LANGUAGES CXX)
if(NOT TARGET irk::irk)
  find_package(irk 0.1 REQUIRED)
endif()
add_executable(follow_circle follow_circle.cpp)
target_compile_features(follow_circle PRIVATE cxx_std_17)
target_link_libraries(follow_circle PRIVATE irk::irk irk::geometry irk::scenario)
