"""The main job: reproduce the paper end to end and write results/paper/summary.md.

Runs the robot model summary, the modal validation (Table 4), the NSGA-II optimisation (Fig 11,
Table 6) on both tasks (our reconstructed arc and the paper's arc length) with the paper's
population 50 and 50 generations, the exhaustive grid front that the reconstructed task's run is
held to (--grid points per variable, 30 by default; 0 to skip) and, beyond the paper, SMS-EMOA's
run with the same operators and budget held to it too (optimize_sms_emoa/), scheme B's tracking and
candidate figures (Fig 12-17), the quintic comparison (Fig 18) with the structure-aware laws at
scheme B, and with --laws the families' comparison of compare_laws.py (its quick settings, both
regimes), and the paper robot's weld program (models/paper_program.yaml: three welds, the air moves
against Ruckig's and a wait).  Every stage writes under --out;
the optimisations and the grid resume from their checkpoints when run again.
"""
from __future__ import annotations

import time
from pathlib import Path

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
    out += ["scheme B", "quintic", "path error", "insensitivity"] + (["laws"] if laws else []) + ["program", "summary"]
    return out


def reproduce(args) -> int:
    """Every stage of the main job (see the module docstring), into ``args.out``."""
    from weld_robot.evaluation.plan import make_plan
    from weld_robot.optimisation.config import prepare_problem
    from weld_robot.reports.files import write_json
    from weld_robot.reports.summary import write_summary
    from weld_robot.scenario import TASKS, load_scenario
    t0 = time.time()
    stage = Stages(stage_labels(list(TASKS), bool(args.grid), args.laws))
    scenarios = {name: load_scenario(path) for name, path in TASKS.items()}
    _precheck(args, scenarios)
    problems = {name: prepare_problem(s, log=lambda text, n=name: print(f"[{n}] {text}")) for name, s in scenarios.items()}
    plans = {name: make_plan(s) for name, s in scenarios.items()}       # the experiments' diagram
    plan = plans["reconstructed"]
    modal = _model_and_modes(plans, args.out, stage)
    tasks, run, exhaustive = _optimisations(args, problems, plans, stage)
    b = tasks["reconstructed"]["schemes"]["B"]
    cmp, tracking, on_seam, robust = _studies(plan, b, tasks["reconstructed"]["schemes"], args.out, stage)
    laws = _laws(args, problems["reconstructed"], stage) if args.laws else None
    program = _program(args.out / "program", stage)
    stage("summary")
    path = write_summary(args.out, modal, tasks, cmp, tracking, run, exhaustive, laws, on_seam, robust, program)
    write_json(run, args.out / "run.json")
    print(cmp["verdict"])
    print(f"wrote {path} in {time.time() - t0:.0f} s")
    return 0


def _precheck(args, scenarios: dict) -> None:
    """Before any work: ValueError in one line when --out holds an optimisation's checkpoint of
    another run or version (what is known before the problems are prepared)."""
    from weld_robot.optimisation.run import precheck_checkpoint
    settings = {"pop": args.pop, "seed": args.seed, "gen": args.gen}
    for name, s in scenarios.items():
        where = args.out / ("optimize" if name == "reconstructed" else f"{name}/optimize")
        precheck_checkpoint(where, settings | {"algorithm": "nsga2"},
                            {"scenario": s.source, "scenario_sha256": s.digest()})
    if args.grid:
        precheck_checkpoint(args.out / "optimize_sms_emoa", settings | {"algorithm": "sms-emoa"},
                            {"scenario": scenarios["reconstructed"].source,
                             "scenario_sha256": scenarios["reconstructed"].digest()})


