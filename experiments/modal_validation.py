"""Modal validation (paper Sec 3.6, Table 4): natural frequencies at q = [0, 90 deg, 0, 0, 0, 0],
effective mass, frequencies along the weld path and a virtual hammer test.

With --calibrate, first fits the open parameters (weld_robot.flex.calibration) to Table 4's
experiment and writes them back to the parameters file (and, for models/params.yaml, regenerates
the model files).  Writes OUT/modal.json, mode_shapes.png, frequencies_along_path.png and
hammer_frf.png.
"""
from __future__ import annotations

from pathlib import Path

import numpy as np

from weld_robot.evaluation.path_tables import path_tables
from weld_robot.flex.calibration import FIT_PARAMETERS, calibrate, get_value
from weld_robot.flex.layout import weld_robot_structure
from weld_robot.flex.model import FlexModel
from weld_robot.robot.dynamics import weld_robot_dynamics
from weld_robot.robot.params import DEFAULT_PARAMS, load_params
from weld_robot.studies.cli import OneLineParser, add_task_arguments, fail, scenario_file
from weld_robot.studies.modal_report import modal_validation
from weld_robot.studies.model_files import write_model_files
from weld_robot.studies.params_file import write_values
from weld_robot.task import build_task


def main(argv: list[str] | None = None) -> int:
    ap = OneLineParser(prog="modal_validation", description=__doc__)
    ap.add_argument("--out", type=Path, default=Path("results/modal"))
    ap.add_argument("--params", type=Path, default=DEFAULT_PARAMS, help="the welding robot's parameters file")
    ap.add_argument("--calibrate", action="store_true", help="fit to Table 4 and write back")
    add_task_arguments(ap)
    args = ap.parse_args(argv)
    try:
        task = build_task(scenario_file(args))
        params = load_params(args.params)
        fitted = None
        if args.calibrate:
            fit = calibrate(weld_robot_dynamics(params), params)
            write_values(args.params, fit["fitted"])
            if args.params.resolve() == DEFAULT_PARAMS.resolve():
                write_model_files(load_params(args.params))
            params = load_params(args.params)
            fitted = fit["fitted"] | {"at_bounds": fit["at_bounds"]}
            print(f"fitted {fit['fitted']} -> {np.round(fit['frequencies_hz'], 3)} Hz; wrote {args.params}")
        else:
            fitted = {fp.path: get_value(params, fp.path) for fp in FIT_PARAMETERS}
        dyn = weld_robot_dynamics(params, task.dyn.model_file, task.dyn.frame_name)
        model = FlexModel(dyn, weld_robot_structure(params))
        tables = path_tables(dyn, task.path, task.q_start, model)
        r = modal_validation(model, tables, args.out, fitted)
    except (ValueError, RuntimeError) as err:
        return fail("modal_validation", err)
    print("f (Hz):", np.round(r["frequencies_hz"][:5], 3), "vs experiment", r["paper_experiment_hz"])
    print("relative error:", np.round(r["relative_error"], 4),
          "effective mass first 3:", round(r["effective_mass_fraction_first3"], 4))
    print("hammer peaks matched:", np.round(r["hammer_peaks_matched_to_first3_hz"], 3))
    print(f"wrote {args.out / 'modal.json'}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
