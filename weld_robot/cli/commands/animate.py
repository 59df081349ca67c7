"""Watch the weld: a Meshcat replay of a candidate with the planned arc, the torch trace and the
motion-induced elastic displacement of every beam (parallelogram links included) magnified K times.

Writes OUT/weld.html (Meshcat's standalone recording: opens offline in a browser) and
OUT/scheme_vs_quintic.png (torch displacement of the candidate and of a quintic of the same
duration, same axes).  Schemes come from --schemes (an optimisation's schemes.json; default
results/paper/optimize/schemes.json when it exists) or else Table 6.
"""
from __future__ import annotations

import time
from pathlib import Path

from weld_robot import paper
from weld_robot.cli.args import (OneLineParser, add_compensation_arguments, add_law_argument, add_out_argument,
                                 add_task_arguments,
                                 check_before_work, check_law, fail, positive_float, read_scheme, scenario_of)

DEFAULT_SCHEMES = Path("results/paper/optimize/schemes.json")


def main(argv: list[str] | None = None, prog: str = "animate") -> int:
    """Record the replay and the side-by-side figure; the exit status."""
    ap = OneLineParser(prog=prog, description=__doc__)
    ap.add_argument("--scheme", choices=["A", "B", "C"], default=None,
                    help="A least time, B least vibration, C least energy; default B")
    ap.add_argument("--vmax", type=positive_float, default=None, help="v_max along the seam, m/s")
    ap.add_argument("--amax", type=positive_float, default=None, help="a_max along the seam, m/s^2")
    ap.add_argument("--jmax", type=positive_float, default=None, help="j_max along the seam, m/s^3")
    add_law_argument(ap)
    ap.add_argument("--magnify", type=positive_float, default=None,
                    help="magnification of the elastic displacement, times; default: ~3 cm peak on screen")
    ap.add_argument("--schemes", type=Path, default=DEFAULT_SCHEMES,
                    help="an optimisation's schemes.json (Table 6 when it does not exist)")
    ap.add_argument("--live", action="store_true", help="print the live Meshcat URL and wait 10 s")
    add_compensation_arguments(ap)
    add_out_argument(ap, "results/animate")
    add_task_arguments(ap)
    args = ap.parse_args(argv)
    check_law(ap, args.law)
    limits = (args.vmax, args.amax, args.jmax)
    if any(x is not None for x in limits) and args.scheme:
        ap.error("give either --scheme or --vmax/--amax/--jmax")
    name = args.scheme or ("custom" if any(x is not None for x in limits) else "B")
    if name != "custom":
        if args.schemes.is_file():
            limits, source = read_scheme(ap, args.schemes, name), str(args.schemes)
        else:
            p = paper.TABLE6[name]
            limits, source = (p["v_max"], p["a_max"], p["j_max"]), "Table 6"
        name = f"scheme {name} ({source})"
    elif None in limits:
        ap.error("--vmax, --amax and --jmax go together")
    check_before_work(ap, args)
    from pydrake.geometry import StartMeshcat

    from weld_robot.evaluation.plan import law_on, make_plan
    from weld_robot.evaluation.simulate import evaluate
    from weld_robot.reports.animation import plot_side_by_side, write_replay
    from weld_robot.studies.replay import default_magnification, record_weld
    from weld_robot.trajectory.polynomial import Quintic
    try:
        plan = make_plan(scenario_of(args))
        the_law = law_on(plan, args.law, *limits)
        laws = {name: the_law, "quintic, same duration": Quintic(0.0, plan.length, the_law.duration)}
        records = [rec for _, rec in evaluate(plan, list(laws.values()))]
        k = args.magnify or default_magnification(records[0])
        meshcat = StartMeshcat()
        record_weld(plan, the_law, k, meshcat)
        title = f"weld replay: {name}, {args.law} (elastic displacement magnified {k:g}x)"
        html = write_replay(meshcat, args.out / "weld.html", title)
        plot_side_by_side(laws, records, args.out / "scheme_vs_quintic.png")
    except (ValueError, RuntimeError) as err:
        return fail(prog, err)
    if args.live:
        print(f"live Meshcat: {meshcat.web_url()} (open it now; closing in 10 s)")
        time.sleep(10)
    print(f"{title}: wrote {html} and {args.out / 'scheme_vs_quintic.png'}")
    return 0
