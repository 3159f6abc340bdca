<?xml version="1.0"?>
<robot name="puma560">
  <link name="base_link">
    <inertial>
      <origin xyz="0 0 -0.29999999999999999" rpy="0 0 0" />
      <mass value="2" />
      <inertia ixx="0.059999999999999998" ixy="0" ixz="0" iyy="0.059999999999999998" iyz="0" izz="0.02" />
    </inertial>
    <visual name="base_link_visual0">
      <origin xyz="0 0 -0.050000000000000003" rpy="0 0 0" />
      <geometry>
        <cylinder radius="0.078" length="0.10000000000000001" />
      </geometry>
      <material name="dark">
        <color rgba="0.25 0.25 0.28 1" />
      </material>
    </visual>
    <collision name="base_link_collision0">
      <origin xyz="0 0 -0.050000000000000003" rpy="0 0 0" />
      <geometry>
        <cylinder radius="0.078" length="0.10000000000000001" />
      </geometry>
    </collision>
  </link>
  <link name="link1">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0" />
      <mass value="13" />
      <inertia ixx="0.4458333333333333" ixy="0" ixz="0" iyy="0.4458333333333333" iyz="0" izz="0.34999999999999998" />
    </inertial>
    <visual name="link1_visual0">
      <origin xyz="0 0 0" rpy="0 0 0" />
      <geometry>
        <cylinder radius="0.066000000000000003" length="0.13200000000000001" />
      </geometry>
      <material name="orange">
        <color rgba="0.95 0.55 0.1 1" />
      </material>
    </visual>
    <visual name="link1_visual1">
      <origin xyz="0 0.12175 0" rpy="-1.5707963267948966 0 0" />
      <geometry>
        <cylinder radius="0.059999999999999998" length="0.24349999999999999" />
      </geometry>
      <material name="orange">
        <color rgba="0.95 0.55 0.1 1" />
      </material>
    </visual>
    <collision name="link1_collision0">
      <origin xyz="0 0 0" rpy="0 0 0" />
      <geometry>
        <cylinder radius="0.066000000000000003" length="0.13200000000000001" />
      </geometry>
    </collision>
    <collision name="link1_collision1">
      <origin xyz="0 0.12175 0" rpy="-1.5707963267948966 0 0" />
      <geometry>
        <cylinder radius="0.059999999999999998" length="0.24349999999999999" />
      </geometry>
    </collision>
  </link>
  <joint name="joint1" type="revolute">
    <origin xyz="0 0 0" rpy="0 0 0" />
    <parent link="base_link" />
    <child link="link1" />
    <axis xyz="0 0 1" />
    <limit lower="-2.7925268031909272" upper="2.7925268031909272" velocity="5" effort="97.599999999999994" />
  </joint>
  <link name="link2">
    <inertial>
      <origin xyz="0.068000000000000005 0.0060000000000000001 -0.016" rpy="0 0 0" />
      <mass value="17.399999999999999" />
      <inertia ixx="0.13" ixy="0" ixz="0" iyy="0.52400000000000002" iyz="0" izz="0.53900000000000003" />
    </inertial>
    <visual name="link2_visual0">
      <origin xyz="0 0 0" rpy="0 0 0" />
      <geometry>
        <cylinder radius="0.066000000000000003" length="0.13200000000000001" />
      </geometry>
      <material name="grey">
        <color rgba="0.6 0.6 0.62 1" />
      </material>
    </visual>
    <visual name="link2_visual1">
      <origin xyz="0.21590000000000001 0 -0.046699999999999998" rpy="3.1415926535897931 1.3577742641839681 3.1415926535897931" />
      <geometry>
        <cylinder radius="0.059999999999999998" length="0.44178592100699632" />
      </geometry>
      <material name="grey">
        <color rgba="0.6 0.6 0.62 1" />
      </material>
    </visual>
    <collision name="link2_collision0">
      <origin xyz="0 0 0" rpy="0 0 0" />
      <geometry>
        <cylinder radius="0.066000000000000003" length="0.13200000000000001" />
      </geometry>
    </collision>
    <collision name="link2_collision1">
      <origin xyz="0.21590000000000001 0 -0.046699999999999998" rpy="3.1415926535897931 1.3577742641839681 3.1415926535897931" />
      <geometry>
        <cylinder radius="0.059999999999999998" length="0.44178592100699632" />
      </geometry>
    </collision>
  </link>
  <joint name="joint2" type="revolute">
    <origin xyz="0 0.24349999999999999 0" rpy="-1.5707963267948966 0 0" />
    <parent link="link1" />
    <child link="link2" />
    <axis xyz="0 0 1" />
    <limit lower="-3.9269908169872414" upper="0.78539816339744828" velocity="5" effort="186.40000000000001" />
  </joint>
  <link name="link3">
    <inertial>
      <origin xyz="0 -0.070000000000000007 0.014" rpy="0 0 0" />
      <mass value="4.7999999999999998" />
      <inertia ixx="0.066000000000000003" ixy="0" ixz="0" iyy="0.012500000000000001" iyz="0" izz="0.066000000000000003" />
    </inertial>
    <visual name="link3_visual0">
      <origin xyz="0 0 0" rpy="0 0 0" />
      <geometry>
        <cylinder radius="0.066000000000000003" length="0.13200000000000001" />
      </geometry>
      <material name="orange">
        <color rgba="0.95 0.55 0.1 1" />
      </material>
    </visual>
    <visual name="link3_visual1">
      <origin xyz="-0.010149999999999999 -0.21654999999999999 0" rpy="1.5707963267948966 -0.046837113113238862 -0.046837113113238855" />
      <geometry>
        <cylinder radius="0.059999999999999998" length="0.43357548362424736" />
      </geometry>
      <material name="orange">
        <color rgba="0.95 0.55 0.1 1" />
      </material>
    </visual>
    <collision name="link3_collision0">
      <origin xyz="0 0 0" rpy="0 0 0" />
      <geometry>
        <cylinder radius="0.066000000000000003" length="0.13200000000000001" />
      </geometry>
    </collision>
    <collision name="link3_collision1">
      <origin xyz="-0.010149999999999999 -0.21654999999999999 0" rpy="1.5707963267948966 -0.046837113113238862 -0.046837113113238855" />
      <geometry>
        <cylinder radius="0.059999999999999998" length="0.43357548362424736" />
      </geometry>
    </collision>
  </link>
  <joint name="joint3" type="revolute">
    <origin xyz="0.43180000000000002 0 -0.093399999999999997" rpy="0 0 0" />
    <parent link="link2" />
    <child link="link3" />
    <axis xyz="0 0 1" />
    <limit lower="-0.78539816339744828" upper="3.9269908169872414" velocity="5" effort="89.400000000000006" />
  </joint>
  <link name="link4">
    <inertial>
      <origin xyz="0 0 -0.019" rpy="0 0 0" />
      <mass value="0.81999999999999995" />
      <inertia ixx="0.0018" ixy="0" ixz="0" iyy="0.0018" iyz="0" izz="0.0012999999999999999" />
    </inertial>
    <visual name="link4_visual0">
      <origin xyz="0 0 0" rpy="0 0 0" />
      <geometry>
        <cylinder radius="0.066000000000000003" length="0.13200000000000001" />
      </geometry>
      <material name="grey">
        <color rgba="0.6 0.6 0.62 1" />
      </material>
    </visual>
    <collision name="link4_collision0">
      <origin xyz="0 0 0" rpy="0 0 0" />
      <geometry>
        <cylinder radius="0.066000000000000003" length="0.13200000000000001" />
      </geometry>
    </collision>
  </link>
  <joint name="joint4" type="revolute">
    <origin xyz="-0.020299999999999999 -0.43309999999999998 0" rpy="1.5707963267948966 0 0" />
    <parent link="link3" />
    <child link="link4" />
    <axis xyz="0 0 1" />
    <limit lower="-1.9198621771937625" upper="2.9670597283903604" velocity="8" effort="24.199999999999999" />
  </joint>
  <link name="link5">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0" />
      <mass value="0.34000000000000002" />
      <inertia ixx="0.00029999999999999997" ixy="0" ixz="0" iyy="0.00029999999999999997" iyz="0" izz="0.00040000000000000002" />
    </inertial>
    <visual name="link5_visual0">
      <origin xyz="0 0 0" rpy="0 0 0" />
      <geometry>
        <cylinder radius="0.066000000000000003" length="0.13200000000000001" />
      </geometry>
      <material name="orange">
        <color rgba="0.95 0.55 0.1 1" />
      </material>
    </visual>
    <collision name="link5_collision0">
      <origin xyz="0 0 0" rpy="0 0 0" />
      <geometry>
        <cylinder radius="0.066000000000000003" length="0.13200000000000001" />
      </geometry>
    </collision>
  </link>
  <joint name="joint5" type="revolute">
    <origin xyz="0 0 0" rpy="-1.5707963267948966 0 0" />
    <parent link="link4" />
    <child link="link5" />
    <axis xyz="0 0 1" />
    <limit lower="-1.7453292519943295" upper="1.7453292519943295" velocity="8" effort="20.100000000000001" />
  </joint>
  <link name="link6">
    <inertial>
      <origin xyz="0 0 0.032000000000000001" rpy="0 0 0" />
      <mass value="0.089999999999999997" />
      <inertia ixx="0.00014999999999999999" ixy="0" ixz="0" iyy="0.00014999999999999999" iyz="0" izz="4.0000000000000003e-05" />
    </inertial>
    <visual name="link6_visual0">
      <origin xyz="0 0 0" rpy="0 0 0" />
      <geometry>
        <cylinder radius="0.066000000000000003" length="0.13200000000000001" />
      </geometry>
      <material name="grey">
        <color rgba="0.6 0.6 0.62 1" />
      </material>
    </visual>
    <visual name="link6_visual1">
      <origin xyz="0 0 0.028125000000000001" rpy="0 0 0" />
      <geometry>
        <cylinder radius="0.059999999999999998" length="0.056250000000000001" />
      </geometry>
      <material name="grey">
        <color rgba="0.6 0.6 0.62 1" />
      </material>
    </visual>
    <collision name="link6_collision0">
      <origin xyz="0 0 0" rpy="0 0 0" />
      <geometry>
        <cylinder radius="0.066000000000000003" length="0.13200000000000001" />
      </geometry>
    </collision>
    <collision name="link6_collision1">
      <origin xyz="0 0 0.028125000000000001" rpy="0 0 0" />
      <geometry>
        <cylinder radius="0.059999999999999998" length="0.056250000000000001" />
      </geometry>
    </collision>
  </link>
  <joint name="joint6" type="revolute">
    <origin xyz="0 0 0" rpy="1.5707963267948966 0 0" />
    <parent link="link5" />
    <child link="link6" />
    <axis xyz="0 0 1" />
    <limit lower="-4.6425758103049164" upper="4.6425758103049164" velocity="8" effort="21.300000000000001" />
  </joint>
  <link name="flange" />
  <joint name="flange_joint" type="fixed">
    <origin xyz="0 0 0.056250000000000001" rpy="0 0 0" />
    <parent link="link6" />
    <child link="flange" />
  </joint>
</robot>
