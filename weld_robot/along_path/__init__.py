"""Physics tabulated along the weld path: IK and path-projected dynamics, the reduced structure
and its stepping (plain numpy, below the Drake systems)."""
