<?xml version="1.0"?>
<robot name="puma560">
  <link name="base_link">
    <inertial>
      <origin xyz="0 0 -0.3" rpy="0 0 0" />
      <mass value="2" />
      <inertia ixx="0.06" ixy="0" ixz="0" iyy="0.06" iyz="0" izz="0.02" />
    </inertial>
    <visual name="base_link_visual0">
      <origin xyz="0 0 -0.05" rpy="0 0 0" />
      <geometry>
        <cylinder radius="0.078" length="0.1" />
      </geometry>
      <material name="dark">
        <color rgba="0.25 0.25 0.28 1" />
      </material>
    </visual>
    <collision name="base_link_collision0">
      <origin xyz="0 0 -0.05" rpy="0 0 0" />
      <geometry>
        <cylinder radius="0.078" length="0.1" />
      </geometry>
    </collision>
  </link>
  <link name="link1">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0" />
      <mass value="13" />
      <inertia ixx="0.445833333333" ixy="0" ixz="0" iyy="0.445833333333" iyz="0" izz="0.35" />
    </inertial>
    <visual name="link1_visual0">
      <origin xyz="0 0 0" rpy="0 0 0" />
      <geometry>
        <cylinder radius="0.066" length="0.132" />
      </geometry>
      <material name="orange">
        <color rgba="0.95 0.55 0.1 1" />
      </material>
    </visual>
    <visual name="link1_visual1">
      <origin xyz="0 0.12175 0" rpy="-1.57079632679 0 0" />
      <geometry>
        <cylinder radius="0.06" length="0.2435" />
      </geometry>
      <material name="orange">
        <color rgba="0.95 0.55 0.1 1" />
      </material>
    </visual>
    <collision name="link1_collision0">
      <origin xyz="0 0 0" rpy="0 0 0" />
      <geometry>
        <cylinder radius="0.066" length="0.132" />
      </geometry>
    </collision>
    <collision name="link1_collision1">
      <origin xyz="0 0.12175 0" rpy="-1.57079632679 0 0" />
      <geometry>
        <cylinder radius="0.06" length="0.2435" />
      </geometry>
    </collision>
  </link>
  <joint name="joint1" type="revolute">
    <origin xyz="0 0 0" rpy="0 0 0" />
    <parent link="base_link" />
    <child link="link1" />
    <axis xyz="0 0 1" />
    <limit lower="-2.79252680319" upper="2.79252680319" velocity="5" effort="97.6" />
  </joint>
  <link name="link2">
    <inertial>
      <origin xyz="0.068 0.006 -0.016" rpy="0 0 0" />
      <mass value="17.4" />
      <inertia ixx="0.13" ixy="0" ixz="0" iyy="0.524" iyz="0" izz="0.539" />
    </inertial>
    <visual name="link2_visual0">
      <origin xyz="0 0 0" rpy="0 0 0" />
      <geometry>
        <cylinder radius="0.066" length="0.132" />
      </geometry>
      <material name="grey">
        <color rgba="0.6 0.6 0.62 1" />
      </material>
    </visual>
    <visual name="link2_visual1">
      <origin xyz="0.2159 0 -0.0467" rpy="3.14159265359 1.35777426418 3.14159265359" />
      <geometry>
        <cylinder radius="0.06" length="0.441785921007" />
      </geometry>
      <material name="grey">
        <color rgba="0.6 0.6 0.62 1" />
      </material>
    </visual>
    <collision name="link2_collision0">
      <origin xyz="0 0 0" rpy="0 0 0" />
      <geometry>
        <cylinder radius="0.066" length="0.132" />
      </geometry>
    </collision>
    <collision name="link2_collision1">
      <origin xyz="0.2159 0 -0.0467" rpy="3.14159265359 1.35777426418 3.14159265359" />
      <geometry>
        <cylinder radius="0.06" length="0.441785921007" />
      </geometry>
    </collision>
  </link>
  <joint name="joint2" type="revolute">
    <origin xyz="0 0.2435 0" rpy="-1.57079632679 0 0" />
    <parent link="link1" />
    <child link="link2" />
    <axis xyz="0 0 1" />
    <limit lower="-3.92699081699" upper="0.785398163397" velocity="5" effort="186.4" />
  </joint>
  <link name="link3">
    <inertial>
      <origin xyz="0 -0.07 0.014" rpy="0 0 0" />
      <mass value="4.8" />
      <inertia ixx="0.066" ixy="0" ixz="0" iyy="0.0125" iyz="0" izz="0.066" />
    </inertial>
    <visual name="link3_visual0">
      <origin xyz="0 0 0" rpy="0 0 0" />
      <geometry>
        <cylinder radius="0.066" length="0.132" />
      </geometry>
      <material name="orange">
        <color rgba="0.95 0.55 0.1 1" />
      </material>
    </visual>
    <visual name="link3_visual1">
      <origin xyz="-0.01015 -0.21655 0" rpy="1.57079632679 -0.0468371131132 -0.0468371131132" />
      <geometry>
        <cylinder radius="0.06" length="0.433575483624" />
      </geometry>
      <material name="orange">
        <color rgba="0.95 0.55 0.1 1" />
      </material>
    </visual>
    <collision name="link3_collision0">
      <origin xyz="0 0 0" rpy="0 0 0" />
      <geometry>
        <cylinder radius="0.066" length="0.132" />
      </geometry>
    </collision>
    <collision name="link3_collision1">
      <origin xyz="-0.01015 -0.21655 0" rpy="1.57079632679 -0.0468371131132 -0.0468371131132" />
      <geometry>
        <cylinder radius="0.06" length="0.433575483624" />
      </geometry>
    </collision>
  </link>
  <joint name="joint3" type="revolute">
    <origin xyz="0.4318 0 -0.0934" rpy="0 0 0" />
    <parent link="link2" />
    <child link="link3" />
    <axis xyz="0 0 1" />
    <limit lower="-0.785398163397" upper="3.92699081699" velocity="5" effort="89.4" />
  </joint>
  <link name="link4">
    <inertial>
      <origin xyz="0 0 -0.019" rpy="0 0 0" />
      <mass value="0.82" />
      <inertia ixx="0.0018" ixy="0" ixz="0" iyy="0.0018" iyz="0" izz="0.0013" />
    </inertial>
    <visual name="link4_visual0">
      <origin xyz="0 0 0" rpy="0 0 0" />
      <geometry>
        <cylinder radius="0.066" length="0.132" />
      </geometry>
      <material name="grey">
        <color rgba="0.6 0.6 0.62 1" />
      </material>
    </visual>
    <collision name="link4_collision0">
      <origin xyz="0 0 0" rpy="0 0 0" />
      <geometry>
        <cylinder radius="0.066" length="0.132" />
      </geometry>
    </collision>
  </link>
  <joint name="joint4" type="revolute">
    <origin xyz="-0.0203 -0.4331 0" rpy="1.57079632679 0 0" />
    <parent link="link3" />
    <child link="link4" />
    <axis xyz="0 0 1" />
    <limit lower="-1.91986217719" upper="2.96705972839" velocity="8" effort="24.2" />
  </joint>
  <link name="link5">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0" />
      <mass value="0.34" />
      <inertia ixx="0.0003" ixy="0" ixz="0" iyy="0.0003" iyz="0" izz="0.0004" />
    </inertial>
    <visual name="link5_visual0">
      <origin xyz="0 0 0" rpy="0 0 0" />
      <geometry>
        <cylinder radius="0.066" length="0.132" />
      </geometry>
      <material name="orange">
        <color rgba="0.95 0.55 0.1 1" />
      </material>
    </visual>
    <collision name="link5_collision0">
      <origin xyz="0 0 0" rpy="0 0 0" />
      <geometry>
        <cylinder radius="0.066" length="0.132" />
      </geometry>
    </collision>
  </link>
  <joint name="joint5" type="revolute">
    <origin xyz="0 0 0" rpy="-1.57079632679 0 0" />
    <parent link="link4" />
    <child link="link5" />
    <axis xyz="0 0 1" />
    <limit lower="-1.74532925199" upper="1.74532925199" velocity="8" effort="20.1" />
  </joint>
  <link name="link6">
    <inertial>
      <origin xyz="0 0 0.032" rpy="0 0 0" />
      <mass value="0.09" />
      <inertia ixx="0.00015" ixy="0" ixz="0" iyy="0.00015" iyz="0" izz="4e-05" />
    </inertial>
    <visual name="link6_visual0">
      <origin xyz="0 0 0" rpy="0 0 0" />
      <geometry>
        <cylinder radius="0.066" length="0.132" />
      </geometry>
      <material name="grey">
        <color rgba="0.6 0.6 0.62 1" />
      </material>
    </visual>
    <visual name="link6_visual1">
      <origin xyz="0 0 0.028125" rpy="0 0 0" />
      <geometry>
        <cylinder radius="0.06" length="0.05625" />
      </geometry>
      <material name="grey">
        <color rgba="0.6 0.6 0.62 1" />
      </material>
    </visual>
    <collision name="link6_collision0">
      <origin xyz="0 0 0" rpy="0 0 0" />
      <geometry>
        <cylinder radius="0.066" length="0.132" />
      </geometry>
    </collision>
    <collision name="link6_collision1">
      <origin xyz="0 0 0.028125" rpy="0 0 0" />
      <geometry>
        <cylinder radius="0.06" length="0.05625" />
      </geometry>
    </collision>
  </link>
  <joint name="joint6" type="revolute">
    <origin xyz="0 0 0" rpy="1.57079632679 0 0" />
    <parent link="link5" />
    <child link="link6" />
    <axis xyz="0 0 1" />
    <limit lower="-4.6425758103" upper="4.6425758103" velocity="8" effort="21.3" />
  </joint>
  <link name="flange" />
  <joint name="flange_joint" type="fixed">
    <origin xyz="0 0 0.05625" rpy="0 0 0" />
    <parent link="link6" />
    <child link="flange" />
  </joint>
</robot>