def _model_and_modes(plans: dict, out: Path, stage: Stages) -> dict:
    """The robot model of each task (model.json, arm_poses.png) and the modal validation
    (Table 4); returns modal.json's content."""
    from weld_robot.reports.modal import write_modal
    from weld_robot.reports.model import write_model
    from weld_robot.studies.modal import modal_validation
    from weld_robot.studies.model import model_summary
    stage("robot model")
    for name, p in plans.items():
        write_model(*model_summary(p.task), out if name == "reconstructed" else out / name)
    stage("modal validation")
    plan = plans["reconstructed"]
    modal, extra = modal_validation(plan.flex_model, plan.tables)
    write_modal(modal, extra, plan.flex_model, out / "modal")
    return modal


def _optimisations(args, problems: dict, plans: dict, stage: Stages) -> tuple[dict, dict, dict | None]:
    """NSGA-II on each task (Fig 11, Table 6), with the exhaustive grid and SMS-EMOA on the
    reconstructed one; returns each task's model, schemes and Table 6's limits evaluated, the
    run's totals and the grid's summary."""
    from weld_robot import paper
    from weld_robot.cli.jobs import optimisation_outputs, optimise
    from weld_robot.evaluation.plan import law_on
    from weld_robot.evaluation.simulate import evaluate
    from weld_robot.optimisation.run import RunSettings
    from weld_robot.studies.model import model_summary
    pop, gen, out = args.pop, args.gen, args.out
    tasks, seconds, evaluations, exhaustive = {}, 0.0, 0, None
    for name, plan in plans.items():
        where = "optimize" if name == "reconstructed" else f"{name}/optimize"
        problem = problems[name]
        stage(f"NSGA-II on the {name} task: population {pop}, {gen} generations, {args.workers} workers")
        t_opt = time.time()
        res = optimise(RunSettings(problem, pop=pop, gen=gen, seed=args.seed, workers=args.workers), out / where)
        seconds += time.time() - t_opt
        evaluations += res["n_eval"]
        overlay = None
        if name == "reconstructed" and args.grid:
            exhaustive, overlay = _grid_and_sms_emoa(args, problem, res, out / where, stage)
        schemes = optimisation_outputs(res, plan, out / where, overlay=overlay)
        limits = {s: evaluate(plan, [law_on(plan, "double_s", p["v_max"], p["a_max"], p["j_max"])])[0][0].as_dict()
                  for s, p in paper.TABLE6.items()}
        tasks[name] = {"model": model_summary(plan.task)[0], "schemes": schemes, "table6_limits": limits,
                       "dir": "." if name == "reconstructed" else name}
    run = {"pop": pop, "gen": gen, "seed": args.seed, "evaluations": evaluations, "seconds": seconds,
           "workers": args.workers}
    return tasks, run, exhaustive


def _grid_and_sms_emoa(args, problem, res: dict, where: Path, stage: Stages) -> tuple[dict, object]:
    """The exhaustive grid front the NSGA-II run is held to, and SMS-EMOA's run with the same
    operators and budget held to it too; returns the grid's summary and its front (Fig 11's overlay)."""
    from weld_robot.cli.jobs import optimise
    from weld_robot.optimisation.run import RunSettings
    from weld_robot.reports.exhaustive import read_front, write_exhaustive, write_front_quality
    from weld_robot.studies.exhaustive import against_exhaustive, exhaustive_front, without_front
    out = args.out
    stage(f"exhaustive {args.grid}^3 grid on the reconstructed task")
    grid = exhaustive_front(problem, args.grid, out / "exhaustive", workers=args.workers)
    exhaustive = write_exhaustive(grid, out / "exhaustive", args.grid, problem)
    front = read_front(out / "exhaustive")
    quality = against_exhaustive(res, front, out / "exhaustive")
    write_front_quality(quality, where)
    exhaustive |= without_front(quality) | {"evaluations": res["n_eval"]}
    stage("SMS-EMOA on the reconstructed task (beyond the paper): the same operators and budget")
    sms = optimise(RunSettings(problem, pop=args.pop, gen=args.gen, seed=args.seed, workers=args.workers,
                               algorithm="sms-emoa"), out / "optimize_sms_emoa")
    sms_quality = against_exhaustive(sms, front, out / "exhaustive")
    write_front_quality(sms_quality, out / "optimize_sms_emoa")
    exhaustive["sms_emoa"] = without_front(sms_quality)
    return exhaustive, quality["front"]


