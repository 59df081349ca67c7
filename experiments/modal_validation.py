"""Modal validation (paper Sec 3.6, Table 4): natural frequencies at q = [0, 90 deg, 0, 0, 0, 0],
effective mass, frequencies along the weld path and a virtual hammer test.

With --calibrate, first fits the open parameters (weld_robot.flex.calibration) to Table 4's
experiment and writes them back to the parameters file.  Writes OUT/modal.json, mode_shapes.png,
frequencies_along_path.png and hammer_frf.png.
"""
from __future__ import annotations

import argparse
from pathlib import Path

import numpy as np

from weld_robot.dynamics import RobotDynamics
from weld_robot.flex.calibration import calibrate, write_back
from weld_robot.flex.validation import modal_validation
from weld_robot.params import DEFAULT_PARAMS, load_params


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--out", type=Path, default=Path("results/modal"))
    ap.add_argument("--params", type=Path, default=DEFAULT_PARAMS, help="parameters file")
    ap.add_argument("--calibrate", action="store_true", help="fit to Table 4 and write back")
    args = ap.parse_args(argv)
    params = load_params(args.params)
    dyn = RobotDynamics(params)
    fitted = None
    if args.calibrate:
        fit = calibrate(dyn, params)
        write_back(args.params, fit["fitted"])
        params = load_params(args.params)
        dyn = RobotDynamics(params)
        fitted = fit["fitted"] | {"at_bounds": fit["at_bounds"]}
        print(f"fitted {fit['fitted']} -> {np.round(fit['frequencies_hz'], 3)} Hz; wrote {args.params}")
    else:
        from weld_robot.flex.calibration import FIT_PARAMETERS, _get
        fitted = {fp.path: _get(params, fp.path) for fp in FIT_PARAMETERS}
    r = modal_validation(dyn, params, args.out, fitted)
    print("f (Hz):", np.round(r["frequencies_hz"][:5], 3), "vs experiment", r["paper_experiment_hz"])
    print("relative error:", np.round(r["relative_error"], 4),
          "effective mass first 3:", round(r["effective_mass_fraction_first3"], 4))
    print("hammer peaks matched:", np.round(r["hammer_peaks_matched_to_first3_hz"], 3))
    print(f"wrote {args.out / 'modal.json'}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
