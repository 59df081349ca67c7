# Table 4's hammer test (Sec 3.6) as measurements, on the paper's task (the rest of this file is
# models/paper_task.yaml's, so that any experiment runs on it; a test holds the two alike).
# `experiments/modal_validation.py --calibrate` fits the two parallelograms' pin stiffnesses to f1
# and f2 through weld_robot.flex.fit and writes them back to params.yaml (pins.right, pins.left);
# f3 is held out, a prediction.  `experiments/calibrate.py --scenario models/table4_measurements.yaml`
# runs the same fit and writes a calibrated structure file instead.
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
             radius: 0.6, centre_hint: [0.300, 0.495, 0.554]}       # m, P_c
  orientation: interpolate                  # from P_0's torch attitude to P_f's
limits:                                     # Eq 58 (position limits: the SDF's)
  velocity: [0.5, 0.5, 0.5, 0.5, 0.5, 0.5]                # rad/s
  acceleration: [5.0, 5.0, 5.0, 5.0, 5.0, 5.0]            # rad/s^2
  torque: [25.0, 12.0, 7.1, 16.0, 3.0, 5.0]               # N m, motor side
bounds:                                     # Sec 5.1: [v_max m/s, a_max m/s^2, j_max m/s^3]
  lower: [0.0281, 0.0157, 0.0136]
  upper: [0.0445, 0.0376, 0.0454]
measurements:
  modes:
    - frequencies_hz: [6.836, 15.625, 23.438]      # Hz, Table 4's experiment
      at: {joints: [0.0, 1.5707963267948966, 0.0, 0.0, 0.0, 0.0]}   # rad: [0, 90, 0, 0, 0, 0] deg
  held_out: ["modes[0].frequencies_hz[2]"]         # f3 is predicted
  fit:                                             # the pins of each parallelogram (models/README.md)
    - bearing right_crank_pivot+pin_N+pin_M translation   # params.yaml's pins.right
    - bearing left_crank_pivot+pin_G+pin_F translation    # params.yaml's pins.left
