"""The robot: parameters, its SDF, kinematics of any serial arm, passive links, inverse dynamics."""
