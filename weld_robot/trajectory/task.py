"""The weld task of the paper (Sec 5.1): the arc from P_0's torch pose to P_f's."""
from __future__ import annotations

from weld_robot.robot.dynamics import RobotDynamics
from weld_robot.trajectory.path import ArcPath


def task_arc(dyn: RobotDynamics) -> ArcPath:
    """The Sec 5.1 weld arc for the robot's torch poses at P_0 and P_f."""
    t = dyn.params.task
    arm = dyn.arm
    return ArcPath(arm.pose(arm.context(t.q_start)), arm.pose(arm.context(t.q_end)), t.radius, t.centre)
