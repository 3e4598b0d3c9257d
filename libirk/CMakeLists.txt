# libirk: the method. Depends on Eigen (public), urdfdom and tinyxml2 (private: neither in a public header).
add_library(irk SHARED
  src/errors.cpp
  src/option_ranges.cpp
  src/files.cpp
  src/model.cpp
  src/urdf_loader.cpp
  src/urdf_chain.cpp
  src/urdf_geometry.cpp
  src/urdf_limits.cpp
  src/limit_options.cpp
  src/kinematics.cpp
  src/rotation.cpp
  src/qp.cpp
  src/qp_active_set.cpp
  src/limits.cpp
  src/otmm.cpp
  src/vpcm.cpp
  src/task.cpp
  src/step_common.cpp
  src/controller.cpp
  src/baselines.cpp
  src/sim.cpp
)
irk_library(irk irk)
set_target_properties(irk PROPERTIES OUTPUT_NAME irk)
find_package(tinyxml2 REQUIRED)
target_link_libraries(irk PUBLIC Eigen3::Eigen PRIVATE ${urdfdom_LIBRARIES} tinyxml2::tinyxml2)
target_include_directories(irk SYSTEM PRIVATE ${urdfdom_INCLUDE_DIRS})
