"""Accelerometer recordings at the torch: reading, writing and synthesising them.

A recording is a CSV with the columns ``t,ax,ay,az`` (s, m/s^2; any order, uniform sampling) of
the torch's acceleration after a tap with a hammer, or after a short test motion stops.
:func:`read_recording` refuses anything else in one line naming the file, the row and column and
the value; :func:`synthetic_recording` makes the recording of a tap test on known modes.
"""
from __future__ import annotations

import csv
import io
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from weld_robot.atomic import write_atomic

COLUMNS = ("t", "ax", "ay", "az")
MIN_SAMPLES = 64              # fewer samples hold no resolvable decay
UNIFORM_TOLERANCE = 0.01      # largest |dt - median dt| / median dt of a uniform sampling


@dataclass(frozen=True, eq=False)
class Recording:
    """An accelerometer recording at the torch.

    ``t`` (m,) s, strictly increasing and uniformly sampled; ``acceleration`` (m, 3) m/s^2 along
    the sensor's x, y, z; ``source``: where it came from (a file name, or "synthetic ...").
    """
    t: np.ndarray
    acceleration: np.ndarray
    source: str

    def __post_init__(self) -> None:
        t = np.array(self.t, dtype=float)
        acc = np.array(self.acceleration, dtype=float)
        if t.ndim != 1 or acc.shape != (t.size, 3):
            raise ValueError(f"{self.source}: t has shape {t.shape} and acceleration {acc.shape}; "
                             "(m,) and (m, 3) expected")
        t.setflags(write=False)
        acc.setflags(write=False)
        object.__setattr__(self, "t", t)
        object.__setattr__(self, "acceleration", acc)

    @property
    def rate_hz(self) -> float:
        """The sampling rate, 1 / median step (Hz)."""
        return 1.0 / float(np.median(np.diff(self.t)))


# ------------------------------------------------------------------------------------------ CSV

def _refuse(source: str, what: str) -> ValueError:
    return ValueError(f"{source}: {what}")


def _read_text(path: Path) -> str:
    """The file's text; refused if missing, not a file, or not text."""
    if not path.exists():
        raise _refuse(str(path), "no such file; a CSV with the header t,ax,ay,az expected")
    if not path.is_file():
        raise _refuse(str(path), "is not a file; a CSV with the header t,ax,ay,az expected")
    raw = path.read_bytes()
    try:
        if b"\x00" in raw:
            raise UnicodeDecodeError("utf-8", raw, raw.index(b"\x00"), raw.index(b"\x00") + 1, "NUL byte")
        return raw.decode("utf-8-sig")
    except UnicodeDecodeError as err:
        raise _refuse(str(path), f"binary content at byte {err.start}; a text CSV with the header "
                      "t,ax,ay,az expected") from None


def _column_order(source: str, header: list[str]) -> list[int]:
    """Index of t, ax, ay, az in the header; refused unless it names each exactly once."""
    names = [h.strip() for h in header]
    if sorted(names) != sorted(COLUMNS):
        raise _refuse(source, f"header {','.join(names)!r}; the columns t,ax,ay,az (any order, "
                      "each once, nothing else) expected")
    return [names.index(c) for c in COLUMNS]


def _parse_cells(source: str, rows: list[list[str]], line_numbers: list[int], order: list[int]) -> np.ndarray:
    """The (m, 4) values of the data rows in the order t, ax, ay, az; refused at the first cell
    that is not a finite number."""
    cells = np.array(rows, dtype=object)[:, order].astype(str)
    values = np.full(cells.shape, np.nan)
    bad = None
    try:
        values = np.char.strip(cells).astype(float)
    except ValueError:
        for (i, j), cell in np.ndenumerate(cells):
            try:
                float(cell)
            except ValueError:
                bad = (i, j)
                break
    if bad is not None:
        i, j = bad
        raise _refuse(source, f"row {line_numbers[i]}, column {COLUMNS[j]}: {cells[i, j].strip()!r} "
                      "is not a number; a decimal number expected")
    finite = np.isfinite(values)
    if not finite.all():
        i, j = np.argwhere(~finite)[0]
        raise _refuse(source, f"row {line_numbers[i]}, column {COLUMNS[j]}: {cells[i, j].strip()!r} "
                      "is not finite; a finite number expected")
    return values


def check_sampling(source: str, t: np.ndarray, rows: list[int] | None = None) -> None:
    """Refuse fewer than MIN_SAMPLES samples, times not strictly increasing, or a sampling that
    is not uniform within UNIFORM_TOLERANCE.  ``rows``: the file row of each sample, if any."""
    where = (lambda i: f"row {rows[i]}, column t: ") if rows is not None else (lambda i: f"t[{i}]: ")
    if t.size < MIN_SAMPLES:
        raise _refuse(source, f"{t.size} samples; at least {MIN_SAMPLES} expected")
    dt = np.diff(t)
    if (dt <= 0).any():
        i = int(np.argmax(dt <= 0)) + 1
        raise _refuse(source, f"{where(i)}{float(t[i])!r} s is not after the previous time "
                      f"{float(t[i - 1])!r} s; strictly increasing times expected")
    step = np.median(dt)
    spread = np.abs(dt - step) / step
    if spread.max() > UNIFORM_TOLERANCE:
        i = int(np.argmax(spread)) + 1
        raise _refuse(source, f"{where(i)}step {dt[i - 1]:.6g} s differs from the median step "
                      f"{step:.6g} s by {100 * spread[i - 1]:.3g} %; uniform sampling within "
                      f"{100 * UNIFORM_TOLERANCE:g} % expected")


