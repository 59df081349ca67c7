"""The layers: physics and simulation load no plotting (the order of the layers themselves is
import-linter's contract in pyproject.toml, run by `make test`)."""
import subprocess
import sys

import pytest


@pytest.mark.parametrize("module", ["weld_robot.optimisation.problem", "weld_robot.optimisation.run",
                                    "weld_robot.evaluation.plan", "weld_robot.evaluation.simulate", "weld_robot.systems.diagrams"])
def test_no_plotting_or_output_code_below_the_reports(module):
    """A fresh interpreter importing the module (what every NSGA-II worker does) loads neither
    matplotlib nor anything from weld_robot.reports."""
    code = (f"import sys, {module}; "
            "bad = sorted(m for m in sys.modules if m == 'matplotlib' or m.startswith('weld_robot.reports')); "
            "print(','.join(bad))")
    r = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=120)
    assert r.returncode == 0, r.stderr
    assert r.stdout.strip() == ""
