# A seam for the UR5-size test arm (ur5_like.urdf, from the UR5's published kinematics and masses):
# a line and an arc in the plane across the torch's axis (the torch points down at q_start), a
# rounded corner; the structure generated from the URDF, the drives harmonic-drive-like (i = 101).
robot:
  model: ur5_like.urdf
  frame: tool0
  q_start: [0.0, -1.2, 1.4, -1.8, -1.57, 0.0]     # rad; the torch at [-0.635, -0.109, 0.328] m, axis -z
  gravity: 9.81
structure: auto
material: {youngs_modulus: 7.0e10, shear_modulus: 2.6e10, density: 2700.0}
drive_defaults: {gear_ratio: 101.0, rotor_inertia: 7.0e-5, motor_damping: 0.05,
                 servo_stiffness: 60.0, reducer_stiffness: 8.0e4, reducer_damping: 40.0}
seam:
  segments:
    - line: {to: [-0.63545, -0.16, 0.32785]}
    - arc: {via: [-0.62, -0.19, 0.32785], to: [-0.59, -0.205, 0.32785]}
  blend_radius: 0.005
  orientation: fixed
limits:
  velocity: [3.15, 3.15, 3.15, 3.15, 3.15, 3.15]
  acceleration: [5.0, 5.0, 5.0, 5.0, 5.0, 5.0]
  torque: [1.48, 1.48, 1.48, 0.277, 0.277, 0.277]       # motor side: UR5's 150 / 28 N m over i = 101
bounds: {lower: [0.01, 0.01, 0.01], upper: [0.10, 0.20, 0.50]}