def read_recording(path: str | Path) -> Recording:
    """Read a CSV with the header ``t,ax,ay,az`` (any order; s and m/s^2), one sample per row.

    Rows are numbered as in a spreadsheet (the header is row 1); blank rows are skipped.  Refuses,
    with a ``ValueError`` of one line naming the file, the row and column and the value: a missing
    or binary file, a header other than the four columns, a row of another length, a cell that is
    not a finite number, fewer than MIN_SAMPLES samples, times not strictly increasing, a
    sampling not uniform within UNIFORM_TOLERANCE.
    """
    path = Path(path)
    source = str(path)
    reader = csv.reader(io.StringIO(_read_text(path)))
    rows, numbers, header = [], [], None
    try:
        for row in reader:
            if not any(cell.strip() for cell in row):
                continue
            if header is None:
                header = row
                order = _column_order(source, header)
                continue
            if len(row) != len(COLUMNS):
                raise _refuse(source, f"row {reader.line_num}: {len(row)} cells {','.join(row)!r}; "
                              f"{len(COLUMNS)} expected (t,ax,ay,az)")
            rows.append(row)
            numbers.append(reader.line_num)
    except csv.Error as err:
        raise _refuse(source, f"row {reader.line_num}: not CSV ({err}); a CSV with the header "
                      "t,ax,ay,az expected") from None
    if header is None:
        raise _refuse(source, "empty; a CSV with the header t,ax,ay,az expected")
    if len(rows) < MIN_SAMPLES:
        raise _refuse(source, f"{len(rows)} samples; at least {MIN_SAMPLES} expected")
    values = _parse_cells(source, rows, numbers, order)
    check_sampling(source, values[:, 0], numbers)
    return Recording(values[:, 0], values[:, 1:], source)


def write_recording(rec: Recording, path: str | Path) -> Path:
    """Write ``rec`` as a CSV ``t,ax,ay,az`` (s, m/s^2; shortest round-trip decimals, so
    :func:`read_recording` gives back the same numbers), atomically.  Returns the path."""
    data = np.column_stack([rec.t, rec.acceleration]).tolist()
    lines = [",".join(COLUMNS)] + [",".join(map(repr, row)) for row in data]
    return write_atomic(path, "\n".join(lines) + "\n")


# ------------------------------------------------------------------------------------ synthetic

def synthetic_recording(modes: list[tuple[float, float, float, np.ndarray]], duration: float,
                        rate_hz: float, noise: float, seed: int, tap_time: float = 0.5) -> Recording:
    """A tap test's recording: zero before ``tap_time`` (s), then the sum over ``modes`` of
    ``amplitude * direction * exp(-zeta omega_n tau) sin(omega_d tau)`` (tau = t - tap_time, the
    acceleration of an ideal impulse), plus white Gaussian noise of standard deviation ``noise``
    (m/s^2) on every axis.

    ``modes``: (frequency_hz (undamped, Hz), damping_ratio, amplitude (m/s^2, the envelope at the
    tap, norm over the axes), direction (3,), normalised here).  ``duration`` s and ``rate_hz``
    Hz give ``round(duration * rate_hz)`` samples at ``t = i / rate_hz``; ``seed`` seeds the noise.
    """
    if not (duration > 0 and rate_hz > 0 and noise >= 0):
        raise ValueError(f"duration = {duration} s, rate_hz = {rate_hz} Hz, noise = {noise} m/s^2; "
                         "duration > 0, rate_hz > 0 and noise >= 0 expected")
    if not 0 <= tap_time < duration:
        raise ValueError(f"tap_time = {tap_time} s; within [0, duration = {duration}) expected")
    t = np.arange(int(round(duration * rate_hz))) / rate_hz
    tau = t - tap_time
    on = tau >= 0
    acc = np.zeros((t.size, 3))
    for i, (f, zeta, amplitude, direction) in enumerate(modes):
        d = np.asarray(direction, dtype=float)
        if not (0 < f < rate_hz / 2 and 0 <= zeta < 1 and amplitude >= 0 and d.shape == (3,)
                and np.linalg.norm(d) > 0):
            raise ValueError(f"modes[{i}] = ({f}, {zeta}, {amplitude}, {direction}); 0 < frequency < "
                             f"{rate_hz / 2:g} Hz (Nyquist), 0 <= damping < 1, amplitude >= 0 and a "
                             "non-zero direction of 3 components expected")
        wn = 2 * np.pi * f
        wave = np.exp(-zeta * wn * tau[on]) * np.sin(wn * np.sqrt(1 - zeta ** 2) * tau[on])
        acc[on] += amplitude * wave[:, None] * (d / np.linalg.norm(d))
    acc += np.random.default_rng(seed).normal(0.0, noise, acc.shape)
    return Recording(t, acc, f"synthetic ({len(modes)} modes, seed {seed})")
