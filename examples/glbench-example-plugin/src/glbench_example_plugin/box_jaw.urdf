<?xml version="1.0"?>
<!-- A box parallel jaw: a palm and two fingers on prismatic slides along y, each finger a
     10 mm thick, 50 mm tall aluminium plate whose inner face is the pad. The hand frame
     is the palm's base; the fingers stand on its top face (z = 30 mm). Masses from the
     volumes at 2700 kg/m^3 (palm 0.30 kg as a hollow housing); inertias of the boxes. -->
<robot name="box_jaw">
  <link name="palm">
    <inertial>
      <origin xyz="0 0 0.015"/>
      <mass value="0.30"/>
      <inertia ixx="3.8e-4" ixy="0" ixz="0" iyy="1.1e-4" iyz="0" izz="4.5e-4"/>
    </inertial>
    <collision>
      <origin xyz="0 0 0.015"/>
      <geometry><box size="0.06 0.12 0.03"/></geometry>
    </collision>
    <visual>
      <origin xyz="0 0 0.015"/>
      <geometry><box size="0.06 0.12 0.03"/></geometry>
    </visual>
  </link>
  <!-- right finger: opens along -y -->
  <joint name="right_slide" type="prismatic">
    <parent link="palm"/>
    <child link="right_finger"/>
    <origin xyz="0 0 0.03"/>
    <axis xyz="0 -1 0"/>
    <limit lower="0.0" upper="0.045" effort="200" velocity="0.2"/>
  </joint>
  <link name="right_finger">
    <inertial>
      <origin xyz="0 -0.005 0.025"/>
      <mass value="0.027"/>
      <inertia ixx="5.9e-6" ixy="0" ixz="0" iyy="6.5e-6" iyz="0" izz="1.1e-6"/>
    </inertial>
    <collision>
      <origin xyz="0 -0.005 0.025"/>
      <geometry><box size="0.02 0.01 0.05"/></geometry>
    </collision>
    <visual>
      <origin xyz="0 -0.005 0.025"/>
      <geometry><box size="0.02 0.01 0.05"/></geometry>
    </visual>
  </link>
  <!-- left finger: opens along +y -->
  <joint name="left_slide" type="prismatic">
    <parent link="palm"/>
    <child link="left_finger"/>
    <origin xyz="0 0 0.03"/>
    <axis xyz="0 1 0"/>
    <limit lower="0.0" upper="0.045" effort="200" velocity="0.2"/>
  </joint>
  <link name="left_finger">
    <inertial>
      <origin xyz="0 0.005 0.025"/>
      <mass value="0.027"/>
      <inertia ixx="5.9e-6" ixy="0" ixz="0" iyy="6.5e-6" iyz="0" izz="1.1e-6"/>
    </inertial>
    <collision>
      <origin xyz="0 0.005 0.025"/>
      <geometry><box size="0.02 0.01 0.05"/></geometry>
    </collision>
    <visual>
      <origin xyz="0 0.005 0.025"/>
      <geometry><box size="0.02 0.01 0.05"/></geometry>
    </visual>
  </link>
</robot>
