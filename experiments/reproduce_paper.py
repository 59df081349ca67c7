"""The main job: reproduce the paper's results with what the package has so far.

Now: the robot model (models/README.md's figure of the arm at P_0 and P_f, chord and arc length).
Writes under --out (default results/paper).
"""
from __future__ import annotations

import argparse
from pathlib import Path

from weld_robot.dynamics import RobotDynamics
from weld_robot.report import model_summary


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--out", type=Path, default=Path("results/paper"), help="output folder")
    args = ap.parse_args(argv)
    dyn = RobotDynamics()
    s = model_summary(dyn, args.out)
    for name, p in s["poses"].items():
        print(f"{name}: torch at {[round(float(x), 4) for x in p['torch_position_m']]} m, "
              f"Euler {[round(float(x), 2) for x in p['torch_euler_deg']]} deg")
    print(f"chord {s['chord_m']:.4f} m, arc length {s['arc_length_m']:.4f} m "
          f"(paper's Table 6 implies {s['paper_implied_arc_length_m']} m)")
    print(f"wrote {args.out / 'model.json'} and {args.out / 'arm_poses.png'}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
