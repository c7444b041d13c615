<?xml version="1.0"?>
<!-- MADAR: omnidirectional base, T-shaped torso, two UR5 arms (DH link frames) with Allegro hands.
     Frames, geometry and limits are described in docs/madar.md. Collision geometry only. -->
<robot name="madar">
  <link name="world"/>
  <joint name="base_x_joint" type="prismatic">
    <parent link="world"/>
    <child link="base_x_link"/>
    <origin xyz="0.0 0.0 0.0" rpy="0.0 0.0 0.0"/>
    <axis xyz="1.0 0.0 0.0"/>
    <limit lower="-5.0" upper="5.0" velocity="1.0" effort="1000.0"/>
  </joint>
  <link name="base_x_link"/>
  <joint name="base_y_joint" type="prismatic">
    <parent link="base_x_link"/>
    <child link="base_y_link"/>
    <origin xyz="0.0 0.0 0.0" rpy="0.0 0.0 0.0"/>
    <axis xyz="0.0 1.0 0.0"/>
    <limit lower="-5.0" upper="5.0" velocity="1.0" effort="1000.0"/>
  </joint>
  <link name="base_y_link"/>
  <joint name="base_yaw_joint" type="continuous">
    <parent link="base_y_link"/>
    <child link="base_link"/>
    <origin xyz="0.0 0.0 0.0" rpy="0.0 0.0 0.0"/>
    <axis xyz="0.0 0.0 1.0"/>
    <limit velocity="1.0" effort="500.0"/>
  </joint>
  <!-- Floor at the base centre; x forward, y left, z up. -->
  <link name="base_link"/>
  <joint name="body_joint" type="fixed">
    <parent link="base_link"/>
    <child link="body_link"/>
    <origin xyz="0.0 0.0 0.0" rpy="0.0 0.0 0.0"/>
  </joint>
  <!-- Round omnidirectional base, 0.72 m diameter, floor to 0.45 m: wheels, drives, batteries and controllers inside. -->
  <link name="body_link">
    <collision>
      <origin xyz="0.0 0.0 0.225" rpy="0.0 0.0 0.0"/>
      <geometry><cylinder radius="0.36" length="0.45"/></geometry>
    </collision>
  </link>
  <joint name="torso_joint" type="fixed">
    <parent link="body_link"/>
    <child link="torso_link"/>
    <origin xyz="0.0 0.0 0.0" rpy="0.0 0.0 0.0"/>
  </joint>
  <!-- T-shaped torso: column, cross bar and the two 45 degree arm mounting plates. -->
  <link name="torso_link">
    <collision>
      <origin xyz="0.0 0.0 0.82" rpy="0.0 0.0 0.0"/>
      <geometry><box size="0.14 0.14 0.74"/></geometry>
    </collision>
    <collision>
      <origin xyz="0.0 0.0 1.26" rpy="0.0 0.0 0.0"/>
      <geometry><box size="0.14 0.38 0.14000000000000012"/></geometry>
    </collision>
    <collision>
      <origin xyz="0.0 0.2276091847198287 1.2419608152801713" rpy="2.5261129449194057 -0.523598775598299 2.5261129449194057"/>
      <geometry><box size="0.155 0.155 0.03"/></geometry>
    </collision>
    <collision>
      <origin xyz="0.0 -0.2276091847198287 1.2419608152801713" rpy="2.5261129449194057 0.5235987755982989 0.6154797086703874"/>
      <geometry><box size="0.155 0.155 0.03"/></geometry>
    </collision>
  </link>
  <joint name="left_arm_mount_joint" type="fixed">
    <parent link="torso_link"/>
    <child link="left_arm_base_link"/>
    <origin xyz="0.0 0.23963 1.22994" rpy="2.5261129449194057 -0.523598775598299 2.5261129449194057"/>
  </joint>
  <link name="left_arm_base_link">
    <collision>
      <origin xyz="0.0 0.0 0.0225" rpy="0.0 0.0 -3.141592653589793"/>
      <geometry><cylinder radius="0.075" length="0.045"/></geometry>
    </collision>
  </link>
  <joint name="left_shoulder_pan_joint" type="revolute">
    <parent link="left_arm_base_link"/>
    <child link="left_shoulder_link"/>
    <origin xyz="0.0 0.0 0.0" rpy="0.0 0.0 0.0"/>
    <axis xyz="0.0 0.0 1.0"/>
    <limit lower="-6.283185307179586" upper="6.283185307179586" velocity="3.15" effort="150.0"/>
  </joint>
  <link name="left_shoulder_link">
    <collision>
      <origin xyz="0.0 0.0 0.097159" rpy="0.0 0.0 -3.141592653589793"/>
      <geometry><cylinder radius="0.06" length="0.104"/></geometry>
    </collision>
    <collision>
      <origin xyz="0.0 -0.0075 0.089159" rpy="-1.5707963267948966 0.0 -3.141592653589793"/>
      <geometry><cylinder radius="0.06" length="0.135"/></geometry>
    </collision>
  </link>
  <joint name="left_shoulder_lift_joint" type="revolute">
    <parent link="left_shoulder_link"/>
    <child link="left_upper_arm_link"/>
    <origin xyz="0.0 0.0 0.089159" rpy="1.5707963267948966 0.0 0.0"/>
    <axis xyz="0.0 0.0 1.0"/>
    <limit lower="-6.283185307179586" upper="6.283185307179586" velocity="3.15" effort="150.0"/>
  </joint>
  <link name="left_upper_arm_link">
    <collision>
      <origin xyz="-0.2125 0.0 0.13584999999999994" rpy="1.5707963267948966 0.0 -1.5707963267948966"/>
      <geometry><cylinder radius="0.054" length="0.425"/></geometry>
    </collision>
    <collision>
      <origin xyz="0.0 0.0 0.13584999999999994" rpy="1.5707963267948966 0.0 -1.5707963267948966"/>
      <geometry><box size="0.12 0.1 0.12"/></geometry>
    </collision>
    <collision>
      <origin xyz="-0.42500000000000004 0.0 0.12584999999999996" rpy="1.5707963267948966 0.0 -1.5707963267948966"/>
      <geometry><box size="0.12 0.12 0.12"/></geometry>
    </collision>
  </link>
  <joint name="left_elbow_joint" type="revolute">
    <parent link="left_upper_arm_link"/>
    <child link="left_forearm_link"/>
    <origin xyz="-0.425 0.0 0.0" rpy="0.0 0.0 0.0"/>
    <axis xyz="0.0 0.0 1.0"/>
    <limit lower="-6.283185307179586" upper="6.283185307179586" velocity="3.15" effort="150.0"/>
  </joint>
  <link name="left_forearm_link">
    <collision>
      <origin xyz="-0.17362500000000006 0.0 0.01615000000000006" rpy="1.5707963267948966 0.0 -1.5707963267948968"/>
      <geometry><cylinder radius="0.045" length="0.34725"/></geometry>
    </collision>
    <collision>
      <origin xyz="0.0 0.0 0.01615000000000004" rpy="1.5707963267948966 0.0 -1.5707963267948968"/>
      <geometry><box size="0.11 0.1 0.11"/></geometry>
    </collision>
  </link>
  <joint name="left_wrist_1_joint" type="revolute">
    <parent link="left_forearm_link"/>
    <child link="left_wrist_1_link"/>
    <origin xyz="-0.39225 0.0 0.0" rpy="0.0 0.0 0.0"/>
    <axis xyz="0.0 0.0 1.0"/>
    <limit lower="-6.283185307179586" upper="6.283185307179586" velocity="3.15" effort="28.0"/>
  </joint>
  <link name="left_wrist_1_link">
    <collision>
      <origin xyz="0.0 0.0 0.016150000000000136" rpy="0.0 0.0 0.0"/>
      <geometry><cylinder radius="0.045" length="0.1"/></geometry>
    </collision>
    <collision>
      <origin xyz="0.0 -0.0025000000000000022 0.10915000000000014" rpy="1.5707963267948966 0.0 0.0"/>
      <geometry><cylinder radius="0.045" length="0.095"/></geometry>
    </collision>
  </link>
  <joint name="left_wrist_2_joint" type="revolute">
    <parent link="left_wrist_1_link"/>
    <child link="left_wrist_2_link"/>
    <origin xyz="0.0 0.0 0.10915" rpy="1.5707963267948966 0.0 0.0"/>
    <axis xyz="0.0 0.0 1.0"/>
    <limit lower="-6.283185307179586" upper="6.283185307179586" velocity="3.15" effort="28.0"/>
  </joint>
  <link name="left_wrist_2_link">
    <collision>
      <origin xyz="0.0 0.012499999999999893 0.09464999999999998" rpy="-1.5707963267948966 0.0 0.0"/>
      <geometry><cylinder radius="0.045" length="0.115"/></geometry>
    </collision>
  </link>
  <joint name="left_wrist_3_joint" type="revolute">
    <parent link="left_wrist_2_link"/>
    <child link="left_wrist_3_link"/>
    <origin xyz="0.0 0.0 0.09465" rpy="-1.5707963267948966 0.0 0.0"/>
    <axis xyz="0.0 0.0 1.0"/>
    <limit lower="-6.283185307179586" upper="6.283185307179586" velocity="3.15" effort="28.0"/>
  </joint>
  <link name="left_wrist_3_link">
    <collision>
      <origin xyz="0.0 0.0 0.07614999999999995" rpy="0.0 0.0 0.0"/>
      <geometry><cylinder radius="0.04" length="0.012299999999999991"/></geometry>
    </collision>
  </link>
  <joint name="left_flange_joint" type="fixed">
    <parent link="left_wrist_3_link"/>
    <child link="left_flange"/>
    <origin xyz="0.0 0.0 0.0823" rpy="0.0 0.0 0.0"/>
  </joint>
  <link name="left_flange">
    <collision>
      <origin xyz="0.0 0.0 0.01" rpy="0.0 0.0 0.0"/>
      <geometry><cylinder radius="0.04" length="0.02"/></geometry>
    </collision>
  </link>
  <joint name="left_hand_mount_joint" type="fixed">
    <parent link="left_flange"/>
    <child link="left_palm_link"/>
    <origin xyz="0.0 0.0 0.115" rpy="0.0 0.0 0.0"/>
  </joint>
  <link name="left_palm_link">
    <collision>
      <origin xyz="-0.0093 0.0 -0.0475" rpy="0.0 0.0 0.0"/>
      <geometry><box size="0.0408 0.113 0.095"/></geometry>
    </collision>
  </link>
  <joint name="left_index_0_joint" type="revolute">
    <parent link="left_palm_link"/>
    <child link="left_index_0_link"/>
    <origin xyz="0.0 -0.0435 -0.001542" rpy="0.08726646259971647 0.0 0.0"/>
    <axis xyz="0.0 0.0 -1.0"/>
    <limit lower="-0.47" upper="0.47" velocity="3.0" effort="0.7"/>
  </joint>
  <link name="left_index_0_link">
    <collision>
      <origin xyz="0.0 0.0 0.0082" rpy="0.0 0.0 0.0"/>
      <geometry><cylinder radius="0.014" length="0.0164"/></geometry>
    </collision>
  </link>
  <joint name="left_index_1_joint" type="revolute">
    <parent link="left_index_0_link"/>
    <child link="left_index_1_link"/>
    <origin xyz="0.0 0.0 0.0164" rpy="0.0 0.0 0.0"/>
    <axis xyz="0.0 1.0 0.0"/>
    <limit lower="-0.196" upper="1.61" velocity="3.0" effort="0.7"/>
  </joint>
  <link name="left_index_1_link">
    <collision>
      <origin xyz="0.0 0.0 0.027" rpy="0.0 0.0 0.0"/>
      <geometry><cylinder radius="0.014" length="0.054"/></geometry>
    </collision>
  </link>
  <joint name="left_index_2_joint" type="revolute">
    <parent link="left_index_1_link"/>
    <child link="left_index_2_link"/>
    <origin xyz="0.0 0.0 0.054" rpy="0.0 0.0 0.0"/>
    <axis xyz="0.0 1.0 0.0"/>
    <limit lower="-0.174" upper="1.709" velocity="3.0" effort="0.7"/>
  </joint>
  <link name="left_index_2_link">
    <collision>
      <origin xyz="0.0 0.0 0.0192" rpy="0.0 0.0 0.0"/>
      <geometry><cylinder radius="0.014" length="0.0384"/></geometry>
    </collision>
  </link>
  <joint name="left_index_3_joint" type="revolute">
    <parent link="left_index_2_link"/>
    <child link="left_index_3_link"/>
    <origin xyz="0.0 0.0 0.0384" rpy="0.0 0.0 0.0"/>
    <axis xyz="0.0 1.0 0.0"/>
    <limit lower="-0.227" upper="1.618" velocity="3.0" effort="0.7"/>
  </joint>
  <link name="left_index_3_link">
    <collision>
      <origin xyz="0.0 0.0 0.01335" rpy="0.0 0.0 0.0"/>
      <geometry><cylinder radius="0.014" length="0.0267"/></geometry>
    </collision>
  </link>
  <joint name="left_index_tip_joint" type="fixed">
    <parent link="left_index_3_link"/>
    <child link="left_index_tip_link"/>
    <origin xyz="0.0 0.0 0.0267" rpy="0.0 0.0 0.0"/>
  </joint>
  <link name="left_index_tip_link">
    <collision>
      <origin xyz="0.0 0.0 0.0" rpy="0.0 0.0 0.0"/>
      <geometry><sphere radius="0.012"/></geometry>
    </collision>
  </link>
  <joint name="left_middle_0_joint" type="revolute">
    <parent link="left_palm_link"/>
    <child link="left_middle_0_link"/>
    <origin xyz="0.0 0.0 0.0007" rpy="0.0 0.0 0.0"/>
    <axis xyz="0.0 0.0 -1.0"/>
    <limit lower="-0.47" upper="0.47" velocity="3.0" effort="0.7"/>
  </joint>
  <link name="left_middle_0_link">
    <collision>
      <origin xyz="0.0 0.0 0.0082" rpy="0.0 0.0 0.0"/>
      <geometry><cylinder radius="0.014" length="0.0164"/></geometry>
    </collision>
  </link>
  <joint name="left_middle_1_joint" type="revolute">
    <parent link="left_middle_0_link"/>
    <child link="left_middle_1_link"/>
    <origin xyz="0.0 0.0 0.0164" rpy="0.0 0.0 0.0"/>
    <axis xyz="0.0 1.0 0.0"/>
    <limit lower="-0.196" upper="1.61" velocity="3.0" effort="0.7"/>
  </joint>
  <link name="left_middle_1_link">
    <collision>
      <origin xyz="0.0 0.0 0.027" rpy="0.0 0.0 0.0"/>
      <geometry><cylinder radius="0.014" length="0.054"/></geometry>
    </collision>
  </link>
  <joint name="left_middle_2_joint" type="revolute">
    <parent link="left_middle_1_link"/>
    <child link="left_middle_2_link"/>
    <origin xyz="0.0 0.0 0.054" rpy="0.0 0.0 0.0"/>
    <axis xyz="0.0 1.0 0.0"/>
    <limit lower="-0.174" upper="1.709" velocity="3.0" effort="0.7"/>
  </joint>
  <link name="left_middle_2_link">
    <collision>
      <origin xyz="0.0 0.0 0.0192" rpy="0.0 0.0 0.0"/>
      <geometry><cylinder radius="0.014" length="0.0384"/></geometry>
    </collision>
  </link>
  <joint name="left_middle_3_joint" type="revolute">
    <parent link="left_middle_2_link"/>
    <child link="left_middle_3_link"/>
    <origin xyz="0.0 0.0 0.0384" rpy="0.0 0.0 0.0"/>
    <axis xyz="0.0 1.0 0.0"/>
    <limit lower="-0.227" upper="1.618" velocity="3.0" effort="0.7"/>
  </joint>
  <link name="left_middle_3_link">
    <collision>
      <origin xyz="0.0 0.0 0.01335" rpy="0.0 0.0 0.0"/>
      <geometry><cylinder radius="0.014" length="0.0267"/></geometry>
    </collision>
  </link>
  <joint name="left_middle_tip_joint" type="fixed">
    <parent link="left_middle_3_link"/>
    <child link="left_middle_tip_link"/>
    <origin xyz="0.0 0.0 0.0267" rpy="0.0 0.0 0.0"/>
  </joint>
  <link name="left_middle_tip_link">
    <collision>
      <origin xyz="0.0 0.0 0.0" rpy="0.0 0.0 0.0"/>
      <geometry><sphere radius="0.012"/></geometry>
    </collision>
  </link>
  <joint name="left_ring_0_joint" type="revolute">
    <parent link="left_palm_link"/>
    <child link="left_ring_0_link"/>
    <origin xyz="0.0 0.0435 -0.001542" rpy="-0.08726646259971647 0.0 0.0"/>
    <axis xyz="0.0 0.0 -1.0"/>
    <limit lower="-0.47" upper="0.47" velocity="3.0" effort="0.7"/>
  </joint>
  <link name="left_ring_0_link">
    <collision>
      <origin xyz="0.0 0.0 0.0082" rpy="0.0 0.0 0.0"/>
      <geometry><cylinder radius="0.014" length="0.0164"/></geometry>
    </collision>
  </link>
  <joint name="left_ring_1_joint" type="revolute">
    <parent link="left_ring_0_link"/>
    <child link="left_ring_1_link"/>
    <origin xyz="0.0 0.0 0.0164" rpy="0.0 0.0 0.0"/>
    <axis xyz="0.0 1.0 0.0"/>
    <limit lower="-0.196" upper="1.61" velocity="3.0" effort="0.7"/>
  </joint>
  <link name="left_ring_1_link">
    <collision>
      <origin xyz="0.0 0.0 0.027" rpy="0.0 0.0 0.0"/>
      <geometry><cylinder radius="0.014" length="0.054"/></geometry>
    </collision>
  </link>
  <joint name="left_ring_2_joint" type="revolute">
    <parent link="left_ring_1_link"/>
    <child link="left_ring_2_link"/>
    <origin xyz="0.0 0.0 0.054" rpy="0.0 0.0 0.0"/>
    <axis xyz="0.0 1.0 0.0"/>
    <limit lower="-0.174" upper="1.709" velocity="3.0" effort="0.7"/>
  </joint>
  <link name="left_ring_2_link">
    <collision>
      <origin xyz="0.0 0.0 0.0192" rpy="0.0 0.0 0.0"/>
      <geometry><cylinder radius="0.014" length="0.0384"/></geometry>
    </collision>
  </link>
  <joint name="left_ring_3_joint" type="revolute">
    <parent link="left_ring_2_link"/>
    <child link="left_ring_3_link"/>
    <origin xyz="0.0 0.0 0.0384" rpy="0.0 0.0 0.0"/>
    <axis xyz="0.0 1.0 0.0"/>
    <limit lower="-0.227" upper="1.618" velocity="3.0" effort="0.7"/>
  </joint>
  <link name="left_ring_3_link">
    <collision>
      <origin xyz="0.0 0.0 0.01335" rpy="0.0 0.0 0.0"/>
      <geometry><cylinder radius="0.014" length="0.0267"/></geometry>
    </collision>
  </link>
  <joint name="left_ring_tip_joint" type="fixed">
    <parent link="left_ring_3_link"/>
    <child link="left_ring_tip_link"/>
    <origin xyz="0.0 0.0 0.0267" rpy="0.0 0.0 0.0"/>
  </joint>
  <link name="left_ring_tip_link">
    <collision>
      <origin xyz="0.0 0.0 0.0" rpy="0.0 0.0 0.0"/>
      <geometry><sphere radius="0.012"/></geometry>
    </collision>
  </link>
  <joint name="left_thumb_0_joint" type="revolute">
    <parent link="left_palm_link"/>
    <child link="left_thumb_0_link"/>
    <origin xyz="-0.0182 -0.019333 -0.045987" rpy="3.141592653589793 -1.4835298641951802 -1.5707963267948968"/>
    <axis xyz="1.0 0.0 0.0"/>
    <limit lower="0.263" upper="1.396" velocity="3.0" effort="0.7"/>
  </joint>
  <link name="left_thumb_0_link">
    <collision>
      <origin xyz="-0.0179 -0.009 0.0145" rpy="0.0 0.0 0.0"/>
      <geometry><box size="0.0358 0.034 0.0455"/></geometry>
    </collision>
  </link>
  <joint name="left_thumb_1_joint" type="revolute">
    <parent link="left_thumb_0_link"/>
    <child link="left_thumb_1_link"/>
    <origin xyz="-0.027 -0.005 0.0399" rpy="0.0 0.0 0.0"/>
    <axis xyz="0.0 0.0 -1.0"/>
    <limit lower="-0.105" upper="1.163" velocity="3.0" effort="0.7"/>
  </joint>
  <link name="left_thumb_1_link"/>
  <joint name="left_thumb_2_joint" type="revolute">
    <parent link="left_thumb_1_link"/>
    <child link="left_thumb_2_link"/>
    <origin xyz="0.0 0.0 0.0177" rpy="0.0 0.0 0.0"/>
    <axis xyz="0.0 1.0 0.0"/>
    <limit lower="-0.189" upper="1.644" velocity="3.0" effort="0.7"/>
  </joint>
  <link name="left_thumb_2_link">
    <collision>
      <origin xyz="0.0 0.0 0.0327" rpy="0.0 0.0 0.0"/>
      <geometry><cylinder radius="0.014" length="0.0374"/></geometry>
    </collision>
  </link>
  <joint name="left_thumb_3_joint" type="revolute">
    <parent link="left_thumb_2_link"/>
    <child link="left_thumb_3_link"/>
    <origin xyz="0.0 0.0 0.0514" rpy="0.0 0.0 0.0"/>
    <axis xyz="0.0 1.0 0.0"/>
    <limit lower="-0.162" upper="1.719" velocity="3.0" effort="0.7"/>
  </joint>
  <link name="left_thumb_3_link">
    <collision>
      <origin xyz="0.0 0.0 0.02115" rpy="0.0 0.0 0.0"/>
      <geometry><cylinder radius="0.014" length="0.0423"/></geometry>
    </collision>
  </link>
  <joint name="left_thumb_tip_joint" type="fixed">
    <parent link="left_thumb_3_link"/>
    <child link="left_thumb_tip_link"/>
    <origin xyz="0.0 0.0 0.0423" rpy="0.0 0.0 0.0"/>
  </joint>
  <link name="left_thumb_tip_link">
    <collision>
      <origin xyz="0.0 0.0 0.0" rpy="0.0 0.0 0.0"/>
      <geometry><sphere radius="0.012"/></geometry>
    </collision>
  </link>
  <joint name="right_arm_mount_joint" type="fixed">
    <parent link="torso_link"/>
    <child link="right_arm_base_link"/>
    <origin xyz="0.0 -0.23963 1.22994" rpy="2.5261129449194057 0.5235987755982989 0.6154797086703874"/>
  </joint>
  <link name="right_arm_base_link">
    <collision>
      <origin xyz="0.0 0.0 0.0225" rpy="0.0 0.0 -3.141592653589793"/>
      <geometry><cylinder radius="0.075" length="0.045"/></geometry>
    </collision>
  </link>
  <joint name="right_shoulder_pan_joint" type="revolute">
    <parent link="right_arm_base_link"/>
    <child link="right_shoulder_link"/>
    <origin xyz="0.0 0.0 0.0" rpy="0.0 0.0 0.0"/>
    <axis xyz="0.0 0.0 1.0"/>
    <limit lower="-6.283185307179586" upper="6.283185307179586" velocity="3.15" effort="150.0"/>
  </joint>
  <link name="right_shoulder_link">
    <collision>
      <origin xyz="0.0 0.0 0.097159" rpy="0.0 0.0 -3.141592653589793"/>
      <geometry><cylinder radius="0.06" length="0.104"/></geometry>
    </collision>
    <collision>
      <origin xyz="0.0 -0.0075 0.089159" rpy="-1.5707963267948966 0.0 -3.141592653589793"/>
      <geometry><cylinder radius="0.06" length="0.135"/></geometry>
    </collision>
  </link>
  <joint name="right_shoulder_lift_joint" type="revolute">
    <parent link="right_shoulder_link"/>
    <child link="right_upper_arm_link"/>
    <origin xyz="0.0 0.0 0.089159" rpy="1.5707963267948966 0.0 0.0"/>
    <axis xyz="0.0 0.0 1.0"/>
    <limit lower="-6.283185307179586" upper="6.283185307179586" velocity="3.15" effort="150.0"/>
  </joint>
  <link name="right_upper_arm_link">
    <collision>
      <origin xyz="-0.2125 0.0 0.13584999999999994" rpy="1.5707963267948966 0.0 -1.5707963267948966"/>
      <geometry><cylinder radius="0.054" length="0.425"/></geometry>
    </collision>
    <collision>
      <origin xyz="0.0 0.0 0.13584999999999994" rpy="1.5707963267948966 0.0 -1.5707963267948966"/>
      <geometry><box size="0.12 0.1 0.12"/></geometry>
    </collision>
    <collision>
      <origin xyz="-0.42500000000000004 0.0 0.12584999999999996" rpy="1.5707963267948966 0.0 -1.5707963267948966"/>
      <geometry><box size="0.12 0.12 0.12"/></geometry>
    </collision>
  </link>
  <joint name="right_elbow_joint" type="revolute">
    <parent link="right_upper_arm_link"/>
    <child link="right_forearm_link"/>
    <origin xyz="-0.425 0.0 0.0" rpy="0.0 0.0 0.0"/>
    <axis xyz="0.0 0.0 1.0"/>
    <limit lower="-6.283185307179586" upper="6.283185307179586" velocity="3.15" effort="150.0"/>
  </joint>
  <link name="right_forearm_link">
    <collision>
      <origin xyz="-0.17362500000000006 0.0 0.01615000000000006" rpy="1.5707963267948966 0.0 -1.5707963267948968"/>
      <geometry><cylinder radius="0.045" length="0.34725"/></geometry>
    </collision>
    <collision>
      <origin xyz="0.0 0.0 0.01615000000000004" rpy="1.5707963267948966 0.0 -1.5707963267948968"/>
      <geometry><box size="0.11 0.1 0.11"/></geometry>
    </collision>
  </link>
  <joint name="right_wrist_1_joint" type="revolute">
    <parent link="right_forearm_link"/>
    <child link="right_wrist_1_link"/>
    <origin xyz="-0.39225 0.0 0.0" rpy="0.0 0.0 0.0"/>
    <axis xyz="0.0 0.0 1.0"/>
    <limit lower="-6.283185307179586" upper="6.283185307179586" velocity="3.15" effort="28.0"/>
  </joint>
  <link name="right_wrist_1_link">
    <collision>
      <origin xyz="0.0 0.0 0.016150000000000136" rpy="0.0 0.0 0.0"/>
      <geometry><cylinder radius="0.045" length="0.1"/></geometry>
    </collision>
    <collision>
      <origin xyz="0.0 -0.0025000000000000022 0.10915000000000014" rpy="1.5707963267948966 0.0 0.0"/>
      <geometry><cylinder radius="0.045" length="0.095"/></geometry>
    </collision>
  </link>
  <joint name="right_wrist_2_joint" type="revolute">
    <parent link="right_wrist_1_link"/>
    <child link="right_wrist_2_link"/>
    <origin xyz="0.0 0.0 0.10915" rpy="1.5707963267948966 0.0 0.0"/>
    <axis xyz="0.0 0.0 1.0"/>
    <limit lower="-6.283185307179586" upper="6.283185307179586" velocity="3.15" effort="28.0"/>
  </joint>
  <link name="right_wrist_2_link">
    <collision>
      <origin xyz="0.0 0.012499999999999893 0.09464999999999998" rpy="-1.5707963267948966 0.0 0.0"/>
      <geometry><cylinder radius="0.045" length="0.115"/></geometry>
    </collision>
  </link>
  <joint name="right_wrist_3_joint" type="revolute">
    <parent link="right_wrist_2_link"/>
    <child link="right_wrist_3_link"/>
    <origin xyz="0.0 0.0 0.09465" rpy="-1.5707963267948966 0.0 0.0"/>
    <axis xyz="0.0 0.0 1.0"/>
    <limit lower="-6.283185307179586" upper="6.283185307179586" velocity="3.15" effort="28.0"/>
  </joint>
  <link name="right_wrist_3_link">
    <collision>
      <origin xyz="0.0 0.0 0.07614999999999995" rpy="0.0 0.0 0.0"/>
      <geometry><cylinder radius="0.04" length="0.012299999999999991"/></geometry>
    </collision>
  </link>
  <joint name="right_flange_joint" type="fixed">
    <parent link="right_wrist_3_link"/>
    <child link="right_flange"/>
    <origin xyz="0.0 0.0 0.0823" rpy="0.0 0.0 0.0"/>
  </joint>
  <link name="right_flange">
    <collision>
      <origin xyz="0.0 0.0 0.01" rpy="0.0 0.0 0.0"/>
      <geometry><cylinder radius="0.04" length="0.02"/></geometry>
    </collision>
  </link>
  <joint name="right_hand_mount_joint" type="fixed">
    <parent link="right_flange"/>
    <child link="right_palm_link"/>
    <origin xyz="0.0 0.0 0.115" rpy="0.0 0.0 0.0"/>
  </joint>
  <link name="right_palm_link">
    <collision>
      <origin xyz="-0.0093 0.0 -0.0475" rpy="0.0 0.0 0.0"/>
      <geometry><box size="0.0408 0.113 0.095"/></geometry>
    </collision>
  </link>
  <joint name="right_index_0_joint" type="revolute">
    <parent link="right_palm_link"/>
    <child link="right_index_0_link"/>
    <origin xyz="0.0 0.0435 -0.001542" rpy="-0.08726646259971647 0.0 0.0"/>
    <axis xyz="0.0 0.0 1.0"/>
    <limit lower="-0.47" upper="0.47" velocity="3.0" effort="0.7"/>
  </joint>
  <link name="right_index_0_link">
    <collision>
      <origin xyz="0.0 0.0 0.0082" rpy="0.0 0.0 0.0"/>
      <geometry><cylinder radius="0.014" length="0.0164"/></geometry>
    </collision>
  </link>
  <joint name="right_index_1_joint" type="revolute">
    <parent link="right_index_0_link"/>
    <child link="right_index_1_link"/>
    <origin xyz="0.0 0.0 0.0164" rpy="0.0 0.0 0.0"/>
    <axis xyz="0.0 1.0 0.0"/>
    <limit lower="-0.196" upper="1.61" velocity="3.0" effort="0.7"/>
  </joint>
  <link name="right_index_1_link">
    <collision>
      <origin xyz="0.0 0.0 0.027" rpy="0.0 0.0 0.0"/>
      <geometry><cylinder radius="0.014" length="0.054"/></geometry>
    </collision>
  </link>
  <joint name="right_index_2_joint" type="revolute">
    <parent link="right_index_1_link"/>
    <child link="right_index_2_link"/>
    <origin xyz="0.0 0.0 0.054" rpy="0.0 0.0 0.0"/>
    <axis xyz="0.0 1.0 0.0"/>
    <limit lower="-0.174" upper="1.709" velocity="3.0" effort="0.7"/>
  </joint>
  <link name="right_index_2_link">
    <collision>
      <origin xyz="0.0 0.0 0.0192" rpy="0.0 0.0 0.0"/>
      <geometry><cylinder radius="0.014" length="0.0384"/></geometry>
    </collision>
  </link>
  <joint name="right_index_3_joint" type="revolute">
    <parent link="right_index_2_link"/>
    <child link="right_index_3_link"/>
    <origin xyz="0.0 0.0 0.0384" rpy="0.0 0.0 0.0"/>
    <axis xyz="0.0 1.0 0.0"/>
    <limit lower="-0.227" upper="1.618" velocity="3.0" effort="0.7"/>
  </joint>
  <link name="right_index_3_link">
    <collision>
      <origin xyz="0.0 0.0 0.01335" rpy="0.0 0.0 0.0"/>
      <geometry><cylinder radius="0.014" length="0.0267"/></geometry>
    </collision>
  </link>
  <joint name="right_index_tip_joint" type="fixed">
    <parent link="right_index_3_link"/>
    <child link="right_index_tip_link"/>
    <origin xyz="0.0 0.0 0.0267" rpy="0.0 0.0 0.0"/>
  </joint>
  <link name="right_index_tip_link">
    <collision>
      <origin xyz="0.0 0.0 0.0" rpy="0.0 0.0 0.0"/>
      <geometry><sphere radius="0.012"/></geometry>
    </collision>
  </link>
  <joint name="right_middle_0_joint" type="revolute">
    <parent link="right_palm_link"/>
    <child link="right_middle_0_link"/>
    <origin xyz="0.0 0.0 0.0007" rpy="0.0 0.0 0.0"/>
    <axis xyz="0.0 0.0 1.0"/>
    <limit lower="-0.47" upper="0.47" velocity="3.0" effort="0.7"/>
  </joint>
  <link name="right_middle_0_link">
    <collision>
      <origin xyz="0.0 0.0 0.0082" rpy="0.0 0.0 0.0"/>
      <geometry><cylinder radius="0.014" length="0.0164"/></geometry>
    </collision>
  </link>
  <joint name="right_middle_1_joint" type="revolute">
    <parent link="right_middle_0_link"/>
    <child link="right_middle_1_link"/>
    <origin xyz="0.0 0.0 0.0164" rpy="0.0 0.0 0.0"/>
    <axis xyz="0.0 1.0 0.0"/>
    <limit lower="-0.196" upper="1.61" velocity="3.0" effort="0.7"/>
  </joint>
  <link name="right_middle_1_link">
    <collision>
      <origin xyz="0.0 0.0 0.027" rpy="0.0 0.0 0.0"/>
      <geometry><cylinder radius="0.014" length="0.054"/></geometry>
    </collision>
  </link>
  <joint name="right_middle_2_joint" type="revolute">
    <parent link="right_middle_1_link"/>
    <child link="right_middle_2_link"/>
    <origin xyz="0.0 0.0 0.054" rpy="0.0 0.0 0.0"/>
    <axis xyz="0.0 1.0 0.0"/>
    <limit lower="-0.174" upper="1.709" velocity="3.0" effort="0.7"/>
  </joint>
  <link name="right_middle_2_link">
    <collision>
      <origin xyz="0.0 0.0 0.0192" rpy="0.0 0.0 0.0"/>
      <geometry><cylinder radius="0.014" length="0.0384"/></geometry>
    </collision>
  </link>
  <joint name="right_middle_3_joint" type="revolute">
    <parent link="right_middle_2_link"/>
    <child link="right_middle_3_link"/>
    <origin xyz="0.0 0.0 0.0384" rpy="0.0 0.0 0.0"/>
    <axis xyz="0.0 1.0 0.0"/>
    <limit lower="-0.227" upper="1.618" velocity="3.0" effort="0.7"/>
  </joint>
  <link name="right_middle_3_link">
    <collision>
      <origin xyz="0.0 0.0 0.01335" rpy="0.0 0.0 0.0"/>
      <geometry><cylinder radius="0.014" length="0.0267"/></geometry>
    </collision>
  </link>
  <joint name="right_middle_tip_joint" type="fixed">
    <parent link="right_middle_3_link"/>
    <child link="right_middle_tip_link"/>
    <origin xyz="0.0 0.0 0.0267" rpy="0.0 0.0 0.0"/>
  </joint>
  <link name="right_middle_tip_link">
    <collision>
      <origin xyz="0.0 0.0 0.0" rpy="0.0 0.0 0.0"/>
      <geometry><sphere radius="0.012"/></geometry>
    </collision>
  </link>
  <joint name="right_ring_0_joint" type="revolute">
    <parent link="right_palm_link"/>
    <child link="right_ring_0_link"/>
    <origin xyz="0.0 -0.0435 -0.001542" rpy="0.08726646259971647 0.0 0.0"/>
    <axis xyz="0.0 0.0 1.0"/>
    <limit lower="-0.47" upper="0.47" velocity="3.0" effort="0.7"/>
  </joint>
  <link name="right_ring_0_link">
    <collision>
      <origin xyz="0.0 0.0 0.0082" rpy="0.0 0.0 0.0"/>
      <geometry><cylinder radius="0.014" length="0.0164"/></geometry>
    </collision>
  </link>
  <joint name="right_ring_1_joint" type="revolute">
    <parent link="right_ring_0_link"/>
    <child link="right_ring_1_link"/>
    <origin xyz="0.0 0.0 0.0164" rpy="0.0 0.0 0.0"/>
    <axis xyz="0.0 1.0 0.0"/>
    <limit lower="-0.196" upper="1.61" velocity="3.0" effort="0.7"/>
  </joint>
  <link name="right_ring_1_link">
    <collision>
      <origin xyz="0.0 0.0 0.027" rpy="0.0 0.0 0.0"/>
      <geometry><cylinder radius="0.014" length="0.054"/></geometry>
    </collision>
  </link>
  <joint name="right_ring_2_joint" type="revolute">
    <parent link="right_ring_1_link"/>
    <child link="right_ring_2_link"/>
    <origin xyz="0.0 0.0 0.054" rpy="0.0 0.0 0.0"/>
    <axis xyz="0.0 1.0 0.0"/>
    <limit lower="-0.174" upper="1.709" velocity="3.0" effort="0.7"/>
  </joint>
  <link name="right_ring_2_link">
    <collision>
      <origin xyz="0.0 0.0 0.0192" rpy="0.0 0.0 0.0"/>
      <geometry><cylinder radius="0.014" length="0.0384"/></geometry>
    </collision>
  </link>
  <joint name="right_ring_3_joint" type="revolute">
    <parent link="right_ring_2_link"/>
    <child link="right_ring_3_link"/>
    <origin xyz="0.0 0.0 0.0384" rpy="0.0 0.0 0.0"/>
    <axis xyz="0.0 1.0 0.0"/>
    <limit lower="-0.227" upper="1.618" velocity="3.0" effort="0.7"/>
  </joint>
  <link name="right_ring_3_link">
    <collision>
      <origin xyz="0.0 0.0 0.01335" rpy="0.0 0.0 0.0"/>
      <geometry><cylinder radius="0.014" length="0.0267"/></geometry>
    </collision>
  </link>
  <joint name="right_ring_tip_joint" type="fixed">
    <parent link="right_ring_3_link"/>
    <child link="right_ring_tip_link"/>
    <origin xyz="0.0 0.0 0.0267" rpy="0.0 0.0 0.0"/>
  </joint>
  <link name="right_ring_tip_link">
    <collision>
      <origin xyz="0.0 0.0 0.0" rpy="0.0 0.0 0.0"/>
      <geometry><sphere radius="0.012"/></geometry>
    </collision>
  </link>
  <joint name="right_thumb_0_joint" type="revolute">
    <parent link="right_palm_link"/>
    <child link="right_thumb_0_link"/>
    <origin xyz="-0.0182 0.019333 -0.045987" rpy="3.141592653589793 -1.4835298641951802 1.5707963267948968"/>
    <axis xyz="-1.0 0.0 0.0"/>
    <limit lower="0.263" upper="1.396" velocity="3.0" effort="0.7"/>
  </joint>
  <link name="right_thumb_0_link">
    <collision>
      <origin xyz="-0.0179 0.009 0.0145" rpy="0.0 0.0 0.0"/>
      <geometry><box size="0.0358 0.034 0.0455"/></geometry>
    </collision>
  </link>
  <joint name="right_thumb_1_joint" type="revolute">
    <parent link="right_thumb_0_link"/>
    <child link="right_thumb_1_link"/>
    <origin xyz="-0.027 0.005 0.0399" rpy="0.0 0.0 0.0"/>
    <axis xyz="0.0 0.0 1.0"/>
    <limit lower="-0.105" upper="1.163" velocity="3.0" effort="0.7"/>
  </joint>
  <link name="right_thumb_1_link"/>
  <joint name="right_thumb_2_joint" type="revolute">
    <parent link="right_thumb_1_link"/>
    <child link="right_thumb_2_link"/>
    <origin xyz="0.0 0.0 0.0177" rpy="0.0 0.0 0.0"/>
    <axis xyz="0.0 1.0 0.0"/>
    <limit lower="-0.189" upper="1.644" velocity="3.0" effort="0.7"/>
  </joint>
  <link name="right_thumb_2_link">
    <collision>
      <origin xyz="0.0 0.0 0.0327" rpy="0.0 0.0 0.0"/>
      <geometry><cylinder radius="0.014" length="0.0374"/></geometry>
    </collision>
  </link>
  <joint name="right_thumb_3_joint" type="revolute">
    <parent link="right_thumb_2_link"/>
    <child link="right_thumb_3_link"/>
    <origin xyz="0.0 0.0 0.0514" rpy="0.0 0.0 0.0"/>
    <axis xyz="0.0 1.0 0.0"/>
    <limit lower="-0.162" upper="1.719" velocity="3.0" effort="0.7"/>
  </joint>
  <link name="right_thumb_3_link">
    <collision>
      <origin xyz="0.0 0.0 0.02115" rpy="0.0 0.0 0.0"/>
      <geometry><cylinder radius="0.014" length="0.0423"/></geometry>
    </collision>
  </link>
  <joint name="right_thumb_tip_joint" type="fixed">
    <parent link="right_thumb_3_link"/>
    <child link="right_thumb_tip_link"/>
    <origin xyz="0.0 0.0 0.0423" rpy="0.0 0.0 0.0"/>
  </joint>
  <link name="right_thumb_tip_link">
    <collision>
      <origin xyz="0.0 0.0 0.0" rpy="0.0 0.0 0.0"/>
      <geometry><sphere radius="0.012"/></geometry>
    </collision>
  </link>
</robot>
