"""Modal validation (paper Sec 3.6): modal.json, mode shapes, frequencies along the weld path,
and the virtual hammer test's FRF set beside the eigenvalues."""
from __future__ import annotations

from pathlib import Path

import numpy as np

from weld_robot import paper
from weld_robot.flex.modal import base_influence, effective_mass, hammer_test, natural_modes
from weld_robot.flex.model import FlexModel
from weld_robot.studies.files import write_json
from weld_robot.studies.plotting import plt, save
from weld_robot.evaluation.path_tables import PathTables


def frequencies_along_path(tables: PathTables, samples: int = 21) -> tuple[np.ndarray, np.ndarray]:
    """(s (samples,) m, frequencies (samples, count) Hz) along the seam, from the path tables
    (the full model's eigenvalues at their grid points)."""
    ft = tables.flex
    idx = np.unique(np.round(np.linspace(0, len(ft.s) - 1, samples)).astype(int))
    return ft.s[idx], ft.frequencies_hz[idx]


def plot_mode_shapes(model: FlexModel, q: np.ndarray, phi: np.ndarray, freqs: np.ndarray,
                     path: str | Path) -> Path:
    """The first three mode shapes over the arm: side (x-z) and top (x-y) views."""
    pos = model.node_positions(q)
    names = list(model.nodes)
    P = np.array([pos[n] for n in names])
    edges = [(a, b) for _, a, b in model.elements]
    joints = [(j.parent, j.child) for j in model.joints if j.parent]
    fig, axs = plt.subplots(2, 3, figsize=(13, 7.5))
    span = np.ptp(P, axis=0).max()
    for m in range(3):
        d = np.array([phi[model.node_index[n]:model.node_index[n] + 3, m] for n in names])
        D = P + d * (0.15 * span / np.abs(d).max())
        for row, (i, j, lab) in enumerate(((0, 2, "z"), (0, 1, "y"))):
            ax = axs[row, m]
            for A, B in edges + joints:
                ia, ib = names.index(A), names.index(B)
                ax.plot(P[[ia, ib], i], P[[ia, ib], j], color="0.7", lw=2)
                ax.plot(D[[ia, ib], i], D[[ia, ib], j], color="tab:red", lw=2)
            ax.set_aspect("equal"); ax.grid(alpha=0.3)
            ax.set_xlabel("x (m)"); ax.set_ylabel(f"{lab} (m)")
            ax.set_title(f"mode {m + 1}: {freqs[m]:.2f} Hz ({'side' if row == 0 else 'top'} view)")
    fig.suptitle("first three mode shapes at q = [0, 90, 0, 0, 0, 0] deg (grey: undeformed)")
    fig.tight_layout()
    return save(fig, path)


def modal_validation(model: FlexModel, tables: PathTables, out_dir: str | Path,
                     fitted: dict | None = None) -> dict:
    """Write modal.json and the figures (mode shapes, frequencies along the path, hammer FRF)."""
    out_dir = Path(out_dir)
    params = model.dyn.params
    q = np.radians(paper.TEST_POSE_DEG)
    S = model.matrices(q)
    f, phi = natural_modes(S.M, S.K, 10)
    m_eff, m_tot = effective_mass(S.M, phi, base_influence(model.n_nodes, model.N - 6 * model.n_nodes))
    first3 = m_eff[:3].sum(axis=0) / m_tot
    damping = [float(phi[:, i] @ S.C @ phi[:, i] / (4 * np.pi * f[i])) for i in range(10)]
    hammer = hammer_test(S.M, S.C, S.K, S.torch_map)
    peaks = np.array(hammer["peaks_hz"])
    matched = [float(peaks[np.argmin(np.abs(peaks - fi))]) if len(peaks) else None for fi in f[:3]]
    s, f_path = frequencies_along_path(tables)
    exp = np.array(paper.TABLE4_EXPERIMENT_HZ)
    result = {
        "pose_deg": paper.TEST_POSE_DEG,
        "dof": model.N,
        "frequencies_hz": f,
        "damping_ratios": damping,
        "paper_experiment_hz": paper.TABLE4_EXPERIMENT_HZ,
        "paper_model_hz": paper.TABLE4_MODEL_HZ,
        "relative_error": f[:3] / exp - 1,
        "paper_model_relative_error": np.array(paper.TABLE4_MODEL_HZ) / exp - 1,
        "effective_mass_fraction_first3": float(m_eff[:3].sum() / m_tot.sum()),
        "effective_mass_fraction_first3_xyz": first3,
        "paper_effective_mass_fraction_first3": paper.EFFECTIVE_MASS_FIRST3,
        "hammer_peaks_hz": hammer["peaks_hz"],
        "hammer_peaks_matched_to_first3_hz": matched,
        "hammer_vs_eigen_relative_difference": [m / fi - 1 for m, fi in zip(matched, f[:3])],
        "frequencies_along_path": {"s_m": s, "frequencies_hz": f_path},
        "fitted_parameters": fitted or {},
        "structure": {"youngs_modulus_pa": params.flex.youngs_modulus,
                      "bearing_stiffness_translation_n_m": params.bearing.stiffness_translation,
                      "bearing_stiffness_tilt_nm_rad": params.bearing.stiffness_tilt},
    }
    write_json(result, out_dir / "modal.json")
    plot_mode_shapes(model, q, phi, f, out_dir / "mode_shapes.png")
    fig, ax = plt.subplots(figsize=(8, 4))
    for i in range(f_path.shape[1]):
        ax.plot(s * 1e3, f_path[:, i], marker=".", label=f"mode {i + 1}")
    ax.set_xlabel("arc length from P_0 (mm)"); ax.set_ylabel("natural frequency (Hz)")
    ax.set_title("natural frequencies along the weld path"); ax.grid(alpha=0.3); ax.legend(ncol=3, fontsize=8)
    save(fig, out_dir / "frequencies_along_path.png")
    fig, ax = plt.subplots(figsize=(8, 4))
    ax.semilogy(hammer["freq_hz"], hammer["frf_m_per_n"], label="virtual hammer FRF (sum of x, y, z taps)")
    for i, fi in enumerate(f[:6]):
        ax.axvline(fi, color="tab:red", ls="--", lw=0.8, label="eigenvalues" if i == 0 else None)
    for fe in paper.TABLE4_EXPERIMENT_HZ:
        ax.axvline(fe, color="k", ls=":", lw=0.8)
    ax.set_xlabel("frequency (Hz)"); ax.set_ylabel("|H| (m/N)"); ax.grid(alpha=0.3, which="both")
    ax.set_title("virtual hammer test at the torch (dotted: Table 4 experiment)"); ax.legend(fontsize=8)
    save(fig, out_dir / "hammer_frf.png")
    return result
