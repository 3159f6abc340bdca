<?xml version="1.0"?>
<robot name="mobile_dual_puma560">
  <link name="world" />
  <link name="platform">
    <inertial>
      <origin xyz="0 0 0.225" rpy="0 0 0" />
      <mass value="30" />
      <inertia ixx="13.851100625" ixy="0" ixz="0" iyy="2.65625" iyz="0" izz="16.194850625" />
    </inertial>
    <visual name="platform_visual0">
      <origin xyz="0 0 0.225" rpy="0 0 0" />
      <geometry>
        <box size="1 2.3405 0.25" />
      </geometry>
      <material name="blue">
        <color rgba="0.2 0.35 0.75 1" />
      </material>
    </visual>
    <collision name="platform_collision0">
      <origin xyz="0 0 0.225" rpy="0 0 0" />
      <geometry>
        <box size="1 2.3405 0.25" />
      </geometry>
    </collision>
  </link>
  <joint name="platform_joint" type="planar">
    <origin xyz="0 0 0" rpy="0 0 0" />
    <parent link="world" />
    <child link="platform" />
    <axis xyz="0 0 1" />
  </joint>
  <link name="arm1_pedestal">
    <inertial>
      <origin xyz="0 0 -0.336" rpy="0 0 0" />
      <mass value="3" />
      <inertia ixx="0.123696" ixy="0" ixz="0" iyy="0.123696" iyz="0" izz="0.0216" />
    </inertial>
    <visual name="arm1_pedestal_visual0">
      <origin xyz="0 0 -0.386" rpy="0 0 0" />
      <geometry>
        <cylinder radius="0.12" length="0.572" />
      </geometry>
      <material name="dark">
        <color rgba="0.25 0.25 0.28 1" />
      </material>
    </visual>
    <collision name="arm1_pedestal_collision0">
      <origin xyz="0 0 -0.386" rpy="0 0 0" />
      <geometry>
        <cylinder radius="0.12" length="0.572" />
      </geometry>
    </collision>
  </link>
  <joint name="arm1_pedestal_joint" type="fixed">
    <origin xyz="0 1.02025 1.022" rpy="0 0 4.71238898038" />
    <parent link="platform" />
    <child link="arm1_pedestal" />
  </joint>
  <link name="arm1_base_link">
    <inertial>
      <origin xyz="0 0 -0.3" rpy="0 0 0" />
      <mass value="2" />
      <inertia ixx="0.06" ixy="0" ixz="0" iyy="0.06" iyz="0" izz="0.02" />
    </inertial>
    <visual name="arm1_base_link_visual0">
      <origin xyz="0 0 -0.05" rpy="0 0 0" />
      <geometry>
        <cylinder radius="0.078" length="0.1" />
      </geometry>
      <material name="dark">
        <color rgba="0.25 0.25 0.28 1" />
      </material>
    </visual>
    <collision name="arm1_base_link_collision0">
      <origin xyz="0 0 -0.05" rpy="0 0 0" />
      <geometry>
        <cylinder radius="0.078" length="0.1" />
      </geometry>
    </collision>
  </link>
  <joint name="arm1_mount" type="fixed">
    <origin xyz="0 0 0" rpy="0 0 0" />
    <parent link="arm1_pedestal" />
    <child link="arm1_base_link" />
  </joint>
  <link name="arm1_link1">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0" />
      <mass value="13" />
      <inertia ixx="0.445833333333" ixy="0" ixz="0" iyy="0.445833333333" iyz="0" izz="0.35" />
    </inertial>
    <visual name="arm1_link1_visual0">
      <origin xyz="0 0 0" rpy="0 0 0" />
      <geometry>
        <cylinder radius="0.066" length="0.132" />
      </geometry>
      <material name="orange">
        <color rgba="0.95 0.55 0.1 1" />
      </material>
    </visual>
    <visual name="arm1_link1_visual1">
      <origin xyz="0 0.12175 0" rpy="-1.57079632679 0 0" />
      <geometry>
        <cylinder radius="0.06" length="0.2435" />
      </geometry>
      <material name="orange">
        <color rgba="0.95 0.55 0.1 1" />
      </material>
    </visual>
    <collision name="arm1_link1_collision0">
      <origin xyz="0 0 0" rpy="0 0 0" />
      <geometry>
        <cylinder radius="0.066" length="0.132" />
      </geometry>
    </collision>
    <collision name="arm1_link1_collision1">
      <origin xyz="0 0.12175 0" rpy="-1.57079632679 0 0" />
      <geometry>
        <cylinder radius="0.06" length="0.2435" />
      </geometry>
    </collision>
  </link>
  <joint name="arm1_joint1" type="revolute">
    <origin xyz="0 0 0" rpy="0 0 0" />
    <parent link="arm1_base_link" />
    <child link="arm1_link1" />
    <axis xyz="0 0 1" />
    <limit lower="-2.79252680319" upper="2.79252680319" velocity="5" effort="97.6" />
  </joint>
  <link name="arm1_link2">
    <inertial>
      <origin xyz="0.068 0.006 -0.016" rpy="0 0 0" />
      <mass value="17.4" />
      <inertia ixx="0.13" ixy="0" ixz="0" iyy="0.524" iyz="0" izz="0.539" />
    </inertial>
    <visual name="arm1_link2_visual0">
      <origin xyz="0 0 0" rpy="0 0 0" />
      <geometry>
        <cylinder radius="0.066" length="0.132" />
      </geometry>
      <material name="grey">
        <color rgba="0.6 0.6 0.62 1" />
      </material>
    </visual>
    <visual name="arm1_link2_visual1">
      <origin xyz="0.2159 0 -0.0467" rpy="3.14159265359 1.35777426418 3.14159265359" />
      <geometry>
        <cylinder radius="0.06" length="0.441785921007" />
      </geometry>
      <material name="grey">
        <color rgba="0.6 0.6 0.62 1" />
      </material>
    </visual>
    <collision name="arm1_link2_collision0">
      <origin xyz="0 0 0" rpy="0 0 0" />
      <geometry>
        <cylinder radius="0.066" length="0.132" />
      </geometry>
    </collision>
    <collision name="arm1_link2_collision1">
      <origin xyz="0.2159 0 -0.0467" rpy="3.14159265359 1.35777426418 3.14159265359" />
      <geometry>
        <cylinder radius="0.06" length="0.441785921007" />
      </geometry>
    </collision>
  </link>
  <joint name="arm1_joint2" type="revolute">
    <origin xyz="0 0.2435 0" rpy="-1.57079632679 0 0" />
    <parent link="arm1_link1" />
    <child link="arm1_link2" />
    <axis xyz="0 0 1" />
    <limit lower="-3.92699081699" upper="0.785398163397" velocity="5" effort="186.4" />
  </joint>
  <link name="arm1_link3">
    <inertial>
      <origin xyz="0 -0.07 0.014" rpy="0 0 0" />
      <mass value="4.8" />
      <inertia ixx="0.066" ixy="0" ixz="0" iyy="0.0125" iyz="0" izz="0.066" />
    </inertial>
    <visual name="arm1_link3_visual0">
      <origin xyz="0 0 0" rpy="0 0 0" />
      <geometry>
        <cylinder radius="0.066" length="0.132" />
      </geometry>
      <material name="orange">
        <color rgba="0.95 0.55 0.1 1" />
      </material>
    </visual>
    <visual name="arm1_link3_visual1">
      <origin xyz="-0.01015 -0.21655 0" rpy="1.57079632679 -0.0468371131132 -0.0468371131132" />
      <geometry>
        <cylinder radius="0.06" length="0.433575483624" />
      </geometry>
      <material name="orange">
        <color rgba="0.95 0.55 0.1 1" />
      </material>
    </visual>
    <collision name="arm1_link3_collision0">
      <origin xyz="0 0 0" rpy="0 0 0" />
      <geometry>
        <cylinder radius="0.066" length="0.132" />
      </geometry>
    </collision>
    <collision name="arm1_link3_collision1">
      <origin xyz="-0.01015 -0.21655 0" rpy="1.57079632679 -0.0468371131132 -0.0468371131132" />
      <geometry>
        <cylinder radius="0.06" length="0.433575483624" />
      </geometry>
    </collision>
  </link>
  <joint name="arm1_joint3" type="revolute">
    <origin xyz="0.4318 0 -0.0934" rpy="0 0 0" />
    <parent link="arm1_link2" />
    <child link="arm1_link3" />
    <axis xyz="0 0 1" />
    <limit lower="-0.785398163397" upper="3.92699081699" velocity="5" effort="89.4" />
  </joint>
  <link name="arm1_link4">
    <inertial>
      <origin xyz="0 0 -0.019" rpy="0 0 0" />
      <mass value="0.82" />
      <inertia ixx="0.0018" ixy="0" ixz="0" iyy="0.0018" iyz="0" izz="0.0013" />
    </inertial>
    <visual name="arm1_link4_visual0">
      <origin xyz="0 0 0" rpy="0 0 0" />
      <geometry>
        <cylinder radius="0.066" length="0.132" />
      </geometry>
      <material name="grey">
        <color rgba="0.6 0.6 0.62 1" />
      </material>
    </visual>
    <collision name="arm1_link4_collision0">
      <origin xyz="0 0 0" rpy="0 0 0" />
      <geometry>
        <cylinder radius="0.066" length="0.132" />
      </geometry>
    </collision>
  </link>
  <joint name="arm1_joint4" type="revolute">
    <origin xyz="-0.0203 -0.4331 0" rpy="1.57079632679 0 0" />
    <parent link="arm1_link3" />
    <child link="arm1_link4" />
    <axis xyz="0 0 1" />
    <limit lower="-1.91986217719" upper="2.96705972839" velocity="8" effort="24.2" />
  </joint>
  <link name="arm1_link5">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0" />
      <mass value="0.34" />
      <inertia ixx="0.0003" ixy="0" ixz="0" iyy="0.0003" iyz="0" izz="0.0004" />
    </inertial>
    <visual name="arm1_link5_visual0">
      <origin xyz="0 0 0" rpy="0 0 0" />
      <geometry>
        <cylinder radius="0.066" length="0.132" />
      </geometry>
      <material name="orange">
        <color rgba="0.95 0.55 0.1 1" />
      </material>
    </visual>
    <collision name="arm1_link5_collision0">
      <origin xyz="0 0 0" rpy="0 0 0" />
      <geometry>
        <cylinder radius="0.066" length="0.132" />
      </geometry>
    </collision>
  </link>
  <joint name="arm1_joint5" type="revolute">
    <origin xyz="0 0 0" rpy="-1.57079632679 0 0" />
    <parent link="arm1_link4" />
    <child link="arm1_link5" />
    <axis xyz="0 0 1" />
    <limit lower="-1.74532925199" upper="1.74532925199" velocity="8" effort="20.1" />
  </joint>
  <link name="arm1_link6">
    <inertial>
      <origin xyz="0 0 0.032" rpy="0 0 0" />
      <mass value="0.09" />
      <inertia ixx="0.00015" ixy="0" ixz="0" iyy="0.00015" iyz="0" izz="4e-05" />
    </inertial>
    <visual name="arm1_link6_visual0">
      <origin xyz="0 0 0" rpy="0 0 0" />
      <geometry>
        <cylinder radius="0.066" length="0.132" />
      </geometry>
      <material name="grey">
        <color rgba="0.6 0.6 0.62 1" />
      </material>
    </visual>
    <visual name="arm1_link6_visual1">
      <origin xyz="0 0 0.028125" rpy="0 0 0" />
      <geometry>
        <cylinder radius="0.06" length="0.05625" />
      </geometry>
      <material name="grey">
        <color rgba="0.6 0.6 0.62 1" />
      </material>
    </visual>
    <collision name="arm1_link6_collision0">
      <origin xyz="0 0 0" rpy="0 0 0" />
      <geometry>
        <cylinder radius="0.066" length="0.132" />
      </geometry>
    </collision>
    <collision name="arm1_link6_collision1">
      <origin xyz="0 0 0.028125" rpy="0 0 0" />
      <geometry>
        <cylinder radius="0.06" length="0.05625" />
      </geometry>
    </collision>
  </link>
  <joint name="arm1_joint6" type="revolute">
    <origin xyz="0 0 0" rpy="1.57079632679 0 0" />
    <parent link="arm1_link5" />
    <child link="arm1_link6" />
    <axis xyz="0 0 1" />
    <limit lower="-4.6425758103" upper="4.6425758103" velocity="8" effort="21.3" />
  </joint>
  <link name="arm1_flange" />
  <joint name="arm1_flange_joint" type="fixed">
    <origin xyz="0 0 0.05625" rpy="0 0 0" />
    <parent link="arm1_link6" />
    <child link="arm1_flange" />
  </joint>
  <link name="arm1_ft_sensor">
    <inertial>
      <origin xyz="0 0 -0.0175" rpy="0 0 0" />
      <mass value="0.5" />
      <inertia ixx="0.000251041666667" ixy="0" ixz="0" iyy="0.000251041666667" iyz="0" izz="0.0004" />
    </inertial>
    <visual name="arm1_ft_sensor_visual0">
      <origin xyz="0 0 -0.0175" rpy="0 0 0" />
      <geometry>
        <cylinder radius="0.04" length="0.035" />
      </geometry>
      <material name="black">
        <color rgba="0.1 0.1 0.1 1" />
      </material>
    </visual>
    <collision name="arm1_ft_sensor_collision0">
      <origin xyz="0 0 -0.0175" rpy="0 0 0" />
      <geometry>
        <cylinder radius="0.04" length="0.035" />
      </geometry>
    </collision>
  </link>
  <joint name="arm1_ft_sensor_joint" type="fixed">
    <origin xyz="0 0 0.035" rpy="0 0 0" />
    <parent link="arm1_flange" />
    <child link="arm1_ft_sensor" />
  </joint>
  <link name="arm1_gripper">
    <inertial>
      <origin xyz="0 0 0.06" rpy="0 0 0" />
      <mass value="0.8" />
      <inertia ixx="0.00162666666667" ixy="0" ixz="0" iyy="0.0012" iyz="0" izz="0.000906666666667" />
    </inertial>
    <visual name="arm1_gripper_visual0">
      <origin xyz="0 0 0.036" rpy="0 0 0" />
      <geometry>
        <box size="0.06 0.1 0.072" />
      </geometry>
      <material name="dark">
        <color rgba="0.25 0.25 0.28 1" />
      </material>
    </visual>
    <visual name="arm1_gripper_visual1">
      <origin xyz="0 0.0425 0.0936" rpy="0 0 0" />
      <geometry>
        <box size="0.06 0.015 0.054" />
      </geometry>
      <material name="dark">
        <color rgba="0.25 0.25 0.28 1" />
      </material>
    </visual>
    <visual name="arm1_gripper_visual2">
      <origin xyz="0 -0.0425 0.0936" rpy="0 0 0" />
      <geometry>
        <box size="0.06 0.015 0.054" />
      </geometry>
      <material name="dark">
        <color rgba="0.25 0.25 0.28 1" />
      </material>
    </visual>
    <collision name="arm1_gripper_collision0">
      <origin xyz="0 0 0.036" rpy="0 0 0" />
      <geometry>
        <box size="0.06 0.1 0.072" />
      </geometry>
    </collision>
    <collision name="arm1_gripper_collision1">
      <origin xyz="0 0.0425 0.0936" rpy="0 0 0" />
      <geometry>
        <box size="0.06 0.015 0.054" />
      </geometry>
    </collision>
    <collision name="arm1_gripper_collision2">
      <origin xyz="0 -0.0425 0.0936" rpy="0 0 0" />
      <geometry>
        <box size="0.06 0.015 0.054" />
      </geometry>
    </collision>
  </link>
  <joint name="arm1_gripper_joint" type="fixed">
    <origin xyz="0 0 0" rpy="0 0 0" />
    <parent link="arm1_ft_sensor" />
    <child link="arm1_gripper" />
  </joint>
  <link name="arm1_grasp" />
  <joint name="arm1_grasp_joint" type="fixed">
    <origin xyz="0 0 0.12" rpy="0 0 0" />
    <parent link="arm1_gripper" />
    <child link="arm1_grasp" />
  </joint>
  <link name="arm2_pedestal">
    <inertial>
      <origin xyz="0 0 -0.336" rpy="0 0 0" />
      <mass value="3" />
      <inertia ixx="0.123696" ixy="0" ixz="0" iyy="0.123696" iyz="0" izz="0.0216" />
    </inertial>
    <visual name="arm2_pedestal_visual0">
      <origin xyz="0 0 -0.386" rpy="0 0 0" />
      <geometry>
        <cylinder radius="0.12" length="0.572" />
      </geometry>
      <material name="dark">
        <color rgba="0.25 0.25 0.28 1" />
      </material>
    </visual>
    <collision name="arm2_pedestal_collision0">
      <origin xyz="0 0 -0.386" rpy="0 0 0" />
      <geometry>
        <cylinder radius="0.12" length="0.572" />
      </geometry>
    </collision>
  </link>
  <joint name="arm2_pedestal_joint" type="fixed">
    <origin xyz="0 -1.02025 1.022" rpy="0 0 1.57079632679" />
    <parent link="platform" />
    <child link="arm2_pedestal" />
  </joint>
  <link name="arm2_base_link">
    <inertial>
      <origin xyz="0 0 -0.3" rpy="0 0 0" />
      <mass value="2" />
      <inertia ixx="0.06" ixy="0" ixz="0" iyy="0.06" iyz="0" izz="0.02" />
    </inertial>
    <visual name="arm2_base_link_visual0">
      <origin xyz="0 0 -0.05" rpy="0 0 0" />
      <geometry>
        <cylinder radius="0.078" length="0.1" />
      </geometry>
      <material name="dark">
        <color rgba="0.25 0.25 0.28 1" />
      </material>
    </visual>
    <collision name="arm2_base_link_collision0">
      <origin xyz="0 0 -0.05" rpy="0 0 0" />
      <geometry>
        <cylinder radius="0.078" length="0.1" />
      </geometry>
    </collision>
  </link>
  <joint name="arm2_mount" type="fixed">
    <origin xyz="0 0 0" rpy="0 0 0" />
    <parent link="arm2_pedestal" />
    <child link="arm2_base_link" />
  </joint>
  <link name="arm2_link1">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0" />
      <mass value="13" />
      <inertia ixx="0.445833333333" ixy="0" ixz="0" iyy="0.445833333333" iyz="0" izz="0.35" />
    </inertial>
    <visual name="arm2_link1_visual0">
      <origin xyz="0 0 0" rpy="0 0 0" />
      <geometry>
        <cylinder radius="0.066" length="0.132" />
      </geometry>
      <material name="orange">
        <color rgba="0.95 0.55 0.1 1" />
      </material>
    </visual>
    <visual name="arm2_link1_visual1">
      <origin xyz="0 0.12175 0" rpy="-1.57079632679 0 0" />
      <geometry>
        <cylinder radius="0.06" length="0.2435" />
      </geometry>
      <material name="orange">
        <color rgba="0.95 0.55 0.1 1" />
      </material>
    </visual>
    <collision name="arm2_link1_collision0">
      <origin xyz="0 0 0" rpy="0 0 0" />
      <geometry>
        <cylinder radius="0.066" length="0.132" />
      </geometry>
    </collision>
    <collision name="arm2_link1_collision1">
      <origin xyz="0 0.12175 0" rpy="-1.57079632679 0 0" />
      <geometry>
        <cylinder radius="0.06" length="0.2435" />
      </geometry>
    </collision>
  </link>
  <joint name="arm2_joint1" type="revolute">
    <origin xyz="0 0 0" rpy="0 0 0" />
    <parent link="arm2_base_link" />
    <child link="arm2_link1" />
    <axis xyz="0 0 1" />
    <limit lower="-2.79252680319" upper="2.79252680319" velocity="5" effort="97.6" />
  </joint>
  <link name="arm2_link2">
    <inertial>
      <origin xyz="0.068 0.006 -0.016" rpy="0 0 0" />
      <mass value="17.4" />
      <inertia ixx="0.13" ixy="0" ixz="0" iyy="0.524" iyz="0" izz="0.539" />
    </inertial>
    <visual name="arm2_link2_visual0">
      <origin xyz="0 0 0" rpy="0 0 0" />
      <geometry>
        <cylinder radius="0.066" length="0.132" />
      </geometry>
      <material name="grey">
        <color rgba="0.6 0.6 0.62 1" />
      </material>
    </visual>
    <visual name="arm2_link2_visual1">
      <origin xyz="0.2159 0 -0.0467" rpy="3.14159265359 1.35777426418 3.14159265359" />
      <geometry>
        <cylinder radius="0.06" length="0.441785921007" />
      </geometry>
      <material name="grey">
        <color rgba="0.6 0.6 0.62 1" />
      </material>
    </visual>
    <collision name="arm2_link2_collision0">
      <origin xyz="0 0 0" rpy="0 0 0" />
      <geometry>
        <cylinder radius="0.066" length="0.132" />
      </geometry>
    </collision>
    <collision name="arm2_link2_collision1">
      <origin xyz="0.2159 0 -0.0467" rpy="3.14159265359 1.35777426418 3.14159265359" />
      <geometry>
        <cylinder radius="0.06" length="0.441785921007" />
      </geometry>
    </collision>
  </link>
  <joint name="arm2_joint2" type="revolute">
    <origin xyz="0 0.2435 0" rpy="-1.57079632679 0 0" />
    <parent link="arm2_link1" />
    <child link="arm2_link2" />
    <axis xyz="0 0 1" />
    <limit lower="-3.92699081699" upper="0.785398163397" velocity="5" effort="186.4" />
  </joint>
  <link name="arm2_link3">
    <inertial>
      <origin xyz="0 -0.07 0.014" rpy="0 0 0" />
      <mass value="4.8" />
      <inertia ixx="0.066" ixy="0" ixz="0" iyy="0.0125" iyz="0" izz="0.066" />
    </inertial>
    <visual name="arm2_link3_visual0">
      <origin xyz="0 0 0" rpy="0 0 0" />
      <geometry>
        <cylinder radius="0.066" length="0.132" />
      </geometry>
      <material name="orange">
        <color rgba="0.95 0.55 0.1 1" />
      </material>
    </visual>
    <visual name="arm2_link3_visual1">
      <origin xyz="-0.01015 -0.21655 0" rpy="1.57079632679 -0.0468371131132 -0.0468371131132" />
      <geometry>
        <cylinder radius="0.06" length="0.433575483624" />
      </geometry>
      <material name="orange">
        <color rgba="0.95 0.55 0.1 1" />
      </material>
    </visual>
    <collision name="arm2_link3_collision0">
      <origin xyz="0 0 0" rpy="0 0 0" />
      <geometry>
        <cylinder radius="0.066" length="0.132" />
      </geometry>
    </collision>
    <collision name="arm2_link3_collision1">
      <origin xyz="-0.01015 -0.21655 0" rpy="1.57079632679 -0.0468371131132 -0.0468371131132" />
      <geometry>
        <cylinder radius="0.06" length="0.433575483624" />
      </geometry>
    </collision>
  </link>
  <joint name="arm2_joint3" type="revolute">
    <origin xyz="0.4318 0 -0.0934" rpy="0 0 0" />
    <parent link="arm2_link2" />
    <child link="arm2_link3" />
    <axis xyz="0 0 1" />
    <limit lower="-0.785398163397" upper="3.92699081699" velocity="5" effort="89.4" />
  </joint>
  <link name="arm2_link4">
    <inertial>
      <origin xyz="0 0 -0.019" rpy="0 0 0" />
      <mass value="0.82" />
      <inertia ixx="0.0018" ixy="0" ixz="0" iyy="0.0018" iyz="0" izz="0.0013" />
    </inertial>
    <visual name="arm2_link4_visual0">
      <origin xyz="0 0 0" rpy="0 0 0" />
      <geometry>
        <cylinder radius="0.066" length="0.132" />
      </geometry>
      <material name="grey">
        <color rgba="0.6 0.6 0.62 1" />
      </material>
    </visual>
    <collision name="arm2_link4_collision0">
      <origin xyz="0 0 0" rpy="0 0 0" />
      <geometry>
        <cylinder radius="0.066" length="0.132" />
      </geometry>
    </collision>
  </link>
  <joint name="arm2_joint4" type="revolute">
    <origin xyz="-0.0203 -0.4331 0" rpy="1.57079632679 0 0" />
    <parent link="arm2_link3" />
    <child link="arm2_link4" />
    <axis xyz="0 0 1" />
    <limit lower="-1.91986217719" upper="2.96705972839" velocity="8" effort="24.2" />
  </joint>
  <link name="arm2_link5">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0" />
      <mass value="0.34" />
      <inertia ixx="0.0003" ixy="0" ixz="0" iyy="0.0003" iyz="0" izz="0.0004" />
    </inertial>
    <visual name="arm2_link5_visual0">
      <origin xyz="0 0 0" rpy="0 0 0" />
      <geometry>
        <cylinder radius="0.066" length="0.132" />
      </geometry>
      <material name="orange">
        <color rgba="0.95 0.55 0.1 1" />
      </material>
    </visual>
    <collision name="arm2_link5_collision0">
      <origin xyz="0 0 0" rpy="0 0 0" />
      <geometry>
        <cylinder radius="0.066" length="0.132" />
      </geometry>
    </collision>
  </link>
  <joint name="arm2_joint5" type="revolute">
    <origin xyz="0 0 0" rpy="-1.57079632679 0 0" />
    <parent link="arm2_link4" />
    <child link="arm2_link5" />
    <axis xyz="0 0 1" />
    <limit lower="-1.74532925199" upper="1.74532925199" velocity="8" effort="20.1" />
  </joint>
  <link name="arm2_link6">
    <inertial>
      <origin xyz="0 0 0.032" rpy="0 0 0" />
      <mass value="0.09" />
      <inertia ixx="0.00015" ixy="0" ixz="0" iyy="0.00015" iyz="0" izz="4e-05" />
    </inertial>
    <visual name="arm2_link6_visual0">
      <origin xyz="0 0 0" rpy="0 0 0" />
      <geometry>
        <cylinder radius="0.066" length="0.132" />
      </geometry>
      <material name="grey">
        <color rgba="0.6 0.6 0.62 1" />
      </material>
    </visual>
    <visual name="arm2_link6_visual1">
      <origin xyz="0 0 0.028125" rpy="0 0 0" />
      <geometry>
        <cylinder radius="0.06" length="0.05625" />
      </geometry>
      <material name="grey">
        <color rgba="0.6 0.6 0.62 1" />
      </material>
    </visual>
    <collision name="arm2_link6_collision0">
      <origin xyz="0 0 0" rpy="0 0 0" />
      <geometry>
        <cylinder radius="0.066" length="0.132" />
      </geometry>
    </collision>
    <collision name="arm2_link6_collision1">
      <origin xyz="0 0 0.028125" rpy="0 0 0" />
      <geometry>
        <cylinder radius="0.06" length="0.05625" />
      </geometry>
    </collision>
  </link>
  <joint name="arm2_joint6" type="revolute">
    <origin xyz="0 0 0" rpy="1.57079632679 0 0" />
    <parent link="arm2_link5" />
    <child link="arm2_link6" />
    <axis xyz="0 0 1" />
    <limit lower="-4.6425758103" upper="4.6425758103" velocity="8" effort="21.3" />
  </joint>
  <link name="arm2_flange" />
  <joint name="arm2_flange_joint" type="fixed">
    <origin xyz="0 0 0.05625" rpy="0 0 0" />
    <parent link="arm2_link6" />
    <child link="arm2_flange" />
  </joint>
  <link name="arm2_ft_sensor">
    <inertial>
      <origin xyz="0 0 -0.0175" rpy="0 0 0" />
      <mass value="0.5" />
      <inertia ixx="0.000251041666667" ixy="0" ixz="0" iyy="0.000251041666667" iyz="0" izz="0.0004" />
    </inertial>
    <visual name="arm2_ft_sensor_visual0">
      <origin xyz="0 0 -0.0175" rpy="0 0 0" />
      <geometry>
        <cylinder radius="0.04" length="0.035" />
      </geometry>
      <material name="black">
        <color rgba="0.1 0.1 0.1 1" />
      </material>
    </visual>
    <collision name="arm2_ft_sensor_collision0">
      <origin xyz="0 0 -0.0175" rpy="0 0 0" />
      <geometry>
        <cylinder radius="0.04" length="0.035" />
      </geometry>
    </collision>
  </link>
  <joint name="arm2_ft_sensor_joint" type="fixed">
    <origin xyz="0 0 0.035" rpy="0 0 0" />
    <parent link="arm2_flange" />
    <child link="arm2_ft_sensor" />
  </joint>
  <link name="arm2_gripper">
    <inertial>
      <origin xyz="0 0 0.06" rpy="0 0 0" />
      <mass value="0.8" />
      <inertia ixx="0.00162666666667" ixy="0" ixz="0" iyy="0.0012" iyz="0" izz="0.000906666666667" />
    </inertial>
    <visual name="arm2_gripper_visual0">
      <origin xyz="0 0 0.036" rpy="0 0 0" />
      <geometry>
        <box size="0.06 0.1 0.072" />
      </geometry>
      <material name="dark">
        <color rgba="0.25 0.25 0.28 1" />
      </material>
    </visual>
    <visual name="arm2_gripper_visual1">
      <origin xyz="0 0.0425 0.0936" rpy="0 0 0" />
      <geometry>
        <box size="0.06 0.015 0.054" />
      </geometry>
      <material name="dark">
        <color rgba="0.25 0.25 0.28 1" />
      </material>
    </visual>
    <visual name="arm2_gripper_visual2">
      <origin xyz="0 -0.0425 0.0936" rpy="0 0 0" />
      <geometry>
        <box size="0.06 0.015 0.054" />
      </geometry>
      <material name="dark">
        <color rgba="0.25 0.25 0.28 1" />
      </material>
    </visual>
    <collision name="arm2_gripper_collision0">
      <origin xyz="0 0 0.036" rpy="0 0 0" />
      <geometry>
        <box size="0.06 0.1 0.072" />
      </geometry>
    </collision>
    <collision name="arm2_gripper_collision1">
      <origin xyz="0 0.0425 0.0936" rpy="0 0 0" />
      <geometry>
        <box size="0.06 0.015 0.054" />
      </geometry>
    </collision>
    <collision name="arm2_gripper_collision2">
      <origin xyz="0 -0.0425 0.0936" rpy="0 0 0" />
      <geometry>
        <box size="0.06 0.015 0.054" />
      </geometry>
    </collision>
  </link>
  <joint name="arm2_gripper_joint" type="fixed">
    <origin xyz="0 0 0" rpy="0 0 0" />
    <parent link="arm2_ft_sensor" />
    <child link="arm2_gripper" />
  </joint>
  <link name="arm2_grasp" />
  <joint name="arm2_grasp_joint" type="fixed">
    <origin xyz="0 0 0.12" rpy="0 0 0" />
    <parent link="arm2_gripper" />
    <child link="arm2_grasp" />
  </joint>
  <link name="object">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0" />
      <mass value="10" />
      <inertia ixx="0.241666666667" ixy="0" ixz="0" iyy="0.260416666667" iyz="0" izz="0.0854166666667" />
    </inertial>
    <visual name="object_visual0">
      <origin xyz="0 0 0" rpy="0 0 0" />
      <geometry>
        <box size="0.25 0.2 0.5" />
      </geometry>
      <material name="wood">
        <color rgba="0.72 0.52 0.3 1" />
      </material>
    </visual>
    <collision name="object_collision0">
      <origin xyz="0 0 0" rpy="0 0 0" />
      <geometry>
        <box size="0.25 0.2 0.5" />
      </geometry>
    </collision>
  </link>
  <joint name="object_joint" type="floating">
    <origin xyz="0 0 0" rpy="0 0 0" />
    <parent link="world" />
    <child link="object" />
  </joint>
  <link name="object_grasp1" />
  <joint name="object_grasp1_joint" type="fixed">
    <origin xyz="0 0 -0.25" rpy="0 0 1.57079632679" />
    <parent link="object" />
    <child link="object_grasp1" />
  </joint>
  <link name="object_grasp2" />
  <joint name="object_grasp2_joint" type="fixed">
    <origin xyz="0 0 0.25" rpy="-3.14159265359 0 1.57079632679" />
    <parent link="object" />
    <child link="object_grasp2" />
  </joint>
</robot>
