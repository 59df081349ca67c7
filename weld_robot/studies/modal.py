"""Modal validation (paper Sec 3.6), what :mod:`weld_robot.reports.modal` writes as modal.json
and figures.  For the welding robot at Table 4's
pose: the modes a hammer test at the torch would see, paired with Table 4, what dominates each,
the virtual hammer test's FRF, the effective mass as the paper defines it, the implied densities
and the fitted parameters.  For any scenario: the same at its start configuration, without
Table 4.  Frequencies along the seam in both cases."""
from __future__ import annotations

import numpy as np

from weld_robot import paper
from weld_robot.along_path.tables import PathTables
from weld_robot.flex.calibration import fitted_parameters, implied_densities
from weld_robot.flex.modal import (VISIBLE, base_influence, dominant, effective_mass, energy_shares,
                                   hammer_test, natural_modes, pair_modes, torch_participation)
from weld_robot.flex.model import FlexModel

EFFECTIVE_MASS_DEFINITION = (
    "Textbook (base excitation, e.g. Chopra, Dynamics of Structures, Sec 13.2): for mass-normalised "
    "mode phi_i and the influence vector r_d of a unit rigid translation of the base along d = x, y, z "
    "(every node's translation moves by 1, rotations and rotor angles do not), the participation "
    "factor is Gamma_id = phi_i^T M r_d (kg^0.5) and the modal effective mass m_id = Gamma_id^2 (kg); "
    "over all modes the m_id of a direction sum to the total mass M_d = r_d^T M r_d, so "
    "m_id / M_d is the fraction of the mass mode i moves in direction d (first3_per_direction_over_total, "
    "the quantity to compare across structures).  The paper does not define its 82.86 %.  "
    "first3_translations_over_moving_mass, the sum of m_id over the first three modes and all three "
    "directions divided by the moving mass of Table 1's nine links (36.13 kg; the 10 kg waist on the "
    "ground bearing and the 0.5 kg torch not counted), comes out near it, but it is not a standard "
    "quantity: it mixes directions, and over all modes it exceeds 1 (all_modes_translations_over_moving_mass).")


def frequencies_along_path(tables: PathTables, samples: int = 21) -> tuple[np.ndarray, np.ndarray]:
    """(s (samples,) m, frequencies (samples, count) Hz) along the seam, from the path tables
    (the full model's eigenvalues at their grid points)."""
    ft = tables.flex
    idx = np.unique(np.round(np.linspace(0, len(ft.s) - 1, samples)).astype(int))
    return ft.s[idx], ft.frequencies_hz[idx]


def modal_validation(model: FlexModel, tables: PathTables, q: np.ndarray | None = None,
                     count: int = 10) -> tuple[dict, dict]:
    """What modal.json holds, and what its figures need (q, phi, the modes shown, the hammer
    test).  ``q``: the configuration (default: Table 4's pose for the welding robot; a
    scenario's start otherwise)."""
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
    gamma = phi.T @ S.M @ r                                     # participation factors (count, 3)
    _, phi_all = natural_modes(S.M, S.K, S.M.shape[0])
    m_all, _ = effective_mass(S.M, phi_all, r)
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
            "participation_factors_per_mode_per_direction": gamma,
            "first3_per_direction_over_total": m_eff[:3].sum(axis=0) / m_tot,
            "computed_modes_per_direction_over_total": m_eff.sum(axis=0) / m_tot,
            "first3_translations_over_moving_mass": float(m_eff[:3].sum() / moving),
            "all_modes_translations_over_moving_mass": float(m_all.sum() / moving),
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
    return result, {"q": q, "phi": phi, "shown": shown, "hammer": hammer}
