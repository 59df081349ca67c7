"""The reference diagram on arms other than the paper's, against the fast diagram.

For each scenario (default README's 6R example, my_seam.yaml as the README writes it, and
tests/data/ur5_like_seam.yaml): one dual-S at the given limits (default
simulate's, Table 6's B) through the fast and the reference diagram; prints both maximum torch
path errors, their ratio, the energy, the reference loop's plant step and w h, and the times.

    python benchmarks/bench_any_arm.py [--scenarios A.yaml B.yaml] [--point V A J] [--compensate MODE]
"""
from __future__ import annotations

import argparse
import platform
import time
from pathlib import Path

from weld_robot.evaluation.plan import law_on, make_plan
from weld_robot.evaluation.simulate import evaluate, reference_diagram
from weld_robot.scenario import load_scenario, with_overrides

ROOT = Path(__file__).resolve().parents[1]


def readme_scenario() -> Path:
    """README's my_seam.yaml, its model path made absolute, in a temporary folder."""
    import re
    import tempfile
    text = (ROOT / "README.md").read_text()
    block = re.search(r"```yaml\n(.*?)```", text, re.S).group(1)
    block = block.replace("model: tests/data/six_r_arm.urdf", f"model: {ROOT / 'tests/data/six_r_arm.urdf'}")
    path = Path(tempfile.mkdtemp()) / "my_seam.yaml"
    path.write_text(block)
    return path


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("--scenarios", nargs="+", default=None, help="default: README's my_seam.yaml and tests/data/ur5_like_seam.yaml")
    ap.add_argument("--point", type=float, nargs=3, default=(0.035, 0.036, 0.016))
    ap.add_argument("--compensate", default="none")
    args = ap.parse_args()
    print(f"machine: {platform.processor() or platform.machine()}, {platform.python_version()}")
    for path in args.scenarios or [str(readme_scenario()), str(ROOT / "tests/data/ur5_like_seam.yaml")]:
        t0 = time.perf_counter()
        plan = make_plan(with_overrides(load_scenario(path), {"compensation.mode": args.compensate}))
        law = law_on(plan, "double_s", *args.point)
        fast = evaluate(plan, [law])[0][0]
        t1 = time.perf_counter()
        loop = reference_diagram(plan, law).loop
        ref = evaluate(plan, [law], reference=True)[0][0]
        t2 = time.perf_counter()
        f, r = fast.path_error["path_error_max_mm"], ref.path_error["path_error_max_mm"]
        print(f"{Path(path).name}: T {law.duration:.3f} s; path error max fast {f:.4g} mm, reference {r:.4g} mm "
              f"(reference / fast {r / f:.3f}); energy fast {fast.Ob2_J:.4g} J, reference {ref.Ob2_J:.4g} J; "
              f"feasible fast {fast.feasible}, reference {ref.feasible}; plant step {loop['plant_step_s'] * 1e3:.3g} ms, "
              f"w h {loop['omega_h_max']:.3f}, kd h {loop['kd_h_max']:.3f}; fast {t1 - t0:.0f} s, reference {t2 - t1:.0f} s")


if __name__ == "__main__":
    main()
