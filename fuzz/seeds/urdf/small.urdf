<?xml version="1.0"?>
<robot name="small">
  <link name="base"/>
  <joint name="a" type="revolute"><parent link="base"/><child link="l1"/><origin xyz="0 0 0.1" rpy="0 0 0.5"/>
    <axis xyz="0 0 1"/><limit lower="-1" upper="1" velocity="1" effort="1"/></joint>
  <link name="l1"><collision><geometry><box size="0.1 0.1 0.2"/></geometry></collision></link>
  <joint name="b" type="continuous"><parent link="l1"/><child link="l2"/><origin xyz="0.2 0 0"/><axis xyz="0 1 0"/>
    <limit velocity="2" effort="1"/></joint>
  <link name="l2"><collision><origin xyz="0 0 0.1"/><geometry><cylinder radius="0.02" length="0.2"/></geometry></collision></link>
  <joint name="c" type="prismatic"><parent link="l2"/><child link="l3"/><axis xyz="1 0 0"/>
    <limit lower="0" upper="0.1" velocity="0.5" effort="1"/></joint>
  <link name="l3"><collision><geometry><sphere radius="0.03"/></geometry></collision></link>
  <joint name="m" type="revolute"><parent link="l3"/><child link="l4"/><axis xyz="1 0 0"/>
    <limit lower="-1" upper="1" velocity="1" effort="1"/><mimic joint="a"/></joint>
  <link name="l4"/>
</robot>
