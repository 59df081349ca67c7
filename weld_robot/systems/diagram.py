"""One function wires the candidate diagram: profile source -> arc pose path -> synchronous
controller -> MultibodyPlant under Drake's InverseDynamicsController (-> drives -> flexible
structure, when a robot model is given) -> loggers."""
from __future__ import annotations

import dataclasses as dc
from pathlib import Path

import numpy as np
from pydrake.multibody.plant import AddMultibodyPlantSceneGraph
from pydrake.systems.analysis import Simulator
from pydrake.systems.controllers import InverseDynamicsController
from pydrake.systems.framework import Diagram, DiagramBuilder
from pydrake.systems.primitives import LogVectorOutput

from weld_robot.config import SimulationConfig
from weld_robot.kinematics import Arm, load_arm_plant
from weld_robot.path import ArcPath
from weld_robot.profiles import PiecewiseProfile
from weld_robot.systems.pose_path import PosePath, make_profile_source
from weld_robot.systems.synchronous_controller import SynchronousController


@dc.dataclass
class TrackingDiagram:
    """A built diagram and the handles needed to run and read it."""
    diagram: Diagram
    plant: object
    arm: Arm
    law: PiecewiseProfile
    path: ArcPath
    q_start: np.ndarray
    loggers: dict
    config: SimulationConfig


def build_tracking_diagram(*, model_file: str | Path, frame: str, law: PiecewiseProfile,
                           path: ArcPath, q_start: np.ndarray, config: SimulationConfig,
                           gravity: float | None = None) -> TrackingDiagram:
    """Wire source -> path -> controller -> plant (tracked by inverse dynamics) -> loggers."""
    builder = DiagramBuilder()
    plant, _ = AddMultibodyPlantSceneGraph(builder, time_step=config.plant_time_step)
    load_arm_plant(model_file, plant=plant, gravity=gravity)
    plant.set_name("plant")
    arm = Arm(model_file, frame, gravity=gravity)           # the controller's own model
    n = arm.n
    source = builder.AddSystem(make_profile_source(law, hold=config.hold))
    pose_path = builder.AddNamedSystem("pose_path", PosePath(path))
    sync = builder.AddNamedSystem("synchronous_controller",
                                  SynchronousController(arm, config.controller, q_start))
    ctrl_plant = load_arm_plant(model_file, gravity=gravity)
    tr = config.tracking
    idc = builder.AddNamedSystem("inverse_dynamics_controller", InverseDynamicsController(
        ctrl_plant, kp=np.full(n, tr.kp), ki=np.zeros(n), kd=np.full(n, tr.kd),
        has_reference_acceleration=True))
    builder.Connect(source.get_output_port(), pose_path.GetInputPort("s"))
    for name in ("X_WE_desired", "V_WE_desired", "A_WE_desired"):
        builder.Connect(pose_path.GetOutputPort(name), sync.GetInputPort(name))
    builder.Connect(sync.GetOutputPort("state_command"), idc.get_input_port_desired_state())
    builder.Connect(sync.GetOutputPort("acceleration_command"), idc.get_input_port_desired_acceleration())
    builder.Connect(plant.get_state_output_port(), idc.get_input_port_estimated_state())
    builder.Connect(idc.get_output_port_control(), plant.get_actuation_input_port())
    period = config.controller.period
    loggers = {
        "s": LogVectorOutput(source.get_output_port(), builder, period),
        "p_desired": LogVectorOutput(pose_path.GetOutputPort("p_WE_desired"), builder, period),
        "state_command": LogVectorOutput(sync.GetOutputPort("state_command"), builder, period),
        "acceleration_command": LogVectorOutput(sync.GetOutputPort("acceleration_command"), builder, period),
        "torch_error": LogVectorOutput(sync.GetOutputPort("torch_error"), builder, period),
        "plant_state": LogVectorOutput(plant.get_state_output_port(), builder, period),
        "actuation": LogVectorOutput(idc.get_output_port_control(), builder, period),
    }
    for name, lg in loggers.items():
        lg.set_name(f"log_{name}")
    diagram = builder.Build()
    diagram.set_name("tracking_diagram")
    return TrackingDiagram(diagram, plant, arm, law, path, np.asarray(q_start, float), loggers, config)


def simulate(td: TrackingDiagram, t_end: float | None = None) -> dict[str, np.ndarray]:
    """Run the diagram to ``t_end`` (default: the motion plus the hold) and return the logs:
    arrays keyed by logger name (samples x size) and ``t`` (samples,)."""
    t_end = td.law.duration + td.config.hold if t_end is None else t_end
    sim = Simulator(td.diagram)
    ctx = sim.get_mutable_context()
    plant_ctx = td.plant.GetMyMutableContextFromRoot(ctx)
    td.plant.SetPositions(plant_ctx, td.q_start)
    sim.Initialize()
    sim.AdvanceTo(t_end)
    out = {}
    for name, lg in td.loggers.items():
        log = lg.FindLog(ctx)
        out[name] = log.data().T.copy()
        out["t"] = log.sample_times().copy()
    return out
