"""The names of a structure's fitted parameters, as a scenario's ``measurements.fit`` writes them.

The grammar alone, with no structure and no solver, so that a scenario's names are checked when it
is loaded: ``drive K``, ``servo K``, ``reducer K`` (K the motor, from 1), ``beam LINK``,
``bearing JOINT[+JOINT...] translation``, ``bearing JOINT[+JOINT...] tilt`` and ``tool.mass`` (the
scenario's tool payload, its inertia scaled with it).  What each acts on
and its bounds: weld_robot.flex.parameters.
"""
from __future__ import annotations

FORMS = ("'drive K', 'servo K', 'reducer K' (K the motor, from 1), 'beam LINK', "
         "'bearing JOINT[+JOINT...] translation', 'bearing JOINT[+JOINT...] tilt' or 'tool.mass'")


def parameter_syntax(name: str) -> tuple[str, tuple[str, ...]]:
    """(kind, of) of a parameter's name; ValueError naming the valid forms."""
    if str(name).strip() == "tool.mass":
        return "tool", ("mass",)
    words = str(name).split()
    bad = ValueError(f"{name!r} is not a parameter; one of {FORMS} expected")
    if len(words) == 2 and words[0] in ("drive", "servo", "reducer"):
        if not (words[1].isdigit() and int(words[1]) >= 1):
            raise bad
        return words[0], (str(int(words[1])),)
    if len(words) == 2 and words[0] == "beam":
        return "beam", (words[1],)
    if len(words) == 3 and words[0] == "bearing" and words[2] in ("translation", "tilt"):
        joints = tuple(words[1].split("+"))
        if not all(joints) or len(set(joints)) != len(joints):
            raise bad
        return words[2], joints
    raise bad

