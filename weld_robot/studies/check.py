"""An exported plan checked on a model: its joint samples replayed as a controller interpolates them,
on any scenario's robot (the robot as it really is, a calibrated model, the plan's own), and the
torch's path error against the seam.

* :func:`read_plan` reads an export's folder (plan.json says what it is: ``format.kind``) into
  :class:`PlanSamples`; :func:`check_samples` takes samples, wherever they come from (a plan's
  export, a weld program's), and a scenario.
* ``mode`` "reference": the reference diagram's plant loop (the drives' servo, stable by
  construction) tracks the samples' quintic interpolant, the drives and the full structure ride
  on the plant's motion, over the motion and the scenario's hold; "quick": forward kinematics of
  the samples plus the model's quasi-static deflection there (its static equilibrium under
  gravity and the samples' inertial load: no vibration).
* The path error e(t) (6,) = [torch position minus the seam's at the samples' arc length s(t)
  (m); the rotation vector from the seam's attitude to the torch's (rad)], the torch the rigid
  forward kinematics of the joints plus the structure's elastic displacement; its maximum, RMS
  and end value over the plan's weld window (:mod:`weld_robot.evaluation.path_error`), and Eq 58
  on the checked model.
"""
from __future__ import annotations

import dataclasses as dc
import json
from pathlib import Path

import numpy as np

from weld_robot.evaluation.objectives import metrics_of
from weld_robot.evaluation.path_error import path_error
from weld_robot.evaluation.record import records_from_logs
from weld_robot.flex.model import FlexModel
from weld_robot.flex.response import elastic_start
from weld_robot.progress import progress_bar
from weld_robot.robot.kinematics import rotation_error
from weld_robot.scenario import Scenario
from weld_robot.studies.measured import is_number
from weld_robot.systems.diagrams import build_replay_diagram, run_diagram
from weld_robot.systems.sampled_command import SampledCommand
from weld_robot.task import build_task
from weld_robot.trajectory.corrected import small_rotation
from weld_robot.trajectory.interpolation import limits_report

MODES = ("reference", "quick")
KINDS = ("weld_robot.plan",)          # the exports whose samples :func:`read_plan` reads
SEAM_TOLERANCE = 1e-6                 # m: the scenario's seam must be the plan's to this
QUICK_POINTS = 600                    # the quick mode's samples over the motion, at most


@dc.dataclass(frozen=True)
class PlanSamples:
    """Joint samples to check: t (m,) s, q, qd, qdd (m, n) rad, rad/s, rad/s^2, s (m,) m the arc
    length along the seam at each, the joints' names, the motion's duration (s), the weld window
    (t0, t1) s, and what the export predicted (``predicted``: its path error metrics, or None),
    its seam points (m, 3) m (None: not known) and ``start_s``, the time in the exported timeline
    that t counts from (s)."""
    t: np.ndarray
    q: np.ndarray
    qd: np.ndarray
    qdd: np.ndarray
    s: np.ndarray
    joint_names: tuple[str, ...]
    duration: float
    weld_window: tuple[float, float]
    kind: str = "weld_robot.plan"
    source: str = ""
    predicted: dict | None = None
    seam_points: np.ndarray | None = None
    start_s: float = 0.0


@dc.dataclass(frozen=True)
class _Timing:
    """What a record needs of a law: its duration and weld window."""
    duration: float
    window: tuple[float, float]

    def cruise(self) -> tuple[float, float]:
        return self.window


