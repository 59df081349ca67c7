"""The main job: reproduce the paper end to end and write results/paper/summary.md.

Runs the robot model summary, the modal validation (Table 4), the NSGA-II optimisation (Fig 11,
Table 6) on both tasks (our reconstructed arc and the paper's arc length) with the paper's
population 50 and 50 generations, the exhaustive grid front that the reconstructed task's run is
held to (--grid points per variable, 30 by default; 0 to skip) and, beyond the paper, SMS-EMOA's
run with the same operators and budget held to it too (optimize_sms_emoa/), scheme B's tracking and
candidate figures (Fig 12-17), the quintic comparison (Fig 18) with the structure-aware laws at
scheme B, and with --laws the families' comparison of compare_laws.py (its quick settings, both
regimes).  About a minute and a half on two cores (without --laws).  Every stage writes under --out;
the optimisations and the grid resume from their checkpoints when run again.
"""
from __future__ import annotations

import time

from weld_robot.cli.args import OneLineParser, add_out_argument, add_run_arguments, check_before_work, fail


def main(argv: list[str] | None = None, prog: str = "reproduce_paper") -> int:
    """Run every stage into --out; the exit status."""
    ap = OneLineParser(prog=prog, description=__doc__)
    add_out_argument(ap, "results/paper")
    add_run_arguments(ap)
    ap.add_argument("--grid", type=int, default=30, help="exhaustive grid points per variable (0: none)")
    ap.add_argument("--laws", action="store_true", help="also compare the families of laws (compare_laws.py)")
    args = ap.parse_args(argv)
    if args.grid == 1 or args.grid < 0:
        ap.error(f"--grid {args.grid}: give 0 (no grid) or at least 2 points per variable")
    check_before_work(ap, args)
    try:
        return reproduce(args)
    except (ValueError, RuntimeError) as err:        # e.g. a checkpoint of other settings in --out
        return fail(prog, err)


class Stages:
    """Prints "[k/N] label", one k per stage, N counted from the stages this run has."""

    def __init__(self, labels: list[str]) -> None:
        self.labels, self.done = labels, 0

    def __call__(self, label: str) -> None:
        self.done += 1
        print(f"[{self.done}/{len(self.labels)}] {label}", flush=True)


def stage_labels(tasks: list[str], grid: bool, laws: bool) -> list[str]:
    """The stages a run has (their kinds, in order): what numbers its progress labels."""
    out = ["model", "modal"]
    for name in tasks:
        out.append(f"nsga2 {name}")
        if name == "reconstructed" and grid:
            out += ["grid", "sms-emoa"]
    out += ["scheme B", "quintic", "path error", "insensitivity"] + (["laws"] if laws else []) + ["summary"]
    return out


