# libirk: the method. Depends on Eigen (public) and urdfdom (private: no urdfdom type in a public header).
add_library(irk SHARED
  src/errors.cpp
  src/model.cpp
  src/urdf_loader.cpp
  src/kinematics.cpp
  src/rotation.cpp
  src/qp.cpp
  src/limits.cpp
  src/otmm.cpp
  src/vpcm.cpp
  src/task.cpp
  src/controller.cpp
  src/baselines.cpp
  src/sim.cpp
)
add_library(irk::irk ALIAS irk)
set_target_properties(irk PROPERTIES OUTPUT_NAME irk VERSION ${PROJECT_VERSION}
                      SOVERSION ${PROJECT_VERSION_MAJOR}.${PROJECT_VERSION_MINOR}
                      EXPORT_NAME irk)
target_include_directories(irk PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(irk PUBLIC Eigen3::Eigen PRIVATE ${urdfdom_LIBRARIES})
target_include_directories(irk SYSTEM PRIVATE ${urdfdom_INCLUDE_DIRS})
target_compile_options(irk PRIVATE -Wall -Wextra -Wpedantic)

if(IRK_INSTALL)
  install(TARGETS irk EXPORT irkTargets
          LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
          ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
          RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
  install(DIRECTORY include/irk DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
endif()
