<?xml version="1.0"?>
<robot name="mobile_dual_puma560">
  <link name="world" />
  <link name="platform">
    <inertial>
      <origin xyz="0 0 0.22499999999999998" rpy="0 0 0" />
      <mass value="30" />
      <inertia ixx="13.851100625000001" ixy="0" ixz="0" iyy="2.65625" iyz="0" izz="16.194850625000001" />
    </inertial>
    <visual name="platform_visual0">
      <origin xyz="0 0 0.22499999999999998" rpy="0 0 0" />
      <geometry>
        <box size="1 2.3405 0.25" />
      </geometry>
      <material name="blue">
        <color rgba="0.2 0.35 0.75 1" />
      </material>
    </visual>
    <collision name="platform_collision0">
      <origin xyz="0 0 0.22499999999999998" rpy="0 0 0" />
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
      <origin xyz="0 0 -0.33600000000000002" rpy="0 0 0" />
      <mass value="3" />
      <inertia ixx="0.12369600000000001" ixy="0" ixz="0" iyy="0.12369600000000001" iyz="0" izz="0.021600000000000001" />
    </inertial>
    <visual name="arm1_pedestal_visual0">
      <origin xyz="0 0 -0.38600000000000001" rpy="0 0 0" />
      <geometry>
        <cylinder radius="0.12" length="0.57200000000000006" />
      </geometry>
      <material name="dark">
        <color rgba="0.25 0.25 0.28 1" />
      </material>
    </visual>
    <collision name="arm1_pedestal_collision0">
      <origin xyz="0 0 -0.38600000000000001" rpy="0 0 0" />
      <geometry>
        <cylinder radius="0.12" length="0.57200000000000006" />
      </geometry>
    </collision>
  </link>
  <joint name="arm1_pedestal_joint" type="fixed">
    <origin xyz="0 1.0202500000000001 1.022" rpy="0 0 4.7123889803846897" />
    <parent link="platform" />
    <child link="arm1_pedestal" />
  </joint>
  <link name="arm1_base_link">
    <inertial>
      <origin xyz="0 0 -0.29999999999999999" rpy="0 0 0" />
      <mass value="2" />
      <inertia ixx="0.059999999999999998" ixy="0" ixz="0" iyy="0.059999999999999998" iyz="0" izz="0.02" />
    </inertial>
    <visual name="arm1_base_link_visual0">
      <origin xyz="0 0 -0.050000000000000003" rpy="0 0 0" />
      <geometry>
        <cylinder radius="0.078" length="0.10000000000000001" />
      </geometry>
      <material name="dark">
        <color rgba="0.25 0.25 0.28 1" />
      </material>
    </visual>
    <collision name="arm1_base_link_collision0">
      <origin xyz="0 0 -0.050000000000000003" rpy="0 0 0" />
      <geometry>
        <cylinder radius="0.078" length="0.10000000000000001" />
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
      <inertia ixx="0.4458333333333333" ixy="0" ixz="0" iyy="0.4458333333333333" iyz="0" izz="0.34999999999999998" />
    </inertial>
    <visual name="arm1_link1_visual0">
      <origin xyz="0 0 0" rpy="0 0 0" />
      <geometry>
        <cylinder radius="0.066000000000000003" length="0.13200000000000001" />
      </geometry>
      <material name="orange">
        <color rgba="0.95 0.55 0.1 1" />
      </material>
    </visual>
    <visual name="arm1_link1_visual1">
      <origin xyz="0 0.12175 0" rpy="-1.5707963267948966 0 0" />
      <geometry>
        <cylinder radius="0.059999999999999998" length="0.24349999999999999" />
      </geometry>
      <material name="orange">
        <color rgba="0.95 0.55 0.1 1" />
      </material>
    </visual>
    <collision name="arm1_link1_collision0">
      <origin xyz="0 0 0" rpy="0 0 0" />
      <geometry>
        <cylinder radius="0.066000000000000003" length="0.13200000000000001" />
      </geometry>
    </collision>
    <collision name="arm1_link1_collision1">
      <origin xyz="0 0.12175 0" rpy="-1.5707963267948966 0 0" />
      <geometry>
        <cylinder radius="0.059999999999999998" length="0.24349999999999999" />
      </geometry>
    </collision>
  </link>
  <joint name="arm1_joint1" type="revolute">
    <origin xyz="0 0 0" rpy="0 0 0" />
    <parent link="arm1_base_link" />
    <child link="arm1_link1" />
    <axis xyz="0 0 1" />
    <limit lower="-2.7925268031909272" upper="2.7925268031909272" velocity="5" effort="97.599999999999994" />
  </joint>
  <link name="arm1_link2">
    <inertial>
      <origin xyz="0.068000000000000005 0.0060000000000000001 -0.016" rpy="0 0 0" />
      <mass value="17.399999999999999" />
      <inertia ixx="0.13" ixy="0" ixz="0" iyy="0.52400000000000002" iyz="0" izz="0.53900000000000003" />
    </inertial>
    <visual name="arm1_link2_visual0">
      <origin xyz="0 0 0" rpy="0 0 0" />
      <geometry>
        <cylinder radius="0.066000000000000003" length="0.13200000000000001" />
      </geometry>
      <material name="grey">
        <color rgba="0.6 0.6 0.62 1" />
      </material>
    </visual>
    <visual name="arm1_link2_visual1">
      <origin xyz="0.21590000000000001 0 -0.046699999999999998" rpy="3.1415926535897931 1.3577742641839681 3.1415926535897931" />
      <geometry>
        <cylinder radius="0.059999999999999998" length="0.44178592100699632" />
      </geometry>
      <material name="grey">
        <color rgba="0.6 0.6 0.62 1" />
      </material>
    </visual>
    <collision name="arm1_link2_collision0">
      <origin xyz="0 0 0" rpy="0 0 0" />
      <geometry>
        <cylinder radius="0.066000000000000003" length="0.13200000000000001" />
      </geometry>
    </collision>
    <collision name="arm1_link2_collision1">
      <origin xyz="0.21590000000000001 0 -0.046699999999999998" rpy="3.1415926535897931 1.3577742641839681 3.1415926535897931" />
      <geometry>
        <cylinder radius="0.059999999999999998" length="0.44178592100699632" />
      </geometry>
    </collision>
  </link>
  <joint name="arm1_joint2" type="revolute">
    <origin xyz="0 0.24349999999999999 0" rpy="-1.5707963267948966 0 0" />
    <parent link="arm1_link1" />
    <child link="arm1_link2" />
    <axis xyz="0 0 1" />
    <limit lower="-3.9269908169872414" upper="0.78539816339744828" velocity="5" effort="186.40000000000001" />
  </joint>
  <link name="arm1_link3">
    <inertial>
      <origin xyz="0 -0.070000000000000007 0.014" rpy="0 0 0" />
      <mass value="4.7999999999999998" />
      <inertia ixx="0.066000000000000003" ixy="0" ixz="0" iyy="0.012500000000000001" iyz="0" izz="0.066000000000000003" />
    </inertial>
    <visual name="arm1_link3_visual0">
      <origin xyz="0 0 0" rpy="0 0 0" />
      <geometry>
        <cylinder radius="0.066000000000000003" length="0.13200000000000001" />
      </geometry>
      <material name="orange">
        <color rgba="0.95 0.55 0.1 1" />
      </material>
    </visual>
    <visual name="arm1_link3_visual1">
      <origin xyz="-0.010149999999999999 -0.21654999999999999 0" rpy="1.5707963267948966 -0.046837113113238862 -0.046837113113238855" />
      <geometry>
        <cylinder radius="0.059999999999999998" length="0.43357548362424736" />
      </geometry>
      <material name="orange">
        <color rgba="0.95 0.55 0.1 1" />
      </material>
    </visual>
    <collision name="arm1_link3_collision0">
      <origin xyz="0 0 0" rpy="0 0 0" />
      <geometry>
        <cylinder radius="0.066000000000000003" length="0.13200000000000001" />
      </geometry>
    </collision>
    <collision name="arm1_link3_collision1">
      <origin xyz="-0.010149999999999999 -0.21654999999999999 0" rpy="1.5707963267948966 -0.046837113113238862 -0.046837113113238855" />
      <geometry>
        <cylinder radius="0.059999999999999998" length="0.43357548362424736" />
      </geometry>
    </collision>
  </link>
  <joint name="arm1_joint3" type="revolute">
    <origin xyz="0.43180000000000002 0 -0.093399999999999997" rpy="0 0 0" />
    <parent link="arm1_link2" />
    <child link="arm1_link3" />
    <axis xyz="0 0 1" />
    <limit lower="-0.78539816339744828" upper="3.9269908169872414" velocity="5" effort="89.400000000000006" />
  </joint>
  <link name="arm1_link4">
    <inertial>
      <origin xyz="0 0 -0.019" rpy="0 0 0" />
      <mass value="0.81999999999999995" />
      <inertia ixx="0.0018" ixy="0" ixz="0" iyy="0.0018" iyz="0" izz="0.0012999999999999999" />
    </inertial>
    <visual name="arm1_link4_visual0">
      <origin xyz="0 0 0" rpy="0 0 0" />
      <geometry>
        <cylinder radius="0.066000000000000003" length="0.13200000000000001" />
      </geometry>
      <material name="grey">
        <color rgba="0.6 0.6 0.62 1" />
      </material>
    </visual>
    <collision name="arm1_link4_collision0">
      <origin xyz="0 0 0" rpy="0 0 0" />
      <geometry>
        <cylinder radius="0.066000000000000003" length="0.13200000000000001" />
      </geometry>
    </collision>
  </link>
  <joint name="arm1_joint4" type="revolute">
    <origin xyz="-0.020299999999999999 -0.43309999999999998 0" rpy="1.5707963267948966 0 0" />
    <parent link="arm1_link3" />
    <child link="arm1_link4" />
    <axis xyz="0 0 1" />
    <limit lower="-1.9198621771937625" upper="2.9670597283903604" velocity="8" effort="24.199999999999999" />
  </joint>
  <link name="arm1_link5">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0" />
      <mass value="0.34000000000000002" />
      <inertia ixx="0.00029999999999999997" ixy="0" ixz="0" iyy="0.00029999999999999997" iyz="0" izz="0.00040000000000000002" />
    </inertial>
    <visual name="arm1_link5_visual0">
      <origin xyz="0 0 0" rpy="0 0 0" />
      <geometry>
        <cylinder radius="0.066000000000000003" length="0.13200000000000001" />
      </geometry>
      <material name="orange">
        <color rgba="0.95 0.55 0.1 1" />
      </material>
    </visual>
    <collision name="arm1_link5_collision0">
      <origin xyz="0 0 0" rpy="0 0 0" />
      <geometry>
        <cylinder radius="0.066000000000000003" length="0.13200000000000001" />
      </geometry>
    </collision>
  </link>
  <joint name="arm1_joint5" type="revolute">
    <origin xyz="0 0 0" rpy="-1.5707963267948966 0 0" />
    <parent link="arm1_link4" />
    <child link="arm1_link5" />
    <axis xyz="0 0 1" />
    <limit lower="-1.7453292519943295" upper="1.7453292519943295" velocity="8" effort="20.100000000000001" />
  </joint>
  <link name="arm1_link6">
    <inertial>
      <origin xyz="0 0 0.032000000000000001" rpy="0 0 0" />
      <mass value="0.089999999999999997" />
      <inertia ixx="0.00014999999999999999" ixy="0" ixz="0" iyy="0.00014999999999999999" iyz="0" izz="4.0000000000000003e-05" />
    </inertial>
    <visual name="arm1_link6_visual0">
      <origin xyz="0 0 0" rpy="0 0 0" />
      <geometry>
        <cylinder radius="0.066000000000000003" length="0.13200000000000001" />
      </geometry>
      <material name="grey">
        <color rgba="0.6 0.6 0.62 1" />
      </material>
    </visual>
    <visual name="arm1_link6_visual1">
      <origin xyz="0 0 0.028125000000000001" rpy="0 0 0" />
      <geometry>
        <cylinder radius="0.059999999999999998" length="0.056250000000000001" />
      </geometry>
      <material name="grey">
        <color rgba="0.6 0.6 0.62 1" />
      </material>
    </visual>
    <collision name="arm1_link6_collision0">
      <origin xyz="0 0 0" rpy="0 0 0" />
      <geometry>
        <cylinder radius="0.066000000000000003" length="0.13200000000000001" />
      </geometry>
    </collision>
    <collision name="arm1_link6_collision1">
      <origin xyz="0 0 0.028125000000000001" rpy="0 0 0" />
      <geometry>
        <cylinder radius="0.059999999999999998" length="0.056250000000000001" />
      </geometry>
    </collision>
  </link>
  <joint name="arm1_joint6" type="revolute">
    <origin xyz="0 0 0" rpy="1.5707963267948966 0 0" />
    <parent link="arm1_link5" />
    <child link="arm1_link6" />
    <axis xyz="0 0 1" />
    <limit lower="-4.6425758103049164" upper="4.6425758103049164" velocity="8" effort="21.300000000000001" />
  </joint>
  <link name="arm1_flange" />
  <joint name="arm1_flange_joint" type="fixed">
    <origin xyz="0 0 0.056250000000000001" rpy="0 0 0" />
    <parent link="arm1_link6" />
    <child link="arm1_flange" />
  </joint>
  <link name="arm1_ft_sensor">
    <inertial>
      <origin xyz="0 0 -0.017500000000000002" rpy="0 0 0" />
      <mass value="0.5" />
      <inertia ixx="0.00025104166666666672" ixy="0" ixz="0" iyy="0.00025104166666666672" iyz="0" izz="0.00040000000000000002" />
    </inertial>
    <visual name="arm1_ft_sensor_visual0">
      <origin xyz="0 0 -0.017500000000000002" rpy="0 0 0" />
      <geometry>
        <cylinder radius="0.040000000000000001" length="0.035000000000000003" />
      </geometry>
      <material name="black">
        <color rgba="0.1 0.1 0.1 1" />
      </material>
    </visual>
    <collision name="arm1_ft_sensor_collision0">
      <origin xyz="0 0 -0.017500000000000002" rpy="0 0 0" />
      <geometry>
        <cylinder radius="0.040000000000000001" length="0.035000000000000003" />
      </geometry>
    </collision>
  </link>
  <joint name="arm1_ft_sensor_joint" type="fixed">
    <origin xyz="0 0 0.035000000000000003" rpy="0 0 0" />
    <parent link="arm1_flange" />
    <child link="arm1_ft_sensor" />
  </joint>
  <link name="arm1_gripper">
    <inertial>
      <origin xyz="0 0 0.059999999999999998" rpy="0 0 0" />
      <mass value="0.80000000000000004" />
      <inertia ixx="0.0016266666666666669" ixy="0" ixz="0" iyy="0.0011999999999999999" iyz="0" izz="0.00090666666666666673" />
    </inertial>
    <visual name="arm1_gripper_visual0">
      <origin xyz="0 0 0.035999999999999997" rpy="0 0 0" />
      <geometry>
        <box size="0.059999999999999998 0.10000000000000001 0.071999999999999995" />
      </geometry>
      <material name="dark">
        <color rgba="0.25 0.25 0.28 1" />
      </material>
    </visual>
    <visual name="arm1_gripper_visual1">
      <origin xyz="0 0.042500000000000003 0.093600000000000003" rpy="0 0 0" />
      <geometry>
        <box size="0.059999999999999998 0.014999999999999999 0.053999999999999999" />
      </geometry>
      <material name="dark">
        <color rgba="0.25 0.25 0.28 1" />
      </material>
    </visual>
    <visual name="arm1_gripper_visual2">
      <origin xyz="0 -0.042500000000000003 0.093600000000000003" rpy="0 0 0" />
      <geometry>
        <box size="0.059999999999999998 0.014999999999999999 0.053999999999999999" />
      </geometry>
      <material name="dark">
        <color rgba="0.25 0.25 0.28 1" />
      </material>
    </visual>
    <collision name="arm1_gripper_collision0">
      <origin xyz="0 0 0.035999999999999997" rpy="0 0 0" />
      <geometry>
        <box size="0.059999999999999998 0.10000000000000001 0.071999999999999995" />
      </geometry>
    </collision>
    <collision name="arm1_gripper_collision1">
      <origin xyz="0 0.042500000000000003 0.093600000000000003" rpy="0 0 0" />
      <geometry>
        <box size="0.059999999999999998 0.014999999999999999 0.053999999999999999" />
      </geometry>
    </collision>
    <collision name="arm1_gripper_collision2">
      <origin xyz="0 -0.042500000000000003 0.093600000000000003" rpy="0 0 0" />
      <geometry>
        <box size="0.059999999999999998 0.014999999999999999 0.053999999999999999" />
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
      <origin xyz="0 0 -0.33600000000000002" rpy="0 0 0" />
      <mass value="3" />
      <inertia ixx="0.12369600000000001" ixy="0" ixz="0" iyy="0.12369600000000001" iyz="0" izz="0.021600000000000001" />
    </inertial>
    <visual name="arm2_pedestal_visual0">
      <origin xyz="0 0 -0.38600000000000001" rpy="0 0 0" />
      <geometry>
        <cylinder radius="0.12" length="0.57200000000000006" />
      </geometry>
      <material name="dark">
        <color rgba="0.25 0.25 0.28 1" />
      </material>
    </visual>
    <collision name="arm2_pedestal_collision0">
      <origin xyz="0 0 -0.38600000000000001" rpy="0 0 0" />
      <geometry>
        <cylinder radius="0.12" length="0.57200000000000006" />
      </geometry>
    </collision>
  </link>
  <joint name="arm2_pedestal_joint" type="fixed">
    <origin xyz="0 -1.0202500000000001 1.022" rpy="0 0 1.5707963267948966" />
    <parent link="platform" />
    <child link="arm2_pedestal" />
  </joint>
  <link name="arm2_base_link">
    <inertial>
      <origin xyz="0 0 -0.29999999999999999" rpy="0 0 0" />
      <mass value="2" />
      <inertia ixx="0.059999999999999998" ixy="0" ixz="0" iyy="0.059999999999999998" iyz="0" izz="0.02" />
    </inertial>
    <visual name="arm2_base_link_visual0">
      <origin xyz="0 0 -0.050000000000000003" rpy="0 0 0" />
      <geometry>
        <cylinder radius="0.078" length="0.10000000000000001" />
      </geometry>
      <material name="dark">
        <color rgba="0.25 0.25 0.28 1" />
      </material>
    </visual>
    <collision name="arm2_base_link_collision0">
      <origin xyz="0 0 -0.050000000000000003" rpy="0 0 0" />
      <geometry>
        <cylinder radius="0.078" length="0.10000000000000001" />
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
      <inertia ixx="0.4458333333333333" ixy="0" ixz="0" iyy="0.4458333333333333" iyz="0" izz="0.34999999999999998" />
    </inertial>
    <visual name="arm2_link1_visual0">
      <origin xyz="0 0 0" rpy="0 0 0" />
      <geometry>
        <cylinder radius="0.066000000000000003" length="0.13200000000000001" />
      </geometry>
      <material name="orange">
        <color rgba="0.95 0.55 0.1 1" />
      </material>
    </visual>
    <visual name="arm2_link1_visual1">
      <origin xyz="0 0.12175 0" rpy="-1.5707963267948966 0 0" />
      <geometry>
        <cylinder radius="0.059999999999999998" length="0.24349999999999999" />
      </geometry>
      <material name="orange">
        <color rgba="0.95 0.55 0.1 1" />
      </material>
    </visual>
    <collision name="arm2_link1_collision0">
      <origin xyz="0 0 0" rpy="0 0 0" />
      <geometry>
        <cylinder radius="0.066000000000000003" length="0.13200000000000001" />
      </geometry>
    </collision>
    <collision name="arm2_link1_collision1">
      <origin xyz="0 0.12175 0" rpy="-1.5707963267948966 0 0" />
      <geometry>
        <cylinder radius="0.059999999999999998" length="0.24349999999999999" />
      </geometry>
    </collision>
  </link>
  <joint name="arm2_joint1" type="revolute">
    <origin xyz="0 0 0" rpy="0 0 0" />
    <parent link="arm2_base_link" />
    <child link="arm2_link1" />
    <axis xyz="0 0 1" />
    <limit lower="-2.7925268031909272" upper="2.7925268031909272" velocity="5" effort="97.599999999999994" />
  </joint>
  <link name="arm2_link2">
    <inertial>
      <origin xyz="0.068000000000000005 0.0060000000000000001 -0.016" rpy="0 0 0" />
      <mass value="17.399999999999999" />
      <inertia ixx="0.13" ixy="0" ixz="0" iyy="0.52400000000000002" iyz="0" izz="0.53900000000000003" />
    </inertial>
    <visual name="arm2_link2_visual0">
      <origin xyz="0 0 0" rpy="0 0 0" />
      <geometry>
        <cylinder radius="0.066000000000000003" length="0.13200000000000001" />
      </geometry>
      <material name="grey">
        <color rgba="0.6 0.6 0.62 1" />
      </material>
    </visual>
    <visual name="arm2_link2_visual1">
      <origin xyz="0.21590000000000001 0 -0.046699999999999998" rpy="3.1415926535897931 1.3577742641839681 3.1415926535897931" />
      <geometry>
        <cylinder radius="0.059999999999999998" length="0.44178592100699632" />
      </geometry>
      <material name="grey">
        <color rgba="0.6 0.6 0.62 1" />
      </material>
    </visual>
    <collision name="arm2_link2_collision0">
      <origin xyz="0 0 0" rpy="0 0 0" />
      <geometry>
        <cylinder radius="0.066000000000000003" length="0.13200000000000001" />
      </geometry>
    </collision>
    <collision name="arm2_link2_collision1">
      <origin xyz="0.21590000000000001 0 -0.046699999999999998" rpy="3.1415926535897931 1.3577742641839681 3.1415926535897931" />
      <geometry>
        <cylinder radius="0.059999999999999998" length="0.44178592100699632" />
      </geometry>
    </collision>
  </link>
  <joint name="arm2_joint2" type="revolute">
    <origin xyz="0 0.24349999999999999 0" rpy="-1.5707963267948966 0 0" />
    <parent link="arm2_link1" />
    <child link="arm2_link2" />
    <axis xyz="0 0 1" />
    <limit lower="-3.9269908169872414" upper="0.78539816339744828" velocity="5" effort="186.40000000000001" />
  </joint>
  <link name="arm2_link3">
    <inertial>
      <origin xyz="0 -0.070000000000000007 0.014" rpy="0 0 0" />
      <mass value="4.7999999999999998" />
      <inertia ixx="0.066000000000000003" ixy="0" ixz="0" iyy="0.012500000000000001" iyz="0" izz="0.066000000000000003" />
    </inertial>
    <visual name="arm2_link3_visual0">
      <origin xyz="0 0 0" rpy="0 0 0" />
      <geometry>
        <cylinder radius="0.066000000000000003" length="0.13200000000000001" />
      </geometry>
      <material name="orange">
        <color rgba="0.95 0.55 0.1 1" />
      </material>
    </visual>
    <visual name="arm2_link3_visual1">
      <origin xyz="-0.010149999999999999 -0.21654999999999999 0" rpy="1.5707963267948966 -0.046837113113238862 -0.046837113113238855" />
      <geometry>
        <cylinder radius="0.059999999999999998" length="0.43357548362424736" />
      </geometry>
      <material name="orange">
        <color rgba="0.95 0.55 0.1 1" />
      </material>
    </visual>
    <collision name="arm2_link3_collision0">
      <origin xyz="0 0 0" rpy="0 0 0" />
      <geometry>
        <cylinder radius="0.066000000000000003" length="0.13200000000000001" />
      </geometry>
    </collision>
    <collision name="arm2_link3_collision1">
      <origin xyz="-0.010149999999999999 -0.21654999999999999 0" rpy="1.5707963267948966 -0.046837113113238862 -0.046837113113238855" />
      <geometry>
        <cylinder radius="0.059999999999999998" length="0.43357548362424736" />
      </geometry>
    </collision>
  </link>
  <joint name="arm2_joint3" type="revolute">
    <origin xyz="0.43180000000000002 0 -0.093399999999999997" rpy="0 0 0" />
    <parent link="arm2_link2" />
    <child link="arm2_link3" />
    <axis xyz="0 0 1" />
    <limit lower="-0.78539816339744828" upper="3.9269908169872414" velocity="5" effort="89.400000000000006" />
  </joint>
  <link name="arm2_link4">
    <inertial>
      <origin xyz="0 0 -0.019" rpy="0 0 0" />
      <mass value="0.81999999999999995" />
      <inertia ixx="0.0018" ixy="0" ixz="0" iyy="0.0018" iyz="0" izz="0.0012999999999999999" />
    </inertial>
    <visual name="arm2_link4_visual0">
      <origin xyz="0 0 0" rpy="0 0 0" />
      <geometry>
        <cylinder radius="0.066000000000000003" length="0.13200000000000001" />
      </geometry>
      <material name="grey">
        <color rgba="0.6 0.6 0.62 1" />
      </material>
    </visual>
    <collision name="arm2_link4_collision0">
      <origin xyz="0 0 0" rpy="0 0 0" />
      <geometry>
        <cylinder radius="0.066000000000000003" length="0.13200000000000001" />
      </geometry>
    </collision>
  </link>
  <joint name="arm2_joint4" type="revolute">
    <origin xyz="-0.020299999999999999 -0.43309999999999998 0" rpy="1.5707963267948966 0 0" />
    <parent link="arm2_link3" />
    <child link="arm2_link4" />
    <axis xyz="0 0 1" />
    <limit lower="-1.9198621771937625" upper="2.9670597283903604" velocity="8" effort="24.199999999999999" />
  </joint>
  <link name="arm2_link5">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0" />
      <mass value="0.34000000000000002" />
      <inertia ixx="0.00029999999999999997" ixy="0" ixz="0" iyy="0.00029999999999999997" iyz="0" izz="0.00040000000000000002" />
    </inertial>
    <visual name="arm2_link5_visual0">
      <origin xyz="0 0 0" rpy="0 0 0" />
      <geometry>
        <cylinder radius="0.066000000000000003" length="0.13200000000000001" />
      </geometry>
      <material name="orange">
        <color rgba="0.95 0.55 0.1 1" />
      </material>
    </visual>
    <collision name="arm2_link5_collision0">
      <origin xyz="0 0 0" rpy="0 0 0" />
      <geometry>
        <cylinder radius="0.066000000000000003" length="0.13200000000000001" />
      </geometry>
    </collision>
  </link>
  <joint name="arm2_joint5" type="revolute">
    <origin xyz="0 0 0" rpy="-1.5707963267948966 0 0" />
    <parent link="arm2_link4" />
    <child link="arm2_link5" />
    <axis xyz="0 0 1" />
    <limit lower="-1.7453292519943295" upper="1.7453292519943295" velocity="8" effort="20.100000000000001" />
  </joint>
  <link name="arm2_link6">
    <inertial>
      <origin xyz="0 0 0.032000000000000001" rpy="0 0 0" />
      <mass value="0.089999999999999997" />
      <inertia ixx="0.00014999999999999999" ixy="0" ixz="0" iyy="0.00014999999999999999" iyz="0" izz="4.0000000000000003e-05" />
    </inertial>
    <visual name="arm2_link6_visual0">
      <origin xyz="0 0 0" rpy="0 0 0" />
      <geometry>
        <cylinder radius="0.066000000000000003" length="0.13200000000000001" />
      </geometry>
      <material name="grey">
        <color rgba="0.6 0.6 0.62 1" />
      </material>
    </visual>
    <visual name="arm2_link6_visual1">
      <origin xyz="0 0 0.028125000000000001" rpy="0 0 0" />
      <geometry>
        <cylinder radius="0.059999999999999998" length="0.056250000000000001" />
      </geometry>
      <material name="grey">
        <color rgba="0.6 0.6 0.62 1" />
      </material>
    </visual>
    <collision name="arm2_link6_collision0">
      <origin xyz="0 0 0" rpy="0 0 0" />
      <geometry>
        <cylinder radius="0.066000000000000003" length="0.13200000000000001" />
      </geometry>
    </collision>
    <collision name="arm2_link6_collision1">
      <origin xyz="0 0 0.028125000000000001" rpy="0 0 0" />
      <geometry>
        <cylinder radius="0.059999999999999998" length="0.056250000000000001" />
      </geometry>
    </collision>
  </link>
  <joint name="arm2_joint6" type="revolute">
    <origin xyz="0 0 0" rpy="1.5707963267948966 0 0" />
    <parent link="arm2_link5" />
    <child link="arm2_link6" />
    <axis xyz="0 0 1" />
    <limit lower="-4.6425758103049164" upper="4.6425758103049164" velocity="8" effort="21.300000000000001" />
  </joint>
  <link name="arm2_flange" />
  <joint name="arm2_flange_joint" type="fixed">
    <origin xyz="0 0 0.056250000000000001" rpy="0 0 0" />
    <parent link="arm2_link6" />
    <child link="arm2_flange" />
  </joint>
  <link name="arm2_ft_sensor">
    <inertial>
      <origin xyz="0 0 -0.017500000000000002" rpy="0 0 0" />
      <mass value="0.5" />
      <inertia ixx="0.00025104166666666672" ixy="0" ixz="0" iyy="0.00025104166666666672" iyz="0" izz="0.00040000000000000002" />
    </inertial>
    <visual name="arm2_ft_sensor_visual0">
      <origin xyz="0 0 -0.017500000000000002" rpy="0 0 0" />
      <geometry>
        <cylinder radius="0.040000000000000001" length="0.035000000000000003" />
      </geometry>
      <material name="black">
        <color rgba="0.1 0.1 0.1 1" />
      </material>
    </visual>
    <collision name="arm2_ft_sensor_collision0">
      <origin xyz="0 0 -0.017500000000000002" rpy="0 0 0" />
      <geometry>
        <cylinder radius="0.040000000000000001" length="0.035000000000000003" />
      </geometry>
    </collision>
  </link>
  <joint name="arm2_ft_sensor_joint" type="fixed">
    <origin xyz="0 0 0.035000000000000003" rpy="0 0 0" />
    <parent link="arm2_flange" />
    <child link="arm2_ft_sensor" />
  </joint>
  <link name="arm2_gripper">
    <inertial>
      <origin xyz="0 0 0.059999999999999998" rpy="0 0 0" />
      <mass value="0.80000000000000004" />
      <inertia ixx="0.0016266666666666669" ixy="0" ixz="0" iyy="0.0011999999999999999" iyz="0" izz="0.00090666666666666673" />
    </inertial>
    <visual name="arm2_gripper_visual0">
      <origin xyz="0 0 0.035999999999999997" rpy="0 0 0" />
      <geometry>
        <box size="0.059999999999999998 0.10000000000000001 0.071999999999999995" />
      </geometry>
      <material name="dark">
        <color rgba="0.25 0.25 0.28 1" />
      </material>
    </visual>
    <visual name="arm2_gripper_visual1">
      <origin xyz="0 0.042500000000000003 0.093600000000000003" rpy="0 0 0" />
      <geometry>
        <box size="0.059999999999999998 0.014999999999999999 0.053999999999999999" />
      </geometry>
      <material name="dark">
        <color rgba="0.25 0.25 0.28 1" />
      </material>
    </visual>
    <visual name="arm2_gripper_visual2">
      <origin xyz="0 -0.042500000000000003 0.093600000000000003" rpy="0 0 0" />
      <geometry>
        <box size="0.059999999999999998 0.014999999999999999 0.053999999999999999" />
      </geometry>
      <material name="dark">
        <color rgba="0.25 0.25 0.28 1" />
      </material>
    </visual>
    <collision name="arm2_gripper_collision0">
      <origin xyz="0 0 0.035999999999999997" rpy="0 0 0" />
      <geometry>
        <box size="0.059999999999999998 0.10000000000000001 0.071999999999999995" />
      </geometry>
    </collision>
    <collision name="arm2_gripper_collision1">
      <origin xyz="0 0.042500000000000003 0.093600000000000003" rpy="0 0 0" />
      <geometry>
        <box size="0.059999999999999998 0.014999999999999999 0.053999999999999999" />
      </geometry>
    </collision>
    <collision name="arm2_gripper_collision2">
      <origin xyz="0 -0.042500000000000003 0.093600000000000003" rpy="0 0 0" />
      <geometry>
        <box size="0.059999999999999998 0.014999999999999999 0.053999999999999999" />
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
      <inertia ixx="0.2416666666666667" ixy="0" ixz="0" iyy="0.26041666666666669" iyz="0" izz="0.085416666666666682" />
    </inertial>
    <visual name="object_visual0">
      <origin xyz="0 0 0" rpy="0 0 0" />
      <geometry>
        <box size="0.25 0.20000000000000001 0.5" />
      </geometry>
      <material name="wood">
        <color rgba="0.72 0.52 0.3 1" />
      </material>
    </visual>
    <collision name="object_collision0">
      <origin xyz="0 0 0" rpy="0 0 0" />
      <geometry>
        <box size="0.25 0.20000000000000001 0.5" />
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
    <origin xyz="0 0 -0.25" rpy="0 0 1.5707963267948966" />
    <parent link="object" />
    <child link="object_grasp1" />
  </joint>
  <link name="object_grasp2" />
  <joint name="object_grasp2_joint" type="fixed">
    <origin xyz="0 0 0.25" rpy="-3.1415926535897931 0 1.5707963267948966" />
    <parent link="object" />
    <child link="object_grasp2" />
  </joint>
</robot>
