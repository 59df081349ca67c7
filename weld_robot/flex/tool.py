"""The tool's payload on a flexible structure: a lumped mass named ``TOOL_MASS`` on the
structure's torch node, whatever made the structure (a file, or ``structure: auto``).

The tool (weld_robot.robot.tool) is given in the robot's model frame F; the structure's masses
are written in the frame of their node's body at the robot's zero configuration, so the tool's
centre of mass and inertia are carried over by the (fixed) pose of F in that body.  The sag, the
modes and the calibration (``tool.mass``, weld_robot.flex.parameters) then follow the tool.
"""
from __future__ import annotations

import copy

import numpy as np

from weld_robot.flex.structure import LumpedMass, Structure
from weld_robot.robot.dynamics import RobotDynamics
from weld_robot.robot.tool import Tool

TOOL_MASS = "tool"         # the name of the tool's lumped mass


def _frame_in_node_body(dyn: RobotDynamics, body: str, q: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """(R (3, 3), p (3,)) of the model frame F in ``body``'s frame at the configuration q."""
    ctx = dyn.context(q)
    motion = dyn.body_motions(ctx)[body]
    X_WF = dyn.arm.model_frame.CalcPoseInWorld(ctx)
    R = motion.R.T @ X_WF.rotation().matrix()
    return R, motion.R.T @ (X_WF.translation() - motion.p)


def with_tool(structure: Structure, dyn: RobotDynamics, tool: Tool | None) -> Structure:
    """A copy of ``structure`` with the tool's payload as the lumped mass ``TOOL_MASS`` on its
    torch node (the structure itself without a tool or a payload of no mass).

    Raises:
        ValueError: the structure has a mass named ``TOOL_MASS`` already; the torch node's body does
            not carry the model frame rigidly.
    """
    if tool is None or tool.mass <= 0:
        return structure
    if any(m.name == TOOL_MASS for m in structure.masses):
        raise ValueError(f"the structure has a mass named {TOOL_MASS!r} already; robot.tool adds it "
                         "(leave it out of the structure file, or robot.tool out of the scenario)")
    body = next(n.body for n in structure.nodes if n.name == structure.torch_node)
    R, p = _frame_in_node_body(dyn, body, np.zeros(dyn.n))
    R2, p2 = _frame_in_node_body(dyn, body, np.linspace(0.3, -0.4, dyn.n))
    if not (np.allclose(R, R2, atol=1e-9) and np.allclose(p, p2, atol=1e-9)):
        raise ValueError(f"robot.frame {dyn.frame_name!r} does not ride rigidly on body {body!r}, the body of the "
                         f"structure's torch node {structure.torch_node!r}: the tool cannot be lumped there")
    com = R @ np.asarray(tool.centre_of_mass, float) + p
    inertia = R @ tool.inertia_matrix() @ R.T
    s = copy.deepcopy(structure)
    s.masses.append(LumpedMass(structure.torch_node, float(tool.mass), [float(x) for x in com],
                               [float(x) for x in inertia.ravel()], TOOL_MASS))
    return s


def tool_mass_of(structure: Structure) -> LumpedMass | None:
    """The structure's tool mass, or None."""
    return next((m for m in structure.masses if m.name == TOOL_MASS), None)
