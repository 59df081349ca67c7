<?xml version="1.0"?>
<!-- A UR5-size arm for testing, written from the published UR5 kinematics (DH: d1 0.089159, a2 -0.425,
     a3 -0.39225, d4 0.10915, d5 0.09465, d6 0.0823 m; alpha pi/2, 0, 0, pi/2, -pi/2, 0) and link masses
     (3.7, 8.393, 2.275, 1.219, 1.219, 0.1879 kg) with centres of mass in the DH frames as UR publishes them;
     inertias are solid cylinders about those centres (radius, length: 0.06 x 0.15, 0.06 x 0.425 and
     0.06 x 0.39225 along the links, 0.045 x 0.12 twice and 0.0375 x 0.0345 on the wrist axes), the
     approximation ur_description makes.  Each joint i sits at DH frame i-1 (its z the joint axis); the next
     joint is offset by Tz(d_i) Tx(a_i) Rx(alpha_i).  No meshes, no drake:rotor_inertia (the scenario's
     drive_defaults give the drives). -->
<robot name="ur5_like">
  <link name="base_link"/>
  <link name="shoulder_link"><inertial><origin xyz="0 -0.00193 0.063549" rpy="1.5708 0 0"/><mass value="3.7"/><inertia ixx="0.0102675" iyy="0.0102675" izz="0.00666" ixy="0" ixz="0" iyz="0"/></inertial></link>
  <link name="upper_arm_link"><inertial><origin xyz="-0.2125 0 0.11336" rpy="0 0 0"/><mass value="8.393"/><inertia ixx="0.0151074" iyy="0.133886" izz="0.133886" ixy="0" ixz="0" iyz="0"/></inertial></link>
  <link name="forearm_link"><inertial><origin xyz="-0.24225 0 0.0265" rpy="0 0 0"/><mass value="2.275"/><inertia ixx="0.004095" iyy="0.0312168" izz="0.0312168" ixy="0" ixz="0" iyz="0"/></inertial></link>
  <link name="wrist_1_link"><inertial><origin xyz="0 -0.01634 0.10735" rpy="1.5708 0 0"/><mass value="1.219"/><inertia ixx="0.00207992" iyy="0.00207992" izz="0.00123424" ixy="0" ixz="0" iyz="0"/></inertial></link>
  <link name="wrist_2_link"><inertial><origin xyz="0 0.01634 0.09285" rpy="-1.5708 0 0"/><mass value="1.219"/><inertia ixx="0.00207992" iyy="0.00207992" izz="0.00123424" ixy="0" ixz="0" iyz="0"/></inertial></link>
  <link name="wrist_3_link"><inertial><origin xyz="0 0 0.081141" rpy="0 0 0"/><mass value="0.1879"/><inertia ixx="8.46959e-05" iyy="8.46959e-05" izz="0.000132117" ixy="0" ixz="0" iyz="0"/></inertial></link>
  <link name="tool0"/>
  <joint name="shoulder_pan_joint" type="revolute"><parent link="base_link"/><child link="shoulder_link"/><origin xyz="0 0 0" rpy="0 0 0"/><axis xyz="0 0 1"/><limit lower="-6.2832" upper="6.2832" effort="150" velocity="3.15"/></joint>
  <joint name="shoulder_lift_joint" type="revolute"><parent link="shoulder_link"/><child link="upper_arm_link"/><origin xyz="0 0 0.089159" rpy="1.5708 0 0"/><axis xyz="0 0 1"/><limit lower="-6.2832" upper="6.2832" effort="150" velocity="3.15"/></joint>
  <joint name="elbow_joint" type="revolute"><parent link="upper_arm_link"/><child link="forearm_link"/><origin xyz="-0.425 0 0" rpy="0 0 0"/><axis xyz="0 0 1"/><limit lower="-6.2832" upper="6.2832" effort="150" velocity="3.15"/></joint>
  <joint name="wrist_1_joint" type="revolute"><parent link="forearm_link"/><child link="wrist_1_link"/><origin xyz="-0.39225 0 0" rpy="0 0 0"/><axis xyz="0 0 1"/><limit lower="-6.2832" upper="6.2832" effort="28" velocity="3.15"/></joint>
  <joint name="wrist_2_joint" type="revolute"><parent link="wrist_1_link"/><child link="wrist_2_link"/><origin xyz="0 0 0.10915" rpy="1.5708 0 0"/><axis xyz="0 0 1"/><limit lower="-6.2832" upper="6.2832" effort="28" velocity="3.15"/></joint>
  <joint name="wrist_3_joint" type="revolute"><parent link="wrist_2_link"/><child link="wrist_3_link"/><origin xyz="0 0 0.09465" rpy="-1.5708 0 0"/><axis xyz="0 0 1"/><limit lower="-6.2832" upper="6.2832" effort="28" velocity="3.15"/></joint>
  <joint name="tool0_fixed_joint" type="fixed"><parent link="wrist_3_link"/><child link="tool0"/><origin xyz="0 0 0.0823" rpy="0 0 0"/></joint>
</robot>
