"""Typed simulation settings (controller gains, tracking gains, timing) from models/simulation.yaml."""

import dataclasses as dc

from weld_robot import MODELS_DIR
from weld_robot.typed_yaml import load_typed

DEFAULT_SIMULATION = MODELS_DIR / "simulation.yaml"


@dc.dataclass
class ControllerConfig:
    kp: float = 20.0                  # 1/s
    kv: float = 20.0                  # 1/s
    period: float = 0.002             # s
    singular_threshold: float = 0.02  # -
    max_damping: float = 0.05         # -


TRACKING_GAINS = ("drives", "fixed")


@dc.dataclass
class TrackingConfig:
    gains: str = "drives"  # "drives": kp, kd from the structure's servo (the reference diagram); "fixed": these
    kp: float = 400.0      # 1/s^2, fixed joint position gain (and the tracking diagram's, which has no structure)
    kd: float = 40.0       # 1/s, fixed joint velocity gain


STRUCTURE_ACCELERATION = ("plant", "command")


@dc.dataclass
class SimulationConfig:
    controller: ControllerConfig = dc.field(default_factory=ControllerConfig)
    tracking: TrackingConfig = dc.field(default_factory=TrackingConfig)
    plant_time_step: float = 0.001  # s, discrete MultibodyPlant step
    hold: float = 1.0               # s simulated after the motion ends
    structure_acceleration: str = "plant"   # the rigid joint acceleration the reference's structure is loaded
                                            # with: the plant's own, or the controller's command


def load_simulation_config(path: "str | Path" = DEFAULT_SIMULATION) -> SimulationConfig:
    """Load the settings; every number must be finite and > 0 (ValueError names the field)."""
    cfg = load_typed(SimulationConfig, path, what="simulation settings file")
    if cfg.tracking.gains not in TRACKING_GAINS:
        raise ValueError(f"{path}: tracking.gains = {cfg.tracking.gains!r}: choose one of {', '.join(TRACKING_GAINS)}")
    for section in (cfg.controller, cfg.tracking):
        for f in dc.fields(section):
            if f.name == "gains":
                continue
            v = getattr(section, f.name)
            if not v > 0:
                raise ValueError(f"{path}: {type(section).__name__}.{f.name} = {v} must be > 0")
    if cfg.structure_acceleration not in STRUCTURE_ACCELERATION:
        raise ValueError(f"{path}: structure_acceleration = {cfg.structure_acceleration!r}: choose one of "
                         f"{', '.join(STRUCTURE_ACCELERATION)}")
    if not cfg.plant_time_step > 0:
        raise ValueError(f"{path}: plant_time_step = {cfg.plant_time_step} must be > 0")
    if not cfg.hold >= 0:
        raise ValueError(f"{path}: hold = {cfg.hold} must be >= 0")
    return cfg