def read_columns(path: Path) -> dict[str, np.ndarray]:
    """A CSV with a header as its columns (header name: values (m,)); ValueError naming the file
    when it is empty or not numbers under its header."""
    if not path.is_file():
        raise ValueError(f"{path}: no such file (the folder is not a whole export: write it again)")
    text = path.read_text().splitlines()
    if not text:
        raise ValueError(f"{path}: empty")
    header = text[0].split(",")
    rows = []
    for k, line in enumerate(text[1:], start=2):
        if not line.strip():
            continue
        cells = line.split(",")
        try:
            rows.append([float(x) for x in cells])
        except ValueError:
            c = next(i for i, x in enumerate(cells) if not is_number(x))
            name = header[c] if c < len(header) else f"{c + 1} (beyond the header's {len(header)})"
            raise ValueError(f"{path}: row {k}, column {name}: {cells[c]!r} is not a number") from None
    rows = np.array(rows)
    if rows.ndim != 2 or rows.shape[1] != len(header):
        raise ValueError(f"{path}: rows do not match its {len(header)} columns")
    return {name: rows[:, k] for k, name in enumerate(header)}


def read_plan(folder: str | Path) -> PlanSamples:
    """An export's samples (plan.json, trajectory.csv, torch.csv under ``folder``).

    Raises:
        ValueError: a folder that is not an export this reads, or files that do not fit it.
    """
    folder = Path(folder)
    if not folder.is_dir():
        raise ValueError(f"{folder}: no such folder (give the folder weld-robot export or weld-robot program wrote)")
    meta = folder / "plan.json"
    if not meta.is_file():
        raise ValueError(f"{folder}: no plan.json (give the folder weld-robot export wrote)")
    try:
        plan = json.loads(meta.read_text())
    except json.JSONDecodeError as err:
        raise ValueError(f"{meta}: not JSON ({err})") from None
    kind = plan.get("format", {}).get("kind")
    if kind not in KINDS:
        raise ValueError(f"{meta}: format.kind = {kind!r}; this reads {', '.join(KINDS)} (an export of this version)")
    names = tuple(plan["joint_names"])
    tr, torch = read_columns(folder / "trajectory.csv"), read_columns(folder / "torch.csv")
    want = [f"{j}_{part}" for part in ("position", "velocity", "acceleration") for j in names]
    missing = [c for c in ["t", *want] if c not in tr]
    if missing:
        raise ValueError(f"{folder / 'trajectory.csv'}: no column {missing[0]!r} (plan.json's joints: {', '.join(names)})")
    if len(torch["t"]) != len(tr["t"]) or not np.allclose(torch["t"], tr["t"]):
        raise ValueError(f"{folder}: trajectory.csv and torch.csv have different sample times")
    cols = lambda part: np.column_stack([tr[f"{j}_{part}"] for j in names])
    seam = np.column_stack([torch[k] + torch["d" + k] - torch["e" + k] for k in "xyz"])
    return PlanSamples(tr["t"], cols("position"), cols("velocity"), cols("acceleration"), torch["s"], names,
                       float(plan["duration_s"]), tuple(plan["weld_window_s"]), kind, str(folder),
                       plan.get("torch_path_error", {}).get("with_this_plan"), seam)


def _seam_checked(task, samples: PlanSamples) -> None:
    """ValueError when the scenario's seam is not the plan's, or its joints are not the plan's."""
    names = task.dyn.arm.joint_names
    if tuple(names) != tuple(samples.joint_names):
        raise ValueError(f"the scenario's robot has joints {', '.join(names)}; the plan's are "
                         f"{', '.join(samples.joint_names)}")
    if samples.seam_points is not None:
        gap = np.linalg.norm(task.path.position(samples.s) - samples.seam_points, axis=1)
        k = int(np.argmax(gap))
        if gap[k] > SEAM_TOLERANCE:
            raise ValueError(f"the scenario's seam is not the plan's: {gap[k] * 1e3:.4g} mm apart at s = "
                             f"{samples.s[k]:.4g} m (check a plan on a model of the same seam)")


