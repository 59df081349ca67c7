"""Watch the weld: a Meshcat replay of a candidate with the planned arc, the torch trace and the
motion-induced elastic displacement of every beam (parallelogram links included) magnified K times.

Writes OUT/weld.html (Meshcat's standalone recording: opens offline in a browser) and
OUT/scheme_vs_quintic.png (torch displacement of the candidate and of a quintic of the same
duration, same axes).  Schemes come from --schemes (an optimisation's schemes.json; default
results/paper/optimize/schemes.json when it exists) or else Table 6.
"""
from __future__ import annotations

import json
import time
from pathlib import Path

from weld_robot import paper
from weld_robot.evaluation.evaluator import CandidateEvaluator
from weld_robot.reports.animation import default_magnification, plot_side_by_side, record_weld
from weld_robot.cli.args import OneLineParser, add_task_arguments, fail, positive_float, scenario_of
from weld_robot.trajectory.families import LAWS
from weld_robot.trajectory.profiles import Quintic

DEFAULT_SCHEMES = Path("results/paper/optimize/schemes.json")


def main(argv: list[str] | None = None) -> int:
    ap = OneLineParser(prog="animate", description=__doc__)
    ap.add_argument("--scheme", choices=["A", "B", "C"], default=None)
    ap.add_argument("--vmax", type=positive_float, default=None)
    ap.add_argument("--amax", type=positive_float, default=None)
    ap.add_argument("--jmax", type=positive_float, default=None)
    ap.add_argument("--law", default="double_s", help=f"one of {', '.join(LAWS)}")
    ap.add_argument("--magnify", type=positive_float, default=None, help="default: ~3 cm peak on screen")
    ap.add_argument("--schemes", type=Path, default=DEFAULT_SCHEMES)
    ap.add_argument("--live", action="store_true", help="print the live Meshcat URL and wait 10 s")
    ap.add_argument("--out", type=Path, default=Path("results/animate"))
    add_task_arguments(ap)
    args = ap.parse_args(argv)
    if args.law not in LAWS:
        ap.error(f"argument --law: {args.law!r} does not exist; choose one of {', '.join(LAWS)}")
    limits = (args.vmax, args.amax, args.jmax)
    if any(x is not None for x in limits) and args.scheme:
        ap.error("give either --scheme or --vmax/--amax/--jmax")
    name = args.scheme or ("custom" if any(x is not None for x in limits) else "B")
    if name != "custom":
        if args.schemes.is_file():
            s = json.loads(args.schemes.read_text())[name]
            limits = (s["v_max_m_s"], s["a_max_m_s2"], s["j_max_m_s3"])
            source = str(args.schemes)
        else:
            p = paper.TABLE6[name]
            limits, source = (p["v_max"], p["a_max"], p["j_max"]), "Table 6"
        name = f"scheme {name} ({source})"
    elif None in limits:
        ap.error("--vmax, --amax and --jmax go together")
    try:
        ev = CandidateEvaluator(scenario_of(args))
        law = ev.law(args.law, *limits)
        k = args.magnify or default_magnification(ev, law)
        r = record_weld(ev, law, k, args.out / "weld.html", title=f"{name}, {args.law}")
        plot_side_by_side(ev, {name: law, "quintic, same duration": Quintic(0.0, ev.length, law.duration)},
                          args.out / "scheme_vs_quintic.png")
    except (ValueError, RuntimeError) as err:
        return fail("animate", err)
    if args.live:
        print(f"live Meshcat: {r['url']} (open it now; closing in 10 s)")
        time.sleep(10)
    print(f"{r['title']}: wrote {r['html']} and {args.out / 'scheme_vs_quintic.png'}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
