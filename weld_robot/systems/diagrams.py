"""The diagrams: the fast candidate diagram (a batch of candidates over the path tables), the
reference candidate diagram (every stage simulated), and the tracking diagram they share with
``track_arc``.  Loggers are added by one helper and named after the ports they log.

    fast:       path_timing -> path_projected_robot       -> rigid_motion_parts  -> loggers
                            -> flexible_structure (reduced) -> torch_parts       -> loggers
                            -> path_samples_parts                                -> loggers
    reference:  path_timing -> pose_path -> synchronous_controller
                -> inverse_dynamics_controller -> plant -> plant_state
                -> drive_torques, flexible_structure (132 DOF)                   -> loggers
    replay:     sampled_command (exported samples, quintic) -> inverse_dynamics_controller
                -> plant -> plant_state -> drive_torques, flexible_structure     -> loggers

The reference and replay loops are stable by construction (:mod:`weld_robot.systems.reference_loop`).
"""
from __future__ import annotations

import dataclasses as dc
from typing import Callable

import numpy as np
from pydrake.multibody.plant import AddMultibodyPlantSceneGraph
from pydrake.systems.analysis import Simulator
from pydrake.systems.controllers import InverseDynamicsController
from pydrake.systems.framework import Diagram, DiagramBuilder, EventStatus, OutputPort
from pydrake.systems.primitives import Demultiplexer, LogVectorOutput, VectorLogSink

from weld_robot.robot.dynamics import RobotDynamics
from weld_robot.robot.kinematics import Arm, load_arm_plant
from weld_robot.scenario.schema import SimulationConfig
from weld_robot.systems.drive_torques import DriveTorques
from weld_robot.systems.flexible_structure import FlexibleStructure
from weld_robot.systems.path_projected import (RIGID_PARTS, TORCH_PARTS, PathProjectedRobot,
                                               ReducedFlexibleStructure)
from weld_robot.systems.recorder import BlockRecorder
from weld_robot.systems.reference_loop import (DivergenceWatch, add_rotor_inertia, loop_report, loop_step,
                                               servo_gains)
from weld_robot.systems.path_timing import PATH_PARTS, SAMPLED_PARTS, add_path_timing, add_sampled_path_timing
from weld_robot.systems.pose_path import PosePath
from weld_robot.systems.synchronous_controller import SynchronousController


def add_loggers(builder: DiagramBuilder, ports: dict[str, OutputPort], period: float
                ) -> dict[str, VectorLogSink]:
    """A VectorLogSink per port, sampling every ``period`` s, named ``log_<name>``."""
    loggers = {}
    for name, port in ports.items():
        loggers[name] = LogVectorOutput(port, builder, period)
        loggers[name].set_name(f"log_{name}")
    return loggers


