"""Modal validation (paper Sec 3.6): modal.json and figures.  For the welding robot at Table 4's
pose: the modes a hammer test at the torch would see, paired with Table 4, what dominates each,
the virtual hammer test's FRF, the effective mass as the paper defines it, the implied densities
and the fitted parameters.  For any scenario: the same at its start configuration, without
Table 4.  Frequencies along the seam in both cases."""
from __future__ import annotations

from pathlib import Path

import numpy as np

from weld_robot import paper
from weld_robot.evaluation.path_tables import PathTables
from weld_robot.flex.calibration import fitted_parameters, implied_densities
from weld_robot.flex.modal import (VISIBLE, base_influence, dominant, effective_mass, energy_shares,
                                   hammer_test, natural_modes, pair_modes, torch_participation)
from weld_robot.flex.model import FlexModel
from weld_robot.studies.files import write_json
from weld_robot.studies.plotting import plt, save

EFFECTIVE_MASS_DEFINITION = (
    "For mass-normalised mode phi_i and a unit rigid translation r_d of the base along d = x, y, z "
    "(every node's translation moves by 1, rotations and rotor angles do not), the modal effective "
    "mass is m_id = (phi_i^T M r_d)^2.  The fraction reported beside the paper's 82.86 % is the sum "
    "of m_id over the first three modes and the three translations, divided by the moving mass of "
    "Table 1's links (all nine, 36.13 kg; the 10 kg waist, which sits on the ground bearing, and the "
    "0.5 kg torch are not counted).  Summed over all modes, m_id gives the structure's total mass in "
    "each direction, so this fraction can exceed 1 in principle; the per-direction fractions over "
    "the total are reported too.")


def frequencies_along_path(tables: PathTables, samples: int = 21) -> tuple[np.ndarray, np.ndarray]:
    """(s (samples,) m, frequencies (samples, count) Hz) along the seam, from the path tables
    (the full model's eigenvalues at their grid points)."""
    ft = tables.flex
    idx = np.unique(np.round(np.linspace(0, len(ft.s) - 1, samples)).astype(int))
    return ft.s[idx], ft.frequencies_hz[idx]


def plot_mode_shapes(model: FlexModel, q: np.ndarray, phi: np.ndarray, freqs: np.ndarray,
                     modes: list[int], path: str | Path, pose: str) -> Path:
    """Mode shapes over the arm: side (x-z) and top (x-y) views."""
    pos = model.node_positions(q)
    names = list(model.nodes)
    P = np.array([pos[n] for n in names])
    edges = [(a, b) for _, a, b in model.elements]
    joints = [(j.parent, j.child) for j in model.joints if j.parent]
    fig, axs = plt.subplots(2, len(modes), figsize=(4.4 * len(modes), 7.5), squeeze=False)
    span = np.ptp(P, axis=0).max()
    for col, m in enumerate(modes):
        d = np.array([phi[model.node_index[n]:model.node_index[n] + 3, m] for n in names])
        D = P + d * (0.15 * span / np.abs(d).max())
        for row, (i, j, lab) in enumerate(((0, 2, "z"), (0, 1, "y"))):
            ax = axs[row, col]
            for A, B in edges + joints:
                ia, ib = names.index(A), names.index(B)
                ax.plot(P[[ia, ib], i], P[[ia, ib], j], color="0.7", lw=2)
                ax.plot(D[[ia, ib], i], D[[ia, ib], j], color="tab:red", lw=2)
            ax.set_aspect("equal"); ax.grid(alpha=0.3)
            ax.set_xlabel("x (m)"); ax.set_ylabel(f"{lab} (m)")
            ax.set_title(f"mode {m + 1}: {freqs[m]:.2f} Hz ({'side' if row == 0 else 'top'} view)")
    fig.suptitle(f"mode shapes seen at the torch, {pose} (grey: undeformed)")
    fig.tight_layout()
    return save(fig, path)


