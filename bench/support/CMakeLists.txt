# The reference code of the benchmarks and the tests: an Orocos KDL chain built from urdfdom's
# parse tree (independent of irk's loader), and the benchmark scenes around irk7.
find_package(orocos_kdl REQUIRED)
add_library(irk_reference STATIC kdl_chain.cpp scenes.cpp)
target_include_directories(irk_reference PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}
                           SYSTEM PUBLIC ${orocos_kdl_INCLUDE_DIRS} ${urdfdom_INCLUDE_DIRS})
target_link_libraries(irk_reference PUBLIC irk::irk irk::geometry ${orocos_kdl_LIBRARIES} ${urdfdom_LIBRARIES})
target_compile_options(irk_reference PRIVATE -Wall -Wextra)