def add_parts(builder: DiagramBuilder, name: str, port: OutputPort, parts: tuple[str, ...]
              ) -> dict[str, OutputPort]:
    """A Demultiplexer (named ``name``) splitting ``port`` into equal ``parts``; their ports by name."""
    demux = builder.AddNamedSystem(name, Demultiplexer([port.size() // len(parts)] * len(parts)))
    builder.Connect(port, demux.get_input_port())
    return {part: demux.get_output_port(k) for k, part in enumerate(parts)}


@dc.dataclass
class LoggedDiagram:
    """A built diagram, its loggers (by quantity) and how to run it.

    ``initial_positions``: (plant, q) to set in the plant's context before initialising, or None;
    ``watch``: called with the root context after every step (raises to end a run that diverged);
    ``loop``: the tracking loop's gains and step (:func:`weld_robot.systems.reference_loop.loop_report`).
    """
    diagram: Diagram
    loggers: dict[str, VectorLogSink | BlockRecorder]
    period: float                 # s, the loggers' sampling period (the logs' time base)
    t_end: float                  # s, simulated time
    initial_positions: tuple | None = None
    watch: Callable | None = None
    loop: dict | None = None


def run_diagram(ld: LoggedDiagram, monitor: Callable[[float], None] | None = None
             ) -> tuple[np.ndarray, dict[str, np.ndarray]]:
    """Run the diagram to ``t_end``; returns the sample times (m,) and each logger's data (m, size).
    ``monitor`` is called with the simulated time after every step (a progress bar)."""
    sim = Simulator(ld.diagram)
    if monitor is not None or ld.watch is not None:
        def watch(context):
            if ld.watch is not None:
                ld.watch(context)
            if monitor is not None:
                monitor(context.get_time())
            return EventStatus.Succeeded()
        sim.set_monitor(watch)
    ctx = sim.get_mutable_context()
    if ld.initial_positions is not None:
        plant, q = ld.initial_positions
        plant.SetPositions(plant.GetMyMutableContextFromRoot(ctx), q)
    sim.Initialize()
    sim.AdvanceTo(ld.t_end)
    sim.AdvancePendingEvents()          # the updates due at t_end itself (a BlockRecorder's last block)
    t, out = None, {}
    for name, lg in ld.loggers.items():
        if isinstance(lg, BlockRecorder):
            t, parts = lg.record(ctx)
            out |= parts
        else:
            log = lg.FindLog(ctx)
            t = log.sample_times().copy()
            out[name] = log.data().T.copy()
    return t, out


def log_end_time(duration: float, hold: float, period: float) -> float:
    """The end of a candidate's simulation: the motion plus the hold, rounded up to a sample."""
    return period * np.ceil((duration + hold) / period - 1e-9)


# -- the fast candidate diagram ------------------------------------------------------------------
def build_candidate_diagram(*, laws: list, tables, hold: float, log_every: int = 2, samples: int = 1,
                            export_ports: bool = True, ringing: bool = True, moments: bool = True) -> LoggedDiagram:
    """Wire N candidates (``laws``) over the path tables: ``path_timing`` (``samples`` instants of
    each step) -> ``path_projected_robot`` and ``flexible_structure`` (the reduced structure,
    stepped every ``tables.flex.step`` s, exactly through the laws' breakpoints), their outputs
    split into one port per quantity (Demultiplexers ``path_samples_parts``,
    ``rigid_motion_parts``, ``torch_parts``) for the diagram's output ports; the three blocks
    are recorded every ``log_every`` steps (:class:`BlockRecorder`, each recording the samples of
    the step that ends there), and so are the structure's exact ringing integrals over each
    candidate's weld window and ``hold`` (``ringing``; without, the records have none and the
    metrics integrate the samples), and with ``moments`` those of Eq 57 (without, Eq 57 comes
    from the samples).  Runs to the longest law plus ``hold``.  With ``export_ports``,
    every logged quantity, ``elastic_coordinates`` and ``ringing_integrals``, is also an output port of the diagram (for
    a diagram that embeds it); without, the Demultiplexers are left out: their Build costs most
    of a batch's build (benchmarks/README.md), which batch evaluation does not need."""
    if tables.flex is None:
        raise ValueError("the fast candidate diagram needs path tables with the structure (model given)")
    count = len(laws)
    step = tables.flex.step
    period = step * log_every
    t_end = max(log_end_time(law.duration, hold, period) for law in laws)
    builder = DiagramBuilder()
    path = add_sampled_path_timing(builder, laws, step, samples, split=export_ports)
    robot = builder.AddNamedSystem("path_projected_robot", PathProjectedRobot(tables.rigid, count, samples))
    flex = builder.AddNamedSystem("flexible_structure", ReducedFlexibleStructure(tables.flex, count, samples,
                                                                                  hold if ringing else None, moments))
    builder.Connect(path["path_samples"], robot.GetInputPort("path_samples"))
    builder.Connect(path["path_samples"], flex.GetInputPort("path_samples"))
    builder.Connect(path["laws"], flex.GetInputPort("laws"))
    loggers = {}
    logged = [("path_samples", path["path_samples"], SAMPLED_PARTS),
              ("rigid_motion", robot.GetOutputPort("rigid_motion"), RIGID_PARTS),
              ("torch", flex.GetOutputPort("torch"), TORCH_PARTS)]
    if ringing:
        logged.append(("ringing", flex.GetOutputPort("ringing_integrals"), ("ringing_integrals",)))
    for name, port, parts in logged:
        loggers[name] = builder.AddNamedSystem(f"log_{name}", BlockRecorder(port.size(), period, parts))
        builder.Connect(port, loggers[name].get_input_port())
    if export_ports:                            # the diagram's own ports, for diagrams that embed it
        ports = {name: path[name] for name in SAMPLED_PARTS}
        ports |= add_parts(builder, "rigid_motion_parts", robot.GetOutputPort("rigid_motion"), RIGID_PARTS)
        ports |= add_parts(builder, "torch_parts", flex.GetOutputPort("torch"), TORCH_PARTS)
        ports["elastic_coordinates"] = flex.GetOutputPort("elastic_coordinates")
        ports["ringing_integrals"] = flex.GetOutputPort("ringing_integrals")
        for name, port in ports.items():
            builder.ExportOutput(port, name)
    diagram = builder.Build()
    diagram.set_name("candidate")
    return LoggedDiagram(diagram, loggers, period, t_end)


# -- the tracking loop, and the reference diagram built on it -------------------------------------
@dc.dataclass
class TrackingLoop:
    """The subsystems of the tracking loop inside a builder."""
    plant: object
    arm: Arm
    path_ports: dict
    pose_path: PosePath
    controller: SynchronousController
    inverse_dynamics: InverseDynamicsController
    plant_state: Demultiplexer       # plant state [q; v] split into q and v
    loop: dict                       # the loop's gains and plant step (reference_loop.loop_report)


def _add_plant_loop(builder: DiagramBuilder, *, model_file, gravity, q_start: np.ndarray, config: SimulationConfig,
                    servo: tuple[np.ndarray, np.ndarray] | None = None, dyn: RobotDynamics | None = None,
                    structure_step: float | None = None):
    """The plant tracked by Drake's InverseDynamicsController: (plant, controller, plant_state
    demultiplexer, the loop's report).  ``servo``: the drives' joint-side servo stiffness and
    damping (n, n); with tracking gains "drives" the loop's gains are :func:`servo_gains` at
    q_start, so that the loop is the servo the structure models (else, or without it, the fixed
    kp, kd).  ``dyn``: the arm's dynamics, whose drives' rotor inertia the plant and the
    controller's model carry where the model file gives none, and whose tool (payload and TCP on
    its frame) and ROS package folders they load the model with; ``structure_step``: the
    structure's step, of which the plant step is a whole fraction when the loop needs a shorter one
    than the configured (:mod:`weld_robot.systems.reference_loop`)."""
    tr = config.tracking
    model = {} if dyn is None else {"frame": dyn.frame_name, "tool": dyn.tool, "package_paths": dyn.package_paths}
    control_plant = load_arm_plant(model_file, gravity=gravity, **model)
    if dyn is not None:
        add_rotor_inertia(control_plant, dyn)
    ctx = control_plant.CreateDefaultContext()
    control_plant.SetPositions(ctx, np.asarray(q_start, float))
    n = control_plant.num_positions()
    kp, kd = np.full(n, tr.kp), np.full(n, tr.kd)
    if servo is not None and tr.gains == "drives":
        kp, kd = servo_gains(control_plant.CalcMassMatrix(ctx), *servo)
    h = loop_step(kp, kd, config.plant_time_step, structure_step or config.plant_time_step)
    plant, _ = AddMultibodyPlantSceneGraph(builder, time_step=h)
    load_arm_plant(model_file, plant=plant, gravity=gravity, **model)
    if dyn is not None:
        add_rotor_inertia(plant, dyn)
    plant.set_name("plant")
    idc = builder.AddNamedSystem("inverse_dynamics_controller", InverseDynamicsController(
        control_plant, kp=kp, ki=np.zeros(n), kd=kd, has_reference_acceleration=True))
    demux = builder.AddNamedSystem("plant_state", Demultiplexer([n, n]))
    builder.Connect(plant.get_state_output_port(), idc.get_input_port_estimated_state())
    builder.Connect(idc.get_output_port_control(), plant.get_actuation_input_port())
    builder.Connect(plant.get_state_output_port(), demux.get_input_port())
    return plant, idc, demux, loop_report(kp, kd, h)


def _add_tracking_loop(builder: DiagramBuilder, *, model_file, frame: str, gravity, law, path,
                       q_start: np.ndarray, config: SimulationConfig, t_end: float,
                       servo: tuple[np.ndarray, np.ndarray] | None = None, dyn: RobotDynamics | None = None,
                       structure_step: float | None = None) -> TrackingLoop:
    """Timing -> pose path -> synchronous controller -> the plant loop (:func:`_add_plant_loop`,
    which takes ``servo``, ``dyn`` and ``structure_step``)."""
    plant, idc, demux, loop = _add_plant_loop(builder, model_file=model_file, gravity=gravity, q_start=q_start,
                                              config=config, servo=servo, dyn=dyn, structure_step=structure_step)
    arm = (Arm(model_file, frame, gravity=gravity) if dyn is None else       # the controller's own model, with
           Arm(model_file, frame, gravity=gravity, tool=dyn.tool, package_paths=dyn.package_paths))   # the TCP
    path_ports = add_path_timing(builder, [law])
    timed = law if hasattr(path, "dynamic_correction") else None      # a correction that needs the jerk
    pose_path = builder.AddNamedSystem("pose_path", PosePath(path, timed))
    sync = builder.AddNamedSystem("synchronous_controller",
                                  SynchronousController(arm, config.controller, q_start))
    builder.Connect(path_ports["path_state"], pose_path.GetInputPort("path_state"))
    for name in ("X_WE_desired", "V_WE_desired", "A_WE_desired"):
        builder.Connect(pose_path.GetOutputPort(name), sync.GetInputPort(name))
    builder.Connect(sync.GetOutputPort("state_command"), idc.get_input_port_desired_state())
    builder.Connect(sync.GetOutputPort("acceleration_command"), idc.get_input_port_desired_acceleration())
    return TrackingLoop(plant, arm, path_ports, pose_path, sync, idc, demux, loop)


def build_tracking_diagram(*, model_file, frame: str, law, path, q_start: np.ndarray,
                           config: SimulationConfig, gravity: float | None = None) -> LoggedDiagram:
    """Timing -> pose path -> synchronous controller -> plant tracked by inverse dynamics, with
    loggers every controller period: s, p_WE_desired, velocity_command, acceleration_command,
    torch_error, q, v, actuation."""
    builder = DiagramBuilder()
    t_end = law.duration + config.hold
    loop = _add_tracking_loop(builder, model_file=model_file, frame=frame, gravity=gravity, law=law,
                              path=path, q_start=q_start, config=config, t_end=t_end)
    ports = {"s": loop.path_ports["s"], "p_WE_desired": loop.pose_path.GetOutputPort("p_WE_desired"),
             "velocity_command": loop.controller.GetOutputPort("velocity_command"),
             "acceleration_command": loop.controller.GetOutputPort("acceleration_command"),
             "torch_error": loop.controller.GetOutputPort("torch_error"),
             "q": loop.plant_state.get_output_port(0), "v": loop.plant_state.get_output_port(1),
             "actuation": loop.inverse_dynamics.get_output_port_control()}
    loggers = add_loggers(builder, ports, config.controller.period)
    diagram = builder.Build()
    diagram.set_name("tracking")
    return LoggedDiagram(diagram, loggers, config.controller.period, t_end,
                         (loop.plant, np.asarray(q_start, float)))


def build_reference_diagram(*, law, dyn: RobotDynamics, path, q_start: np.ndarray, flex_model,
                            config: SimulationConfig, hold: float, flex_dt: float = 1e-3,
                            velocity_limit: np.ndarray | None = None) -> LoggedDiagram:
    """One candidate with every stage simulated, on the robot that ``dyn`` holds: the tracking
    loop (with tracking gains "drives", the structure's own servo: :func:`servo_gains`), then
    ``drive_torques`` and the full ``flexible_structure`` (Newmark every ``flex_dt`` s) fed by the
    plant's state and its acceleration (``config.structure_acceleration`` "plant": the rigid
    motion the structure rides on, which holds the transients by which the drives follow a
    commanded rate step, as a dynamic compensation's feed-forward commands; "command": the
    controller's 2 ms zero-order-held acceleration command); logged every ``flex_dt`` s, to the
    law's end plus ``hold`` s.  The loop is stable by construction and a run that diverges anyway
    ends with :class:`~weld_robot.systems.reference_loop.DivergenceError` (``velocity_limit``
    (n,) rad/s: Eq 58's, what the watch measures a joint's speed against; default 3 rad/s)."""
    builder = DiagramBuilder()
    t_end = log_end_time(law.duration, hold, flex_dt)
    loop = _add_tracking_loop(builder, model_file=dyn.model_file, frame=dyn.frame_name,
                              gravity=dyn.gravity, law=law, path=path, q_start=q_start,
                              config=config, t_end=t_end, servo=flex_model.joint_servo(), dyn=dyn,
                              structure_step=flex_dt)
    acceleration = loop.controller.GetOutputPort("acceleration_command")
    path_ports = {name: loop.path_ports[name] for name in PATH_PARTS}
    return _with_structure(builder, loop.plant, loop.plant_state, acceleration, path_ports, loop.loop, dyn=dyn,
                           flex_model=flex_model, config=config, flex_dt=flex_dt, t_end=t_end, q_start=q_start,
                           velocity_limit=velocity_limit, name="candidate_reference")


def build_replay_diagram(*, command, dyn: RobotDynamics, q_start: np.ndarray, flex_model, config: SimulationConfig,
                         t_end: float, flex_dt: float = 1e-3, velocity_limit: np.ndarray | None = None) -> LoggedDiagram:
    """Joint samples replayed on the robot that ``dyn`` holds: ``command`` (a
    :class:`~weld_robot.systems.sampled_command.SampledCommand`, the samples interpolated as a
    controller does) drives the plant loop of the reference diagram (the drives' servo, stable by
    construction), and ``drive_torques`` and the full ``flexible_structure`` ride on the plant's
    motion, as in :func:`build_reference_diagram`; logged every ``flex_dt`` s to ``t_end``."""
    builder = DiagramBuilder()
    t_end = log_end_time(t_end, 0.0, flex_dt)
    plant, idc, demux, loop = _add_plant_loop(builder, model_file=dyn.model_file, gravity=dyn.gravity, q_start=q_start,
                                              config=config, servo=flex_model.joint_servo(), dyn=dyn,
                                              structure_step=flex_dt)
    cmd = builder.AddNamedSystem("sampled_command", command)
    builder.Connect(cmd.GetOutputPort("state_command"), idc.get_input_port_desired_state())
    builder.Connect(cmd.GetOutputPort("acceleration_command"), idc.get_input_port_desired_acceleration())
    path_ports = {name: cmd.GetOutputPort(name) for name in PATH_PARTS}
    return _with_structure(builder, plant, demux, cmd.GetOutputPort("acceleration_command"), path_ports, loop, dyn=dyn,
                           flex_model=flex_model, config=config, flex_dt=flex_dt, t_end=t_end, q_start=q_start,
                           velocity_limit=velocity_limit, name="replay")


def _with_structure(builder, plant, plant_state, command_acceleration, path_ports: dict, loop: dict, *, dyn,
                    flex_model, config: SimulationConfig, flex_dt: float, t_end: float, q_start, velocity_limit,
                    name: str) -> LoggedDiagram:
    """``drive_torques`` and the full ``flexible_structure`` on the plant's motion (the structure's
    acceleration the plant's or the command's, ``config.structure_acceleration``), the loggers, the
    divergence watch; the built diagram."""
    drives = builder.AddNamedSystem("drive_torques", DriveTorques(dyn))
    flex = builder.AddNamedSystem("flexible_structure", FlexibleStructure(flex_model, dt=flex_dt))
    acceleration = (plant.get_generalized_acceleration_output_port() if config.structure_acceleration == "plant"
                    else command_acceleration)
    motion = {"q": plant_state.get_output_port(0), "v": plant_state.get_output_port(1), "a": acceleration}
    for port_name, port in motion.items():
        builder.Connect(port, drives.GetInputPort(port_name))
        builder.Connect(port, flex.GetInputPort(port_name))
    ports = dict(path_ports) | motion
    ports.update({p: drives.GetOutputPort(p) for p in ("motor_torque", "motor_power")})
    ports.update({p: flex.GetOutputPort(p) for p in TORCH_PARTS})
    loggers = add_loggers(builder, ports, flex_dt)
    diagram = builder.Build()
    diagram.set_name(name)
    limit = np.full(dyn.n, 3.0) if velocity_limit is None else np.asarray(velocity_limit, float)
    watch = DivergenceWatch(plant, limit, path_ports["s"], flex)
    return LoggedDiagram(diagram, loggers, flex_dt, t_end, (plant, np.asarray(q_start, float)), watch, loop)
