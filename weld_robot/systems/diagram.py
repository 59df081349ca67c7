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
                           gravity: float | None = None, finish: bool = True):
    """Wire source -> path -> controller -> plant (tracked by inverse dynamics) -> loggers.

    With ``finish=False`` returns (builder, named subsystems) before loggers are added."""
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
    if not finish:
        return builder, {"plant": plant, "profile_source": source, "pose_path": pose_path,
                         "synchronous_controller": sync, "inverse_dynamics_controller": idc}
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


@dc.dataclass
class CandidateDiagram:
    diagram: Diagram
    law: PiecewiseProfile
    loggers: dict
    reference: bool
    plant: object = None
    q_start: np.ndarray | None = None
    step: float = 0.0        # s, the flexible structure's step


def build_candidate_diagram(*, law: PiecewiseProfile, dyn, path: ArcPath, config: SimulationConfig,
                            tables=None, reference: bool = False, flex_model=None,
                            flex_dt: float = 1e-3, log_every: int = 2) -> CandidateDiagram:
    """Wire one candidate: profile source -> (path -> synchronous controller -> plant under
    inverse dynamics -> drive torques -> flexible structure) -> loggers.

    ``reference=True`` simulates every stage (the reference).  Otherwise the path, controller and
    plant collapse to ``PathProjectedRobot`` over ``tables`` (the CLIK started on the path follows
    q(s) to < 1e-9 m) and the structure is ``ReducedFlexibleStructure``: the fast diagram the
    optimisation evaluates.  The two log different ports; :func:`simulate_candidate` returns the
    same names for both.
    """
    from weld_robot.systems.drive_torques import DriveTorques
    from weld_robot.systems.flexible_structure import FlexibleStructure
    from weld_robot.systems.path_projected import PathProjectedRobot, ReducedFlexibleStructure
    if reference:
        from weld_robot.robot_model import DEFAULT_SDF, TORCH_FRAME
        td = build_tracking_diagram(model_file=DEFAULT_SDF, frame=TORCH_FRAME, law=law, path=path,
                                    q_start=dyn.params.task.q_start, config=config,
                                    gravity=dyn.params.gravity, finish=False)
        builder, sub = td
        drives = builder.AddNamedSystem("drive_torques", DriveTorques(dyn))
        builder.Connect(sub["plant"].get_state_output_port(), drives.GetInputPort("state"))
        builder.Connect(sub["synchronous_controller"].GetOutputPort("acceleration_command"),
                        drives.GetInputPort("acceleration"))
        flex = builder.AddNamedSystem("flexible_structure", FlexibleStructure(flex_model, dt=flex_dt))
        builder.Connect(sub["plant"].get_state_output_port(), flex.GetInputPort("state"))
        builder.Connect(sub["synchronous_controller"].GetOutputPort("acceleration_command"),
                        flex.GetInputPort("acceleration"))
        ports = {"s": sub["profile_source"].get_output_port(),
                 "state": sub["plant"].get_state_output_port(),
                 "acceleration": sub["synchronous_controller"].GetOutputPort("acceleration_command")}
        period = flex_dt
        plant = sub["plant"]
    else:
        builder = DiagramBuilder()
        source = builder.AddSystem(make_profile_source(law, hold=config.hold))
        robot = builder.AddNamedSystem("path_projected_robot", PathProjectedRobot(tables))
        flex = builder.AddNamedSystem("flexible_structure", ReducedFlexibleStructure(tables))
        builder.Connect(source.get_output_port(), robot.GetInputPort("s"))
        builder.Connect(source.get_output_port(), flex.GetInputPort("s"))
        ports = {"s": source.get_output_port(), "signals": robot.GetOutputPort("signals")}
        period = tables.flex.step
        plant = None
    if reference:
        ports["motor_torque"] = drives.GetOutputPort("motor_torque")
        ports["motor_power"] = drives.GetOutputPort("motor_power")
        ports["torch"] = flex.GetOutputPort("torch_elastic_displacement")
    else:
        ports["torch_vibration"] = flex.GetOutputPort("torch_vibration")
    loggers = {}
    for name, port in ports.items():
        # the fast diagram logs every log_every steps (see simulate_candidate for the alignment)
        every = 1 if reference else log_every
        loggers[name] = LogVectorOutput(port, builder, period * every)
        loggers[name].set_name(f"log_{name}")
    diagram = builder.Build()
    diagram.set_name("candidate_reference" if reference else "candidate")
    return CandidateDiagram(diagram, law, loggers, reference, plant,
                            dyn.params.task.q_start if reference else None,
                            flex_dt if reference else tables.flex.step)


def simulate_candidate(cd: CandidateDiagram, t_end: float) -> dict[str, np.ndarray]:
    """Run a candidate diagram to t_end; logs as arrays (samples, size) and ``t``: ``s``,
    ``state``, ``acceleration``, ``motor_torque``, ``motor_power``, and the reference's total
    ``torch`` displacement or the fast diagram's motion-induced ``eps`` at times ``t_eps``.

    A logger sampling at t_k runs before the structure's update at t_k and so sees its state one
    step old: the reference's every-step torch log is shifted back one sample; the fast
    diagram's sparser log is re-timed instead."""
    sim = Simulator(cd.diagram)
    ctx = sim.get_mutable_context()
    if cd.plant is not None:
        cd.plant.SetPositions(cd.plant.GetMyMutableContextFromRoot(ctx), cd.q_start)
    sim.Initialize()
    sim.AdvanceTo(t_end)
    out = {name: lg.FindLog(ctx).data().T.copy() for name, lg in cd.loggers.items()}
    out["t"] = cd.loggers["s"].FindLog(ctx).sample_times().copy()
    if "signals" in out:
        sig = out.pop("signals")
        out["state"], out["acceleration"] = sig[:, :12], sig[:, 12:18]
        out["motor_torque"], out["motor_power"] = sig[:, 18:24], sig[:, 24:30]
    if "torch" in out:          # logged every step: sample k + 1 holds the state of t_k
        torch = out["torch"]
        out["torch"] = np.vstack([torch[1:], torch[-1:]])
    else:                       # logged every few steps: each sample is one step old
        out["t_eps"] = out["t"] - cd.step
        out["eps"] = out.pop("torch_vibration")
    return out
