"""Studies: what the experiments compute from plans and optimisation runs (the quintic
comparison, the torch on the seam, robustness, tracking, modal validation, calibration, the
families' comparison, the exhaustive grid, the schemes of a front).  They return results; the
reports write them."""
