"""The main job: reproduce the paper end to end and write results/paper/summary.md.

Runs the robot model summary, the modal validation (Table 4), the NSGA-II optimisation (Fig 11,
Table 6; reduced population and generations by default, --full for the paper's 50 x 50), scheme B's
tracking and candidate figures (Fig 12-17) and the quintic comparison (Fig 18).  Every stage writes
under --out; the optimisation resumes from its checkpoint when run again.
"""
from __future__ import annotations

import json
import time
from pathlib import Path

from weld_robot.candidate import CandidateEvaluator
from weld_robot.config import load_simulation_config
from weld_robot.dynamics import RobotDynamics
from weld_robot.flex.calibration import FIT_PARAMETERS, _get
from weld_robot.flex.validation import modal_validation
from weld_robot.optimize import RunSettings, run_nsga2
from weld_robot.profiles import DoubleS
from weld_robot.report import model_summary
from weld_robot.robot_model import DEFAULT_SDF, TORCH_FRAME
from weld_robot.study import OneLineParser, compare, evaluate_and_report, optimization_outputs
from weld_robot.summary import write_summary
from weld_robot.tracking import track_arc


def main(argv: list[str] | None = None) -> int:
    ap = OneLineParser(prog="reproduce_paper", description=__doc__)
    ap.add_argument("--out", type=Path, default=Path("results/paper"))
    ap.add_argument("--full", action="store_true", help="the paper's population 50, 50 generations")
    ap.add_argument("--pop", type=int, default=None)
    ap.add_argument("--gen", type=int, default=None)
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--workers", type=int, default=2)
    args = ap.parse_args(argv)
    pop = args.pop or (50 if args.full else 20)
    gen = args.gen or (50 if args.full else 10)
    out = args.out
    t0 = time.time()
    dyn = RobotDynamics()
    print("[1/6] robot model"); model = model_summary(dyn, out)
    print("[2/6] modal validation")
    fitted = {fp.path: _get(dyn.params, fp.path) for fp in FIT_PARAMETERS}
    modal = modal_validation(dyn, dyn.params, out / "modal", fitted)
    print(f"[3/6] NSGA-II: population {pop}, {gen} generations, {args.workers} workers")
    t_opt = time.time()
    res = run_nsga2(RunSettings(pop=pop, gen=gen, seed=args.seed, workers=args.workers), out / "optimize")
    seconds = time.time() - t_opt
    ev = CandidateEvaluator()
    schemes = optimization_outputs(res, ev, out / "optimize")
    b = schemes["B"]
    print("[4/6] scheme B: candidate figures and tracking")
    evaluate_and_report(ev, DoubleS(0.0, ev.length, b["v_max_m_s"], b["a_max_m_s2"], b["j_max_m_s3"]),
                        out / "scheme_B", "scheme B")
    p = dyn.params
    tracking = track_arc(model_file=DEFAULT_SDF, frame=TORCH_FRAME, q_start=p.task.q_start,
                         q_end=p.task.q_end, radius=p.task.radius, centre=p.task.centre,
                         v_max=b["v_max_m_s"], a_max=b["a_max_m_s2"], j_max=b["j_max_m_s3"],
                         config=load_simulation_config(), gravity=p.gravity, out_dir=out / "track_B")
    print("[5/6] quintic comparison")
    cmp = compare(ev, b, p.task.upper, out / "compare")
    print("[6/6] summary")
    run = {"mode": "full" if args.full else "reduced", "pop": pop, "gen": gen, "seed": args.seed,
           "evaluations": res["n_eval"], "seconds": seconds}
    path = write_summary(out, model, modal, schemes, cmp, tracking, run)
    (out / "run.json").write_text(json.dumps(run, indent=2))
    print(cmp["verdict"])
    print(f"wrote {path} in {time.time() - t0:.0f} s")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
