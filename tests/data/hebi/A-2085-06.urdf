<?xml version="1.0"?>
<!-- written by tools/make_hebi_urdf.py from HebiRobotics/hebi_description's published numbers -->
<robot name="A-2085-06">
  <link name="base_link" />
  <joint name="base_joint" type="fixed">
    <origin xyz="0 0 0" rpy="0 0 0" />
    <parent link="base_link" />
    <child link="J1_base/INPUT_INTERFACE" />
  </joint>
  <link name="J1_base/INPUT_INTERFACE">
    <visual>
      <origin xyz="0.0 0.0 0.0" rpy="0.0 0.0 0.0" />
      <geometry>
        <mesh filename="package://hebi_description/meshes/X8.stl" scale="0.001 0.001 0.001" />
      </geometry>
    </visual>
    <collision>
      <origin xyz="0.0 0.0 0.0" rpy="0.0 0.0 0.0" />
      <geometry>
        <mesh filename="package://hebi_description/meshes/X8.stl" scale="0.001 0.001 0.001" />
      </geometry>
    </collision>
    <inertial>
      <origin xyz="-0.0145 -0.0031 0.0242" rpy="0.0 0.0 0.0" />
      <mass value="0.48" />
      <inertia ixx="0.000246" ixy="4.44e-05" ixz="2.66e-05" iyy="0.00038" iyz="4.22e-06" izz="0.000463" />
    </inertial>
  </link>
  <joint name="J1_base" type="continuous">
    <parent link="J1_base/INPUT_INTERFACE" />
    <child link="shoulder_bracket/INPUT_INTERFACE" />
    <origin xyz="0.0 0.0 0.045" rpy="0.0 0.0 0.0" />
    <axis xyz="0 0 1" />
    <limit effort="20.0" velocity="3.142" />
    <dynamics damping="0.5" friction="0.5" />
  </joint>
  <link name="shoulder_bracket/INPUT_INTERFACE">
    <visual>
      <origin xyz="0.0 0.0 0.005" rpy="1.5707963267948966 0.0 1.5707963267948966" />
      <geometry>
        <mesh filename="package://hebi_description/meshes/PM-2149-01.stl" scale="0.001 0.001 0.001" />
      </geometry>
    </visual>
    <collision>
      <origin xyz="0.0 0.0 0.005" rpy="1.5707963267948966 0.0 1.5707963267948966" />
      <geometry>
        <mesh filename="package://hebi_description/meshes/PM-2149-01.stl" scale="0.001 0.001 0.001" />
      </geometry>
    </collision>
    <visual>
      <origin xyz="0.0 -0.03 0.04" rpy="1.5707963267948966 0.0 0.0" />
      <geometry>
        <mesh filename="package://hebi_description/meshes/PM-2150-01R.stl" scale="0.001 0.001 0.001" />
      </geometry>
    </visual>
    <collision>
      <origin xyz="0.0 -0.03 0.04" rpy="1.5707963267948966 0.0 0.0" />
      <geometry>
        <mesh filename="package://hebi_description/meshes/PM-2150-01R.stl" scale="0.001 0.001 0.001" />
      </geometry>
    </collision>
    <inertial>
      <origin xyz="0.0 -0.01875 0.0275" rpy="0.0 0.0 0.0" />
      <mass value="0.215" />
      <inertia ixx="0.00030960000000000004" ixy="0.0" ixz="0.0" iyy="0.00030960000000000004" iyz="0.0" izz="0.00030960000000000004" />
    </inertial>
  </link>
  <joint name="shoulder_bracket/OUTPUT_INTERFACE" type="fixed">
    <parent link="shoulder_bracket/INPUT_INTERFACE" />
    <child link="J2_shoulder/INPUT_INTERFACE" />
    <origin xyz="0.0 -0.0375 0.055" rpy="1.5707963267948966 0.0 0.0" />
  </joint>
  <link name="J2_shoulder/INPUT_INTERFACE">
    <visual>
      <origin xyz="0.0 0.0 0.0" rpy="0.0 0.0 0.0" />
      <geometry>
        <mesh filename="package://hebi_description/meshes/X8.stl" scale="0.001 0.001 0.001" />
      </geometry>
    </visual>
    <collision>
      <origin xyz="0.0 0.0 0.0" rpy="0.0 0.0 0.0" />
      <geometry>
        <mesh filename="package://hebi_description/meshes/X8.stl" scale="0.001 0.001 0.001" />
      </geometry>
    </collision>
    <inertial>
      <origin xyz="-0.0145 -0.0031 0.0242" rpy="0.0 0.0 0.0" />
      <mass value="0.5" />
      <inertia ixx="0.000246" ixy="4.44e-05" ixz="2.66e-05" iyy="0.00038" iyz="4.22e-06" izz="0.000463" />
    </inertial>
  </link>
  <joint name="J2_shoulder" type="continuous">
    <parent link="J2_shoulder/INPUT_INTERFACE" />
    <child link="shoulder_elbow/INPUT_INTERFACE" />
    <origin xyz="0.0 0.0 0.045" rpy="0.0 0.0 0.0" />
    <axis xyz="0 0 1" />
    <limit effort="38.0" velocity="1.571" />
    <dynamics damping="0.5" friction="0.5" />
  </joint>
  <link name="shoulder_elbow/INPUT_INTERFACE">
    <visual>
      <origin xyz="0.0 0.0 0.0" rpy="0.0 0.0 0.0" />
      <geometry>
        <mesh filename="package://hebi_description/meshes/A-2038-02.stl" scale="0.001 0.001 0.001" />
      </geometry>
    </visual>
    <collision>
      <origin xyz="0.0 0.0 0.0" rpy="0.0 0.0 0.0" />
      <geometry>
        <mesh filename="package://hebi_description/meshes/A-2038-02.stl" scale="0.001 0.001 0.001" />
      </geometry>
    </collision>
    <visual>
      <origin xyz="0.1625 0.0 0.02" rpy="0.0 1.57075 0.0" />
      <geometry>
        <cylinder length="0.29960000000000003" radius="0.016" />
      </geometry>
    </visual>
    <collision>
      <origin xyz="0.1625 0.0 0.02" rpy="0.0 1.57075 0.0" />
      <geometry>
        <cylinder length="0.29960000000000003" radius="0.016" />
      </geometry>
    </collision>
    <visual>
      <origin xyz="0.325 -2.4492935982947064e-18 0.0" rpy="-3.141592653589793 0.0 0.0" />
      <geometry>
        <mesh filename="package://hebi_description/meshes/A-2039-02.stl" scale="0.001 0.001 0.001" />
      </geometry>
    </visual>
    <collision>
      <origin xyz="0.325 -2.4492935982947064e-18 0.0" rpy="-3.141592653589793 0.0 0.0" />
      <geometry>
        <mesh filename="package://hebi_description/meshes/A-2039-02.stl" scale="0.001 0.001 0.001" />
      </geometry>
    </collision>
    <inertial>
      <origin xyz="0.1625 0.0 0.02" rpy="0.0 0.0 0.0" />
      <mass value="0.402" />
      <inertia ixx="8.04e-05" ixy="0.0" ixz="0.0" iyy="0.003618837500000001" iyz="0.0" izz="0.003618837500000001" />
    </inertial>
  </link>
  <joint name="shoulder_elbow/OUTPUT_JOINT" type="fixed">
    <parent link="shoulder_elbow/INPUT_INTERFACE" />
    <child link="J3_elbow/INPUT_INTERFACE" />
    <origin xyz="0.325 -2.4492935982947064e-18 0.0" rpy="3.141592653589793 0.0 0.0" />
  </joint>
  <link name="J3_elbow/INPUT_INTERFACE">
    <visual>
      <origin xyz="0.0 0.0 0.0" rpy="0.0 0.0 0.0" />
      <geometry>
        <mesh filename="package://hebi_description/meshes/X8.stl" scale="0.001 0.001 0.001" />
      </geometry>
    </visual>
    <collision>
      <origin xyz="0.0 0.0 0.0" rpy="0.0 0.0 0.0" />
      <geometry>
        <mesh filename="package://hebi_description/meshes/X8.stl" scale="0.001 0.001 0.001" />
      </geometry>
    </collision>
    <inertial>
      <origin xyz="-0.0145 -0.0031 0.0242" rpy="0.0 0.0 0.0" />
      <mass value="0.48" />
      <inertia ixx="0.000246" ixy="4.44e-05" ixz="2.66e-05" iyy="0.00038" iyz="4.22e-06" izz="0.000463" />
    </inertial>
  </link>
  <joint name="J3_elbow" type="continuous">
    <parent link="J3_elbow/INPUT_INTERFACE" />
    <child link="elbow_wrist1/INPUT_INTERFACE" />
    <origin xyz="0.0 0.0 0.045" rpy="0.0 0.0 0.0" />
    <axis xyz="0 0 1" />
    <limit effort="20.0" velocity="3.142" />
    <dynamics damping="0.5" friction="0.5" />
  </joint>
  <link name="elbow_wrist1/INPUT_INTERFACE">
    <visual>
      <origin xyz="0.0 0.0 0.0" rpy="0.0 0.0 0.0" />
      <geometry>
        <mesh filename="package://hebi_description/meshes/A-2038-02.stl" scale="0.001 0.001 0.001" />
      </geometry>
    </visual>
    <collision>
      <origin xyz="0.0 0.0 0.0" rpy="0.0 0.0 0.0" />
      <geometry>
        <mesh filename="package://hebi_description/meshes/A-2038-02.stl" scale="0.001 0.001 0.001" />
      </geometry>
    </collision>
    <visual>
      <origin xyz="0.1625 0.0 0.02" rpy="0.0 1.57075 0.0" />
      <geometry>
        <cylinder length="0.29960000000000003" radius="0.016" />
      </geometry>
    </visual>
    <collision>
      <origin xyz="0.1625 0.0 0.02" rpy="0.0 1.57075 0.0" />
      <geometry>
        <cylinder length="0.29960000000000003" radius="0.016" />
      </geometry>
    </collision>
    <visual>
      <origin xyz="0.325 -2.4492935982947064e-18 0.0" rpy="-3.141592653589793 0.0 0.0" />
      <geometry>
        <mesh filename="package://hebi_description/meshes/A-2039-02.stl" scale="0.001 0.001 0.001" />
      </geometry>
    </visual>
    <collision>
      <origin xyz="0.325 -2.4492935982947064e-18 0.0" rpy="-3.141592653589793 0.0 0.0" />
      <geometry>
        <mesh filename="package://hebi_description/meshes/A-2039-02.stl" scale="0.001 0.001 0.001" />
      </geometry>
    </collision>
    <inertial>
      <origin xyz="0.1625 0.0 0.02" rpy="0.0 0.0 0.0" />
      <mass value="0.402" />
      <inertia ixx="8.04e-05" ixy="0.0" ixz="0.0" iyy="0.003618837500000001" iyz="0.0" izz="0.003618837500000001" />
    </inertial>
  </link>
  <joint name="elbow_wrist1/OUTPUT_JOINT" type="fixed">
    <parent link="elbow_wrist1/INPUT_INTERFACE" />
    <child link="J4_wrist1/INPUT_INTERFACE" />
    <origin xyz="0.325 -2.4492935982947064e-18 0.0" rpy="3.141592653589793 0.0 0.0" />
  </joint>
  <link name="J4_wrist1/INPUT_INTERFACE">
    <visual>
      <origin xyz="0.0 0.0 0.0" rpy="0.0 0.0 0.0" />
      <geometry>
        <mesh filename="package://hebi_description/meshes/X5.stl" scale="0.001 0.001 0.001" />
      </geometry>
    </visual>
    <collision>
      <origin xyz="0.0 0.0 0.0" rpy="0.0 0.0 0.0" />
      <geometry>
        <mesh filename="package://hebi_description/meshes/X5.stl" scale="0.001 0.001 0.001" />
      </geometry>
    </collision>
    <inertial>
      <origin xyz="-0.0142 -0.0031 0.0165" rpy="0.0 0.0 0.0" />
      <mass value="0.315" />
      <inertia ixx="0.00015" ixy="3.41e-05" ixz="1.18e-05" iyy="0.000255" iyz="2.29e-06" izz="0.00035" />
    </inertial>
  </link>
  <joint name="J4_wrist1" type="continuous">
    <parent link="J4_wrist1/INPUT_INTERFACE" />
    <child link="wrist2_bracket/INPUT_INTERFACE" />
    <origin xyz="0.0 0.0 0.031" rpy="0.0 0.0 0.0" />
    <axis xyz="0 0 1" />
    <limit effort="2.5" velocity="9.425" />
    <dynamics damping="0.1" friction="0.1" />
  </joint>
  <link name="wrist2_bracket/INPUT_INTERFACE">
    <visual>
      <origin xyz="0.0 0.0 0.0" rpy="1.5707963267948966 0.0 -1.5707963267948966" />
      <geometry>
        <mesh filename="package://hebi_description/meshes/PM-2132-01R.stl" scale="0.001 0.001 0.001" />
      </geometry>
    </visual>
    <collision>
      <origin xyz="0.0 0.0 0.0" rpy="1.5707963267948966 0.0 -1.5707963267948966" />
      <geometry>
        <mesh filename="package://hebi_description/meshes/PM-2132-01R.stl" scale="0.001 0.001 0.001" />
      </geometry>
    </collision>
    <inertial>
      <origin xyz="0.0 -0.0215 0.02" rpy="0.0 0.0 0.0" />
      <mass value="0.1" />
      <inertia ixx="0.000144" ixy="0.0" ixz="0.0" iyy="0.000144" iyz="0.0" izz="0.000144" />
    </inertial>
  </link>
  <joint name="wrist2_bracket/OUTPUT_INTERFACE" type="fixed">
    <parent link="wrist2_bracket/INPUT_INTERFACE" />
    <child link="J5_wrist2/INPUT_INTERFACE" />
    <origin xyz="0.0 -0.043 0.04" rpy="1.5707963267948966 0.0 0.0" />
  </joint>
  <link name="J5_wrist2/INPUT_INTERFACE">
    <visual>
      <origin xyz="0.0 0.0 0.0" rpy="0.0 0.0 0.0" />
      <geometry>
        <mesh filename="package://hebi_description/meshes/X5.stl" scale="0.001 0.001 0.001" />
      </geometry>
    </visual>
    <collision>
      <origin xyz="0.0 0.0 0.0" rpy="0.0 0.0 0.0" />
      <geometry>
        <mesh filename="package://hebi_description/meshes/X5.stl" scale="0.001 0.001 0.001" />
      </geometry>
    </collision>
    <inertial>
      <origin xyz="-0.0142 -0.0031 0.0165" rpy="0.0 0.0 0.0" />
      <mass value="0.315" />
      <inertia ixx="0.00015" ixy="3.41e-05" ixz="1.18e-05" iyy="0.000255" iyz="2.29e-06" izz="0.00035" />
    </inertial>
  </link>
  <joint name="J5_wrist2" type="continuous">
    <parent link="J5_wrist2/INPUT_INTERFACE" />
    <child link="wrist3_bracket/INPUT_INTERFACE" />
    <origin xyz="0.0 0.0 0.031" rpy="0.0 0.0 0.0" />
    <axis xyz="0 0 1" />
    <limit effort="2.5" velocity="9.425" />
    <dynamics damping="0.1" friction="0.1" />
  </joint>
  <link name="wrist3_bracket/INPUT_INTERFACE">
    <visual>
      <origin xyz="0.0 0.0 0.0" rpy="1.5707963267948966 0.0 -1.5707963267948966" />
      <geometry>
        <mesh filename="package://hebi_description/meshes/PM-2132-01R.stl" scale="0.001 0.001 0.001" />
      </geometry>
    </visual>
    <collision>
      <origin xyz="0.0 0.0 0.0" rpy="1.5707963267948966 0.0 -1.5707963267948966" />
      <geometry>
        <mesh filename="package://hebi_description/meshes/PM-2132-01R.stl" scale="0.001 0.001 0.001" />
      </geometry>
    </collision>
    <inertial>
      <origin xyz="0.0 -0.0215 0.02" rpy="0.0 0.0 0.0" />
      <mass value="0.1" />
      <inertia ixx="0.000144" ixy="0.0" ixz="0.0" iyy="0.000144" iyz="0.0" izz="0.000144" />
    </inertial>
  </link>
  <joint name="wrist3_bracket/OUTPUT_INTERFACE" type="fixed">
    <parent link="wrist3_bracket/INPUT_INTERFACE" />
    <child link="J6_wrist3/INPUT_INTERFACE" />
    <origin xyz="0.0 -0.043 0.04" rpy="1.5707963267948966 0.0 0.0" />
  </joint>
  <link name="J6_wrist3/INPUT_INTERFACE">
    <visual>
      <origin xyz="0.0 0.0 0.0" rpy="0.0 0.0 0.0" />
      <geometry>
        <mesh filename="package://hebi_description/meshes/X5.stl" scale="0.001 0.001 0.001" />
      </geometry>
    </visual>
    <collision>
      <origin xyz="0.0 0.0 0.0" rpy="0.0 0.0 0.0" />
      <geometry>
        <mesh filename="package://hebi_description/meshes/X5.stl" scale="0.001 0.001 0.001" />
      </geometry>
    </collision>
    <inertial>
      <origin xyz="-0.0142 -0.0031 0.0165" rpy="0.0 0.0 0.0" />
      <mass value="0.315" />
      <inertia ixx="0.00015" ixy="3.41e-05" ixz="1.18e-05" iyy="0.000255" iyz="2.29e-06" izz="0.00035" />
    </inertial>
  </link>
  <joint name="J6_wrist3" type="continuous">
    <parent link="J6_wrist3/INPUT_INTERFACE" />
    <child link="end_effector/INPUT_INTERFACE" />
    <origin xyz="0.0 0.0 0.031" rpy="0.0 0.0 0.0" />
    <axis xyz="0 0 1" />
    <limit effort="2.5" velocity="9.425" />
    <dynamics damping="0.1" friction="0.1" />
  </joint>
  <link name="end_effector/INPUT_INTERFACE" />
</robot>
