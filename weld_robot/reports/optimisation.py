"""The optimisation's files (Fig 11, Table 6): history.csv and evaluations.csv every generation
(:class:`GenerationWriter`, the run's ``on_generation``), then pareto.csv, schemes.json,
frame.json, fig11_pareto.png and hypervolume.png."""
from __future__ import annotations

from pathlib import Path

import numpy as np

from weld_robot.evaluation.metrics import CONSTRAINTS, VIBRATION, objective_names
from weld_robot.optimisation.problem import PATH_ERROR_COLUMNS
from weld_robot.optimisation.algorithms import ALGORITHM_NAMES
from weld_robot.optimisation.frame import HV_REFERENCE, ObjectiveFrame
from weld_robot.trajectory.families import DURATION, family
from weld_robot.atomic import write_atomic
from weld_robot.reports.files import csv_text, write_csv, write_json
from weld_robot.reports.plotting import plt, save

HISTORY_COLUMNS = ["generation", "evaluations", "feasible", "front_size", "hypervolume", "elapsed_s"]


class GenerationWriter:
    """Writes history.csv (with the fixed hypervolume frame in its last columns) and
    evaluations.csv after each generation, each whole and atomically.  The evaluations only grow,
    so their rows are formatted once: each generation formats its new rows and writes the text
    kept so far (re-formatting every row every generation would make the writing quadratic in
    the generations)."""

    def __init__(self, out_dir: Path, variables: list[str], objectives: list[str]) -> None:
        self.out_dir = Path(out_dir)
        self.header = ["generation", *variables, *objectives, *[f"g_{c}" for c in CONSTRAINTS],
                       *PATH_ERROR_COLUMNS, "status"]
        self._text, self._rows = csv_text(self.header, []), 0

    def __call__(self, state: dict) -> None:
        frame = state["frame"]
        write_csv(self.out_dir / "history.csv", HISTORY_COLUMNS + ["hv_ideal", "hv_nadir", "hv_reference"],
                  ([h[c] for c in HISTORY_COLUMNS] + [" ".join(f"{x:.6g}" for x in frame.ideal),
                                                      " ".join(f"{x:.6g}" for x in frame.nadir), HV_REFERENCE]
                   for h in state["history"]))
        evaluations = state["evaluations"]
        if len(evaluations) < self._rows:                 # another run's state: start again
            self._text, self._rows = csv_text(self.header, []), 0
        blank = [float("nan")] * len(PATH_ERROR_COLUMNS)
        self._text += csv_text(None, ([e["generation"], *e["X"], *e["F"], *e["G"],
                                       *(blank if e.get("path_error") is None else e["path_error"]), e["status"]]
                                      for e in evaluations[self._rows:]))
        self._rows = len(evaluations)
        write_atomic(self.out_dir / "evaluations.csv", self._text)


def frame_record(frame: ObjectiveFrame, objectives: list[str]) -> dict:
    """frame.json's content (the same for an optimisation and an exhaustive grid of one problem)."""
    return {"ideal": frame.ideal, "nadir": frame.nadir, "reference": HV_REFERENCE,
            "objectives": objectives, "definition": "objectives scaled to [0, 1] by their range "
            "over the bounds' corners; hypervolume of the feasible front up to the reference point"}


def variable_names(law: str) -> list[str]:
    """The optimisation variables' column names of a law family."""
    return ["duration_s"] if family(law).variables == DURATION else list(family(law).variables)


def write_pareto(res: dict, path: Path, variables: list[str], objectives: list[str]) -> None:
    """pareto.csv: the front's variables, objectives, Eq 58's constraints and feasibility."""
    names = ([v + u for v, u in zip(variables, ("_m_s", "_m_s2", "_m_s3"))] if len(variables) == 3
             else variables)
    write_csv(path, [*names, *objectives, *[f"g_{c}" for c in CONSTRAINTS], "feasible", "status"],
              ([*x, *f, *g, bool(np.all(g <= 0)), s]
               for x, f, g, s in zip(res["X"], res["F"], res["G"], res["status"])))


SCHEME_MEANING = {"A": "least time", "B": "least vibration", "C": "least energy"}
SCHEME_STYLE = {"A": ("*", "tab:red", (6, 6)), "B": ("P", "tab:green", (6, -12)), "C": ("X", "tab:purple", (-14, 6))}


