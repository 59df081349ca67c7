"""The fastest jerk-limited timing with the structure in it: the jerk-limited optimum
(:mod:`weld_robot.trajectory.jerk_limited`) given a little more time, ``slack``, and re-timed so
that the structure's modes ring as little as they can through the weld and after the stop, whatever
their frequencies within +-``band`` of the model's.

Why a time-domain programme: in time, the ringing a law leaves is linear in its motion.  Each mode
of the structure along the path (:class:`weld_robot.trajectory.path_modes.PathModes`: eigenvalue
lam(s), forcing g(s), torch amplitude per unit coordinate) obeys z' = lam z + g . u' with
u' = [jerk, 2 sdot sddot, sddot]: it follows the motion's load quasi-statically (what the weld
metrics subtract) and rings where the load changes.  On a time grid of step h with the
acceleration linear between nodes (the jerk constant per step: the law piecewise cubic) and u'
taken at each step's middle, the recursion z_k+1 = e^(lam h) z_k + g (e^(lam h) - 1) / lam . u'_k is
linear in the node accelerations and speeds (2 sdot sddot linearised about the last iterate), and
so are the speeds and positions.

The programme (a linear programme, HiGHS's interior point through scipy), over T = (1 + slack) T_opt:

* minimise r + 1e-3 TV(jerk) / j_max: r bounds every mode's torch amplitude at every 4th node of
  the weld window [T/3, 2T/3] and at the stop (there weighed by its RMS over a 1 s hold, a decaying
  mode counting less, and allowed 3 r), for 9 frequency errors across +-band (|z| <= r as
  Re(e^(i theta) z) <= r cos(pi / 16), 16 directions); the jerk's total variation keeps the law
  from chattering between +-j_max, which rings the modes above the ones modelled;
* the speed constant through the weld window (zero acceleration: no load changes there, the
  metric's constant-speed phase, and the weld laid at one travel speed), where the limits leave
  such a speed within the slack (else without it);
* |a_k+1 - a_k| <= j_max h (1 - margin): the jerk bound, exactly;
* Eq 58 at every node, linearised about the last iterate in (s, sdot, sddot), with a relative
  margin; a trust region of 20 % of the path and of the peak speed;
* rest to rest: a_0 = a_N = 0, sdot_N = 0, s_N = L; sdot >= 0.

It starts from the jerk-limited optimum played 1 + slack times slower (which meets every limit
with room to spare) and re-linearises until the positions settle (1e-5 of the path).  The
linearised limits are not conservative, so the law is checked directly as the plain optimum is
(:func:`weld_robot.trajectory.path_limits.law_ratios`, 33 samples a piece); where a piece breaks a
limit the margins at its nodes grow by the excess and the programme is solved again.  What is
returned meets Eq 58 at every checked sample and |d3s/dt3| <= j_max, or RuntimeError.  The
frequency band is covered at 9 errors; the fast diagram's metrics over it are what the tests and
the benchmark hold the law to.
"""
from __future__ import annotations

import math
import time

import numpy as np
from scipy.optimize import linprog

from weld_robot.trajectory.jerk_limited import JerkLimitedOptimum, optimum
from weld_robot.trajectory.path_limits import PathLimits, law_ratios, piece_ratios
from weld_robot.trajectory.path_modes import PathModes, single_mode
from weld_robot.trajectory.profile import PiecewiseProfile

__all__ = ["RobustJerkLimited", "robust_optimum", "ringing", "single_mode"]

_DIRECTIONS = 16           # polygon approximating |z| <= r
_ERRORS = 9                # frequency errors across the band
_EVERY = 4                 # weld-window nodes between ringing checks
_ITERATIONS = 4            # re-linearisations of Eq 58 at most
_ROUNDS = 4                # re-solves with grown margins after a failed check
_ACTIVE = 0.3              # a limit enters the programme where the reference uses this share of it
_TRUST = 0.2               # trust region: positions within this share of the path, speeds of the peak speed
_HOLD = 1.0                # s: the residual's RMS is weighed over this time after the stop
_RESIDUAL_SHARE = 3.0      # the residual's RMS may be this many times the cruise's
_SMOOTH = 1e-3             # weight of the jerk's total variation (in j_max) against r (in a jerk step's ringing)