def torch_error(task, q: np.ndarray, elastic: np.ndarray, s: np.ndarray) -> np.ndarray:
    """e (m, 6) [m; rad]: the torch (forward kinematics of q (m, n) plus the elastic displacement
    (m, 6) [m; rad], world frame) against the seam's pose at arc lengths s (m,)."""
    arm = task.dyn.arm
    ctx = arm.plant.CreateDefaultContext()
    out = np.empty((len(q), 6))
    for k, (qk, dk) in enumerate(zip(q, elastic)):
        arm.set_state(ctx, qk)
        X = arm.pose(ctx)
        R = small_rotation(dk[3:]) @ X.rotation().matrix()
        out[k, :3] = X.translation() + dk[:3] - task.path.position(np.array(s[k]))
        out[k, 3:] = rotation_error(R, task.path.rotation(float(s[k])))
    return out


def _error_metrics(t: np.ndarray, e: np.ndarray, samples: PlanSamples) -> dict:
    zero = np.zeros_like(e)
    full = path_error(t, e, zero, zero, zero, samples.duration, samples.weld_window)
    return {k: full[k] for k in ("path_error_max_mm", "path_error_rms_mm", "path_error_end_mm",
                                 "path_error_max_mrad", "path_error_rms_mrad", "path_error_end_mrad")}


def _quick(task, samples: PlanSamples) -> tuple[dict, np.ndarray, np.ndarray, np.ndarray]:
    """Forward kinematics plus the quasi-static deflection at (a decimation of) the samples."""
    model = FlexModel(task.dyn, task.structure)
    moving = samples.t <= samples.duration + 1e-9
    idx = np.flatnonzero(moving)
    idx = np.unique(np.r_[idx[:: max(1, int(np.ceil(len(idx) / QUICK_POINTS)))], idx[-1],
                          np.searchsorted(samples.t, samples.weld_window)]).clip(0, len(samples.t) - 1)
    elastic = np.array([elastic_start(model, samples.q[k], samples.qd[k], samples.qdd[k]).torch_total for k in idx])
    e = torch_error(task, samples.q[idx], elastic, samples.s[idx])
    lim = task.limits
    eq58 = limits_report(samples.t, samples.q, samples.qd, samples.qdd, lim.velocity, lim.acceleration)
    tau = np.abs(task.dyn.drive_torques(samples.q[idx], samples.qd[idx], samples.qdd[idx]).motor).max(axis=0)
    torque = tau / np.asarray(lim.torque, float)
    within = np.all(samples.q >= lim.lower - 1e-12) and np.all(samples.q <= lim.upper + 1e-12)
    feasible = bool(eq58["within_limits"] and np.all(torque <= 1.0) and within)
    summary = {"feasible_under_eq58": feasible, "position_within_limits": bool(within),
               "interpolation": eq58, "motor_torque_over_limit": torque,
               "binding_constraint": _binding(eq58, tau, torque, lim)}
    return summary, samples.t[idx], e, samples.s[idx]


def _binding(eq58: dict, tau: np.ndarray, torque: np.ndarray, lim) -> str:
    """The quick check's limit nearest its bound (or furthest over), in words: a joint's velocity or
    acceleration as a controller's interpolant reaches it, or a drive's torque at the samples."""
    found = [(float(torque[j]), f"drive {j + 1} motor-side torque {tau[j]:.4g} N m against its limit "
                                f"{lim.torque[j]:g} N m at the samples") for j in range(len(torque))]
    for kind in ("quintic", "cubic"):
        for what, unit, limits in (("velocity", "rad/s", lim.velocity), ("acceleration", "rad/s^2", lim.acceleration)):
            ratio = np.asarray(eq58[kind][f"{what}_over_limit"], float)
            found += [(float(ratio[j]), f"joint {j + 1} {what} {ratio[j] * limits[j]:.4g} {unit} against its limit "
                                        f"{limits[j]:g} {unit} as the {kind} interpolant reaches it")
                      for j in range(len(ratio))]
    ratio, words = max(found, key=lambda x: x[0])
    return f"{words} ({ratio:.3g} x)"