def plot_front(res: dict, schemes: dict[str, int], path: Path, objectives: list[str],
               overlay: np.ndarray | None = None, overlay_label: str = "",
               title: str = "Pareto front (Fig 11 style): 3D and 2D projections", bound_s: float | None = None,
               front_label: str | None = None) -> None:
    """Fig 11: the feasible front in 3D and its three 2D projections (schemes marked, each its own
    marker, in the legend; a scheme at another's point drawn smaller inside it); with ``overlay``
    another front (e.g. the exhaustive grid's) drawn behind it; with ``bound_s`` the seam's
    time-optimal bound on the Ob1 axes: a line, or a note at the axes' edge when it lies below
    half the front's least Ob1 (a line would squeeze the front into a corner).  ``front_label``:
    the front's legend entry (default the algorithm's front)."""
    F = res["F"][np.all(res["G"] <= 0, axis=1)]
    labels = ["Ob1 (s)", "Ob2 (J)", next((o.label for o in VIBRATION.values() if o.metric == objectives[2]),
                                         objectives[2])]
    fig = plt.figure(figsize=(18, 4.6))
    grid = fig.add_gridspec(1, 4, width_ratios=(1.2, 1, 1, 1), wspace=0.38)
    ax = fig.add_subplot(grid[0], projection="3d")
    if overlay is not None:
        ax.scatter(overlay[:, 0], overlay[:, 1], overlay[:, 2], s=4, color="0.7")
    ax.scatter(F[:, 0], F[:, 1], F[:, 2], s=12)
    ax.set_xlabel(labels[0], labelpad=6); ax.set_ylabel(labels[1], labelpad=6)
    ax.set_zlabel(labels[2], labelpad=14)              # clear of the tick labels
    ax.tick_params(axis="z", pad=6)
    ax.set_box_aspect(None, zoom=0.82)                 # room for the labels inside the panel
    for k, (i, j) in enumerate(((0, 1), (0, 2), (1, 2))):
        a = fig.add_subplot(grid[k + 1])
        if overlay is not None:
            a.scatter(overlay[:, i], overlay[:, j], s=4, color="0.7", label=overlay_label)
        a.scatter(F[:, i], F[:, j], s=12,
                  label=front_label or f"{ALGORITHM_NAMES[res.get('algorithm', 'nsga2')]} front")
        seen: list[int] = []
        for name, idx in schemes.items():
            marker, color, offset = SCHEME_STYLE[name]
            a.scatter(res["F"][idx, i], res["F"][idx, j], s=70 if idx not in seen else 25, marker=marker, color=color,
                      zorder=3 + len(seen), label=f"{name}: {SCHEME_MEANING[name]}")
            seen.append(idx)
            a.annotate(name, (res["F"][idx, i], res["F"][idx, j]), textcoords="offset points", xytext=offset,
                       color=color, fontsize=8)
        if bound_s is not None and i == 0 and len(F) and bound_s >= 0.5 * F[:, 0].min():
            a.axvline(bound_s, color="k", ls="--", lw=1, label=f"time-optimal bound {bound_s:.3f} s")
            a.set_xlim(left=min(a.get_xlim()[0], bound_s - 0.05 * (a.get_xlim()[1] - bound_s)))
        elif bound_s is not None and i == 0:
            a.annotate(f"← time-optimal bound {bound_s:.3f} s (off the axis)", (0.01, 0.01), xycoords="axes fraction",
                       va="bottom", fontsize=7)                 # a front falls away from the lower left
        a.set_xlabel(labels[i]); a.set_ylabel(labels[j]); a.grid(alpha=0.3)
        a.margins(0.08)                                # the schemes' letters inside the axes
        if k == 0:
            a.legend(fontsize=7, loc="upper right")
    fig.suptitle(title)
    fig.subplots_adjust(left=0.02, right=0.985, bottom=0.13, top=0.88)
    save(fig, path)


def plot_history(history: list[dict], path: Path) -> None:
    fig, ax = plt.subplots(figsize=(6, 3.5))
    ax.plot([h["generation"] for h in history], [h["hypervolume"] for h in history], marker=".")
    ax.set_xlabel("generation"); ax.set_ylabel("hypervolume (fixed frame)"); ax.grid(alpha=0.3)
    save(fig, path)


def write_optimisation_outputs(res: dict, schemes: dict, idx: dict[str, int], out_dir: Path,
                               vibration: str = "eq57", overlay: np.ndarray | None = None) -> None:
    """schemes.json (every metric of A, B, C beside Table 6:
    :func:`weld_robot.studies.schemes.scheme_summaries`), fig11_pareto.png and hypervolume.png
    (pareto.csv: :func:`write_pareto`, written first, also when no point is feasible)."""
    out_dir = Path(out_dir)
    objectives = objective_names(vibration)
    write_json(schemes, out_dir / "schemes.json")
    bound = next(iter(schemes.values()))["time_optimal_bound_s"]
    plot_front(res, idx, out_dir / "fig11_pareto.png", objectives, overlay, "exhaustive grid front", bound_s=bound)
    plot_history(res["history"], out_dir / "hypervolume.png")