def modal_validation(model: FlexModel, tables: PathTables, out_dir: str | Path, q: np.ndarray | None = None,
                     count: int = 10) -> dict:
    """Write modal.json and the figures; returns what modal.json holds.  ``q``: the configuration
    (default: Table 4's pose for the welding robot; a scenario's start otherwise)."""
    out_dir = Path(out_dir)
    params = model.dyn.params
    welding = params is not None
    q = np.radians(paper.TEST_POSE_DEG) if q is None else np.asarray(q, float)
    S = model.matrices(q)
    f, phi = natural_modes(S.M, S.K, count)
    part = torch_participation(phi, S.torch_map)
    stiff, mass = model.parts(q)
    strain, kinetic = energy_shares(phi, stiff), energy_shares(phi, mass)
    damping = [float(phi[:, i] @ S.C @ phi[:, i] / (4 * np.pi * f[i])) for i in range(count)]
    modes = [{"mode_index": i, "frequency_hz": f[i], "damping_ratio": damping[i], "torch_participation": part[i],
              "seen_at_torch": bool(part[i] >= VISIBLE), "dominant": dominant(strain[i], kinetic[i])}
             for i in range(count)]
    hammer = hammer_test(S.M, S.C, S.K, S.torch_map)
    peaks = np.array(hammer["peaks_hz"])
    seen = [i for i in range(count) if part[i] >= VISIBLE]
    shown = seen[:3]
    r = base_influence(model.n_nodes, model.N - 6 * model.n_nodes)
    m_eff, m_tot = effective_mass(S.M, phi, r)
    if welding:
        moving = float(sum(getattr(params.links, n).mass for n in params.links.__dataclass_fields__))
        included = "the nine links of Table 1"
    else:
        moving = float(m_tot[0])
        included = "every mass the structure carries (the generated structure's moving links)"
    result = {
        "pose_deg": np.degrees(q), "dof": model.N, "frequencies_hz": f, "damping_ratios": damping,
        "torch_participation": part, "visible_threshold": VISIBLE, "modes": modes,
        "hammer_peaks_hz": hammer["peaks_hz"],
        "effective_mass": {
            "definition": EFFECTIVE_MASS_DEFINITION, "per_mode_per_direction": m_eff,
            "total_per_direction_kg": m_tot, "moving_mass_kg": moving, "included": included,
            "first3_translations_over_moving_mass": float(m_eff[:3].sum() / moving),
            "first3_per_direction_over_total": m_eff[:3].sum(axis=0) / m_tot,
        },
        "frequencies_along_path": dict(zip(("s_m", "frequencies_hz"), frequencies_along_path(tables))),
    }
    result["effective_mass_fraction_first3"] = result["effective_mass"]["first3_translations_over_moving_mass"]
    result["effective_mass_fraction_first3_xyz"] = result["effective_mass"]["first3_per_direction_over_total"]
    if welding:
        exp = np.array(paper.TABLE4_EXPERIMENT_HZ)
        idx = pair_modes(f, part, exp)
        shown = idx
        matched = [float(peaks[np.argmin(np.abs(peaks - f[i]))]) if len(peaks) else None for i in idx]
        result.update({
            "paper_experiment_hz": paper.TABLE4_EXPERIMENT_HZ, "paper_model_hz": paper.TABLE4_MODEL_HZ,
            "paired_modes": [{"experiment_hz": e, "model_hz": f[i], "relative_error": f[i] / e - 1, "mode_index": i,
                              "torch_participation": part[i], "dominant": modes[i]["dominant"]}
                             for e, i in zip(exp, idx)],
            "relative_error": f[idx] / exp - 1,
            "paper_model_relative_error": np.array(paper.TABLE4_MODEL_HZ) / exp - 1,
            "paper_effective_mass_fraction_first3": paper.EFFECTIVE_MASS_FIRST3,
            "hammer_peaks_matched_to_first3_hz": matched,
            "hammer_vs_eigen_relative_difference": [m / f[i] - 1 for m, i in zip(matched, idx)],
            "fitted_parameters": fitted_parameters(params),
            "implied_density_kg_m3": implied_densities(params),
            "structure": {"youngs_modulus_pa": params.flex.youngs_modulus,
                          "bearing_stiffness_translation_n_m": params.bearing.stiffness_translation,
                          "bearing_stiffness_tilt_nm_rad": params.bearing.stiffness_tilt},
        })
    write_json(result, out_dir / "modal.json")
    pose = "q = [0, 90, 0, 0, 0, 0] deg" if welding else "the scenario's start"
    plot_mode_shapes(model, q, phi, f, shown, out_dir / "mode_shapes.png", pose)
    s, f_path = result["frequencies_along_path"]["s_m"], result["frequencies_along_path"]["frequencies_hz"]
    fig, ax = plt.subplots(figsize=(8, 4))
    for i in range(f_path.shape[1]):
        ax.plot(s * 1e3, f_path[:, i], marker=".", label=f"mode {i + 1}")
    ax.set_xlabel("arc length along the seam (mm)"); ax.set_ylabel("natural frequency (Hz)")
    ax.set_title("natural frequencies along the weld path"); ax.grid(alpha=0.3); ax.legend(ncol=3, fontsize=8)
    save(fig, out_dir / "frequencies_along_path.png")
    fig, ax = plt.subplots(figsize=(8, 4))
    ax.semilogy(hammer["freq_hz"], hammer["frf_m_per_n"], label="virtual hammer FRF (sum of x, y, z taps)")
    for k, i in enumerate(range(min(count, 8))):
        style = dict(color="tab:red", ls="--") if part[i] >= VISIBLE else dict(color="0.6", ls=":")
        ax.axvline(f[i], lw=0.8, label=("eigenvalue seen at the torch" if k == 0 else None), **style)
    if welding:
        for fe in paper.TABLE4_EXPERIMENT_HZ:
            ax.axvline(fe, color="k", ls=":", lw=0.8)
    ax.set_xlabel("frequency (Hz)"); ax.set_ylabel("|H| (m/N)"); ax.grid(alpha=0.3, which="both")
    ax.set_title("virtual hammer test at the torch (grey dotted: modes not seen there; black: Table 4)")
    ax.legend(fontsize=8)
    save(fig, out_dir / "hammer_frf.png")
    return result