def _studies(plan, b: dict, schemes: dict, out: Path, stage: Stages) -> tuple[dict, dict, dict, dict]:
    """Scheme B's candidate and tracking (Fig 12-17), the quintic comparison (Fig 18), the torch
    on the seam and the laws' insensitivity at the fast point."""
    from weld_robot.evaluation.plan import law_on
    from weld_robot.reports.candidate import write_candidate
    from weld_robot.reports.compare import write_compare
    from weld_robot.reports.path_error import write_path_error
    from weld_robot.reports.robustness import write_insensitivity
    from weld_robot.reports.tracking import write_tracking
    from weld_robot.studies.candidate import evaluate_candidate
    from weld_robot.studies.compare import FAST_HEADLINE, compare
    from weld_robot.studies.on_seam import torch_on_seam
    from weld_robot.studies.robustness import insensitivity_at
    from weld_robot.studies.tracking import track_path
    x_b = (b["v_max_m_s"], b["a_max_m_s2"], b["j_max_m_s3"])
    stage("scheme B: candidate figures and tracking")
    write_candidate(*evaluate_candidate(plan, law_on(plan, "double_s", *x_b)), out / "scheme_B", "scheme B")
    dyn = plan.dyn
    tracking = write_tracking(track_path(model_file=dyn.model_file, frame=dyn.frame_name, path=plan.path,
                                         q_start=plan.q_start, v_max=x_b[0], a_max=x_b[1], j_max=x_b[2],
                                         config=plan.scenario.simulation, gravity=dyn.gravity), out / "track_B")
    stage("quintic comparison")
    cmp, records = compare(plan, b, plan.task.bounds[1])
    write_compare(cmp, records, out / "compare")
    stage("the torch on the seam: path error without and with the static and the dynamic compensation")
    points = {f"scheme {k}": (v["v_max_m_s"], v["a_max_m_s2"], v["j_max_m_s3"]) for k, v in schemes.items()}
    points[f"fast {FAST_HEADLINE}"] = FAST_HEADLINE
    on_seam, recs, corrections = torch_on_seam(plan, points)
    write_path_error(on_seam, recs, corrections, (plan.tables.flex.s, plan.tables.flex.static_full), out / "path_error")
    stage(f"the laws with the model's frequencies off by up to 10 % at {FAST_HEADLINE}")
    robust = insensitivity_at(plan, FAST_HEADLINE)
    write_insensitivity(robust, out / "robustness")
    return cmp, tracking, on_seam, robust


def _program(out: Path, stage: Stages) -> dict:
    """The paper robot's weld program (models/paper_program.yaml): its files under ``out``;
    returns program.json's content."""
    from weld_robot.reports.program import write_program
    from weld_robot.scenario import PAPER_PROGRAM, load_scenario
    from weld_robot.studies.program import program_study
    from weld_robot.studies.program_export import program_export
    from weld_robot.studies.program_summary import program_summary
    stage("a weld program on the paper's robot: three welds, the air moves against Ruckig's and a wait")
    study = program_study(load_scenario(PAPER_PROGRAM))
    export = program_export(study.program, study.air_plans, study.chosen, 100.0)
    summary = program_summary(study, export["summary"])
    write_program(summary, study.chosen, study.baseline, export, out)
    return summary


def _laws(args, problem, stage: Stages) -> dict:
    """The families of laws compared (compare_laws' quick settings, both regimes)."""
    from weld_robot.cli.jobs import optimise
    from weld_robot.reports.laws import write_laws
    from weld_robot.studies.compare_laws import CompareSettings, compare_laws
    stage("the families of laws (compare_laws)")
    cs = CompareSettings(scenario=problem.scenario, seed=args.seed, workers=args.workers)
    return write_laws(compare_laws(cs, args.out / "laws", optimise=optimise), args.out / "laws")
