<?xml version="1.0"?>
<!-- UR3e, mesh-free, written for this project from published numbers:
     kinematics: Universal Robots, "DH Parameters for calculations of kinematics and dynamics"
     (UR3e: d1 0.15185, a2 -0.24355, a3 -0.2132, d4 0.13105, d5 0.08535, d6 0.0921 m);
     joint origins, masses, centres of mass, inertias (2025 CAD update) and limits:
     UniversalRobots/Universal_Robots_ROS2_Description (BSD-3-Clause), config/ur3e/
     default_kinematics.yaml, physical_parameters.yaml, joint_limits.yaml and urdf/ur_macro.xacro
     (snapshot 2221ec0, Oct 2024; inertias from 3426d67). No meshes: collision primitives are
     cylinders sized to the links, for clearance checks only (the inertias are the CAD ones).
     The base link has no published inertia; it is fixed to the world and moves nothing.
     wrist_3 is unlimited on the robot; here it is revolute within +-2 pi as the other wrists.
     Frames: base_link (the robot base, z up); tool0 (the flange, z out of the tool). -->
<robot name="ur3e">
  <mujoco><compiler fusestatic="false" discardvisual="true"/></mujoco>
  <link name="base_link">
    <inertial><mass value="2.0"/><origin xyz="0 0 0.05"/>
      <inertia ixx="0.003" ixy="0" ixz="0" iyy="0.003" iyz="0" izz="0.004"/></inertial>
    <collision><origin xyz="0 0 0.045"/><geometry><cylinder radius="0.064" length="0.09"/></geometry></collision>
  </link>
  <link name="base_link_inertia"/>
  <joint name="base_link-base_link_inertia" type="fixed"><parent link="base_link"/><child link="base_link_inertia"/><origin xyz="0 0 0" rpy="0 0 3.141592653589793"/></joint>
  <link name="shoulder_link">
    <inertial><mass value="1.98"/><origin xyz="0 0 -0.02" rpy="1.5707963267948966 0 0"/>
      <inertia ixx="0.0027657" ixy="0.0000096" ixz="-0.0000149" iyy="0.0021501" iyz="0.0001873" izz="0.0025626"/></inertial>
    <collision><origin xyz="0 0 0" rpy="0 0 0"/><geometry><cylinder radius="0.06" length="0.15"/></geometry></collision>
  </link>
  <link name="upper_arm_link">
    <inertial><mass value="3.4445"/><origin xyz="-0.11355 0 0.1157" rpy="0 0 0"/>
      <inertia ixx="0.0042623" ixy="-0.0000409" ixz="-0.0014960" iyy="0.0460284" iyz="-0.0000129" izz="0.0448947"/></inertial>
    <collision><origin xyz="-0.121775 0 0.12" rpy="0 1.5707963267948966 0"/><geometry><cylinder radius="0.054" length="0.24355"/></geometry></collision>
  </link>
  <link name="forearm_link">
    <inertial><mass value="1.437"/><origin xyz="-0.1632 0 0.0238" rpy="0 0 0"/>
      <inertia ixx="0.0010511" ixy="0" ixz="-0.0000331" iyy="0.0113396" iyz="0.0000022" izz="0.0110895"/></inertial>
    <collision><origin xyz="-0.1066 0 0.027" rpy="0 1.5707963267948966 0"/><geometry><cylinder radius="0.04" length="0.2132"/></geometry></collision>
  </link>
  <link name="wrist_1_link">
    <inertial><mass value="0.871"/><origin xyz="0 -0.01 0" rpy="1.5707963267948966 0 0"/>
      <inertia ixx="0.0008174" ixy="-0.0000005" ixz="0.0000021" iyy="0.0006844" iyz="0.0000617" izz="0.0005497"/></inertial>
    <collision><origin xyz="0 0 0" rpy="1.5707963267948966 0 0"/><geometry><cylinder radius="0.032" length="0.12"/></geometry></collision>
  </link>
  <link name="wrist_2_link">
    <inertial><mass value="0.805"/><origin xyz="0 0.01 0" rpy="-1.5707963267948966 0 0"/>
      <inertia ixx="0.0006059" ixy="-0.0000006" ixz="-0.0000006" iyy="0.0005837" iyz="-0.0000271" izz="0.0003831"/></inertial>
    <collision><origin xyz="0 0 0" rpy="1.5707963267948966 0 0"/><geometry><cylinder radius="0.032" length="0.12"/></geometry></collision>
  </link>
  <link name="wrist_3_link">
    <inertial><mass value="0.261"/><origin xyz="0 0 -0.02" rpy="0 0 0"/>
      <inertia ixx="0.0001080" ixy="-0.0000001" ixz="-0.0000001" iyy="0.0001086" iyz="-0.0000002" izz="0.0001371"/></inertial>
    <collision><origin xyz="0 0 -0.02" rpy="0 0 0"/><geometry><cylinder radius="0.032" length="0.04"/></geometry></collision>
  </link>
  <joint name="shoulder_pan_joint" type="revolute"><parent link="base_link_inertia"/><child link="shoulder_link"/>
    <origin xyz="0 0 0.15185" rpy="0 0 0"/><axis xyz="0 0 1"/>
    <limit lower="-6.28318530717959" upper="6.28318530717959" velocity="3.14159265358979" effort="54"/></joint>
  <joint name="shoulder_lift_joint" type="revolute"><parent link="shoulder_link"/><child link="upper_arm_link"/>
    <origin xyz="0 0 0" rpy="1.5707963267948966 0 0"/><axis xyz="0 0 1"/>
    <limit lower="-6.28318530717959" upper="6.28318530717959" velocity="3.14159265358979" effort="54"/></joint>
  <joint name="elbow_joint" type="revolute"><parent link="upper_arm_link"/><child link="forearm_link"/>
    <origin xyz="-0.24355 0 0" rpy="0 0 0"/><axis xyz="0 0 1"/>
    <limit lower="-3.14159265358979" upper="3.14159265358979" velocity="3.14159265358979" effort="28"/></joint>
  <joint name="wrist_1_joint" type="revolute"><parent link="forearm_link"/><child link="wrist_1_link"/>
    <origin xyz="-0.2132 0 0.13105" rpy="0 0 0"/><axis xyz="0 0 1"/>
    <limit lower="-6.28318530717959" upper="6.28318530717959" velocity="6.28318530717959" effort="9"/></joint>
  <joint name="wrist_2_joint" type="revolute"><parent link="wrist_1_link"/><child link="wrist_2_link"/>
    <origin xyz="0 -0.08535 0" rpy="1.5707963267948966 0 0"/><axis xyz="0 0 1"/>
    <limit lower="-6.28318530717959" upper="6.28318530717959" velocity="6.28318530717959" effort="9"/></joint>
  <joint name="wrist_3_joint" type="revolute"><parent link="wrist_2_link"/><child link="wrist_3_link"/>
    <origin xyz="0 0.0921 0" rpy="1.5707963267948966 3.141592653589793 3.141592653589793"/><axis xyz="0 0 1"/>
    <limit lower="-6.28318530717959" upper="6.28318530717959" velocity="6.28318530717959" effort="9"/></joint>
  <link name="flange"/>
  <joint name="wrist_3-flange" type="fixed"><parent link="wrist_3_link"/><child link="flange"/><origin xyz="0 0 0" rpy="0 -1.5707963267948966 -1.5707963267948966"/></joint>
  <link name="tool0"/>
  <joint name="flange-tool0" type="fixed"><parent link="flange"/><child link="tool0"/><origin xyz="0 0 0" rpy="1.5707963267948966 0 1.5707963267948966"/></joint>
</robot>
