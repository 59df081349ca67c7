"""The welding robot's flexible structure (paper Sec 3.3-3.5) as data, from its parameters.

Instantaneous structure (assumption 2): at a configuration q the links are beams fixed in their
current poses, and the elastic coordinates U are small motions about them.  Substructures:

* beams (Eq 24-36): 11 spatial Euler-Bernoulli elements: rear arm 2, pull rod 2, rotating arm 2
  (its rear and front parts), left crank, right crank, auxiliary rod, forearm, wrist; each link's
  density makes rho A L its Table 1 mass; Rayleigh damping C = alpha M + beta K;
* rigid bodies on nodes: the waist (on its bearing) and the flange with the torch;
* bearings (Eq 37-38) at every joint and pin: stiff in the three translations and the two
  tilts, free about the pin axis; the parallelograms' pins may have their own radial stiffness
  (``params.pins``: right and left);
* drives (Eq 19-23) at the six driven joints; motors 2 and 3 sit on the waist and turn the right
  and left cranks.

Every pin keeps its two sides as separate 6-DOF nodes joined by a bearing, so the model has
21 nodes x 6 + 6 rotors = 132 coordinates, not the paper's 57 + 6 = 63 (the paper does not give
its node layout; a bearing needs both sides).  ``models/weld_robot_structure.yaml`` is this
structure written out (``python -m weld_robot.reports.model_files``; a test fails when stale).
"""
from __future__ import annotations

import numpy as np

from weld_robot.flex.beam import tube_section
from weld_robot.flex.structure import Axis, Beam, Bearing, BodyPoint, Drive, Joint, LumpedMass, Node, Section, Structure
from weld_robot.robot.params import RobotParams
from weld_robot.robot.sdf import body_inertias


RIGHT_PINS = ("right_crank_pivot", "pin_N", "pin_M")   # drive 2's load path to the rear arm
LEFT_PINS = ("left_crank_pivot", "pin_G", "pin_F")     # drive 3's load path to the rotating arm


