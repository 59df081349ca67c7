# A weld program on the paper's robot (weld_robot.evaluation.program_plan): three welds on one
# workpiece in reach, two lines on its top face (z = 0.2934 m, the torch vertical) and the paper's
# arc from P_0 to P_f between them; from home, through the three, and back.  The scenario's own
# seam is the paper's arc (models/paper_task.yaml).  `weld-robot program --scenario
# models/paper_program.yaml` runs it.
robot:
  model: weld_robot.sdf
  frame: torch_tip
  q_start: [0.0, 1.0471975511965976, 0.0, 0.0, -1.0471975511965976, 0.0]   # rad: P_0
  gravity: 9.8062
  params: params.yaml
structure: weld_robot_structure.yaml
seam:
  segments:
    - arc: {to_joints: [0.08726646259971647, 0.7853981633974483, 0.20943951023931956, 0.2617993877991494, -1.1693705988362009, 0.0],
             radius: 0.6, centre_hint: [0.300, 0.495, 0.554]}
  orientation: interpolate
limits:
  velocity: [0.5, 0.5, 0.5, 0.5, 0.5, 0.5]                # rad/s
  acceleration: [5.0, 5.0, 5.0, 5.0, 5.0, 5.0]            # rad/s^2
  torque: [25.0, 12.0, 7.1, 16.0, 3.0, 5.0]               # N m, motor side
  jerk: [100.0, 100.0, 100.0, 100.0, 100.0, 100.0]        # rad/s^3, the air moves' (the acceleration limit in 50 ms)
bounds:
  lower: [0.0281, 0.0157, 0.0136]
  upper: [0.0445, 0.0376, 0.0454]
compensation: {mode: static}                             # the torch on each seam's start: its sag commanded away
program:
  home: [0.0, 1.2, 0.0, 0.0, -1.1, 0.0]                   # rad: the torch 0.12 m above the workpiece's top
  welds:
    - start: [-0.245, 1.1069, -0.0964, 0.0, -1.0105, -0.245]    # rad: the torch at [0.80, -0.20, 0.2934] m, vertical
      seam: {segments: [{line: {to: [0.80, -0.08, 0.2934]}}]}   # 0.12 m along +y on the top face
      travel_speed: 0.01                                   # m/s (a 5 mm fillet's order)
    - start: [0.0, 1.0471975511965976, 0.0, 0.0, -1.0471975511965976, 0.0]   # P_0: the paper's arc
      seam:
        segments:
          - arc: {to_joints: [0.08726646259971647, 0.7853981633974483, 0.20943951023931956, 0.2617993877991494, -1.1693705988362009, 0.0],
                   radius: 0.6, centre_hint: [0.300, 0.495, 0.554]}
        orientation: interpolate
      travel_speed: 0.01
    - start: [0.2276, 0.8834, 0.28, 0.0, -1.1634, 0.2276]         # rad: the torch at [0.95, 0.22, 0.2934] m, vertical
      seam: {segments: [{line: {to: [0.95, 0.10, 0.2934]}}]}    # 0.12 m along -y on the top face
      travel_speed: 0.01
