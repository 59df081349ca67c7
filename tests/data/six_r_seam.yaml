# A seam for the generic 6R test arm (six_r_arm.urdf): a line and an arc across the torch's axis,
# a rounded corner and a weave; the structure generated from the URDF.
robot:
  model: six_r_arm.urdf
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
    - arc: {via: [0.6355, 0.19, 0.315], to: [0.6355, 0.205, 0.285]}
  blend_radius: 0.005
  orientation: fixed
  weave: {amplitude: 0.002, wavelength: 0.02}
limits:
  velocity: [3.0, 3.0, 3.0, 3.0, 3.0, 3.0]
  acceleration: [5.0, 5.0, 5.0, 5.0, 5.0, 5.0]
  torque: [50.0, 50.0, 50.0, 20.0, 20.0, 20.0]
bounds: {lower: [0.01, 0.01, 0.01], upper: [0.10, 0.20, 0.50]}
