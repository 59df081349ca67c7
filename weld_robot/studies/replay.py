"""Meshcat replay of a candidate: the fast diagram inside a diagram with MeshcatVisualizer, the
arm, its parallelogram links and beams deformed by the motion-induced elastic displacement
magnified K times, the planned path and the torch trace, recorded into the Meshcat scene (its
standalone HTML plays offline: :mod:`weld_robot.reports.animation` writes it)."""
from __future__ import annotations

import dataclasses as dc
import math

import numpy as np
from pydrake.geometry import MeshcatVisualizer, MeshcatVisualizerParams, Rgba, SceneGraph
from pydrake.math import RigidTransform
from pydrake.multibody.plant import MultibodyPlant
from pydrake.systems.analysis import Simulator
from pydrake.systems.framework import DiagramBuilder
from pydrake.systems.primitives import Multiplexer
from pydrake.systems.rendering import MultibodyPositionToGeometryPose

from weld_robot.evaluation.plan import Plan, restep
from weld_robot.evaluation.record import CandidateRecord
from weld_robot.evaluation.simulate import evaluate, fast_diagram
from weld_robot.robot.kinematics import add_visual_model, model_parser
from weld_robot.systems.animation import WeldOverlay


def default_magnification(rec: CandidateRecord) -> float:
    """A round factor that makes a record's largest motion-induced torch displacement about 3 cm."""
    peak = float(np.abs(rec.torch_vibration[:, :3]).max())
    k = 0.03 / max(peak, 1e-12)
    e = math.floor(math.log10(k))
    return float(10**e * (5 if k / 10**e >= 5 else 1))


def torch_trace(plan: Plan, rec: CandidateRecord, magnify: float) -> np.ndarray:
    """The magnified torch tip (m, 3) along a record: planned position plus K times the vibration."""
    dyn = plan.dyn
    ctx = dyn.plant.CreateDefaultContext()
    out = []
    for q, e in zip(rec.q, rec.torch_vibration):
        dyn.set_state(ctx, q)
        out.append(dyn.arm.pose(ctx).translation() + magnify * e[:3])
    return np.array(out)


def record_weld(plan: Plan, law, magnify: float, meshcat, fps: float = 30.0) -> tuple[CandidateRecord, np.ndarray]:
    """Record the replay of ``law`` into ``meshcat`` (its scene and animation, the path and the
    magnified torch trace drawn); returns the law's record and that trace (m, 3)."""
    # the replay steps once a frame, one sample a step, so that each port holds the frame's values
    replay = restep(plan, dc.replace(plan.stepping, flex_step=1.0 / fps, samples=1, log_every=1))
    candidate = fast_diagram(replay, [law])
    builder = DiagramBuilder()
    cand = builder.AddNamedSystem("candidate", candidate.diagram)
    scene_graph = builder.AddSystem(SceneGraph())
    vis_plant = MultibodyPlant(0.0)
    vis_plant.RegisterAsSourceForSceneGraph(scene_graph)
    add_visual_model(model_parser(vis_plant, plan.dyn.model_file), plan.dyn.model_file)  # package:// as the arm's
    vis_plant.Finalize()
    n = plan.dyn.n
    state = builder.AddSystem(Multiplexer([n, n]))             # [q; v] for the pose converter
    builder.Connect(cand.GetOutputPort("q"), state.get_input_port(0))
    builder.Connect(cand.GetOutputPort("v"), state.get_input_port(1))
    to_pose = builder.AddSystem(MultibodyPositionToGeometryPose(vis_plant, input_multibody_state=True))
    builder.Connect(state.get_output_port(), to_pose.get_input_port())
    builder.Connect(to_pose.get_output_port(), scene_graph.get_source_pose_port(vis_plant.get_source_id()))
    meshcat.Delete()
    vis = MeshcatVisualizer.AddToBuilder(builder, scene_graph, meshcat,
                                         MeshcatVisualizerParams(publish_period=1.0 / fps))
    overlay = builder.AddNamedSystem("weld_overlay", WeldOverlay(meshcat, plan.flex_model, replay.tables.flex.basis,
                                                                 magnify, fps))
    for name in ("q", "elastic_coordinates", "torch_vibration"):
        builder.Connect(cand.GetOutputPort(name), overlay.GetInputPort(name))
    diagram = builder.Build()
    path = plan.path.position(np.linspace(0.0, plan.length, 80))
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
    _, rec = evaluate(plan, [law])[0]
    trace = torch_trace(plan, rec, magnify)
    meshcat.SetLine("/weld/trace", trace.T, 2.0, Rgba(0.9, 0.1, 0.1, 1))
    return rec, trace
