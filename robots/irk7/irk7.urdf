<?xml version="1.0"?>
<!-- irk7: a 7-joint revolute arm written for irk. Its kinematic layout (shoulder 0.36 m, upper arm
     0.42 m, forearm 0.40 m, flange 0.126 m; joint axes alternating z and y) and its position,
     velocity and effort limits are the published figures of the KUKA LBR iiwa 14 R820; the collision
     geometry (cylinders and spheres) is our own approximation. Acceleration limits are in
     joint_limits.yaml beside this file. -->
<robot name="irk7">
  <link name="irk7_link0">
    <collision>
      <origin xyz="0 0 0.09" rpy="0 0 0"/>
      <geometry><cylinder radius="0.1" length="0.18"/></geometry>
    </collision>
  </link>
  <joint name="irk7_joint1" type="revolute">
    <parent link="irk7_link0"/>
    <child link="irk7_link1"/>
    <origin xyz="0 0 0.18" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.967060" upper="2.967060" velocity="1.483530" effort="320"/>
  </joint>
  <link name="irk7_link1">
    <collision name="irk7_link1_joint">
      <geometry><sphere radius="0.08"/></geometry>
    </collision>
    <collision name="irk7_link1_body">
      <origin xyz="0 0 0.09" rpy="0 0 0"/>
      <geometry><cylinder radius="0.075" length="0.18"/></geometry>
    </collision>
  </link>
  <joint name="irk7_joint2" type="revolute">
    <parent link="irk7_link1"/>
    <child link="irk7_link2"/>
    <origin xyz="0 0 0.18" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-2.094395" upper="2.094395" velocity="1.483530" effort="320"/>
  </joint>
  <link name="irk7_link2">
    <collision name="irk7_link2_joint">
      <geometry><sphere radius="0.075"/></geometry>
    </collision>
    <collision name="irk7_link2_body">
      <origin xyz="0 0 0.105" rpy="0 0 0"/>
      <geometry><cylinder radius="0.07" length="0.21"/></geometry>
    </collision>
  </link>
  <joint name="irk7_joint3" type="revolute">
    <parent link="irk7_link2"/>
    <child link="irk7_link3"/>
    <origin xyz="0 0 0.21" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.967060" upper="2.967060" velocity="1.745329" effort="176"/>
  </joint>
  <link name="irk7_link3">
    <collision name="irk7_link3_joint">
      <geometry><sphere radius="0.07"/></geometry>
    </collision>
    <collision name="irk7_link3_body">
      <origin xyz="0 0 0.105" rpy="0 0 0"/>
      <geometry><cylinder radius="0.065" length="0.21"/></geometry>
    </collision>
  </link>
  <joint name="irk7_joint4" type="revolute">
    <parent link="irk7_link3"/>
    <child link="irk7_link4"/>
    <origin xyz="0 0 0.21" rpy="0 0 0"/>
    <axis xyz="0 -1 0"/>
    <limit lower="-2.094395" upper="2.094395" velocity="1.308997" effort="176"/>
  </joint>
  <link name="irk7_link4">
    <collision name="irk7_link4_joint">
      <geometry><sphere radius="0.07"/></geometry>
    </collision>
    <collision name="irk7_link4_body">
      <origin xyz="0 0 0.1" rpy="0 0 0"/>
      <geometry><cylinder radius="0.065" length="0.2"/></geometry>
    </collision>
  </link>
  <joint name="irk7_joint5" type="revolute">
    <parent link="irk7_link4"/>
    <child link="irk7_link5"/>
    <origin xyz="0 0 0.2" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.967060" upper="2.967060" velocity="2.268928" effort="110"/>
  </joint>
  <link name="irk7_link5">
    <collision name="irk7_link5_joint">
      <geometry><sphere radius="0.065"/></geometry>
    </collision>
    <collision name="irk7_link5_body">
      <origin xyz="0 0 0.1" rpy="0 0 0"/>
      <geometry><cylinder radius="0.06" length="0.2"/></geometry>
    </collision>
  </link>
  <joint name="irk7_joint6" type="revolute">
    <parent link="irk7_link5"/>
    <child link="irk7_link6"/>
    <origin xyz="0 0 0.2" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-2.094395" upper="2.094395" velocity="2.356194" effort="40"/>
  </joint>
  <link name="irk7_link6">
    <collision name="irk7_link6_joint">
      <geometry><sphere radius="0.06"/></geometry>
    </collision>
    <collision name="irk7_link6_body">
      <origin xyz="0 0 0.0405" rpy="0 0 0"/>
      <geometry><cylinder radius="0.055" length="0.081"/></geometry>
    </collision>
  </link>
  <joint name="irk7_joint7" type="revolute">
    <parent link="irk7_link6"/>
    <child link="irk7_link7"/>
    <origin xyz="0 0 0.081" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-3.054326" upper="3.054326" velocity="2.356194" effort="40"/>
  </joint>
  <link name="irk7_link7">
    <collision name="irk7_link7_joint">
      <geometry><sphere radius="0.05"/></geometry>
    </collision>
    <collision name="irk7_link7_body">
      <origin xyz="0 0 0.0225" rpy="0 0 0"/>
      <geometry><cylinder radius="0.045" length="0.045"/></geometry>
    </collision>
  </link>
  <joint name="irk7_flange_joint" type="fixed">
    <parent link="irk7_link7"/>
    <child link="irk7_tool0"/>
    <origin xyz="0 0 0.045" rpy="0 0 0"/>
  </joint>
  <link name="irk7_tool0">
    <collision>
      <origin xyz="0 0 0.03" rpy="0 0 0"/>
      <geometry><box size="0.06 0.06 0.06"/></geometry>
    </collision>
  </link>
</robot>
