"""Modal validation (paper Sec 3.6, Table 4): the modes a hammer test at the torch would see at
q = [0, 90 deg, 0, 0, 0, 0], paired with Table 4, what dominates each, the effective mass as the
paper defines it, a virtual hammer test, and the natural frequencies along the weld path.  For a
scenario of another robot: the same at its start configuration and along its seam.  The model is
the scenario's (its ``structure:`` file or ``auto``, its tool); --params rebuilds the welding
robot's structure from another parameters file instead.

With --calibrate, first fits the welding robot's open parameters (weld_robot.flex.calibration,
through weld_robot.flex.fit) to the scenario's measurements, or to Table 4's
(models/table4_measurements.yaml) when it has none, and writes them back to the parameters file
(for models/params.yaml the model files are regenerated).  Writes OUT/modal.json,
mode_shapes.png, frequencies_along_path.png and hammer_frf.png.
"""
from __future__ import annotations

from pathlib import Path

import numpy as np

from weld_robot.cli.args import (OneLineParser, add_out_argument, add_task_arguments, check_before_work, fail,
                                 scenario_of)


def main(argv: list[str] | None = None, prog: str = "modal_validation") -> int:
    """Compute the modes (calibrating first with --calibrate) and write their files; the exit status."""
    ap = OneLineParser(prog=prog, description=__doc__)
    add_out_argument(ap, "results/modal")
    ap.add_argument("--params", type=Path, default=None,
                    help="the welding robot's parameters file (default: the scenario's, models/params.yaml)")
    ap.add_argument("--calibrate", action="store_true",
                    help="fit to the scenario's measurements (default Table 4's) and write back")
    add_task_arguments(ap)
    args = ap.parse_args(argv)
    check_before_work(ap, args)
    from weld_robot.along_path.tables import path_tables
    from weld_robot.flex.layout import weld_robot_structure
    from weld_robot.flex.model import FlexModel
    from weld_robot.flex.tool import with_tool
    from weld_robot.reports.modal import write_modal
    from weld_robot.robot.dynamics import weld_robot_dynamics
    from weld_robot.studies.modal import modal_validation
    from weld_robot.robot.params import load_params
    from weld_robot.task import build_task
    try:
        task = build_task(scenario_of(args))
        welding = task.dyn.params is not None
        if not welding and (args.params or args.calibrate):
            ap.error("--params and --calibrate are for the welding robot's scenarios")
        dyn, model, q = task.dyn, FlexModel(task.dyn, task.structure), task.q_start
        if welding:
            params_path = args.params or task.scenario.file(task.scenario.robot.params)
            if args.calibrate:
                calibrate_params(task, params_path)
                task = build_task(scenario_of(args))       # the scenario's structure, regenerated if it is the default
                dyn, model = task.dyn, FlexModel(task.dyn, task.structure)
            if args.params:                                # an explicit parameters file: its own structure
                params = load_params(params_path)
                dyn = weld_robot_dynamics(params, task.dyn.model_file, task.dyn.frame_name, tool=task.dyn.tool)
                model = FlexModel(dyn, with_tool(weld_robot_structure(params), dyn, dyn.tool))
            q = None
        r, extra = modal_validation(model, path_tables(dyn, task.path, task.q_start, model), q)
        write_modal(r, extra, model, args.out)
    except (ValueError, RuntimeError) as err:
        return fail(prog, err)
    print("f (Hz):", np.round(r["frequencies_hz"][:6], 3), " seen at the torch:",
          [m["seen_at_torch"] for m in r["modes"][:6]])
    for m in r.get("paired_modes", []):
        print(f"  Table 4 {m['experiment_hz']:.3f} Hz <-> mode {m['mode_index'] + 1} {m['model_hz']:.3f} Hz "
              f"({m['relative_error']:+.1%}); {m['dominant']}")
    print(f"effective mass, first 3 modes x 3 translations / moving mass: "
          f"{r['effective_mass']['first3_translations_over_moving_mass']:.1%}")
    print(f"wrote {args.out / 'modal.json'}")
    return 0


def calibrate_params(task, params_path: str | Path) -> None:
    """Fit the welding robot's open parameters to the task's measurements (Table 4's when it has
    none) and write them back to ``params_path`` (the model files too for models/params.yaml)."""
    from weld_robot.studies.calibration import measurements_of
    from weld_robot.flex.calibration import calibrate
    from weld_robot.reports.model_files import write_model_files
    from weld_robot.reports.params_file import write_values
    from weld_robot.robot.dynamics import weld_robot_dynamics
    from weld_robot.robot.params import DEFAULT_PARAMS, load_params
    from weld_robot.scenario import TABLE4_MEASUREMENTS
    from weld_robot.task import build_task
    params = load_params(params_path)
    source = task if task.scenario.measurements is not None else build_task(TABLE4_MEASUREMENTS)
    fit = calibrate(weld_robot_dynamics(params), params, [m.modes for m in measurements_of(source)],
                    source.scenario.measurements.fit)
    write_values(params_path, fit["fitted"])
    if Path(params_path).resolve() == DEFAULT_PARAMS.resolve():
        write_model_files(load_params(params_path))
    print(f"fitted {fit['fitted']} (at a bound: {fit['at_bounds'] or 'none'}) -> paired "
          f"{np.round(fit['frequencies_hz'], 3)} Hz; wrote {params_path}")
