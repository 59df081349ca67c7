"""Meshcat replay of a candidate: the arm, its parallelogram links and beams deformed by the
motion-induced elastic displacement magnified K times, the planned path and the torch trace;
saved as Meshcat's standalone HTML (plays offline), and the side-by-side figure."""
from __future__ import annotations

import dataclasses as dc

import math
import re
from pathlib import Path

import numpy as np
from pydrake.geometry import MeshcatVisualizer, MeshcatVisualizerParams, Rgba, SceneGraph
from pydrake.math import RigidTransform
from pydrake.multibody.plant import MultibodyPlant
from pydrake.systems.analysis import Simulator
from pydrake.systems.framework import DiagramBuilder
from pydrake.systems.primitives import Multiplexer
from pydrake.systems.rendering import MultibodyPositionToGeometryPose

from weld_robot.atomic import write_atomic
from weld_robot.robot.kinematics import add_visual_model, model_parser
from weld_robot.evaluation.evaluator import CandidateEvaluator
from weld_robot.reports.plotting import plt, save
from weld_robot.systems.animation import WeldOverlay


def default_magnification(ev: CandidateEvaluator, law) -> float:
    """A round factor that makes the largest motion-induced torch displacement about 3 cm."""
    _, rec = ev.evaluate(law)
    peak = float(np.abs(rec.torch_vibration[:, :3]).max())
    k = 0.03 / max(peak, 1e-12)
    e = math.floor(math.log10(k))
    return float(10**e * (5 if k / 10**e >= 5 else 1))


def torch_trace(ev: CandidateEvaluator, rec, magnify: float) -> np.ndarray:
    """The magnified torch tip (m, 3) along a record: planned position plus K times the vibration."""
    ctx = ev.dyn.plant.CreateDefaultContext()
    out = []
    for q, e in zip(rec.q, rec.torch_vibration):
        ev.dyn.set_state(ctx, q)
        out.append(ev.dyn.arm.pose(ctx).translation() + magnify * e[:3])
    return np.array(out)


def record_weld(ev: CandidateEvaluator, law, magnify: float, out_html: str | Path, meshcat=None,
                fps: float = 30.0, title: str = "") -> dict:
    """The fast candidate diagram inside a diagram with MeshcatVisualizer; the recording written
    as standalone HTML.  Returns the path, the magnified torch trace and the title."""
    from pydrake.geometry import StartMeshcat
    meshcat = StartMeshcat() if meshcat is None else meshcat
    # the replay steps once a frame, one sample a step, so that each port holds the frame's values
    replay = ev.with_settings(dc.replace(ev.settings, flex_step=1.0 / fps, samples=1, log_every=1))
    candidate = replay.fast_diagram([law])
    builder = DiagramBuilder()
    cand = builder.AddNamedSystem("candidate", candidate.diagram)
    scene_graph = builder.AddSystem(SceneGraph())
    vis_plant = MultibodyPlant(0.0)
    vis_plant.RegisterAsSourceForSceneGraph(scene_graph)
    add_visual_model(model_parser(vis_plant, ev.dyn.model_file), ev.dyn.model_file)  # package:// as the arm's
    vis_plant.Finalize()
    n = ev.dyn.n
    state = builder.AddSystem(Multiplexer([n, n]))             # [q; v] for the pose converter
    builder.Connect(cand.GetOutputPort("q"), state.get_input_port(0))
    builder.Connect(cand.GetOutputPort("v"), state.get_input_port(1))
    to_pose = builder.AddSystem(MultibodyPositionToGeometryPose(vis_plant, input_multibody_state=True))
    builder.Connect(state.get_output_port(), to_pose.get_input_port())
    builder.Connect(to_pose.get_output_port(), scene_graph.get_source_pose_port(vis_plant.get_source_id()))
    meshcat.Delete()
    vis = MeshcatVisualizer.AddToBuilder(builder, scene_graph, meshcat,
                                         MeshcatVisualizerParams(publish_period=1.0 / fps))
    overlay = builder.AddNamedSystem("weld_overlay", WeldOverlay(meshcat, ev.flex_model, replay.tables.flex.basis,
                                                                 magnify, fps))
    for name in ("q", "elastic_coordinates", "torch_vibration"):
        builder.Connect(cand.GetOutputPort(name), overlay.GetInputPort(name))
    diagram = builder.Build()
    path = ev.path.position(np.linspace(0.0, ev.length, 80))
    meshcat.SetLine("/weld/path", path.T, 2.0, Rgba(0, 0, 0, 1))
    meshcat.SetProperty("/drake/visualizer", "modulated_opacity", 0.35)
    # the scene-tree camera property survives in the static HTML (SetCameraPose does not);
    # Meshcat's camera frame is y-up; moving /Cameras/default moves the point it orbits
    meshcat.SetTransform("/Cameras/default", RigidTransform([0.45, 0.05, 0.45]))
    meshcat.SetProperty("/Cameras/default/rotated/<object>", "position", [0.9, 0.6, 1.1])
    sim = Simulator(diagram)
    vis.StartRecording(False)
    meshcat.StartRecording(fps, False)
    sim.AdvanceTo(candidate.t_end)
    vis.StopRecording()
    vis.PublishRecording()
    _, rec = ev.evaluate(law)
    trace = torch_trace(ev, rec, magnify)
    meshcat.SetLine("/weld/trace", trace.T, 2.0, Rgba(0.9, 0.1, 0.1, 1))
    html = meshcat.StaticHtml()
    label = f"weld replay: {title} (elastic displacement magnified {magnify:g}x)"
    html = re.sub(r"<title>.*?</title>", f"<title>{label}</title>", html, count=1, flags=re.S)
    if "<title>" not in html:
        html = html.replace("<head>", f"<head><title>{label}</title>", 1)
    write_atomic(out_html, html)
    return {"html": Path(out_html), "trace": trace, "magnify": magnify, "title": label, "url": meshcat.web_url()}


def plot_side_by_side(ev: CandidateEvaluator, laws: dict, path: str | Path) -> Path:
    """|motion-induced torch displacement| over time for several laws, on the same axes."""
    results = ev.evaluate_batch(list(laws.values()))
    fig, axs = plt.subplots(1, len(laws), figsize=(6 * len(laws), 3.8), sharey=True, squeeze=False)
    for ax, (name, law), (_, rec) in zip(axs[0], laws.items(), results):
        ax.plot(rec.t, np.linalg.norm(rec.torch_vibration[:, :3], axis=1) * 1e6)
        ax.axvline(law.duration, color="0.5", ls=":")
        ax.set_title(f"{name} (T = {law.duration:.2f} s)"); ax.set_xlabel("t (s)"); ax.grid(alpha=0.3)
    axs[0, 0].set_ylabel("|torch elastic displacement| (um)")
    fig.suptitle("motion-induced torch displacement, same axes (dotted: stop)")
    fig.tight_layout()
    return save(fig, path)