def reproduce(args) -> int:
    """Every stage of the main job (see the module docstring), into ``args.out``."""
    from weld_robot import paper
    from weld_robot.evaluation.evaluator import CandidateEvaluator
    from weld_robot.evaluation.tracking import track_path
    from weld_robot.optimisation.compare_laws import CompareSettings, compare_laws
    from weld_robot.optimisation.config import prepare_problem
    from weld_robot.optimisation.exhaustive import exhaustive_front
    from weld_robot.optimisation.run import RunSettings
    from weld_robot.reports.candidate import evaluate_and_report
    from weld_robot.reports.compare import write_compare
    from weld_robot.reports.exhaustive import without_front, write_exhaustive, write_front_quality
    from weld_robot.reports.files import write_json
    from weld_robot.reports.laws import write_laws
    from weld_robot.reports.modal import write_modal
    from weld_robot.reports.model import model_summary
    from weld_robot.reports.optimisation import optimisation_outputs, optimise
    from weld_robot.reports.summary import write_summary
    from weld_robot.evaluation.compare import FAST_HEADLINE
    from weld_robot.reports.path_error import write_path_error
    from weld_robot.reports.robustness import write_insensitivity
    from weld_robot.reports.tracking import write_tracking
    from weld_robot.scenario import TASKS
    pop, gen, out = args.pop, args.gen, args.out
    t0 = time.time()
    stage = Stages(stage_labels(list(TASKS), bool(args.grid), args.laws))
    problems = {name: prepare_problem(path, log=lambda s, n=name: print(f"[{n}] {s}")) for name, path in TASKS.items()}
    evs = {name: CandidateEvaluator(p.scenario) for name, p in problems.items()}   # the experiments' diagram
    ev = evs["reconstructed"]
    stage("robot model")
    models = {name: model_summary(e.task, out if name == "reconstructed" else out / name) for name, e in evs.items()}
    stage("modal validation")
    modal = write_modal(ev.flex_model, ev.tables, out / "modal")
    tasks, seconds, evaluations, exhaustive = {}, 0.0, 0, None
    for name, e in evs.items():
        where = "optimize" if name == "reconstructed" else f"{name}/optimize"
        problem = problems[name]
        stage(f"NSGA-II on the {name} task: population {pop}, {gen} generations, {args.workers} workers")
        t_opt = time.time()
        res = optimise(RunSettings(problem, pop=pop, gen=gen, seed=args.seed, workers=args.workers), out / where)
        seconds += time.time() - t_opt
        evaluations += res["n_eval"]
        overlay = None
        if name == "reconstructed" and args.grid:
            stage(f"exhaustive {args.grid}^3 grid on the {name} task")
            grid = exhaustive_front(problem, args.grid, out / "exhaustive", workers=args.workers)
            exhaustive = write_exhaustive(grid, out / "exhaustive", args.grid, problem)
            quality = write_front_quality(res, out / "exhaustive", out / where)
            exhaustive |= without_front(quality) | {"evaluations": res["n_eval"]}
            overlay = quality["front"]
            stage(f"SMS-EMOA on the {name} task (beyond the paper): the same operators and budget")
            sms = optimise(RunSettings(problem, pop=pop, gen=gen, seed=args.seed, workers=args.workers,
                                       algorithm="sms-emoa"), out / "optimize_sms_emoa")
            sms_quality = write_front_quality(sms, out / "exhaustive", out / "optimize_sms_emoa")
            exhaustive["sms_emoa"] = without_front(sms_quality)
        schemes = optimisation_outputs(res, e, out / where, overlay=overlay)
        limits = {s: e.evaluate(e.law("double_s", p["v_max"], p["a_max"], p["j_max"]))[0].as_dict()
                  for s, p in paper.TABLE6.items()}
        tasks[name] = {"model": models[name], "schemes": schemes, "table6_limits": limits,
                       "dir": "." if name == "reconstructed" else name}
    b = tasks["reconstructed"]["schemes"]["B"]
    stage("scheme B: candidate figures and tracking")
    evaluate_and_report(ev, ev.law("double_s", b["v_max_m_s"], b["a_max_m_s2"], b["j_max_m_s3"]),
                        out / "scheme_B", "scheme B")
    dyn = ev.dyn
    tracking = write_tracking(track_path(model_file=dyn.model_file, frame=dyn.frame_name, path=ev.path,
                                         q_start=ev.q_start, v_max=b["v_max_m_s"], a_max=b["a_max_m_s2"],
                                         j_max=b["j_max_m_s3"], config=ev.simulation, gravity=dyn.gravity),
                              out / "track_B")
    stage("quintic comparison")
    cmp = write_compare(ev, b, ev.task.upper, out / "compare")
    stage("the torch on the seam: path error without and with the static and the dynamic compensation")
    points = {f"scheme {k}": (v["v_max_m_s"], v["a_max_m_s2"], v["j_max_m_s3"])
              for k, v in tasks["reconstructed"]["schemes"].items()}
    points[f"fast {FAST_HEADLINE}"] = FAST_HEADLINE
    on_seam = write_path_error(ev, points, out / "path_error")
    stage(f"the laws with the model's frequencies off by up to 10 % at {FAST_HEADLINE}")
    robust = write_insensitivity(ev, FAST_HEADLINE, out / "robustness")
    laws = None
    if args.laws:
        stage("the families of laws (compare_laws)")
        laws = write_laws(compare_laws(CompareSettings(scenario=problems["reconstructed"].scenario, seed=args.seed,
                                                       workers=args.workers), out / "laws", optimise=optimise),
                          out / "laws")
    stage("summary")
    run = {"pop": pop, "gen": gen, "seed": args.seed, "evaluations": evaluations, "seconds": seconds,
           "workers": args.workers}
    path = write_summary(out, modal, tasks, cmp, tracking, run, exhaustive, laws, on_seam, robust)
    write_json(run, out / "run.json")
    print(cmp["verdict"])
    print(f"wrote {path} in {time.time() - t0:.0f} s")
    return 0
