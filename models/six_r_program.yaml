# A weld program on the repository's generic 6R test arm (tests/data/six_r_arm.urdf, its structure
# generated from the URDF): two lines on a vertical plate (the torch's axis -x), from home and back.
# `weld-robot program --scenario models/six_r_program.yaml` runs it.
robot:
  model: ../tests/data/six_r_arm.urdf
  frame: tool0
  q_start: [0.0, -1.2, 1.4, -1.8, -1.57, 0.0]     # rad; the torch at [0.636, 0.109, 0.328] m, axis -x
  gravity: 9.81
structure: auto
material: {youngs_modulus: 7.0e10, shear_modulus: 2.6e10, density: 2700.0}
drive_defaults: {gear_ratio: 100.0, rotor_inertia: 1.0e-4, motor_damping: 0.1,
                 servo_stiffness: 100.0, reducer_stiffness: 1.0e5, reducer_damping: 50.0}
seam:
  segments:
    - line: {to: [0.6355, 0.16, 0.328]}
limits:
  velocity: [3.0, 3.0, 3.0, 3.0, 3.0, 3.0]                # rad/s
  acceleration: [5.0, 5.0, 5.0, 5.0, 5.0, 5.0]            # rad/s^2
  torque: [50.0, 50.0, 50.0, 20.0, 20.0, 20.0]            # N m, motor side
  jerk: [100.0, 100.0, 100.0, 100.0, 100.0, 100.0]        # rad/s^3
bounds: {lower: [0.01, 0.01, 0.01], upper: [0.10, 0.20, 0.50]}
compensation: {mode: static}
program:
  home: [0.0, -1.5, 1.6, -1.7, -1.57, 0.0]                # rad: the torch 0.12 m back from the plate
  welds:
    - start: [0.0, -1.2, 1.4, -1.8, -1.57, 0.0]           # the torch at [0.6355, 0.109, 0.328] m
      seam: {segments: [{line: {to: [0.6355, 0.16, 0.328]}}]}       # 5 cm along +y
      travel_speed: 0.01
    - start: [-0.1731, -1.2062, 1.4822, -1.8754, -1.565, -0.1731]   # the torch at [0.6355, 0.0, 0.30] m
      seam: {segments: [{line: {to: [0.6355, 0.0, 0.35]}}]}         # 5 cm up
      travel_speed: 0.01
      dwell_start: 0.2
      dwell_end: 0.3