def weld_robot_structure(p: RobotParams) -> Structure:
    """The welding robot's structure for the parameters ``p``."""
    L = p.links
    d = p.geometry.side_offset
    l1, l2, l4, l5, l6 = (L.left_crank.length, L.pull_rod.length, L.rear_arm.length,
                          L.auxiliary_rod.length, L.right_crank.length)
    nodes = [
        ("W0", "waist", (0, 0, 0)),
        ("S_ra", "rear_arm", (0, 0, 0)), ("M_ra", "rear_arm", (l6, 0, 0)), ("E_ra", "rear_arm", (l4, 0, 0)),
        ("P_rc", "right_crank", (0, 0, 0)), ("N_rc", "right_crank", (l6, 0, 0)),
        ("N_ar", "auxiliary_rod", (0, 0, 0)), ("M_ar", "auxiliary_rod", (l5, 0, 0)),
        ("O_lc", "left_crank", (0, 0, 0)), ("G_lc", "left_crank", (0, 0, l1)),
        ("G_pr", "pull_rod", (0, 0, 0)), ("Q_pr", "pull_rod", (l2 / 2, 0, 0)), ("F_pr", "pull_rod", (l2, 0, 0)),
        ("F_rot", "rotating_arm", (0, 0, L.rotating_arm_rear.length)), ("E_rot", "rotating_arm", (0, 0, 0)),
        ("W4_rot", "rotating_arm", (0, 0, -L.rotating_arm_front.length)),
        ("W4_fa", "forearm", (0, 0, 0)), ("W5_fa", "forearm", (0, 0, -L.forearm.length)),
        ("W5_wr", "wrist", (0, 0, 0)), ("W6_wr", "wrist", (0, 0, -L.wrist.length)),
        ("T", "flange", (0, 0, 0)),
    ]
    elements = [("rear_arm", "S_ra", "M_ra"), ("rear_arm", "M_ra", "E_ra"),
                ("right_crank", "P_rc", "N_rc"), ("auxiliary_rod", "N_ar", "M_ar"),
                ("left_crank", "O_lc", "G_lc"), ("pull_rod", "G_pr", "Q_pr"), ("pull_rod", "Q_pr", "F_pr"),
                ("rotating_arm_rear", "F_rot", "E_rot"), ("rotating_arm_front", "E_rot", "W4_rot"),
                ("forearm", "W4_fa", "W5_fa"), ("wrist", "W5_wr", "W6_wr")]
    fx = p.flex
    beams = []
    for link_name, a, b in elements:
        link = getattr(p.links, link_name)
        sec = getattr(fx.sections, link_name)
        A, _, _, _ = tube_section(sec.outer_diameter, sec.wall)
        n_el = sum(1 for e in elements if e[0] == link_name)
        beams.append(Beam(link=link_name, a=a, b=b, length=link.length / n_el,
                          section=Section(sec.outer_diameter, sec.wall), youngs_modulus=fx.youngs_modulus,
                          shear_modulus=fx.shear_modulus, density=link.mass / (A * link.length)))
    S = (p.geometry.shoulder_forward, 0.0, p.geometry.shoulder_height)
    pin = ("waist", (0, -1, 0))
    layout = [   # (name, parent node, parent point (body, point) or None, child node, axis (body, dir), motor)
        ("joint_1", None, None, "W0", ("waist", (0, 0, 1)), 0),
        ("shoulder", "W0", ("waist", S), "S_ra", pin, None),
        ("right_crank_pivot", "W0", ("waist", (S[0] - l5, -d, S[2])), "P_rc", pin, 1),
        ("left_crank_pivot", "W0", ("waist", (S[0], d, S[2])), "O_lc", pin, 2),
        ("pin_N", "N_rc", None, "N_ar", pin, None),
        ("pin_M", "M_ra", ("rear_arm", (l6, -d, 0)), "M_ar", pin, None),
        ("pin_G", "G_lc", None, "G_pr", pin, None),
        ("pin_F", "F_rot", ("rotating_arm", (0, d, L.rotating_arm_rear.length)), "F_pr", pin, None),
        ("elbow", "E_ra", None, "E_rot", pin, None),
        ("joint_4", "W4_rot", None, "W4_fa", ("rotating_arm", (0, 0, -1)), 3),
        ("joint_5", "W5_fa", None, "W5_wr", ("forearm", (0, -1, 0)), 4),
        ("joint_6", "W6_wr", None, "T", ("wrist", (0, 0, -1)), 5),
    ]
    bp = p.bearing
    bearing = Bearing(bp.stiffness_translation, bp.stiffness_tilt, bp.damping_translation, bp.damping_rotation)
    pins = {}
    if p.pins is not None:
        pins = {name: Bearing(k, bp.stiffness_tilt, bp.damping_translation, bp.damping_rotation)
                for names, k in ((RIGHT_PINS, p.pins.right), (LEFT_PINS, p.pins.left)) for name in names}
    joints = []
    for name, parent, ppoint, child, (ax_body, ax_dir), motor in layout:
        drive = None
        if motor is not None:
            dr = p.drives[motor]
            drive = Drive(motor, dr.gear_ratio, dr.rotor_inertia, dr.motor_damping, dr.servo_stiffness,
                          dr.reducer_stiffness, dr.reducer_damping)
        joints.append(Joint(name=name, parent=parent,
                            parent_point=None if ppoint is None else BodyPoint(ppoint[0], [float(x) for x in ppoint[1]]),
                            child=child, axis=Axis(ax_body, [float(x) for x in ax_dir]),
                            bearing=pins.get(name, bearing), drive=drive))
    bi = body_inertias(p)
    masses = [LumpedMass(node, bi[body].mass, [float(x) for x in bi[body].com],
                         [float(x) for x in np.asarray(bi[body].inertia).ravel()])
              for node, body in (("W0", "waist"), ("T", "flange"))]
    return Structure(nodes=[Node(n, b, [float(x) for x in pt]) for n, b, pt in nodes], beams=beams,
                     joints=joints, masses=masses, rayleigh_alpha=fx.rayleigh_alpha,
                     rayleigh_beta=fx.rayleigh_beta, torch_node="T")