def _motion(a: np.ndarray, h: float) -> tuple[np.ndarray, np.ndarray]:
    """Node speeds and positions (N+1,) from rest of node accelerations a (N+1,), the
    acceleration linear between nodes of step h."""
    v = np.r_[0.0, np.cumsum((a[:-1] + a[1:]) * h / 2)]
    return v, np.r_[0.0, np.cumsum(v[:-1] * h + (2 * a[:-1] + a[1:]) * h * h / 6)]


def _step_maps(modes: PathModes, s_mid: np.ndarray, h: float, e: float) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Per step of length h at the positions s_mid (N,): e^(lam h) (N, p), the forcing's map
    g (e^(lam h) - 1) / lam (N, p, 3) (complex), for the frequency error e."""
    lam, g, _ = modes.at(s_mid, e)
    decay = np.exp(lam * h)
    return decay, g * ((decay - 1) / lam)[..., None], lam


def ringing(a: np.ndarray, h: float, modes: PathModes, e: float = 0.0) -> np.ndarray:
    """The modes' torch amplitudes |z| * torch (N+1, p) m at the nodes of a motion from rest with
    node accelerations a (N+1,) (linear between nodes of step h), u' taken at each step's middle
    (module docstring's model; the frequencies times 1 + e)."""
    N = len(a) - 1
    v, s = _motion(a, h)
    mid = lambda x: 0.5 * (x[:-1] + x[1:])
    du = np.stack([np.diff(a) / h, 2 * mid(v) * mid(a), mid(a)], axis=1)      # (N, 3)
    decay, push, _ = _step_maps(modes, mid(s), h, e)
    z = np.zeros((N + 1, modes.count), complex)
    for k in range(N):
        z[k + 1] = decay[k] * z[k] + push[k] @ du[k]
    return np.abs(z) * modes.at(s, e)[2]


class _Sparse:
    """Sparse rows gathered block by block: A (rows, n), and their right-hand sides."""

    def __init__(self, n: int) -> None:
        self.n, self.r, self.rows, self.cols, self.vals, self.rhs = n, 0, [], [], [], []

    def add(self, terms, rhs) -> None:
        """terms: (column index array (m,), value array (m,) or scalar) each; rhs (m,)."""
        rhs = np.asarray(rhs, float)
        m = len(rhs)
        for cols, vals in terms:
            self.rows.append(self.r + np.arange(m))
            self.cols.append(np.broadcast_to(np.asarray(cols), (m,)))
            self.vals.append(np.broadcast_to(np.asarray(vals, float), (m,)))
        self.rhs.append(rhs)
        self.r += m

    def matrix(self) -> tuple:
        import scipy.sparse as sp
        A = sp.csr_matrix((np.concatenate(self.vals), (np.concatenate(self.rows), np.concatenate(self.cols))),
                          shape=(self.r, self.n))
        return A, np.concatenate(self.rhs)


def _slopes(limits: PathLimits, s: np.ndarray) -> dict[str, np.ndarray]:
    """d/ds of the tables (m, n) at s (m,), central differences over one table spacing."""
    d = float(np.min(np.diff(limits.s)))
    up, down = limits.at(s + d), limits.at(s - d)
    width = (np.clip(s + d, 0, limits.length) - np.clip(s - d, 0, limits.length))[:, None]
    return {k: (up[k] - down[k]) / np.maximum(width, 1e-300) for k in up}


def _linearised(limits: PathLimits, s: np.ndarray, v: np.ndarray, a: np.ndarray) -> dict:
    """Eq 58's quantities at the nodes' (s, v, a) (N+1,) and their derivatives in s, v, a:
    {quantity: (value, d/ds, d/dv, d/da)}, each (N+1, n)."""
    c, ds = limits.at(s), _slopes(limits, s)
    v_, a_ = v[:, None], a[:, None]
    zero = np.zeros_like(c["q1"])
    return {"speed": (c["q1"] * v_, ds["q1"] * v_, c["q1"], zero),
            "acceleration": (c["q1"] * a_ + c["q2"] * v_**2, ds["q1"] * a_ + ds["q2"] * v_**2, 2 * c["q2"] * v_,
                             c["q1"]),
            "torque": (c["tau_a"] * a_ + c["tau_b"] * v_**2 + c["tau_d"] * v_ + c["tau_g"],
                       ds["tau_a"] * a_ + ds["tau_b"] * v_**2 + ds["tau_d"] * v_ + ds["tau_g"],
                       2 * c["tau_b"] * v_ + c["tau_d"], c["tau_a"])}


def _ringing_block(eq: _Sparse, ub: _Sparse, modes: PathModes, ref: tuple, h: float, errors: np.ndarray,
                   window: np.ndarray, cols: dict) -> None:
    """The modes' recursions z_k+1 = e^(lam h) z_k + map . u'_k (u' at each step's middle, its
    product term 2 sdot sddot linearised at the reference) as equalities, and their amplitudes
    at the ``window`` nodes, |z| torch <= r (in ``cols['unit']`` m), as a polygon: for each mode
    and frequency error the real and imaginary parts of z (N+1 each) from column
    cols['z'](mode, error)."""
    s_ref, v_ref, a_ref = ref
    N = len(s_ref) - 1
    k = np.arange(N)
    ia, iv, ir, unit = cols["a"], cols["v"], cols["r"], cols["unit"]
    vm, am = 0.5 * (v_ref[:-1] + v_ref[1:]), 0.5 * (a_ref[:-1] + a_ref[1:])
    theta = np.exp(1j * np.linspace(0, 2 * np.pi, _DIRECTIONS, endpoint=False))
    cos = math.cos(math.pi / _DIRECTIONS)
    for e, err in enumerate(errors):
        decay, push, _ = _step_maps(modes, 0.5 * (s_ref[:-1] + s_ref[1:]), h, err)
        lam_w, _, torch = modes.at(s_ref[window], err)
        # at the stop (the window's last node) the mode rings on through the hold: its RMS there
        # over a steady ringing's, sqrt(2 (1 - e^(-2 sigma H)) / (4 sigma H)), and the share the
        # residual may take of the cruise's
        sigma = np.maximum(-lam_w[-1].real, 1e-9) * _HOLD
        torch = torch.copy()
        torch[-1] *= np.sqrt(2 * -np.expm1(-2 * sigma) / (4 * sigma)) / _RESIDUAL_SHARE
        for i in range(modes.count):
            iz, jz = cols["z"](i, e), cols["z"](i, e) + N + 1            # real, imaginary parts
            d, c = decay[:, i], push[:, i] / unit                           # (N,), (N, 3) per unit
            # c . u'_k, u' = [(a_k+1 - a_k) / h, 2 v a, a] at the step's middle, 2 v a linearised
            # about the reference's middle (vm, am): 2 (vm a~ + am v~ - vm am), x~ = (x_k + x_k+1) / 2
            coef = [(ia + k + 1, c[:, 0] / h + c[:, 1] * vm + c[:, 2] / 2),
                    (ia + k, -c[:, 0] / h + c[:, 1] * vm + c[:, 2] / 2),
                    (iv + k + 1, c[:, 1] * am), (iv + k, c[:, 1] * am)]
            const = -2 * c[:, 1] * vm * am
            # z_k+1 = d z_k + coef . vars + const, split into real (x) and imaginary (y) parts
            eq.add([(iz + k + 1, 1.0), (iz + k, -d.real), (jz + k, d.imag)]
                   + [(col, -w.real) for col, w in coef], const.real)
            eq.add([(jz + k + 1, 1.0), (iz + k, -d.imag), (jz + k, -d.real)]
                   + [(col, -w.imag) for col, w in coef], const.imag)
            for th in theta:                                                 # Re(e^{i th} z) torch <= r cos
                ub.add([(iz + window, th.real * torch[:, i]), (jz + window, -th.imag * torch[:, i]),
                        (ir, -cos)], np.zeros(len(window)))


def _solve_lp(limits: PathLimits, j_max: float, h: float, ref: tuple, modes: PathModes, errors: np.ndarray,
              margin: np.ndarray, unit: float, cruise: bool) -> tuple[np.ndarray, float] | None:
    """One linear programme linearised at the reference (s, v, a) (N+1,) each: the node
    accelerations (N+1,) and r (in ``unit`` m), or None when it has no solution; ``cruise``: the
    speed held constant through the weld window.

    Unknowns: a, v, s (N+1 each), per mode and frequency error the real and imaginary parts of z
    (N+1 each), r, and w (N-1) >= |the jerk's change| h; the motion and the modes are tied by their
    recursions (sparse equalities)."""
    s_ref, v_ref, a_ref = ref
    N = len(s_ref) - 1
    n, E, p = N + 1, len(errors), modes.count
    ia, iv, is_ = 0, n, 2 * n
    ir = 3 * n + 2 * E * p * n
    iw = ir + 1
    nz = iw + N - 1
    cols = {"a": ia, "v": iv, "r": ir, "unit": unit, "z": lambda i, e: 3 * n + 2 * n * (e * p + i)}
    k = np.arange(N)
    eq, ub = _Sparse(nz), _Sparse(nz)
    eq.add([(iv + k + 1, 1.0), (iv + k, -1.0), (ia + k, -h / 2), (ia + k + 1, -h / 2)], np.zeros(N))
    eq.add([(is_ + k + 1, 1.0), (is_ + k, -1.0), (iv + k, -h), (ia + k, -h * h / 3), (ia + k + 1, -h * h / 6)],
           np.zeros(N))
    first, last = _weld_nodes(N)
    window = np.r_[np.arange(first, last, _EVERY), last, N]
    _ringing_block(eq, ub, modes, ref, h, errors, window, cols)
    jl = j_max * h * (1 - np.minimum(margin[:-1], margin[1:]))
    ub.add([(ia + k + 1, 1.0), (ia + k, -1.0)], jl)
    ub.add([(ia + k + 1, -1.0), (ia + k, 1.0)], jl)
    kk = np.arange(N - 1)                            # the jerk's changes: (a_k+2 - 2 a_k+1 + a_k) / h
    for sign in (1.0, -1.0):
        ub.add([(ia + kk + 2, sign), (ia + kk + 1, -2 * sign), (ia + kk, sign), (iw + kk, -1.0)], np.zeros(N - 1))
    bound = {"speed": limits.velocity, "acceleration": limits.acceleration, "torque": limits.torque}
    for q, (val, d_s, d_v, d_a) in _linearised(limits, s_ref, v_ref, a_ref).items():
        node, joint = np.nonzero(np.abs(val) > _ACTIVE * bound[q][None, :])
        if len(node) == 0:
            continue
        lim = bound[q][joint] * (1 - margin[node])
        const = (val - d_s * s_ref[:, None] - d_v * v_ref[:, None] - d_a * a_ref[:, None])[node, joint]
        terms = [(is_ + node, d_s[node, joint]), (iv + node, d_v[node, joint]), (ia + node, d_a[node, joint])]
        ub.add(terms, lim - const)
        ub.add([(c, -v) for c, v in terms], lim + const)
    A_eq, b_eq = eq.matrix()
    A_ub, b_ub = ub.matrix()
    L = limits.length
    ds, dv = _TRUST * L, _TRUST * max(float(v_ref.max()), 1e-9)
    bounds = np.full((nz, 2), [-np.inf, np.inf])
    bounds[iv:iv + n] = np.c_[np.maximum(v_ref - dv, 0.0), v_ref + dv]
    bounds[is_:is_ + n] = np.c_[s_ref - ds, s_ref + ds]
    bounds[[ia, ia + N, iv, iv + N, is_]] = 0.0
    if cruise:
        bounds[ia + np.arange(first, last + 1)] = 0.0                       # a constant speed through the weld
    bounds[is_ + N] = L
    for e in range(E):
        for i in range(p):
            bounds[[cols["z"](i, e), cols["z"](i, e) + n]] = 0.0           # at rest at the start
    bounds[ir:] = [0.0, np.inf]
    cost = np.zeros(nz)
    cost[ir] = 1.0
    cost[iw:] = _SMOOTH / (h * j_max)                # the jerk's total variation in units of j_max
    res = linprog(cost, A_ub=A_ub, b_ub=b_ub, A_eq=A_eq, b_eq=b_eq, bounds=bounds, method="highs-ipm")
    if res.status != 0:
        return None
    return res.x[ia:ia + n], float(res.x[ir])


class RobustJerkLimited(PiecewiseProfile):
    """The rest-to-rest law from 0 to the path's end under Eq 58 and |d3s/dt3| <= j_max that takes
    (1 + slack) times the jerk-limited optimum and leaves the structure's modes ringing least over
    +-band of their frequencies (module docstring).

    Args:
        limits: Eq 58 along the path (:class:`PathLimits`).
        j_max: the path jerk limit, m/s^3 (> 0).
        modes: the structure's modes along the path (:class:`PathModes`; :func:`single_mode` when
            only the first frequency is known).
        slack: the time allowed beyond the jerk-limited optimum, a fraction in (0, 0.5).
        band: the relative frequency error the law tolerates, in (0, 0.5).
        step: the grid step, s (default 5 ms; the recursions are exact for any step, the step
            sets how finely the jerk is shaped).
        margin: relative margin on every limit and j_max, in [0, 0.1).
        plain: the jerk-limited optimum to start from (default: computed, cached per j_max).

    Attributes:
        plain (the :class:`JerkLimitedOptimum`), slack, band, j_max; constant_speed (whether the
        speed is held through the weld window: where the path's limits leave no such speed within
        the slack the programme goes without it); ringing and plain_ringing:
        the model's largest torch amplitude over the band, the weld window and the stop, of this
        law and of the optimum played 1 + slack times slower (m); ratios (:func:`law_ratios`);
        iterations (linear programmes), rounds (re-solves with grown margins, 1 if none),
        computed_in_s (s, this law's own, the plain optimum's excluded).
    Raises:
        ValueError: a bad argument (naming it).  RuntimeError: no such law meets the limits.
    """

    def __init__(self, limits: PathLimits, j_max: float, modes: PathModes, *, slack: float = 0.048,
                 band: float = 0.1, step: float | None = None, margin: float = 1e-3,
                 plain: JerkLimitedOptimum | None = None) -> None:
        begin = time.perf_counter()
        for name, value, lo, hi in (("slack", slack, 0.0, 0.5), ("band", band, 0.0, 0.5)):
            if not (isinstance(value, (int, float, np.floating)) and lo < value < hi):
                raise ValueError(f"{name} = {value!r} must be a number in ({lo:g}, {hi:g})")
        if not (isinstance(margin, (int, float, np.floating)) and 0 <= margin < 0.1):
            raise ValueError(f"margin = {margin!r} must be a number in [0, 0.1)")
        if not isinstance(modes, PathModes):
            raise ValueError(f"modes: expected a PathModes, got {type(modes).__name__}")
        plain = optimum(limits, j_max) if plain is None else plain
        if not isinstance(plain, JerkLimitedOptimum) or plain.j_max != float(j_max):
            raise ValueError(f"plain: expected the JerkLimitedOptimum at j_max = {j_max}")
        h0 = 0.005 if step is None else step
        if not (isinstance(h0, (int, float, np.floating)) and np.isfinite(h0) and h0 > 0):
            raise ValueError(f"step = {step!r} must be a number > 0 (s)")
        N = int(math.ceil((1 + slack) * plain.duration / h0))
        h = (1 + slack) * plain.duration / N
        self.q0, self.q1, self.v0, self.v1 = 0.0, limits.length, 0.0, 0.0
        self.plain, self.slack, self.band, self.j_max = plain, float(slack), float(band), float(j_max)
        self.modes_count = modes.count
        errors = np.linspace(-band, band, _ERRORS)
        t = np.arange(N + 1) * h
        s0, v0, a0, _ = plain.evaluate(t / (1 + slack))
        ref = (s0, v0 / (1 + slack), a0 / (1 + slack) ** 2)
        self.plain_ringing = _worst(ref[2], h, modes, errors)
        node_margin, iterations, self.constant_speed = np.full(N + 1, float(margin)), 0, True
        for rounds in range(1, _ROUNDS + 2):
            a, ref, iterations = self._iterate(limits, h, ref, modes, errors, node_margin, iterations)
            self.breaks, self.coeffs = t, _coeffs(a, h)
            excess = piece_ratios(self, limits)[0].max(axis=1) - 1.0
            if excess.max() <= 0:
                break
            bad = excess > 0
            node_margin[:-1][bad] += excess[bad] + margin
            node_margin[1:][bad] += excess[bad] + margin
        else:
            raise RuntimeError(f"the robust jerk-limited law at j_max = {j_max:g} m/s^3 still breaks a limit by "
                               f"{excess.max():.2e} after {_ROUNDS} re-solves with grown margins")
        self.ringing, self.iterations, self.rounds = _worst(a, h, modes, errors), iterations, rounds
        self.ratios = law_ratios(self, limits)
        self.computed_in_s = time.perf_counter() - begin

    def details(self) -> dict:
        """How the law was made (candidate.json's ``robust_jerk_limited``, with its plain optimum's)."""
        return self.plain.details() | {"robust_jerk_limited": {
            "slack": self.slack, "band": self.band, "modes": self.modes_count, "constant_speed_through_weld": self.constant_speed,
            "ringing_model_m": self.ringing, "plain_ringing_model_m": self.plain_ringing,
            "linear_programmes": self.iterations, "rounds": self.rounds, "computed_in_s": self.computed_in_s,
            "largest_limit_ratios": {k: self.ratios[k] for k in ("speed", "acceleration", "torque")},
            "peak_jerk_m_s3": self.ratios["jerk"]}}

    def _iterate(self, limits: PathLimits, h: float, ref: tuple, modes: PathModes, errors: np.ndarray,
                 margin: np.ndarray, iterations: int) -> tuple:
        """Linear programmes re-linearised at their own solution until the positions settle (to
        1e-5 of the path): (node accelerations (N+1,), the last reference, the programmes spent)."""
        unit = max(self.plain_ringing, 1e-300)
        a = None
        for _ in range(_ITERATIONS):
            out = _solve_lp(limits, self.j_max, h, ref, modes, errors, margin, unit, self.constant_speed)
            iterations += 1
            if out is None and a is None and self.constant_speed:   # the path's limits leave no
                self.constant_speed = False                         # constant speed through the weld
                continue                                            # within the slack: without it
            if out is None:
                if a is None:
                    raise RuntimeError(f"no robust jerk-limited law at j_max = {self.j_max:g} m/s^3 within "
                                       f"+{self.slack:.0%} of the optimum's time (a larger slack may fit)")
                break
            a = out[0]
            v, s = _motion(a, h)
            moved = float(np.abs(s - ref[0]).max()) / limits.length
            ref = (s, v, a)
            if moved < 1e-5:
                break
        return a, ref, iterations


def _weld_nodes(N: int) -> tuple[int, int]:
    """The first and last node (of N steps) of the weld window: the nodes on either side of T/3
    and 2T/3, so that the nodes between cover the middle third."""
    return max(int(math.ceil(N / 3)) - 1, 1), min(int(math.floor(2 * N / 3)) + 1, N - 1)


def _worst(a: np.ndarray, h: float, modes: PathModes, errors: np.ndarray) -> float:
    """m: the largest summed amplitude of the modes over the errors, the weld window and the stop."""
    N = len(a) - 1
    first, last = _weld_nodes(N)
    window = np.r_[np.arange(first, last + 1), N]
    return float(max(ringing(a, h, modes, e)[window].sum(axis=1).max() for e in errors))


def _coeffs(a: np.ndarray, h: float) -> np.ndarray:
    """Cubic pieces (N, 4) of node accelerations a (N+1,) on the grid of step h, from rest."""
    v, s = _motion(a, h)
    return np.stack([s[:-1], v[:-1], a[:-1] / 2, np.diff(a) / h / 6], axis=1)


_CACHE: dict = {}          # per process: (path digest, j_max, modes id) -> RobustJerkLimited
_CACHED = 32


def robust_optimum(limits: PathLimits, j_max: float, modes: PathModes) -> RobustJerkLimited:
    """:class:`RobustJerkLimited` with the default settings, kept per process (the last 32)."""
    key = (limits.key(), float(j_max), modes.key())
    law = _CACHE.pop(key, None)
    if law is None:
        law = RobustJerkLimited(limits, j_max, modes)
        if len(_CACHE) >= _CACHED:
            _CACHE.pop(next(iter(_CACHE)))
    _CACHE[key] = law
    return law
