"""The robot's own checks of a scenario: its tool (payload and TCP), its per-joint drives and its
package paths; each ``ValueError`` one line naming the field, the value and what is valid.

    robot:
      tool:                              # the payload on robot.frame and the TCP (both in that frame)
        mass: 2.5                        # kg: torch, wire feeder, cable pack
        centre_of_mass: [0, 0, 0.08]     # m
        inertia: [0.01, 0.01, 0.004, 0, 0, 0]   # kg m^2 about the com: ixx iyy izz ixy ixz iyz
        tcp: [0, 0, 0.2, 0, 0, 0]        # m, rad: x y z roll pitch yaw of the TCP
      package_path: [../ros_ws/src]      # folders holding ROS packages (package:// URIs)
    drives:                              # per joint; drive_defaults for the fields and joints left out
      - {joint: wrist_1_joint, gear_ratio: 100, rotor_inertia: 2.0e-5, servo_stiffness: 2.0}

Whether each ``drives[k].joint`` names a joint of the model is checked when the robot is built
(weld_robot.task).
"""
from __future__ import annotations

import dataclasses as dc
import math

from weld_robot.robot.tool import Tool, check_tool
from weld_robot.scenario.schema import DriveSpec, Scenario

_NON_NEGATIVE = ("motor_damping", "reducer_damping")


def tool_of(s: Scenario) -> Tool | None:
    """The scenario's tool (weld_robot.robot.tool.Tool), or None without one."""
    t = s.robot.tool
    if t is None:
        return None
    return Tool(float(t.mass), tuple(map(float, t.centre_of_mass)), tuple(map(float, t.inertia)),
                tuple(map(float, t.tcp)))


def validate_robot(s: Scenario) -> None:
    """robot.tool, robot.package_path and drives (module docstring)."""
    r = s.robot
    if r.tool is not None:
        check_tool(_unchecked(r.tool))
    for k, folder in enumerate(r.package_path or ()):
        if not s.file(folder).is_dir():
            raise ValueError(f"robot.package_path[{k}] = {folder!r}: no such folder ({s.file(folder)}); a folder "
                             "holding ROS packages (each with its package.xml) expected")
    if s.drives is None:
        return
    if r.params:
        raise ValueError("drives: the welding robot's drives are Table 2's, in its parameters file "
                         f"({r.params}); set them there, or leave drives out")
    seen: dict[str, int] = {}
    for k, d in enumerate(s.drives):
        where = f"drives[{k}]"
        if not d.joint:
            raise ValueError(f"{where}.joint is missing: the name of a joint of {r.model or 'the model'} expected")
        if d.joint in seen:
            raise ValueError(f"{where}.joint = {d.joint!r} is drives[{seen[d.joint]}]'s already; one entry per joint")
        seen[d.joint] = k
        for f in dc.fields(DriveSpec):
            if f.name == "joint":
                continue
            v = getattr(d, f.name)
            if math.isnan(v):
                continue
            ok = math.isfinite(v) and (v >= 0 if f.name in _NON_NEGATIVE else v > 0)
            if not ok:
                bound = ">= 0" if f.name in _NON_NEGATIVE else "> 0"
                raise ValueError(f"{where}.{f.name} = {v} must be a finite number {bound} (or left out: "
                                 "drive_defaults')")


def _unchecked(t) -> Tool:
    """A Tool built without its own check, for check_tool to name the scenario's field."""
    tool = object.__new__(Tool)
    for name, value in (("mass", float(t.mass)), ("centre_of_mass", tuple(t.centre_of_mass)),
                        ("inertia", tuple(t.inertia)), ("tcp", tuple(t.tcp))):
        object.__setattr__(tool, name, value)
    return tool
