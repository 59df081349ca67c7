"""The equivalent open chain of the welding robot (paper Sec 2) and its SDF file.

``models/weld_robot.sdf`` is generated from ``models/params.yaml`` by :func:`sdf_text` (run
``python -m weld_robot.reports.model_files``); a test checks that the committed file is up to date.

Zero configuration (all six joint angles 0), in the world frame W (x forward, z up):
the waist turns about the world z axis; the rear arm leaves the shoulder S = (a, 0, h) along +x;
the rotating arm hangs from the elbow E = S + L4 x along -z (front part down to joint 4, rear part
L31 up to the pull-rod pin F); forearm, wrist and torch continue along -z.  Joints 2, 3 and 5 turn
about -y, so that a positive angle lifts the link: with q2 = 90 deg the rear arm is vertical and with
q3 = 0 the rotating arm is then horizontal.  Every link frame is parallel to W at zero configuration
with its origin on the link's proximal joint axis.
"""
from __future__ import annotations

import dataclasses as dc

import numpy as np

from weld_robot import MODELS_DIR
from weld_robot.robot.params import Link, RobotParams

DEFAULT_SDF = MODELS_DIR / "weld_robot.sdf"
TORCH_FRAME = "torch_tip"
JOINT_NAMES = [f"joint_{i}" for i in range(1, 7)]


def equivalent_cylinder(mass: float, length: float, inertia: float, axial: bool = False
                        ) -> tuple[float, float]:
    """Principal moments (axial, transverse) in kg m^2 of the solid cylinder of ``mass`` (kg) and
    ``length`` (m) that has the given ``inertia`` about its centre: a transverse moment, or the
    axial one when ``axial`` is True.  Table 1 gives one moment per link; this supplies the others.
    """
    if axial:
        r2 = 2.0 * inertia / mass
        return inertia, mass * (3.0 * r2 + length**2) / 12.0
    r2 = (12.0 * inertia / mass - length**2) / 3.0
    if r2 <= 0:
        raise ValueError(f"transverse inertia {inertia} kg m^2 is below a slender rod's "
                         f"{mass * length**2 / 12:.4g} for mass {mass} kg, length {length} m")
    return 0.5 * mass * r2, inertia


@dc.dataclass
class RigidInertia:
    """Mass (kg), centre of mass (m, body frame) and rotational inertia about it (kg m^2, body frame)."""
    mass: float
    com: np.ndarray
    inertia: np.ndarray

    def __add__(self, other: "RigidInertia") -> "RigidInertia":
        m = self.mass + other.mass
        c = (self.mass * self.com + other.mass * other.com) / m
        return RigidInertia(m, c, _shift(self, c) + _shift(other, c))


def _shift(b: RigidInertia, point: np.ndarray) -> np.ndarray:
    d = b.com - point
    return b.inertia + b.mass * (d @ d * np.eye(3) - np.outer(d, d))


def link_inertia(link: Link, direction: np.ndarray, start: np.ndarray | None = None,
                 axial: bool = False) -> RigidInertia:
    """Inertia of a straight link from ``start`` (m) along unit ``direction``.

    Table 1's moment is about the centre of mass and the axis of the joint that swings the link
    (a transverse axis; the cylinder's two transverse moments are equal), or about the link's own
    axis when ``axial``; the other moments follow from the equivalent solid cylinder.
    """
    start = np.zeros(3) if start is None else np.asarray(start, float)
    d = np.asarray(direction, float)
    i_ax, i_tr = equivalent_cylinder(link.mass, link.length, link.inertia, axial=axial)
    inertia = i_tr * np.eye(3) + (i_ax - i_tr) * np.outer(d, d)
    return RigidInertia(link.mass, start + link.com * d, inertia)


def zero_config_points(p: RobotParams) -> dict[str, np.ndarray]:
    """Joint centres and pins at zero configuration, world frame, m."""
    g, L = p.geometry, p.links
    z = np.array([0.0, 0.0, 1.0])
    S = np.array([g.shoulder_forward, 0.0, g.shoulder_height])
    E = S + np.array([L.rear_arm.length, 0.0, 0.0])
    W4 = E - L.rotating_arm_front.length * z
    W5 = W4 - L.forearm.length * z
    W6 = W5 - L.wrist.length * z
    return {"S": S, "E": E, "F": E + L.rotating_arm_rear.length * z, "W4": W4, "W5": W5,
            "W6": W6, "tip": W6 - g.torch_length * z}


def body_inertias(p: RobotParams) -> dict[str, RigidInertia]:
    """Inertias of the open chain's bodies in their own frames (origin on the proximal joint)."""
    g, L = p.geometry, p.links
    x, y, z = np.eye(3)
    h = g.shoulder_height
    r2 = g.waist_radius**2
    waist = RigidInertia(g.waist_mass, np.array([0, 0, h / 2]),
                         np.diag([g.waist_mass * (3 * r2 + h**2) / 12] * 2 + [g.waist_mass * r2 / 2]))
    rot = (link_inertia(L.rotating_arm_front, -z)
           + link_inertia(L.rotating_arm_rear, z))
    torch_r = 0.03  # m, radius of gyration of the lumped torch (a small sphere); its inertia is minor
    torch = RigidInertia(g.torch_mass, -0.5 * g.torch_length * z,
                         np.eye(3) * 0.4 * g.torch_mass * torch_r**2)
    return {
        "waist": waist,
        "rear_arm": link_inertia(L.rear_arm, x),
        "rotating_arm": rot,
        "forearm": link_inertia(L.forearm, -z, axial=True),
        "wrist": link_inertia(L.wrist, -z),
        "flange": torch,
    }


