<?xml version="1.0"?>
<!-- Planning groups, limits and named states of MADAR (robots/madar/madar.urdf). Format:
     docs/robot-description.md; the choices are explained in docs/madar.md. -->
<robot_groups robot="madar" state_group="whole_body">

  <!-- ===== groups ===== -->
  <group name="left_arm">
    <joint name="left_shoulder_pan_joint"/>
    <joint name="left_shoulder_lift_joint"/>
    <joint name="left_elbow_joint"/>
    <joint name="left_wrist_1_joint"/>
    <joint name="left_wrist_2_joint"/>
    <joint name="left_wrist_3_joint"/>
  </group>
  <group name="right_arm">
    <joint name="right_shoulder_pan_joint"/>
    <joint name="right_shoulder_lift_joint"/>
    <joint name="right_elbow_joint"/>
    <joint name="right_wrist_1_joint"/>
    <joint name="right_wrist_2_joint"/>
    <joint name="right_wrist_3_joint"/>
  </group>
  <group name="arms">
    <group name="left_arm"/>
    <group name="right_arm"/>
  </group>
  <group name="base">
    <joint name="base_x_joint"/>
    <joint name="base_y_joint"/>
    <joint name="base_yaw_joint"/>
  </group>
  <!-- The thesis's torso joint is the base yaw. -->
  <group name="upper_body">
    <joint name="base_yaw_joint"/>
    <group name="arms"/>
  </group>
  <group name="left_hand">
    <joint name="left_index_0_joint"/>
    <joint name="left_index_1_joint"/>
    <joint name="left_index_2_joint"/>
    <joint name="left_index_3_joint"/>
    <joint name="left_middle_0_joint"/>
    <joint name="left_middle_1_joint"/>
    <joint name="left_middle_2_joint"/>
    <joint name="left_middle_3_joint"/>
    <joint name="left_ring_0_joint"/>
    <joint name="left_ring_1_joint"/>
    <joint name="left_ring_2_joint"/>
    <joint name="left_ring_3_joint"/>
    <joint name="left_thumb_0_joint"/>
    <joint name="left_thumb_1_joint"/>
    <joint name="left_thumb_2_joint"/>
    <joint name="left_thumb_3_joint"/>
  </group>
  <group name="right_hand">
    <joint name="right_index_0_joint"/>
    <joint name="right_index_1_joint"/>
    <joint name="right_index_2_joint"/>
    <joint name="right_index_3_joint"/>
    <joint name="right_middle_0_joint"/>
    <joint name="right_middle_1_joint"/>
    <joint name="right_middle_2_joint"/>
    <joint name="right_middle_3_joint"/>
    <joint name="right_ring_0_joint"/>
    <joint name="right_ring_1_joint"/>
    <joint name="right_ring_2_joint"/>
    <joint name="right_ring_3_joint"/>
    <joint name="right_thumb_0_joint"/>
    <joint name="right_thumb_1_joint"/>
    <joint name="right_thumb_2_joint"/>
    <joint name="right_thumb_3_joint"/>
  </group>
  <group name="left_hand_arm">
    <group name="left_arm"/>
    <group name="left_hand"/>
  </group>
  <group name="right_hand_arm">
    <group name="right_arm"/>
    <group name="right_hand"/>
  </group>
  <!-- The base and both arms: the approach planner's group (thesis Section 5.1.3: base x, y and the
       upper body, whose yaw is the base's). -->
  <group name="mobile_upper_body">
    <group name="base"/>
    <group name="arms"/>
  </group>
  <group name="whole_body">
    <group name="base"/>
    <group name="left_arm"/>
    <group name="right_arm"/>
    <group name="left_hand"/>
    <group name="right_hand"/>
  </group>

  <!-- ===== distance weights: 1 m of base travel counts as 1 rad of joint motion ===== -->
  <distance_weight joint="base_x_joint" value="1.0"/>
  <distance_weight joint="base_y_joint" value="1.0"/>

  <!-- ===== topology: only the base yaw wraps ===== -->
  <joint_topology joint="base_x_joint" type="bounded"/>
  <joint_topology joint="base_y_joint" type="bounded"/>
  <joint_topology joint="base_yaw_joint" type="continuous"/>
  <joint_topology joint="left_shoulder_pan_joint" type="bounded"/>
  <joint_topology joint="left_shoulder_lift_joint" type="bounded"/>
  <joint_topology joint="left_elbow_joint" type="bounded"/>
  <joint_topology joint="left_wrist_1_joint" type="bounded"/>
  <joint_topology joint="left_wrist_2_joint" type="bounded"/>
  <joint_topology joint="left_wrist_3_joint" type="bounded"/>
  <joint_topology joint="right_shoulder_pan_joint" type="bounded"/>
  <joint_topology joint="right_shoulder_lift_joint" type="bounded"/>
  <joint_topology joint="right_elbow_joint" type="bounded"/>
  <joint_topology joint="right_wrist_1_joint" type="bounded"/>
  <joint_topology joint="right_wrist_2_joint" type="bounded"/>
  <joint_topology joint="right_wrist_3_joint" type="bounded"/>
  <joint_topology joint="left_index_0_joint" type="bounded"/>
  <joint_topology joint="left_index_1_joint" type="bounded"/>
  <joint_topology joint="left_index_2_joint" type="bounded"/>
  <joint_topology joint="left_index_3_joint" type="bounded"/>
  <joint_topology joint="left_middle_0_joint" type="bounded"/>
  <joint_topology joint="left_middle_1_joint" type="bounded"/>
  <joint_topology joint="left_middle_2_joint" type="bounded"/>
  <joint_topology joint="left_middle_3_joint" type="bounded"/>
  <joint_topology joint="left_ring_0_joint" type="bounded"/>
  <joint_topology joint="left_ring_1_joint" type="bounded"/>
  <joint_topology joint="left_ring_2_joint" type="bounded"/>
  <joint_topology joint="left_ring_3_joint" type="bounded"/>
  <joint_topology joint="left_thumb_0_joint" type="bounded"/>
  <joint_topology joint="left_thumb_1_joint" type="bounded"/>
  <joint_topology joint="left_thumb_2_joint" type="bounded"/>
  <joint_topology joint="left_thumb_3_joint" type="bounded"/>
  <joint_topology joint="right_index_0_joint" type="bounded"/>
  <joint_topology joint="right_index_1_joint" type="bounded"/>
  <joint_topology joint="right_index_2_joint" type="bounded"/>
  <joint_topology joint="right_index_3_joint" type="bounded"/>
  <joint_topology joint="right_middle_0_joint" type="bounded"/>
  <joint_topology joint="right_middle_1_joint" type="bounded"/>
  <joint_topology joint="right_middle_2_joint" type="bounded"/>
  <joint_topology joint="right_middle_3_joint" type="bounded"/>
  <joint_topology joint="right_ring_0_joint" type="bounded"/>
  <joint_topology joint="right_ring_1_joint" type="bounded"/>
  <joint_topology joint="right_ring_2_joint" type="bounded"/>
  <joint_topology joint="right_ring_3_joint" type="bounded"/>
  <joint_topology joint="right_thumb_0_joint" type="bounded"/>
  <joint_topology joint="right_thumb_1_joint" type="bounded"/>
  <joint_topology joint="right_thumb_2_joint" type="bounded"/>
  <joint_topology joint="right_thumb_3_joint" type="bounded"/>

  <!-- ===== acceleration limits (m/s^2, rad/s^2); last match wins ===== -->
  <acceleration_limit joints="base_x_joint" value="1.0"/>
  <acceleration_limit joints="base_y_joint" value="1.0"/>
  <acceleration_limit joints="base_yaw_joint" value="1.5"/>
  <acceleration_limit joints="left_*" value="20.0"/>
  <acceleration_limit joints="left_shoulder_*" value="15.0"/>
  <acceleration_limit joints="left_elbow_joint" value="15.0"/>
  <acceleration_limit joints="left_wrist_*" value="25.0"/>
  <acceleration_limit joints="right_*" value="20.0"/>
  <acceleration_limit joints="right_shoulder_*" value="15.0"/>
  <acceleration_limit joints="right_elbow_joint" value="15.0"/>
  <acceleration_limit joints="right_wrist_*" value="25.0"/>

  <!-- ===== named states ===== -->
  <group_state name="home" group="whole_body">
    <joint name="base_x_joint" value="0.0"/>
    <joint name="base_y_joint" value="0.0"/>
    <joint name="base_yaw_joint" value="0.0"/>
    <joint name="left_shoulder_pan_joint" value="0.0"/>
    <joint name="left_shoulder_lift_joint" value="-2.183"/>
    <joint name="left_elbow_joint" value="1.864"/>
    <joint name="left_wrist_1_joint" value="-0.629"/>
    <joint name="left_wrist_2_joint" value="1.046"/>
    <joint name="left_wrist_3_joint" value="-0.959"/>
    <joint name="right_shoulder_pan_joint" value="0.0"/>
    <joint name="right_shoulder_lift_joint" value="-0.9586"/>
    <joint name="right_elbow_joint" value="-1.864"/>
    <joint name="right_wrist_1_joint" value="-2.5126"/>
    <joint name="right_wrist_2_joint" value="-1.046"/>
    <joint name="right_wrist_3_joint" value="-2.1826"/>
    <joint name="left_index_0_joint" value="0.0"/>
    <joint name="left_index_1_joint" value="0.0"/>
    <joint name="left_index_2_joint" value="0.0"/>
    <joint name="left_index_3_joint" value="0.0"/>
    <joint name="left_middle_0_joint" value="0.0"/>
    <joint name="left_middle_1_joint" value="0.0"/>
    <joint name="left_middle_2_joint" value="0.0"/>
    <joint name="left_middle_3_joint" value="0.0"/>
    <joint name="left_ring_0_joint" value="0.0"/>
    <joint name="left_ring_1_joint" value="0.0"/>
    <joint name="left_ring_2_joint" value="0.0"/>
    <joint name="left_ring_3_joint" value="0.0"/>
    <joint name="left_thumb_0_joint" value="0.263"/>
    <joint name="left_thumb_1_joint" value="0.0"/>
    <joint name="left_thumb_2_joint" value="0.0"/>
    <joint name="left_thumb_3_joint" value="0.0"/>
    <joint name="right_index_0_joint" value="0.0"/>
    <joint name="right_index_1_joint" value="0.0"/>
    <joint name="right_index_2_joint" value="0.0"/>
    <joint name="right_index_3_joint" value="0.0"/>
    <joint name="right_middle_0_joint" value="0.0"/>
    <joint name="right_middle_1_joint" value="0.0"/>
    <joint name="right_middle_2_joint" value="0.0"/>
    <joint name="right_middle_3_joint" value="0.0"/>
    <joint name="right_ring_0_joint" value="0.0"/>
    <joint name="right_ring_1_joint" value="0.0"/>
    <joint name="right_ring_2_joint" value="0.0"/>
    <joint name="right_ring_3_joint" value="0.0"/>
    <joint name="right_thumb_0_joint" value="0.263"/>
    <joint name="right_thumb_1_joint" value="0.0"/>
    <joint name="right_thumb_2_joint" value="0.0"/>
    <joint name="right_thumb_3_joint" value="0.0"/>
  </group_state>
  <group_state name="ready" group="whole_body">
    <joint name="base_x_joint" value="0.0"/>
    <joint name="base_y_joint" value="0.0"/>
    <joint name="base_yaw_joint" value="0.0"/>
    <joint name="left_shoulder_pan_joint" value="-0.445"/>
    <joint name="left_shoulder_lift_joint" value="-1.513"/>
    <joint name="left_elbow_joint" value="1.976"/>
    <joint name="left_wrist_1_joint" value="-0.46"/>
    <joint name="left_wrist_2_joint" value="1.912"/>
    <joint name="left_wrist_3_joint" value="0.786"/>
    <joint name="right_shoulder_pan_joint" value="0.445"/>
    <joint name="right_shoulder_lift_joint" value="-1.6286"/>
    <joint name="right_elbow_joint" value="-1.976"/>
    <joint name="right_wrist_1_joint" value="-2.6816"/>
    <joint name="right_wrist_2_joint" value="-1.912"/>
    <joint name="right_wrist_3_joint" value="2.3556"/>
    <joint name="left_index_0_joint" value="0.0"/>
    <joint name="left_index_1_joint" value="0.0"/>
    <joint name="left_index_2_joint" value="0.0"/>
    <joint name="left_index_3_joint" value="0.0"/>
    <joint name="left_middle_0_joint" value="0.0"/>
    <joint name="left_middle_1_joint" value="0.0"/>
    <joint name="left_middle_2_joint" value="0.0"/>
    <joint name="left_middle_3_joint" value="0.0"/>
    <joint name="left_ring_0_joint" value="0.0"/>
    <joint name="left_ring_1_joint" value="0.0"/>
    <joint name="left_ring_2_joint" value="0.0"/>
    <joint name="left_ring_3_joint" value="0.0"/>
    <joint name="left_thumb_0_joint" value="0.263"/>
    <joint name="left_thumb_1_joint" value="0.0"/>
    <joint name="left_thumb_2_joint" value="0.0"/>
    <joint name="left_thumb_3_joint" value="0.0"/>
    <joint name="right_index_0_joint" value="0.0"/>
    <joint name="right_index_1_joint" value="0.0"/>
    <joint name="right_index_2_joint" value="0.0"/>
    <joint name="right_index_3_joint" value="0.0"/>
    <joint name="right_middle_0_joint" value="0.0"/>
    <joint name="right_middle_1_joint" value="0.0"/>
    <joint name="right_middle_2_joint" value="0.0"/>
    <joint name="right_middle_3_joint" value="0.0"/>
    <joint name="right_ring_0_joint" value="0.0"/>
    <joint name="right_ring_1_joint" value="0.0"/>
    <joint name="right_ring_2_joint" value="0.0"/>
    <joint name="right_ring_3_joint" value="0.0"/>
    <joint name="right_thumb_0_joint" value="0.263"/>
    <joint name="right_thumb_1_joint" value="0.0"/>
    <joint name="right_thumb_2_joint" value="0.0"/>
    <joint name="right_thumb_3_joint" value="0.0"/>
  </group_state>
  <group_state name="left_hand_open" group="left_hand">
    <joint name="left_index_0_joint" value="0.0"/>
    <joint name="left_index_1_joint" value="0.0"/>
    <joint name="left_index_2_joint" value="0.0"/>
    <joint name="left_index_3_joint" value="0.0"/>
    <joint name="left_middle_0_joint" value="0.0"/>
    <joint name="left_middle_1_joint" value="0.0"/>
    <joint name="left_middle_2_joint" value="0.0"/>
    <joint name="left_middle_3_joint" value="0.0"/>
    <joint name="left_ring_0_joint" value="0.0"/>
    <joint name="left_ring_1_joint" value="0.0"/>
    <joint name="left_ring_2_joint" value="0.0"/>
    <joint name="left_ring_3_joint" value="0.0"/>
    <joint name="left_thumb_0_joint" value="0.263"/>
    <joint name="left_thumb_1_joint" value="0.0"/>
    <joint name="left_thumb_2_joint" value="0.0"/>
    <joint name="left_thumb_3_joint" value="0.0"/>
  </group_state>
  <group_state name="left_hand_closed" group="left_hand">
    <joint name="left_index_0_joint" value="0.0"/>
    <joint name="left_index_1_joint" value="1.1"/>
    <joint name="left_index_2_joint" value="1.1"/>
    <joint name="left_index_3_joint" value="0.9"/>
    <joint name="left_middle_0_joint" value="0.0"/>
    <joint name="left_middle_1_joint" value="1.1"/>
    <joint name="left_middle_2_joint" value="1.1"/>
    <joint name="left_middle_3_joint" value="0.9"/>
    <joint name="left_ring_0_joint" value="0.0"/>
    <joint name="left_ring_1_joint" value="1.1"/>
    <joint name="left_ring_2_joint" value="1.1"/>
    <joint name="left_ring_3_joint" value="0.9"/>
    <joint name="left_thumb_0_joint" value="1.35"/>
    <joint name="left_thumb_1_joint" value="0.9"/>
    <joint name="left_thumb_2_joint" value="0.6"/>
    <joint name="left_thumb_3_joint" value="0.6"/>
  </group_state>
  <group_state name="right_hand_open" group="right_hand">
    <joint name="right_index_0_joint" value="0.0"/>
    <joint name="right_index_1_joint" value="0.0"/>
    <joint name="right_index_2_joint" value="0.0"/>
    <joint name="right_index_3_joint" value="0.0"/>
    <joint name="right_middle_0_joint" value="0.0"/>
    <joint name="right_middle_1_joint" value="0.0"/>
    <joint name="right_middle_2_joint" value="0.0"/>
    <joint name="right_middle_3_joint" value="0.0"/>
    <joint name="right_ring_0_joint" value="0.0"/>
    <joint name="right_ring_1_joint" value="0.0"/>
    <joint name="right_ring_2_joint" value="0.0"/>
    <joint name="right_ring_3_joint" value="0.0"/>
    <joint name="right_thumb_0_joint" value="0.263"/>
    <joint name="right_thumb_1_joint" value="0.0"/>
    <joint name="right_thumb_2_joint" value="0.0"/>
    <joint name="right_thumb_3_joint" value="0.0"/>
  </group_state>
  <group_state name="right_hand_closed" group="right_hand">
    <joint name="right_index_0_joint" value="0.0"/>
    <joint name="right_index_1_joint" value="1.1"/>
    <joint name="right_index_2_joint" value="1.1"/>
    <joint name="right_index_3_joint" value="0.9"/>
    <joint name="right_middle_0_joint" value="0.0"/>
    <joint name="right_middle_1_joint" value="1.1"/>
    <joint name="right_middle_2_joint" value="1.1"/>
    <joint name="right_middle_3_joint" value="0.9"/>
    <joint name="right_ring_0_joint" value="0.0"/>
    <joint name="right_ring_1_joint" value="1.1"/>
    <joint name="right_ring_2_joint" value="1.1"/>
    <joint name="right_ring_3_joint" value="0.9"/>
    <joint name="right_thumb_0_joint" value="1.35"/>
    <joint name="right_thumb_1_joint" value="0.9"/>
    <joint name="right_thumb_2_joint" value="0.6"/>
    <joint name="right_thumb_3_joint" value="0.6"/>
  </group_state>

  <!-- ===== capsules: arm tubes and finger phalanges ===== -->
  <capsule link="left_upper_arm_link"/>
  <capsule link="left_forearm_link"/>
  <capsule link="left_index_0_link"/>
  <capsule link="left_index_1_link"/>
  <capsule link="left_index_2_link"/>
  <capsule link="left_index_3_link"/>
  <capsule link="left_middle_0_link"/>
  <capsule link="left_middle_1_link"/>
  <capsule link="left_middle_2_link"/>
  <capsule link="left_middle_3_link"/>
  <capsule link="left_ring_0_link"/>
  <capsule link="left_ring_1_link"/>
  <capsule link="left_ring_2_link"/>
  <capsule link="left_ring_3_link"/>
  <capsule link="left_thumb_2_link"/>
  <capsule link="left_thumb_3_link"/>
  <capsule link="right_upper_arm_link"/>
  <capsule link="right_forearm_link"/>
  <capsule link="right_index_0_link"/>
  <capsule link="right_index_1_link"/>
  <capsule link="right_index_2_link"/>
  <capsule link="right_index_3_link"/>
  <capsule link="right_middle_0_link"/>
  <capsule link="right_middle_1_link"/>
  <capsule link="right_middle_2_link"/>
  <capsule link="right_middle_3_link"/>
  <capsule link="right_ring_0_link"/>
  <capsule link="right_ring_1_link"/>
  <capsule link="right_ring_2_link"/>
  <capsule link="right_ring_3_link"/>
  <capsule link="right_thumb_2_link"/>
  <capsule link="right_thumb_3_link"/>

  <!-- BEGIN generated collision pairs (synergos-collision-pairs) -->
  <!-- samples=20000 seed=1 always>=0.999 within margin=0.01 m: always = closer than the planning margin in that share of the samples, which no planner can satisfy; never seen = no contact (zero margin) in any sample -->
  <!-- 96 adjacent, 6 always (disabled); 399 never seen colliding (checked; 4 of them proven apart) -->
  <disable_collisions link1="body_link" link2="torso_link" reason="adjacent"/>
  <disable_collisions link1="body_link" link2="left_arm_base_link" reason="adjacent"/>
  <disable_collisions link1="body_link" link2="right_arm_base_link" reason="adjacent"/>
  <disable_collisions link1="body_link" link2="left_shoulder_link" reason="adjacent"/>
  <disable_collisions link1="body_link" link2="right_shoulder_link" reason="adjacent"/>
  <disable_collisions link1="torso_link" link2="left_arm_base_link" reason="adjacent"/>
  <disable_collisions link1="torso_link" link2="right_arm_base_link" reason="adjacent"/>
  <disable_collisions link1="torso_link" link2="left_shoulder_link" reason="adjacent"/>
  <disable_collisions link1="torso_link" link2="right_shoulder_link" reason="adjacent"/>
  <disable_collisions link1="left_arm_base_link" link2="right_arm_base_link" reason="adjacent"/>
  <disable_collisions link1="left_arm_base_link" link2="left_shoulder_link" reason="adjacent"/>
  <disable_collisions link1="left_arm_base_link" link2="right_shoulder_link" reason="adjacent"/>
  <disable_collisions link1="right_arm_base_link" link2="left_shoulder_link" reason="adjacent"/>
  <disable_collisions link1="right_arm_base_link" link2="right_shoulder_link" reason="adjacent"/>
  <disable_collisions link1="left_shoulder_link" link2="left_upper_arm_link" reason="adjacent"/>
  <disable_collisions link1="right_shoulder_link" link2="right_upper_arm_link" reason="adjacent"/>
  <disable_collisions link1="left_upper_arm_link" link2="left_forearm_link" reason="adjacent"/>
  <disable_collisions link1="right_upper_arm_link" link2="right_forearm_link" reason="adjacent"/>
  <disable_collisions link1="left_forearm_link" link2="left_wrist_1_link" reason="adjacent"/>
  <disable_collisions link1="right_forearm_link" link2="right_wrist_1_link" reason="adjacent"/>
  <disable_collisions link1="left_wrist_1_link" link2="left_wrist_2_link" reason="adjacent"/>
  <disable_collisions link1="right_wrist_1_link" link2="right_wrist_2_link" reason="adjacent"/>
  <disable_collisions link1="left_wrist_2_link" link2="left_wrist_3_link" reason="adjacent"/>
  <disable_collisions link1="left_wrist_2_link" link2="left_flange" reason="adjacent"/>
  <disable_collisions link1="left_wrist_2_link" link2="left_palm_link" reason="adjacent"/>
  <disable_collisions link1="right_wrist_2_link" link2="right_wrist_3_link" reason="adjacent"/>
  <disable_collisions link1="right_wrist_2_link" link2="right_flange" reason="adjacent"/>
  <disable_collisions link1="right_wrist_2_link" link2="right_palm_link" reason="adjacent"/>
  <disable_collisions link1="left_wrist_3_link" link2="left_flange" reason="adjacent"/>
  <disable_collisions link1="left_wrist_3_link" link2="left_palm_link" reason="adjacent"/>
  <disable_collisions link1="left_wrist_3_link" link2="left_index_0_link" reason="adjacent"/>
  <disable_collisions link1="left_wrist_3_link" link2="left_middle_0_link" reason="adjacent"/>
  <disable_collisions link1="left_wrist_3_link" link2="left_ring_0_link" reason="adjacent"/>
  <disable_collisions link1="left_wrist_3_link" link2="left_thumb_0_link" reason="adjacent"/>
  <disable_collisions link1="right_wrist_3_link" link2="right_flange" reason="adjacent"/>
  <disable_collisions link1="right_wrist_3_link" link2="right_palm_link" reason="adjacent"/>
  <disable_collisions link1="right_wrist_3_link" link2="right_index_0_link" reason="adjacent"/>
  <disable_collisions link1="right_wrist_3_link" link2="right_middle_0_link" reason="adjacent"/>
  <disable_collisions link1="right_wrist_3_link" link2="right_ring_0_link" reason="adjacent"/>
  <disable_collisions link1="right_wrist_3_link" link2="right_thumb_0_link" reason="adjacent"/>
  <disable_collisions link1="left_flange" link2="left_palm_link" reason="adjacent"/>
  <disable_collisions link1="left_flange" link2="left_index_0_link" reason="adjacent"/>
  <disable_collisions link1="left_flange" link2="left_middle_0_link" reason="adjacent"/>
  <disable_collisions link1="left_flange" link2="left_ring_0_link" reason="adjacent"/>
  <disable_collisions link1="left_flange" link2="left_thumb_0_link" reason="adjacent"/>
  <disable_collisions link1="right_flange" link2="right_palm_link" reason="adjacent"/>
  <disable_collisions link1="right_flange" link2="right_index_0_link" reason="adjacent"/>
  <disable_collisions link1="right_flange" link2="right_middle_0_link" reason="adjacent"/>
  <disable_collisions link1="right_flange" link2="right_ring_0_link" reason="adjacent"/>
  <disable_collisions link1="right_flange" link2="right_thumb_0_link" reason="adjacent"/>
  <disable_collisions link1="left_palm_link" link2="left_index_0_link" reason="adjacent"/>
  <disable_collisions link1="left_palm_link" link2="left_middle_0_link" reason="adjacent"/>
  <disable_collisions link1="left_palm_link" link2="left_ring_0_link" reason="adjacent"/>
  <disable_collisions link1="left_palm_link" link2="left_thumb_0_link" reason="adjacent"/>
  <disable_collisions link1="left_palm_link" link2="left_index_1_link" reason="always"/>
  <disable_collisions link1="left_palm_link" link2="left_middle_1_link" reason="always"/>
  <disable_collisions link1="left_palm_link" link2="left_ring_1_link" reason="always"/>
  <disable_collisions link1="right_palm_link" link2="right_index_0_link" reason="adjacent"/>
  <disable_collisions link1="right_palm_link" link2="right_middle_0_link" reason="adjacent"/>
  <disable_collisions link1="right_palm_link" link2="right_ring_0_link" reason="adjacent"/>
  <disable_collisions link1="right_palm_link" link2="right_thumb_0_link" reason="adjacent"/>
  <disable_collisions link1="right_palm_link" link2="right_index_1_link" reason="always"/>
  <disable_collisions link1="right_palm_link" link2="right_middle_1_link" reason="always"/>
  <disable_collisions link1="right_palm_link" link2="right_ring_1_link" reason="always"/>
  <disable_collisions link1="left_index_0_link" link2="left_index_1_link" reason="adjacent"/>
  <disable_collisions link1="left_middle_0_link" link2="left_middle_1_link" reason="adjacent"/>
  <disable_collisions link1="left_ring_0_link" link2="left_ring_1_link" reason="adjacent"/>
  <disable_collisions link1="left_thumb_0_link" link2="left_thumb_2_link" reason="adjacent"/>
  <disable_collisions link1="right_index_0_link" link2="right_index_1_link" reason="adjacent"/>
  <disable_collisions link1="right_middle_0_link" link2="right_middle_1_link" reason="adjacent"/>
  <disable_collisions link1="right_ring_0_link" link2="right_ring_1_link" reason="adjacent"/>
  <disable_collisions link1="right_thumb_0_link" link2="right_thumb_2_link" reason="adjacent"/>
  <disable_collisions link1="left_index_1_link" link2="left_index_2_link" reason="adjacent"/>
  <disable_collisions link1="left_middle_1_link" link2="left_middle_2_link" reason="adjacent"/>
  <disable_collisions link1="left_ring_1_link" link2="left_ring_2_link" reason="adjacent"/>
  <disable_collisions link1="right_index_1_link" link2="right_index_2_link" reason="adjacent"/>
  <disable_collisions link1="right_middle_1_link" link2="right_middle_2_link" reason="adjacent"/>
  <disable_collisions link1="right_ring_1_link" link2="right_ring_2_link" reason="adjacent"/>
  <disable_collisions link1="left_index_2_link" link2="left_index_3_link" reason="adjacent"/>
  <disable_collisions link1="left_index_2_link" link2="left_index_tip_link" reason="adjacent"/>
  <disable_collisions link1="left_middle_2_link" link2="left_middle_3_link" reason="adjacent"/>
  <disable_collisions link1="left_middle_2_link" link2="left_middle_tip_link" reason="adjacent"/>
  <disable_collisions link1="left_ring_2_link" link2="left_ring_3_link" reason="adjacent"/>
  <disable_collisions link1="left_ring_2_link" link2="left_ring_tip_link" reason="adjacent"/>
  <disable_collisions link1="left_thumb_2_link" link2="left_thumb_3_link" reason="adjacent"/>
  <disable_collisions link1="left_thumb_2_link" link2="left_thumb_tip_link" reason="adjacent"/>
  <disable_collisions link1="right_index_2_link" link2="right_index_3_link" reason="adjacent"/>
  <disable_collisions link1="right_index_2_link" link2="right_index_tip_link" reason="adjacent"/>
  <disable_collisions link1="right_middle_2_link" link2="right_middle_3_link" reason="adjacent"/>
  <disable_collisions link1="right_middle_2_link" link2="right_middle_tip_link" reason="adjacent"/>
  <disable_collisions link1="right_ring_2_link" link2="right_ring_3_link" reason="adjacent"/>
  <disable_collisions link1="right_ring_2_link" link2="right_ring_tip_link" reason="adjacent"/>
  <disable_collisions link1="right_thumb_2_link" link2="right_thumb_3_link" reason="adjacent"/>
  <disable_collisions link1="right_thumb_2_link" link2="right_thumb_tip_link" reason="adjacent"/>
  <disable_collisions link1="left_index_3_link" link2="left_index_tip_link" reason="adjacent"/>
  <disable_collisions link1="left_middle_3_link" link2="left_middle_tip_link" reason="adjacent"/>
  <disable_collisions link1="left_ring_3_link" link2="left_ring_tip_link" reason="adjacent"/>
  <disable_collisions link1="left_thumb_3_link" link2="left_thumb_tip_link" reason="adjacent"/>
  <disable_collisions link1="right_index_3_link" link2="right_index_tip_link" reason="adjacent"/>
  <disable_collisions link1="right_middle_3_link" link2="right_middle_tip_link" reason="adjacent"/>
  <disable_collisions link1="right_ring_3_link" link2="right_ring_tip_link" reason="adjacent"/>
  <disable_collisions link1="right_thumb_3_link" link2="right_thumb_tip_link" reason="adjacent"/>
  <never_seen_colliding link1="body_link" link2="left_upper_arm_link"/>
  <never_seen_colliding link1="body_link" link2="right_upper_arm_link"/>
  <never_seen_colliding link1="left_arm_base_link" link2="left_upper_arm_link"/>
  <never_seen_colliding link1="right_arm_base_link" link2="right_upper_arm_link"/>
  <never_seen_colliding link1="left_shoulder_link" link2="right_shoulder_link"/>
  <never_seen_colliding link1="left_wrist_1_link" link2="left_wrist_3_link"/>
  <never_seen_colliding link1="left_wrist_1_link" link2="left_flange"/>
  <never_seen_colliding link1="left_wrist_1_link" link2="left_index_0_link"/>
  <never_seen_colliding link1="left_wrist_1_link" link2="left_middle_0_link"/>
  <never_seen_colliding link1="left_wrist_1_link" link2="left_ring_0_link"/>
  <never_seen_colliding link1="left_wrist_1_link" link2="left_index_1_link"/>
  <never_seen_colliding link1="left_wrist_1_link" link2="left_middle_1_link"/>
  <never_seen_colliding link1="left_wrist_1_link" link2="left_ring_1_link"/>
  <never_seen_colliding link1="left_wrist_1_link" link2="left_index_2_link"/>
  <never_seen_colliding link1="left_wrist_1_link" link2="left_middle_2_link"/>
  <never_seen_colliding link1="left_wrist_1_link" link2="left_ring_2_link"/>
  <never_seen_colliding link1="right_wrist_1_link" link2="right_wrist_3_link"/>
  <never_seen_colliding link1="right_wrist_1_link" link2="right_flange"/>
  <never_seen_colliding link1="right_wrist_1_link" link2="right_index_0_link"/>
  <never_seen_colliding link1="right_wrist_1_link" link2="right_middle_0_link"/>
  <never_seen_colliding link1="right_wrist_1_link" link2="right_ring_0_link"/>
  <never_seen_colliding link1="right_wrist_1_link" link2="right_index_1_link"/>
  <never_seen_colliding link1="right_wrist_1_link" link2="right_middle_1_link"/>
  <never_seen_colliding link1="right_wrist_1_link" link2="right_ring_1_link"/>
  <never_seen_colliding link1="right_wrist_1_link" link2="right_index_2_link"/>
  <never_seen_colliding link1="right_wrist_1_link" link2="right_middle_2_link"/>
  <never_seen_colliding link1="right_wrist_1_link" link2="right_ring_2_link"/>
  <never_seen_colliding link1="right_wrist_1_link" link2="right_middle_tip_link"/>
  <never_seen_colliding link1="left_wrist_2_link" link2="left_index_0_link"/>
  <never_seen_colliding link1="left_wrist_2_link" link2="left_middle_0_link"/>
  <never_seen_colliding link1="left_wrist_2_link" link2="left_ring_0_link"/>
  <never_seen_colliding link1="left_wrist_2_link" link2="left_thumb_0_link"/>
  <never_seen_colliding link1="left_wrist_2_link" link2="left_index_1_link"/>
  <never_seen_colliding link1="left_wrist_2_link" link2="left_middle_1_link"/>
  <never_seen_colliding link1="left_wrist_2_link" link2="left_ring_1_link"/>
  <never_seen_colliding link1="left_wrist_2_link" link2="left_index_2_link"/>
  <never_seen_colliding link1="left_wrist_2_link" link2="left_middle_2_link"/>
  <never_seen_colliding link1="left_wrist_2_link" link2="left_ring_2_link"/>
  <never_seen_colliding link1="left_wrist_2_link" link2="left_thumb_2_link"/>
  <never_seen_colliding link1="left_wrist_2_link" link2="left_index_3_link"/>
  <never_seen_colliding link1="left_wrist_2_link" link2="left_middle_3_link"/>
  <never_seen_colliding link1="left_wrist_2_link" link2="left_ring_3_link"/>
  <never_seen_colliding link1="left_wrist_2_link" link2="left_thumb_3_link"/>
  <never_seen_colliding link1="left_wrist_2_link" link2="left_index_tip_link"/>
  <never_seen_colliding link1="left_wrist_2_link" link2="left_middle_tip_link"/>
  <never_seen_colliding link1="left_wrist_2_link" link2="left_ring_tip_link"/>
  <never_seen_colliding link1="left_wrist_2_link" link2="left_thumb_tip_link"/>
  <never_seen_colliding link1="right_wrist_2_link" link2="right_index_0_link"/>
  <never_seen_colliding link1="right_wrist_2_link" link2="right_middle_0_link"/>
  <never_seen_colliding link1="right_wrist_2_link" link2="right_ring_0_link"/>
  <never_seen_colliding link1="right_wrist_2_link" link2="right_thumb_0_link"/>
  <never_seen_colliding link1="right_wrist_2_link" link2="right_index_1_link"/>
  <never_seen_colliding link1="right_wrist_2_link" link2="right_middle_1_link"/>
  <never_seen_colliding link1="right_wrist_2_link" link2="right_ring_1_link"/>
  <never_seen_colliding link1="right_wrist_2_link" link2="right_index_2_link"/>
  <never_seen_colliding link1="right_wrist_2_link" link2="right_middle_2_link"/>
  <never_seen_colliding link1="right_wrist_2_link" link2="right_ring_2_link"/>
  <never_seen_colliding link1="right_wrist_2_link" link2="right_thumb_2_link"/>
  <never_seen_colliding link1="right_wrist_2_link" link2="right_index_3_link"/>
  <never_seen_colliding link1="right_wrist_2_link" link2="right_middle_3_link"/>
  <never_seen_colliding link1="right_wrist_2_link" link2="right_ring_3_link"/>
  <never_seen_colliding link1="right_wrist_2_link" link2="right_thumb_3_link"/>
  <never_seen_colliding link1="right_wrist_2_link" link2="right_index_tip_link"/>
  <never_seen_colliding link1="right_wrist_2_link" link2="right_middle_tip_link"/>
  <never_seen_colliding link1="right_wrist_2_link" link2="right_ring_tip_link"/>
  <never_seen_colliding link1="right_wrist_2_link" link2="right_thumb_tip_link"/>
  <never_seen_colliding link1="left_wrist_3_link" link2="left_index_1_link"/>  <!-- proven apart -->
  <never_seen_colliding link1="left_wrist_3_link" link2="left_middle_1_link"/>
  <never_seen_colliding link1="left_wrist_3_link" link2="left_ring_1_link"/>  <!-- proven apart -->
  <never_seen_colliding link1="left_wrist_3_link" link2="left_index_2_link"/>
  <never_seen_colliding link1="left_wrist_3_link" link2="left_middle_2_link"/>
  <never_seen_colliding link1="left_wrist_3_link" link2="left_ring_2_link"/>
  <never_seen_colliding link1="left_wrist_3_link" link2="left_thumb_2_link"/>
  <never_seen_colliding link1="left_wrist_3_link" link2="left_index_3_link"/>
  <never_seen_colliding link1="left_wrist_3_link" link2="left_middle_3_link"/>
  <never_seen_colliding link1="left_wrist_3_link" link2="left_ring_3_link"/>
  <never_seen_colliding link1="left_wrist_3_link" link2="left_thumb_3_link"/>
  <never_seen_colliding link1="left_wrist_3_link" link2="left_index_tip_link"/>
  <never_seen_colliding link1="left_wrist_3_link" link2="left_middle_tip_link"/>
  <never_seen_colliding link1="left_wrist_3_link" link2="left_ring_tip_link"/>
  <never_seen_colliding link1="left_wrist_3_link" link2="left_thumb_tip_link"/>
  <never_seen_colliding link1="left_wrist_3_link" link2="right_middle_tip_link"/>
  <never_seen_colliding link1="right_wrist_3_link" link2="right_index_1_link"/>  <!-- proven apart -->
  <never_seen_colliding link1="right_wrist_3_link" link2="right_middle_1_link"/>
  <never_seen_colliding link1="right_wrist_3_link" link2="right_ring_1_link"/>  <!-- proven apart -->
  <never_seen_colliding link1="right_wrist_3_link" link2="right_index_2_link"/>
  <never_seen_colliding link1="right_wrist_3_link" link2="right_middle_2_link"/>
  <never_seen_colliding link1="right_wrist_3_link" link2="right_ring_2_link"/>
  <never_seen_colliding link1="right_wrist_3_link" link2="right_thumb_2_link"/>
  <never_seen_colliding link1="right_wrist_3_link" link2="right_index_3_link"/>
  <never_seen_colliding link1="right_wrist_3_link" link2="right_middle_3_link"/>
  <never_seen_colliding link1="right_wrist_3_link" link2="right_ring_3_link"/>
  <never_seen_colliding link1="right_wrist_3_link" link2="right_thumb_3_link"/>
  <never_seen_colliding link1="right_wrist_3_link" link2="left_ring_tip_link"/>
  <never_seen_colliding link1="right_wrist_3_link" link2="right_index_tip_link"/>
  <never_seen_colliding link1="right_wrist_3_link" link2="right_middle_tip_link"/>
  <never_seen_colliding link1="right_wrist_3_link" link2="right_ring_tip_link"/>
  <never_seen_colliding link1="right_wrist_3_link" link2="right_thumb_tip_link"/>
  <never_seen_colliding link1="left_flange" link2="left_index_1_link"/>
  <never_seen_colliding link1="left_flange" link2="left_middle_1_link"/>
  <never_seen_colliding link1="left_flange" link2="left_ring_1_link"/>
  <never_seen_colliding link1="left_flange" link2="left_index_2_link"/>
  <never_seen_colliding link1="left_flange" link2="left_middle_2_link"/>
  <never_seen_colliding link1="left_flange" link2="left_ring_2_link"/>
  <never_seen_colliding link1="left_flange" link2="left_thumb_2_link"/>
  <never_seen_colliding link1="left_flange" link2="left_index_3_link"/>
  <never_seen_colliding link1="left_flange" link2="left_middle_3_link"/>
  <never_seen_colliding link1="left_flange" link2="left_ring_3_link"/>
  <never_seen_colliding link1="left_flange" link2="left_thumb_3_link"/>
  <never_seen_colliding link1="left_flange" link2="left_index_tip_link"/>
  <never_seen_colliding link1="left_flange" link2="left_middle_tip_link"/>
  <never_seen_colliding link1="left_flange" link2="left_ring_tip_link"/>
  <never_seen_colliding link1="left_flange" link2="left_thumb_tip_link"/>
  <never_seen_colliding link1="right_flange" link2="right_index_1_link"/>
  <never_seen_colliding link1="right_flange" link2="right_middle_1_link"/>
  <never_seen_colliding link1="right_flange" link2="right_ring_1_link"/>
  <never_seen_colliding link1="right_flange" link2="right_index_2_link"/>
  <never_seen_colliding link1="right_flange" link2="right_middle_2_link"/>
  <never_seen_colliding link1="right_flange" link2="right_ring_2_link"/>
  <never_seen_colliding link1="right_flange" link2="right_thumb_2_link"/>
  <never_seen_colliding link1="right_flange" link2="right_index_3_link"/>
  <never_seen_colliding link1="right_flange" link2="right_middle_3_link"/>
  <never_seen_colliding link1="right_flange" link2="right_ring_3_link"/>
  <never_seen_colliding link1="right_flange" link2="right_thumb_3_link"/>
  <never_seen_colliding link1="right_flange" link2="right_index_tip_link"/>
  <never_seen_colliding link1="right_flange" link2="right_middle_tip_link"/>
  <never_seen_colliding link1="right_flange" link2="right_ring_tip_link"/>
  <never_seen_colliding link1="right_flange" link2="right_thumb_tip_link"/>
  <never_seen_colliding link1="left_palm_link" link2="left_index_2_link"/>
  <never_seen_colliding link1="left_palm_link" link2="left_middle_2_link"/>
  <never_seen_colliding link1="left_palm_link" link2="left_ring_2_link"/>
  <never_seen_colliding link1="right_palm_link" link2="right_index_2_link"/>
  <never_seen_colliding link1="right_palm_link" link2="right_middle_2_link"/>
  <never_seen_colliding link1="right_palm_link" link2="right_ring_2_link"/>
  <never_seen_colliding link1="left_index_0_link" link2="left_middle_0_link"/>
  <never_seen_colliding link1="left_index_0_link" link2="left_ring_0_link"/>
  <never_seen_colliding link1="left_index_0_link" link2="left_thumb_0_link"/>
  <never_seen_colliding link1="left_index_0_link" link2="right_index_0_link"/>
  <never_seen_colliding link1="left_index_0_link" link2="right_middle_0_link"/>
  <never_seen_colliding link1="left_index_0_link" link2="left_middle_1_link"/>
  <never_seen_colliding link1="left_index_0_link" link2="left_ring_1_link"/>
  <never_seen_colliding link1="left_index_0_link" link2="right_middle_1_link"/>
  <never_seen_colliding link1="left_index_0_link" link2="left_index_2_link"/>
  <never_seen_colliding link1="left_index_0_link" link2="left_middle_2_link"/>
  <never_seen_colliding link1="left_index_0_link" link2="left_ring_2_link"/>
  <never_seen_colliding link1="left_index_0_link" link2="left_thumb_2_link"/>
  <never_seen_colliding link1="left_index_0_link" link2="right_middle_2_link"/>
  <never_seen_colliding link1="left_index_0_link" link2="left_index_3_link"/>
  <never_seen_colliding link1="left_index_0_link" link2="left_middle_3_link"/>
  <never_seen_colliding link1="left_index_0_link" link2="left_ring_3_link"/>
  <never_seen_colliding link1="left_index_0_link" link2="right_ring_3_link"/>
  <never_seen_colliding link1="left_index_0_link" link2="left_index_tip_link"/>
  <never_seen_colliding link1="left_index_0_link" link2="left_middle_tip_link"/>
  <never_seen_colliding link1="left_index_0_link" link2="left_ring_tip_link"/>
  <never_seen_colliding link1="left_index_0_link" link2="right_ring_tip_link"/>
  <never_seen_colliding link1="left_middle_0_link" link2="left_ring_0_link"/>
  <never_seen_colliding link1="left_middle_0_link" link2="left_thumb_0_link"/>
  <never_seen_colliding link1="left_middle_0_link" link2="right_index_0_link"/>
  <never_seen_colliding link1="left_middle_0_link" link2="right_ring_0_link"/>
  <never_seen_colliding link1="left_middle_0_link" link2="left_index_1_link"/>
  <never_seen_colliding link1="left_middle_0_link" link2="left_ring_1_link"/>
  <never_seen_colliding link1="left_middle_0_link" link2="right_ring_1_link"/>
  <never_seen_colliding link1="left_middle_0_link" link2="left_index_2_link"/>
  <never_seen_colliding link1="left_middle_0_link" link2="left_middle_2_link"/>
  <never_seen_colliding link1="left_middle_0_link" link2="left_ring_2_link"/>
  <never_seen_colliding link1="left_middle_0_link" link2="left_thumb_2_link"/>
  <never_seen_colliding link1="left_middle_0_link" link2="left_index_3_link"/>
  <never_seen_colliding link1="left_middle_0_link" link2="left_middle_3_link"/>
  <never_seen_colliding link1="left_middle_0_link" link2="left_ring_3_link"/>
  <never_seen_colliding link1="left_middle_0_link" link2="left_index_tip_link"/>
  <never_seen_colliding link1="left_middle_0_link" link2="left_middle_tip_link"/>
  <never_seen_colliding link1="left_middle_0_link" link2="left_ring_tip_link"/>
  <never_seen_colliding link1="left_middle_0_link" link2="right_middle_tip_link"/>
  <never_seen_colliding link1="left_middle_0_link" link2="right_thumb_tip_link"/>
  <never_seen_colliding link1="left_ring_0_link" link2="left_thumb_0_link"/>
  <never_seen_colliding link1="left_ring_0_link" link2="left_index_1_link"/>
  <never_seen_colliding link1="left_ring_0_link" link2="left_middle_1_link"/>
  <never_seen_colliding link1="left_ring_0_link" link2="left_index_2_link"/>
  <never_seen_colliding link1="left_ring_0_link" link2="left_middle_2_link"/>
  <never_seen_colliding link1="left_ring_0_link" link2="left_ring_2_link"/>
  <never_seen_colliding link1="left_ring_0_link" link2="left_thumb_2_link"/>
  <never_seen_colliding link1="left_ring_0_link" link2="right_index_2_link"/>
  <never_seen_colliding link1="left_ring_0_link" link2="right_thumb_2_link"/>
  <never_seen_colliding link1="left_ring_0_link" link2="left_index_3_link"/>
  <never_seen_colliding link1="left_ring_0_link" link2="left_middle_3_link"/>
  <never_seen_colliding link1="left_ring_0_link" link2="left_ring_3_link"/>
  <never_seen_colliding link1="left_ring_0_link" link2="right_index_3_link"/>
  <never_seen_colliding link1="left_ring_0_link" link2="right_middle_3_link"/>
  <never_seen_colliding link1="left_ring_0_link" link2="left_index_tip_link"/>
  <never_seen_colliding link1="left_ring_0_link" link2="left_middle_tip_link"/>
  <never_seen_colliding link1="left_ring_0_link" link2="left_ring_tip_link"/>
  <never_seen_colliding link1="left_ring_0_link" link2="right_index_tip_link"/>
  <never_seen_colliding link1="left_ring_0_link" link2="right_middle_tip_link"/>
  <never_seen_colliding link1="left_thumb_0_link" link2="right_ring_0_link"/>
  <never_seen_colliding link1="left_thumb_0_link" link2="left_index_1_link"/>
  <never_seen_colliding link1="left_thumb_0_link" link2="left_middle_1_link"/>
  <never_seen_colliding link1="left_thumb_0_link" link2="left_ring_1_link"/>
  <never_seen_colliding link1="left_thumb_0_link" link2="left_index_2_link"/>
  <never_seen_colliding link1="left_thumb_0_link" link2="left_middle_2_link"/>
  <never_seen_colliding link1="left_thumb_0_link" link2="left_ring_2_link"/>
  <never_seen_colliding link1="left_thumb_0_link" link2="right_thumb_2_link"/>
  <never_seen_colliding link1="left_thumb_0_link" link2="left_ring_3_link"/>
  <never_seen_colliding link1="left_thumb_0_link" link2="right_index_3_link"/>
  <never_seen_colliding link1="left_thumb_0_link" link2="right_thumb_3_link"/>
  <never_seen_colliding link1="left_thumb_0_link" link2="left_ring_tip_link"/>
  <never_seen_colliding link1="left_thumb_0_link" link2="right_index_tip_link"/>
  <never_seen_colliding link1="left_thumb_0_link" link2="right_thumb_tip_link"/>
  <never_seen_colliding link1="right_index_0_link" link2="right_middle_0_link"/>
  <never_seen_colliding link1="right_index_0_link" link2="right_ring_0_link"/>
  <never_seen_colliding link1="right_index_0_link" link2="right_thumb_0_link"/>
  <never_seen_colliding link1="right_index_0_link" link2="left_index_1_link"/>
  <never_seen_colliding link1="right_index_0_link" link2="right_middle_1_link"/>
  <never_seen_colliding link1="right_index_0_link" link2="right_ring_1_link"/>
  <never_seen_colliding link1="right_index_0_link" link2="left_ring_2_link"/>
  <never_seen_colliding link1="right_index_0_link" link2="left_thumb_2_link"/>
  <never_seen_colliding link1="right_index_0_link" link2="right_index_2_link"/>
  <never_seen_colliding link1="right_index_0_link" link2="right_middle_2_link"/>
  <never_seen_colliding link1="right_index_0_link" link2="right_ring_2_link"/>
  <never_seen_colliding link1="right_index_0_link" link2="right_thumb_2_link"/>
  <never_seen_colliding link1="right_index_0_link" link2="left_thumb_3_link"/>
  <never_seen_colliding link1="right_index_0_link" link2="right_index_3_link"/>
  <never_seen_colliding link1="right_index_0_link" link2="right_middle_3_link"/>
  <never_seen_colliding link1="right_index_0_link" link2="right_ring_3_link"/>
  <never_seen_colliding link1="right_index_0_link" link2="left_ring_tip_link"/>
  <never_seen_colliding link1="right_index_0_link" link2="left_thumb_tip_link"/>
  <never_seen_colliding link1="right_index_0_link" link2="right_index_tip_link"/>
  <never_seen_colliding link1="right_index_0_link" link2="right_middle_tip_link"/>
  <never_seen_colliding link1="right_index_0_link" link2="right_ring_tip_link"/>
  <never_seen_colliding link1="right_middle_0_link" link2="right_ring_0_link"/>
  <never_seen_colliding link1="right_middle_0_link" link2="right_thumb_0_link"/>
  <never_seen_colliding link1="right_middle_0_link" link2="right_index_1_link"/>
  <never_seen_colliding link1="right_middle_0_link" link2="right_ring_1_link"/>
  <never_seen_colliding link1="right_middle_0_link" link2="left_ring_2_link"/>
  <never_seen_colliding link1="right_middle_0_link" link2="right_index_2_link"/>
  <never_seen_colliding link1="right_middle_0_link" link2="right_middle_2_link"/>
  <never_seen_colliding link1="right_middle_0_link" link2="right_ring_2_link"/>
  <never_seen_colliding link1="right_middle_0_link" link2="right_thumb_2_link"/>
  <never_seen_colliding link1="right_middle_0_link" link2="left_index_3_link"/>
  <never_seen_colliding link1="right_middle_0_link" link2="left_ring_3_link"/>
  <never_seen_colliding link1="right_middle_0_link" link2="right_index_3_link"/>
  <never_seen_colliding link1="right_middle_0_link" link2="right_middle_3_link"/>
  <never_seen_colliding link1="right_middle_0_link" link2="right_ring_3_link"/>
  <never_seen_colliding link1="right_middle_0_link" link2="left_index_tip_link"/>
  <never_seen_colliding link1="right_middle_0_link" link2="left_middle_tip_link"/>
  <never_seen_colliding link1="right_middle_0_link" link2="left_ring_tip_link"/>
  <never_seen_colliding link1="right_middle_0_link" link2="left_thumb_tip_link"/>
  <never_seen_colliding link1="right_middle_0_link" link2="right_index_tip_link"/>
  <never_seen_colliding link1="right_middle_0_link" link2="right_middle_tip_link"/>
  <never_seen_colliding link1="right_middle_0_link" link2="right_ring_tip_link"/>
  <never_seen_colliding link1="right_ring_0_link" link2="right_thumb_0_link"/>
  <never_seen_colliding link1="right_ring_0_link" link2="left_ring_1_link"/>
  <never_seen_colliding link1="right_ring_0_link" link2="right_index_1_link"/>
  <never_seen_colliding link1="right_ring_0_link" link2="right_middle_1_link"/>
  <never_seen_colliding link1="right_ring_0_link" link2="left_ring_2_link"/>
  <never_seen_colliding link1="right_ring_0_link" link2="right_index_2_link"/>
  <never_seen_colliding link1="right_ring_0_link" link2="right_middle_2_link"/>
  <never_seen_colliding link1="right_ring_0_link" link2="right_ring_2_link"/>
  <never_seen_colliding link1="right_ring_0_link" link2="right_thumb_2_link"/>
  <never_seen_colliding link1="right_ring_0_link" link2="left_ring_3_link"/>
  <never_seen_colliding link1="right_ring_0_link" link2="right_index_3_link"/>
  <never_seen_colliding link1="right_ring_0_link" link2="right_middle_3_link"/>
  <never_seen_colliding link1="right_ring_0_link" link2="right_ring_3_link"/>
  <never_seen_colliding link1="right_ring_0_link" link2="left_middle_tip_link"/>
  <never_seen_colliding link1="right_ring_0_link" link2="left_ring_tip_link"/>
  <never_seen_colliding link1="right_ring_0_link" link2="right_index_tip_link"/>
  <never_seen_colliding link1="right_ring_0_link" link2="right_middle_tip_link"/>
  <never_seen_colliding link1="right_ring_0_link" link2="right_ring_tip_link"/>
  <never_seen_colliding link1="right_thumb_0_link" link2="right_index_1_link"/>
  <never_seen_colliding link1="right_thumb_0_link" link2="right_middle_1_link"/>
  <never_seen_colliding link1="right_thumb_0_link" link2="right_ring_1_link"/>
  <never_seen_colliding link1="right_thumb_0_link" link2="right_index_2_link"/>
  <never_seen_colliding link1="right_thumb_0_link" link2="right_middle_2_link"/>
  <never_seen_colliding link1="right_thumb_0_link" link2="right_ring_2_link"/>
  <never_seen_colliding link1="right_thumb_0_link" link2="left_index_3_link"/>
  <never_seen_colliding link1="right_thumb_0_link" link2="right_ring_3_link"/>
  <never_seen_colliding link1="right_thumb_0_link" link2="left_index_tip_link"/>
  <never_seen_colliding link1="right_thumb_0_link" link2="left_middle_tip_link"/>
  <never_seen_colliding link1="right_thumb_0_link" link2="left_ring_tip_link"/>
  <never_seen_colliding link1="right_thumb_0_link" link2="right_ring_tip_link"/>
  <never_seen_colliding link1="left_index_1_link" link2="left_ring_1_link"/>
  <never_seen_colliding link1="left_index_1_link" link2="left_ring_2_link"/>
  <never_seen_colliding link1="left_index_1_link" link2="left_thumb_2_link"/>
  <never_seen_colliding link1="left_index_1_link" link2="left_index_3_link"/>
  <never_seen_colliding link1="left_index_1_link" link2="left_ring_3_link"/>
  <never_seen_colliding link1="left_index_1_link" link2="left_index_tip_link"/>
  <never_seen_colliding link1="left_index_1_link" link2="left_ring_tip_link"/>
  <never_seen_colliding link1="left_middle_1_link" link2="right_ring_1_link"/>
  <never_seen_colliding link1="left_middle_1_link" link2="left_thumb_2_link"/>
  <never_seen_colliding link1="left_middle_1_link" link2="right_ring_2_link"/>
  <never_seen_colliding link1="left_middle_1_link" link2="left_middle_3_link"/>
  <never_seen_colliding link1="left_middle_1_link" link2="right_ring_3_link"/>
  <never_seen_colliding link1="left_middle_1_link" link2="left_middle_tip_link"/>
  <never_seen_colliding link1="left_middle_1_link" link2="right_index_tip_link"/>
  <never_seen_colliding link1="left_middle_1_link" link2="right_ring_tip_link"/>
  <never_seen_colliding link1="left_middle_1_link" link2="right_thumb_tip_link"/>
  <never_seen_colliding link1="left_ring_1_link" link2="left_index_2_link"/>
  <never_seen_colliding link1="left_ring_1_link" link2="left_thumb_2_link"/>
  <never_seen_colliding link1="left_ring_1_link" link2="left_index_3_link"/>
  <never_seen_colliding link1="left_ring_1_link" link2="left_ring_3_link"/>
  <never_seen_colliding link1="left_ring_1_link" link2="left_index_tip_link"/>
  <never_seen_colliding link1="left_ring_1_link" link2="left_ring_tip_link"/>
  <never_seen_colliding link1="left_ring_1_link" link2="right_index_tip_link"/>
  <never_seen_colliding link1="right_index_1_link" link2="right_ring_1_link"/>
  <never_seen_colliding link1="right_index_1_link" link2="left_thumb_2_link"/>
  <never_seen_colliding link1="right_index_1_link" link2="right_ring_2_link"/>
  <never_seen_colliding link1="right_index_1_link" link2="right_thumb_2_link"/>
  <never_seen_colliding link1="right_index_1_link" link2="right_index_3_link"/>
  <never_seen_colliding link1="right_index_1_link" link2="right_ring_3_link"/>
  <never_seen_colliding link1="right_index_1_link" link2="right_index_tip_link"/>
  <never_seen_colliding link1="right_index_1_link" link2="right_ring_tip_link"/>
  <never_seen_colliding link1="right_middle_1_link" link2="left_ring_2_link"/>
  <never_seen_colliding link1="right_middle_1_link" link2="right_thumb_2_link"/>
  <never_seen_colliding link1="right_middle_1_link" link2="left_index_3_link"/>
  <never_seen_colliding link1="right_middle_1_link" link2="left_ring_3_link"/>
  <never_seen_colliding link1="right_middle_1_link" link2="left_thumb_3_link"/>
  <never_seen_colliding link1="right_middle_1_link" link2="right_middle_3_link"/>
  <never_seen_colliding link1="right_middle_1_link" link2="left_index_tip_link"/>
  <never_seen_colliding link1="right_middle_1_link" link2="left_ring_tip_link"/>
  <never_seen_colliding link1="right_middle_1_link" link2="left_thumb_tip_link"/>
  <never_seen_colliding link1="right_middle_1_link" link2="right_middle_tip_link"/>
  <never_seen_colliding link1="right_ring_1_link" link2="left_middle_2_link"/>
  <never_seen_colliding link1="right_ring_1_link" link2="right_index_2_link"/>
  <never_seen_colliding link1="right_ring_1_link" link2="right_thumb_2_link"/>
  <never_seen_colliding link1="right_ring_1_link" link2="left_middle_3_link"/>
  <never_seen_colliding link1="right_ring_1_link" link2="left_ring_3_link"/>
  <never_seen_colliding link1="right_ring_1_link" link2="right_index_3_link"/>
  <never_seen_colliding link1="right_ring_1_link" link2="right_ring_3_link"/>
  <never_seen_colliding link1="right_ring_1_link" link2="left_middle_tip_link"/>
  <never_seen_colliding link1="right_ring_1_link" link2="left_ring_tip_link"/>
  <never_seen_colliding link1="right_ring_1_link" link2="right_index_tip_link"/>
  <never_seen_colliding link1="right_ring_1_link" link2="right_ring_tip_link"/>
  <never_seen_colliding link1="left_index_2_link" link2="right_thumb_2_link"/>
  <never_seen_colliding link1="left_index_2_link" link2="right_middle_tip_link"/>
  <never_seen_colliding link1="left_middle_2_link" link2="right_ring_2_link"/>
  <never_seen_colliding link1="left_middle_2_link" link2="right_thumb_2_link"/>
  <never_seen_colliding link1="left_middle_2_link" link2="right_ring_3_link"/>
  <never_seen_colliding link1="left_middle_2_link" link2="right_ring_tip_link"/>
  <never_seen_colliding link1="left_middle_2_link" link2="right_thumb_tip_link"/>
  <never_seen_colliding link1="left_ring_2_link" link2="left_thumb_2_link"/>
  <never_seen_colliding link1="left_ring_2_link" link2="right_thumb_2_link"/>
  <never_seen_colliding link1="left_ring_2_link" link2="right_thumb_3_link"/>
  <never_seen_colliding link1="left_ring_2_link" link2="right_thumb_tip_link"/>
  <never_seen_colliding link1="left_thumb_2_link" link2="right_index_2_link"/>
  <never_seen_colliding link1="left_thumb_2_link" link2="right_index_3_link"/>
  <never_seen_colliding link1="left_thumb_2_link" link2="right_index_tip_link"/>
  <never_seen_colliding link1="left_thumb_2_link" link2="right_ring_tip_link"/>
  <never_seen_colliding link1="right_middle_2_link" link2="left_middle_3_link"/>
  <never_seen_colliding link1="right_middle_2_link" link2="left_ring_3_link"/>
  <never_seen_colliding link1="right_middle_2_link" link2="left_index_tip_link"/>
  <never_seen_colliding link1="right_middle_2_link" link2="left_middle_tip_link"/>
  <never_seen_colliding link1="right_middle_2_link" link2="left_ring_tip_link"/>
  <never_seen_colliding link1="right_middle_2_link" link2="left_thumb_tip_link"/>
  <never_seen_colliding link1="right_ring_2_link" link2="left_middle_3_link"/>
  <never_seen_colliding link1="right_ring_2_link" link2="left_middle_tip_link"/>
  <never_seen_colliding link1="right_thumb_2_link" link2="left_index_3_link"/>
  <never_seen_colliding link1="right_thumb_2_link" link2="left_middle_3_link"/>
  <never_seen_colliding link1="right_thumb_2_link" link2="left_ring_3_link"/>
  <never_seen_colliding link1="right_thumb_2_link" link2="left_index_tip_link"/>
  <never_seen_colliding link1="right_thumb_2_link" link2="left_middle_tip_link"/>
  <never_seen_colliding link1="right_thumb_2_link" link2="left_ring_tip_link"/>
  <never_seen_colliding link1="left_index_3_link" link2="right_thumb_3_link"/>
  <never_seen_colliding link1="left_index_3_link" link2="right_index_tip_link"/>
  <never_seen_colliding link1="left_index_3_link" link2="right_middle_tip_link"/>
  <never_seen_colliding link1="left_index_3_link" link2="right_ring_tip_link"/>
  <never_seen_colliding link1="left_index_3_link" link2="right_thumb_tip_link"/>
  <never_seen_colliding link1="left_middle_3_link" link2="right_middle_3_link"/>
  <never_seen_colliding link1="left_middle_3_link" link2="right_index_tip_link"/>
  <never_seen_colliding link1="left_middle_3_link" link2="right_middle_tip_link"/>
  <never_seen_colliding link1="left_middle_3_link" link2="right_ring_tip_link"/>
  <never_seen_colliding link1="left_ring_3_link" link2="right_thumb_3_link"/>
  <never_seen_colliding link1="left_ring_3_link" link2="right_index_tip_link"/>
  <never_seen_colliding link1="left_ring_3_link" link2="right_middle_tip_link"/>
  <never_seen_colliding link1="left_ring_3_link" link2="right_thumb_tip_link"/>
  <never_seen_colliding link1="left_thumb_3_link" link2="right_index_tip_link"/>
  <never_seen_colliding link1="left_thumb_3_link" link2="right_thumb_tip_link"/>
  <never_seen_colliding link1="right_index_3_link" link2="left_ring_tip_link"/>
  <never_seen_colliding link1="right_middle_3_link" link2="left_index_tip_link"/>
  <never_seen_colliding link1="right_middle_3_link" link2="left_middle_tip_link"/>
  <never_seen_colliding link1="right_middle_3_link" link2="left_ring_tip_link"/>
  <never_seen_colliding link1="right_middle_3_link" link2="left_thumb_tip_link"/>
  <never_seen_colliding link1="right_ring_3_link" link2="left_middle_tip_link"/>
  <never_seen_colliding link1="right_thumb_3_link" link2="left_index_tip_link"/>
  <never_seen_colliding link1="right_thumb_3_link" link2="left_ring_tip_link"/>
  <never_seen_colliding link1="right_thumb_3_link" link2="left_thumb_tip_link"/>
  <never_seen_colliding link1="left_index_tip_link" link2="right_index_tip_link"/>
  <never_seen_colliding link1="left_index_tip_link" link2="right_middle_tip_link"/>
  <never_seen_colliding link1="left_index_tip_link" link2="right_ring_tip_link"/>
  <never_seen_colliding link1="left_index_tip_link" link2="right_thumb_tip_link"/>
  <never_seen_colliding link1="left_middle_tip_link" link2="right_index_tip_link"/>
  <never_seen_colliding link1="left_middle_tip_link" link2="right_middle_tip_link"/>
  <never_seen_colliding link1="left_middle_tip_link" link2="right_ring_tip_link"/>
  <never_seen_colliding link1="left_ring_tip_link" link2="right_index_tip_link"/>
  <never_seen_colliding link1="left_ring_tip_link" link2="right_middle_tip_link"/>
  <never_seen_colliding link1="left_ring_tip_link" link2="right_ring_tip_link"/>
  <never_seen_colliding link1="left_ring_tip_link" link2="right_thumb_tip_link"/>
  <never_seen_colliding link1="left_thumb_tip_link" link2="right_index_tip_link"/>
  <never_seen_colliding link1="left_thumb_tip_link" link2="right_middle_tip_link"/>
  <never_seen_colliding link1="left_thumb_tip_link" link2="right_ring_tip_link"/>
  <never_seen_colliding link1="left_thumb_tip_link" link2="right_thumb_tip_link"/>
  <!-- END generated collision pairs -->
</robot_groups>
