# The paper's task with Table 6's arc length (0.2913 m, docs/paper.md, item 1): the same circle as
# paper_task.yaml (from P_0's torch position, in the plane and direction towards P_f's, R = 0.6 m),
# followed for 0.2913 m; the attitude still goes from P_0's torch attitude to P_f's.  The end
# configuration comes from IK (within the joint limits).
robot:
  model: weld_robot.sdf                     # the equivalent open chain (generated from params.yaml)
  frame: torch_tip
  q_start: [0.0, 1.0471975511965976, 0.0, 0.0, -1.0471975511965976, 0.0]   # rad: P_0 = [0, 60, 0, 0, -60, 0] deg
  gravity: 9.8062                           # m/s^2 (Sec 2.3)
  params: params.yaml                       # parallelogram links, drive map, Table 2 drives
structure: weld_robot_structure.yaml        # generated from params.yaml
seam:
  segments:
    - arc: {to_joints: [0.08726646259971647, 0.7853981633974483, 0.20943951023931956, 0.2617993877991494, -1.1693705988362009, 0.0],   # P_f = [5, 45, 12, 15, -67, 0] deg
             radius: 0.6, centre_hint: [0.300, 0.495, 0.554], length: 0.2913}
  orientation: interpolate                  # from P_0's torch attitude to P_f's
limits:                                     # Eq 58 (position limits: the SDF's)
  velocity: [0.5, 0.5, 0.5, 0.5, 0.5, 0.5]                # rad/s
  acceleration: [5.0, 5.0, 5.0, 5.0, 5.0, 5.0]            # rad/s^2
  torque: [25.0, 12.0, 7.1, 16.0, 3.0, 5.0]               # N m, motor side
bounds:                                     # Sec 5.1: [v_max m/s, a_max m/s^2, j_max m/s^3]
  lower: [0.0281, 0.0157, 0.0136]
  upper: [0.0445, 0.0376, 0.0454]
