"""Modal analysis of the assembled structure: natural frequencies, mode shapes, effective mass."""
from __future__ import annotations

import numpy as np
from scipy.linalg import eigh


def natural_modes(M: np.ndarray, K: np.ndarray, count: int) -> tuple[np.ndarray, np.ndarray]:
    """First ``count`` natural frequencies (Hz) and mass-normalised mode shapes (N, count) of the
    generalised symmetric eigenproblem K phi = w^2 M phi."""
    w2, phi = eigh(K, M, subset_by_index=[0, count - 1])
    return np.sqrt(np.clip(w2, 0, None)) / (2 * np.pi), phi


def base_influence(n_nodes: int, n_extra: int) -> np.ndarray:
    """(N, 3) displacement of every coordinate under a unit rigid translation of the base along
    x, y, z: node translations follow, rotations and rotor angles do not."""
    N = 6 * n_nodes + n_extra
    r = np.zeros((N, 3))
    for d in range(3):
        r[d:6 * n_nodes:6, d] = 1.0
    return r


def effective_mass(M: np.ndarray, phi: np.ndarray, influence: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Modal effective masses (modes, directions) kg, and the total mass per direction (kg)."""
    gamma = phi.T @ M @ influence                     # participation (mass-normalised modes)
    return gamma**2, np.einsum("nd,nm,md->d", influence, M, influence)


def hammer_test(M: np.ndarray, C: np.ndarray, K: np.ndarray, torch_map: np.ndarray,
                duration: float = 20.0, dt: float = 1e-3, pulse: float = 2e-3, force: float = 100.0,
                band: tuple[float, float] = (2.0, 40.0)) -> dict:
    """A virtual hammer test at the torch: a ``pulse`` s half-sine of ``force`` N along x, y and z
    in turn (no rigid motion); the drive-point FRFs H = X(f)/F(f) from the Newmark time
    responses, summed in magnitude over the three taps; peaks by parabolic interpolation of
    log |H|.  Returns ``freq_hz``, ``frf_m_per_n`` (within ``band``) and ``peaks_hz``."""
    from weld_robot.flex.newmark import integrate
    t = np.arange(0, duration, dt)
    f_t = np.where(t < pulse, force * np.sin(np.pi * t / pulse), 0.0)
    n_fft = 8 * len(t)
    freq = np.fft.rfftfreq(n_fft, dt)
    F = np.fft.rfft(f_t, n_fft)
    H_sum = np.zeros(len(freq))
    for d in range(3):
        u, _, _ = integrate(M, C, K, np.outer(f_t, torch_map[d]), dt)
        H_sum += np.abs(np.fft.rfft(u @ torch_map[d], n_fft) / F)
    k = np.flatnonzero((freq >= band[0]) & (freq <= band[1]))
    mag = np.log(H_sum[k])
    peaks = []
    for i in range(1, len(k) - 1):
        if mag[i] > mag[i - 1] and mag[i] >= mag[i + 1]:
            a, b, c = mag[i - 1], mag[i], mag[i + 1]
            shift = 0.5 * (a - c) / (a - 2 * b + c)
            peaks.append(float(freq[k[i]] + shift * (freq[1] - freq[0])))
    return {"freq_hz": freq[k], "frf_m_per_n": H_sum[k], "peaks_hz": peaks}


VISIBLE = 0.05   # a mode whose torch displacement is below 5 % of the largest is not seen at the torch


def torch_participation(phi: np.ndarray, torch_map: np.ndarray, among: int = 10) -> np.ndarray:
    """Each mode's translation at the torch |T phi_i| as a fraction of the largest among the first
    ``among`` modes (mass-normalised phi (N, k), torch map (6, N)); (k,)."""
    t = np.linalg.norm(torch_map[:3] @ phi, axis=0)
    return t / t[:among].max()


def pair_modes(freqs: np.ndarray, participation: np.ndarray, targets, threshold: float = VISIBLE
               ) -> list[int]:
    """The mode index paired with each target frequency, as a hammer test at the torch sees them:
    the modes the torch sees (participation >= threshold), in ascending frequency, paired with the
    targets in order.  Modes below the threshold (a rotor ringing on its servo, say) are never
    paired.  ValueError when fewer modes are seen than there are targets."""
    seen = [i for i in np.argsort(freqs) if participation[i] >= threshold]
    if len(seen) < len(targets):
        raise ValueError(f"only {len(seen)} of the modes are seen at the torch; {len(targets)} targets")
    return [int(i) for i in seen[:len(targets)]]


def energy_shares(phi: np.ndarray, parts: dict[str, np.ndarray]) -> list[dict[str, float]]:
    """Each mode's energy (phi^T P phi) split over the parts P (dicts of shares summing to 1)."""
    out = []
    for i in range(phi.shape[1]):
        e = {k: float(phi[:, i] @ P @ phi[:, i]) for k, P in parts.items()}
        total = sum(e.values())
        out.append({k: v / total for k, v in sorted(e.items(), key=lambda kv: -kv[1])})
    return out


def dominant(strain: dict[str, float], kinetic: dict[str, float], top: int = 3) -> str:
    """What dominates a mode, in words: its largest strain-energy shares (which drive, which
    bearing or beam deforms) and kinetic-energy shares (which link moves)."""
    def words(shares: dict[str, float]) -> str:
        merged: dict[str, float] = {}
        for k, v in shares.items():
            kind, name = k.split(" ", 1)
            key = f"drive {name} ({kind})" if kind in ("servo", "reducer", "rotor") else (
                name if kind in ("beam", "mass") else f"{kind} {name}")
            merged[key] = merged.get(key, 0.0) + v
        return ", ".join(f"{k} {v:.0%}" for k, v in sorted(merged.items(), key=lambda kv: -kv[1])[:top])
    return f"strain: {words(strain)}; motion: {words(kinetic)}"