# (body, parent, joint axis in the body frame at zero configuration, joint origin key or None)
_CHAIN = [
    ("waist", "world", (0, 0, 1), None),
    ("rear_arm", "waist", (0, -1, 0), "S"),
    ("rotating_arm", "rear_arm", (0, -1, 0), "E"),
    ("forearm", "rotating_arm", (0, 0, -1), "W4"),
    ("wrist", "forearm", (0, -1, 0), "W5"),
    ("flange", "wrist", (0, 0, -1), "W6"),
]
_COLOURS = {"waist": "0.3 0.3 0.35 1", "rear_arm": "0.9 0.45 0.1 1", "rotating_arm": "0.9 0.45 0.1 1",
            "forearm": "0.85 0.85 0.85 1", "wrist": "0.2 0.4 0.8 1", "flange": "0.8 0.1 0.1 1"}


def _cylinder(name: str, a: np.ndarray, b: np.ndarray, radius: float, colour: str) -> str:
    """A visual cylinder from a to b (body frame)."""
    d = b - a
    length = float(np.linalg.norm(d))
    mid = (a + b) / 2
    u = d / length
    pitch = float(np.arccos(np.clip(u[2], -1, 1)))  # rotate local z onto u about y (u lies in xz)
    if abs(u[1]) > 1e-12:
        raise ValueError("visual cylinders must lie in the body's xz plane")
    pitch = pitch if u[0] >= 0 else -pitch
    return (f'      <visual name="{name}">\n'
            f'        <pose>{mid[0]:.6g} {mid[1]:.6g} {mid[2]:.6g} 0 {pitch:.6g} 0</pose>\n'
            f'        <geometry><cylinder><radius>{radius}</radius><length>{length:.6g}</length>'
            f'</cylinder></geometry>\n'
            f'        <material><diffuse>{colour}</diffuse></material>\n'
            f'      </visual>\n')


def sdf_text(p: RobotParams) -> str:
    """The SDF (1.9) text of the equivalent open chain with drives, from the parameters."""
    pts = zero_config_points(p)
    inertias = body_inertias(p)
    origin = {"waist": np.zeros(3)} | {b: pts[k] for b, _, _, k in _CHAIN if k}
    lim = p.limits
    S, E = pts["S"], pts["E"]
    vis = {
        "waist": [("column", np.zeros(3), S - origin["waist"], 0.08)],
        "rear_arm": [("beam", np.zeros(3), E - S, 0.04)],
        "rotating_arm": [("beam", pts["F"] - E, pts["W4"] - E, 0.035)],
        "forearm": [("beam", np.zeros(3), pts["W5"] - pts["W4"], 0.03)],
        "wrist": [("beam", np.zeros(3), pts["W6"] - pts["W5"], 0.025)],
        "flange": [("torch", np.zeros(3), pts["tip"] - pts["W6"], 0.012)],
    }
    out = ['<?xml version="1.0"?>\n',
           "<!-- Generated by `python -m weld_robot.reports.model_files` from models/params.yaml. Do not edit. -->\n",
           '<sdf version="1.9" xmlns:drake="http://drake.mit.edu">\n',
           '  <model name="weld_robot">\n']
    for body, _, _, _ in _CHAIN:
        o, b = origin[body], inertias[body]
        I = b.inertia
        out.append(f'    <link name="{body}">\n'
                   f'      <pose>{o[0]:.12g} {o[1]:.12g} {o[2]:.12g} 0 0 0</pose>\n'
                   f'      <inertial>\n        <pose>{b.com[0]:.12g} {b.com[1]:.12g} {b.com[2]:.12g} 0 0 0</pose>\n'
                   f'        <mass>{b.mass:.12g}</mass>\n'
                   f'        <inertia><ixx>{I[0, 0]:.12g}</ixx><ixy>{I[0, 1]:.12g}</ixy><ixz>{I[0, 2]:.12g}</ixz>'
                   f'<iyy>{I[1, 1]:.12g}</iyy><iyz>{I[1, 2]:.12g}</iyz><izz>{I[2, 2]:.12g}</izz></inertia>\n'
                   f'      </inertial>\n')
        for name, a, c, r in vis[body]:
            out.append(_cylinder(name, a, c, r, _COLOURS[body]))
        out.append("    </link>\n")
    tip = pts["tip"] - origin["flange"]
    out.append(f'    <frame name="{TORCH_FRAME}" attached_to="flange">\n'
               f'      <pose relative_to="flange">{tip[0]:.12g} {tip[1]:.12g} {tip[2]:.12g} {np.pi!r} 0 0</pose>\n'
               f'    </frame>\n')
    for i, (body, parent, axis, _) in enumerate(_CHAIN):
        d = p.drives[i]
        qmax = np.radians(lim.position_deg[i])
        out.append(f'    <joint name="{JOINT_NAMES[i]}" type="revolute">\n'
                   f'      <parent>{parent}</parent>\n      <child>{body}</child>\n'
                   f'      <axis>\n        <xyz>{axis[0]} {axis[1]} {axis[2]}</xyz>\n'
                   f'        <limit><lower>{-qmax:.12g}</lower><upper>{qmax:.12g}</upper>'
                   f'<effort>{lim.torque[i] * d.gear_ratio:.12g}</effort>'
                   f'<velocity>{lim.velocity:.12g}</velocity></limit>\n'
                   f'      </axis>\n'
                   f'      <drake:rotor_inertia>{d.rotor_inertia:.12g}</drake:rotor_inertia>\n'
                   f'      <drake:gear_ratio>{d.gear_ratio:.12g}</drake:gear_ratio>\n'
                   f'    </joint>\n')
    out.append("  </model>\n</sdf>\n")
    return "".join(out)
