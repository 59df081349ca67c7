# Frozen copy of models/params.yaml on the day the structure became a file (its task section
# removed): tests/flex/test_structure.py builds the reference matrices' model from it.
# Parameters of the series-parallel hybrid welding manipulator (Ban et al., MSSP 2024).
# Every number the code uses comes from here.  Units are SI unless a field's name says _deg.
# Paper tables: Table 1 (links), Table 2 (drives), Table 3 (bearings, damping row only), Eq 58
# (limits), Sec 5.1 (task).  Values marked "assumed" are not in the paper: models/README.md says why.

gravity: 9.8062                 # m/s^2, Sec 2.3

links:
  # length: m; com: m from the proximal pin (Table 1's L_s; "assumed" mid-length where Table 1 has "-");
  # mass: kg; inertia: kg m^2 about the centre of mass and the axis of the joint that swings the link.
  left_crank:        {length: 0.2,    com: 0.1,     mass: 1.677,  inertia: 8.40e-3}
  pull_rod:          {length: 0.6,    com: 0.3,     mass: 4.222,  inertia: 1.474e-1}
  rotating_arm_rear: {length: 0.2,    com: 0.1,     mass: 4.274,  inertia: 3.026e-2}   # com assumed
  rotating_arm_front: {length: 0.1725, com: 0.08625, mass: 2.0,   inertia: 3.026e-2}   # com assumed
  rear_arm:          {length: 0.6,    com: 0.3,     mass: 12.68,  inertia: 4.443e-1}
  auxiliary_rod:     {length: 0.26,   com: 0.13,    mass: 1.994,  inertia: 1.681e-2}
  right_crank:       {length: 0.3,    com: 0.15,    mass: 2.440,  inertia: 2.314e-2}
  forearm:           {length: 0.366,  com: 0.183,   mass: 3.699,  inertia: 7.633e-3}   # com assumed; inertia about its roll axis (joint 4)
  wrist:             {length: 0.257,  com: 0.1285,  mass: 3.145,  inertia: 2.816e-2}   # com assumed

# Drives 1..6 (Table 2).  rotor_inertia: kg m^2; motor_damping C_m: N m s/rad; servo_stiffness K_m:
# N m/rad; reducer_damping C_H: N m s/rad; reducer_stiffness K_H: N m/rad; gear_ratio i_H: -.
drives:
  - {rotor_inertia: 3.9e-3, motor_damping: 0.142, servo_stiffness: 130.0, reducer_damping: 76.2, reducer_stiffness: 1.27e5, gear_ratio: 100.0}
  - {rotor_inertia: 2.5e-3, motor_damping: 0.21,  servo_stiffness: 50.0,  reducer_damping: 76.2, reducer_stiffness: 1.8e5,  gear_ratio: 50.0}
  - {rotor_inertia: 2.5e-3, motor_damping: 0.21,  servo_stiffness: 50.0,  reducer_damping: 76.2, reducer_stiffness: 1.8e5,  gear_ratio: 50.0}
  - {rotor_inertia: 2.5e-3, motor_damping: 0.21,  servo_stiffness: 50.0,  reducer_damping: 76.2, reducer_stiffness: 1.8e5,  gear_ratio: 50.0}
  - {rotor_inertia: 1.5e-3, motor_damping: 0.34,  servo_stiffness: 80.0,  reducer_damping: 76.2, reducer_stiffness: 1.6e5,  gear_ratio: 80.0}
  - {rotor_inertia: 1.5e-3, motor_damping: 0.34,  servo_stiffness: 80.0,  reducer_damping: 76.2, reducer_stiffness: 1.6e5,  gear_ratio: 80.0}

# Crossed-roller bearings (Table 3).  The damping row is the paper's; its stiffness row repeats
# Table 2 and is not physical (docs/paper.md, item 7), so the stiffnesses are catalogue-order values: the
# translational one assumed, the tilt one fitted to Table 4 (bounds 1e5-1e7 N m/rad).
bearing:
  stiffness_translation: 5.0e8   # N/m, radial and axial (assumed)
  stiffness_tilt: 1e+07          # N m/rad, about the two axes normal to the pin (fitted, at its upper bound)
  damping_translation: 500.0     # N s/m (Table 3)
  damping_rotation: 700.0        # N m s/rad (Table 3)

# Flexible model (paper Sec 3).  Sections and material are not in the paper (assumed: circular tubes of
# cast aluminium); each element's density is set so that rho A L equals the link's Table 1 mass.
# Values marked "fitted" are calibrated to Table 4 by experiments/modal_validation.py --calibrate.
flex:
  youngs_modulus: 7.0e10         # Pa
  shear_modulus: 2.6e10          # Pa
  rayleigh_alpha: 0.0            # 1/s, beam damping C = alpha M + beta K
  rayleigh_beta: 2.0e-4          # s
  sections:                      # circular tubes: outer diameter and wall, m
    left_crank:         {outer_diameter: 0.0329196, wall: 0.010}   # outer_diameter fitted
    pull_rod:           {outer_diameter: 0.05, wall: 0.006}
    rotating_arm_rear:  {outer_diameter: 0.12, wall: 0.010}
    rotating_arm_front: {outer_diameter: 0.12, wall: 0.010}
    rear_arm:           {outer_diameter: 0.12, wall: 0.008}
    auxiliary_rod:      {outer_diameter: 0.05, wall: 0.006}
    right_crank:        {outer_diameter: 0.026356, wall: 0.010}    # outer_diameter fitted
    forearm:            {outer_diameter: 0.10, wall: 0.008}
    wrist:              {outer_diameter: 0.08, wall: 0.008}

# Link geometry the paper does not give (docs/paper.md, item 6); all assumed, see models/README.md.
geometry:
  shoulder_height: 0.45          # m, joint-2 axis above the base plane (joint 1 axis is the world z axis)
  shoulder_forward: 0.10         # m, joint-2 axis ahead of the joint-1 axis, along the waist x axis
  side_offset: 0.10              # m, the left/right parallelogram planes sit at y = +/- side_offset
  waist_mass: 10.0               # kg, turns about the vertical axis only
  waist_radius: 0.15             # m, solid-cylinder inertia of the waist
  torch_mass: 0.5                # kg, flange plus torch, lumped at the torch's centre
  torch_length: 0.15             # m, joint-6 centre to torch tip along the flange axis

# Limits of Eq 58: joint position |q| <= position_deg; |qdot| <= velocity; |qddot| <= acceleration;
# |tau_motor| <= torque (motor-side, N m).
limits:
  position_deg: [160.0, 120.0, 70.0, 170.0, 90.0, 180.0]
  velocity: 0.5                  # rad/s
  acceleration: 5.0              # rad/s^2
  torque: [25.0, 12.0, 7.1, 16.0, 3.0, 5.0]   # N m, motor side
