# A downstream project: finds an installed irk and uses irk::irk.
cmake_minimum_required(VERSION 3.16)
project(irk_consumer LANGUAGES CXX)
find_package(irk 0.1 REQUIRED)
add_executable(consumer main.cpp)
target_link_libraries(consumer PRIVATE irk::irk irk::geometry)