def _reference(scenario: Scenario, task, samples: PlanSamples):
    """The samples replayed on the reference diagram's loop and structure; (summary, t, e, s)."""
    model = FlexModel(task.dyn, task.structure)
    sim = scenario.simulation
    t_end = samples.duration + sim.hold
    ld = build_replay_diagram(command=SampledCommand(samples.t, samples.q, samples.qd, samples.qdd, samples.s),
                              dyn=task.dyn, q_start=samples.q[0], flex_model=model, config=sim, t_end=t_end,
                              flex_dt=sim.reference_flex_dt, velocity_limit=task.limits.velocity)
    with progress_bar(round(ld.t_end, 3), "replay on the reference diagram", "s") as bar:
        t, logs = run_diagram(ld, monitor=lambda now: bar.update(round(now, 3) - bar.n))
    rec = records_from_logs(t, logs, [_Timing(samples.duration, samples.weld_window)], [t_end])[0]
    rec.check_finite()
    m = metrics_of(rec, task.limits)
    e = torch_error(task, rec.q, rec.torch_total, rec.s)
    summary = {"feasible_under_eq58": bool(m.feasible), "binding_constraint": m.binding(),
               "constraints": m.constraints, "energy_J": m.Ob2_J,
               "ringing": {"cruise_vibration_rms_mm": m.cruise_vibration_rms_mm, "residual_rms_mm": m.residual_rms_mm,
                           "residual_peak_mm": m.residual_peak_mm, "settling_time_s": m.settling_time_s},
               "loop": ld.loop}
    return summary, rec.t, e, rec.s


def check_samples(scenario: Scenario, samples: PlanSamples, mode: str = "reference", task=None) -> dict:
    """The samples checked on the scenario's robot (see the module docstring): a dict with the
    path error metrics (``torch_path_error``), Eq 58 on that model, with "reference" its ringing
    and the loop's step, the export's prediction and the ratio when known, and ``series`` (t, s,
    e (m, 6)) for the figure.  ``task``: the seam the samples follow on the scenario's robot
    (default the scenario's own; a weld program's weld gives its seam's).

    Raises:
        ValueError: a bad mode, a scenario whose seam or joints are not the plan's.
        RuntimeError: a replay that diverged (one line naming when and where).
    """
    if mode not in MODES:
        raise ValueError(f"check mode {mode!r}: choose one of {', '.join(MODES)}")
    task = build_task(scenario) if task is None else task
    _seam_checked(task, samples)
    summary, t, e, s = _quick(task, samples) if mode == "quick" else _reference(scenario, task, samples)
    err = _error_metrics(t, e, samples)
    out = {"format": {"kind": "weld_robot.check", "version": 1}, "plan": samples.source, "plan_kind": samples.kind,
           "scenario": str(scenario.source), "scenario_sha256": scenario.digest(), "mode": mode,
           "weld_window_s": list(samples.weld_window), "torch_path_error": err} | summary
    if samples.predicted is not None and "path_error_max_mm" in samples.predicted:
        p = samples.predicted["path_error_max_mm"]
        out["predicted_by_export"] = {k: samples.predicted[k] for k in err if k in samples.predicted}
        out["max_over_predicted"] = err["path_error_max_mm"] / p if p > 0 else None
    out["definitions"] = {"torch_path_error": "e = the torch (forward kinematics of the joints plus the structure's "
                                              "elastic displacement) minus the seam's pose at the samples' arc length "
                                              "s(t); max and RMS over weld_window_s, end where the motion stops "
                                              "(mm: |position|, mrad: |rotation vector|)",
                          "scenario_sha256": "sha256 of the scenario file, its overrides (--set, and options such as "
                                             "export's --compensate) and every file it names: the export's "
                                             "(plan.json) differs from the check's when the export had overrides",
                          "mode": "reference: the plant loop tracks the samples' quintic interpolant, the full "
                                  "structure rides on it; quick: forward kinematics plus the quasi-static deflection "
                                  "under gravity and the samples' inertial load (no vibration)"}
    out["series"] = {"t": t, "s": s, "e": e}
    return out
