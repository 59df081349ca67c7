"""Identify the modes of a tap test: the dominant modes of an accelerometer recording at the torch
(CSV with the header t,ax,ay,az in s and m/s^2), from its Welch PSD's peaks, ESPRIT guesses and a
joint damped-sinusoid least-squares fit (weld_robot.identification.modes).

Writes OUT/modes.json (a list of {frequency_hz, damping_ratio, amplitude, direction,
frequency_se_hz, damping_ratio_se}, strongest first: the undamped natural frequency in Hz, the
damping ratio, the envelope in m/s^2 at the start of the free decay, the unit direction at the
sensor, and the standard errors of the frequency and the damping ratio) and OUT/psd.png (the PSD
with the modes).  The free decay starts just after the tap, found where the recording rises out of
its noise; a recording whose tap does not stand out of its noise is refused unless --start is
given.
A scenario's measurements section can name the recording for experiments/calibrate.py.
"""
from __future__ import annotations

from pathlib import Path

from weld_robot.cli.args import OneLineParser, add_out_argument, check_before_work, fail, positive_float, positive_int


def main(argv: list[str] | None = None, prog: str = "identify_modes") -> int:
    """Identify the recording's modes and write modes.json and psd.png; the exit status."""
    ap = OneLineParser(prog=prog, description=__doc__)
    ap.add_argument("recording", type=Path, help="the tap test's CSV: t,ax,ay,az (s, m/s^2)")
    ap.add_argument("--max-modes", type=positive_int, default=4, help="modes reported at most")
    ap.add_argument("--band", type=positive_float, nargs=2, default=None, metavar=("LOW", "HIGH"),
                    help="Hz, where modes are sought; default from three periods of the low edge in the free "
                         "decay to 0.8 of the Nyquist frequency")
    ap.add_argument("--start", type=float, default=None, metavar="S",
                    help="s, the start of the free decay (after the hammer's contact); default: found "
                         "from the recording")
    add_out_argument(ap, "results/modes")
    args = ap.parse_args(argv)
    check_before_work(ap, args)
    from weld_robot.reports.identification import write_identification
    from weld_robot.studies.identification import identify_recording
    try:
        found, psd = identify_recording(args.recording, args.max_modes, None if args.band is None else tuple(args.band),
                                        args.start)
        modes = write_identification(args.recording, found, psd, args.out)
    except (ValueError, RuntimeError) as err:
        return fail(prog, err)
    for m in modes:
        print(f"{m['frequency_hz']:.4f} +- {m['frequency_se_hz']:.4f} Hz, damping {m['damping_ratio']:.2%} "
              f"+- {m['damping_ratio_se']:.2%}, amplitude {m['amplitude']:.3g} m/s^2")
    print(f"wrote {args.out / 'modes.json'} and psd.png")
    return 0
