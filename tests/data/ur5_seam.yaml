# The UR5 of example-robot-data (its URDF unedited, BSD-3: example-robot-data/LICENSE) with a torch
# on tool0, a short line across its reach and the structure generated from the URDF; a tap test at
# q_start measured 7.5 and 19 Hz (the figures a new user's test gave).
robot:
  model: example-robot-data/robots/ur_description/urdf/ur5_robot.urdf
  frame: tool0
  q_start: [0.0, -1.9, 1.9, -1.57, -1.57, 0.0]     # rad
  gravity: 9.81
  tool: {mass: 1.2, centre_of_mass: [0.0, 0.0, 0.07], inertia: [0.004, 0.004, 0.001, 0.0, 0.0, 0.0],
         tcp: [0.0, 0.0, 0.15, 0.0, 0.0, 0.0]}
structure: auto
material: {youngs_modulus: 7.0e10, shear_modulus: 2.6e10, density: 2700.0}
drive_defaults: {gear_ratio: 101.0, rotor_inertia: 6.0e-5, motor_damping: 0.02,
                 servo_stiffness: 100.0, reducer_stiffness: 1.0e5, reducer_damping: 50.0}
seam:
  segments:
    - line: {to: [0.3493, 0.2093, 0.259]}
limits:
  velocity: [3.15, 3.15, 3.15, 3.2, 3.2, 3.2]
  acceleration: [8.0, 8.0, 8.0, 10.0, 10.0, 10.0]
  torque: [1.5, 1.5, 1.5, 0.3, 0.3, 0.3]
bounds: {lower: [0.01, 0.01, 0.01], upper: [0.10, 0.20, 0.50]}
measurements:
  modes:
    - frequencies_hz: [7.5, 19.0]
      at: {joints: [0.0, -1.9, 1.9, -1.57, -1.57, 0.0]}
