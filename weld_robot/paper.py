"""Every number the paper publishes that we compare with (Ban et al., MSSP 2024), in one place.

Inputs the paper gives (Tables 1-3, Eq 58, Sec 5.1) live in ``models/``; this module holds only
the published *results* and test conditions our results are set beside.
"""
from __future__ import annotations

# Sec 3.6, Table 4: natural frequencies at the test pose (hammer test and the paper's model)
TEST_POSE_DEG = (0.0, 90.0, 0.0, 0.0, 0.0, 0.0)
TABLE4_EXPERIMENT_HZ = (6.836, 15.625, 23.438)
TABLE4_MODEL_HZ = (6.892, 16.157, 24.293)
EFFECTIVE_MASS_FIRST3 = 0.8286          # fraction of the structure's mass in the first three modes

# Table 6: the three Pareto schemes ((v_max, a_max, j_max) in m/s, m/s^2, m/s^3; Ob1 s, Ob2 J, Ob3 mm)
TABLE6 = {
    "A": {"v_max": 0.044, "a_max": 0.037, "j_max": 0.045, "Ob1_s": 8.629, "Ob2_J": 147.0, "Ob3_mm": 0.001143},
    "B": {"v_max": 0.035, "a_max": 0.036, "j_max": 0.016, "Ob1_s": 11.281, "Ob2_J": 113.0, "Ob3_mm": 0.000631},
    "C": {"v_max": 0.029, "a_max": 0.016, "j_max": 0.014, "Ob1_s": 13.065, "Ob2_J": 98.0, "Ob3_mm": 0.000754},
}

# Sec 5.2, Fig 18: the quintic of scheme B's duration against scheme B
QUINTIC = {"energy_J": 113.06, "Ob3_mm": 0.001109, "energy_change": -0.0005, "Ob3_change": -0.43}

# The arc length that Table 6's three schemes imply with the standard dual-S (docs/paper.md, item 1)
IMPLIED_ARC_LENGTH_M = 0.2913
