"""The grammar of the parameters' names (weld_robot.flex.parameter_names): the forms it reads, the
names it refuses, and that it loads nothing of the structure or the solvers (the scenario checks
names with it)."""
import subprocess
import sys

import pytest

from weld_robot.flex.parameter_names import parameter_syntax


@pytest.mark.parametrize("name, parsed", [
    ("drive 2", ("drive", ("2",))),
    ("servo 04", ("servo", ("4",))),
    ("reducer 1", ("reducer", ("1",))),
    ("beam forearm", ("beam", ("forearm",))),
    ("bearing pin_N+pin_M translation", ("translation", ("pin_N", "pin_M"))),
    ("bearing elbow tilt", ("tilt", ("elbow",))),
])
def test_the_forms(name, parsed):
    assert parameter_syntax(name) == parsed


@pytest.mark.parametrize("name", ["drive", "drive 0", "servo x", "beam", "beam a b",
                                  "bearing pin_N stiffness", "bearing pin_N+pin_N tilt", "bearing +pin_N tilt"])
def test_a_name_outside_the_grammar_is_refused(name):
    with pytest.raises(ValueError) as err:
        parameter_syntax(name)
    assert f"{name!r} is not a parameter; one of 'drive K'" in str(err.value) and "\n" not in str(err.value)


@pytest.mark.parametrize("module", ["weld_robot.flex.parameter_names", "weld_robot.scenario"])
def test_the_grammar_loads_no_structure_or_solver(module):
    """A fresh interpreter importing the grammar, or the scenario, loads no other module of
    weld_robot.flex and no scipy."""
    code = (f"import sys, {module}; "
            "bad = sorted(m for m in sys.modules if m == 'scipy' or m.startswith('scipy.') or "
            "(m.startswith('weld_robot.flex.') and m != 'weld_robot.flex.parameter_names')); "
            "print(','.join(bad))")
    r = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=120)
    assert r.returncode == 0, r.stderr
    assert r.stdout.strip() == ""
