# irk::plant: the arm as a physics engine simulates it (MuJoCo from Debian's libmujoco-dev): the
# model built from what irk loaded, actuators, imperfections and a simulated depth camera.
# No MuJoCo type in its headers.
find_package(mujoco 2.2 REQUIRED)
find_package(fcl REQUIRED)

add_library(irk_plant SHARED
  src/mujoco_scene.cpp
  src/clearance_probe.cpp
  src/depth_camera.cpp
  src/camera_witnesses.cpp
  src/mjcf_builder.cpp
  src/mjcf_dynamics.cpp
  src/mujoco_plant.cpp
  src/mujoco_plant_options.cpp
)
irk_library(irk_plant plant)
set_target_properties(irk_plant PROPERTIES OUTPUT_NAME irk_plant)
target_link_libraries(irk_plant PUBLIC irk::irk irk::geometry PRIVATE mujoco::mujoco fcl)
# FCL measures the clearance exactly (clearance_probe.hpp: MuJoCo 2.2's distances of near pairs are not).
