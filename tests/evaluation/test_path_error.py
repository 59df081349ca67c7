"""The torch path error and the static and dynamic deflection compensation, against independent computations:
forward kinematics of the commanded joints plus the full model's static deflection, a closed-form
record, and the sag a stiffness error leaves."""
import numpy as np
import pytest

from weld_robot.evaluation.path_error import path_error
from weld_robot.evaluation.plan import compensated, law_on, with_feedforward
from weld_robot.evaluation.simulate import evaluate

FASTEST = (0.0445, 0.0376, 0.0454)   # the paper bounds' fastest corner (our scheme A)


@pytest.fixture(scope="module")
def static_plan(paper_plan):
    return compensated(paper_plan, "static")


def test_the_metric_on_a_record_with_known_parts():
    """A record whose sag, quasi-static and oscillating parts are given in closed form: the max,
    RMS and end of the position error over the cruise window are those of their sum, in mm, and
    the orientation is reported apart in mrad."""
    t = np.linspace(0.0, 2.0, 2001)
    sag = np.zeros((len(t), 6)); sag[:, 2] = -5e-3; sag[:, 4] = 1e-3            # 5 mm down, 1 mrad
    quasi = np.zeros((len(t), 6)); quasi[:, 0] = 1e-4
    osc = np.zeros((len(t), 6)); osc[:, 0] = 3e-5 * np.sin(2 * np.pi * 6 * t)
    vib = quasi + osc
    out = path_error(t, sag + vib, vib, quasi, np.zeros_like(sag), 2.0, (0.5, 1.5))
    w = (t >= 0.5) & (t <= 1.5)
    norm = np.hypot(1e-4 + osc[w, 0], 5e-3) * 1e3
    assert out["path_error_max_mm"] == pytest.approx(norm.max(), rel=1e-9)
    assert out["path_error_rms_mm"] == pytest.approx(np.sqrt(np.trapezoid(norm ** 2, t[w]) / 1.0), rel=1e-9)
    assert out["path_error_end_mm"] == pytest.approx(np.hypot(1e-4 + osc[-1, 0], 5e-3) * 1e3, rel=1e-9)
    assert out["path_error_max_mrad"] == pytest.approx(1.0, rel=1e-12)
    assert out["path_error_static_max_mm"] == pytest.approx(5.0, rel=1e-12)
    assert out["path_error_oscillation_max_mm"] == pytest.approx(3e-2 * np.abs(np.sin(2 * np.pi * 6 * t[w])).max(), rel=1e-9)


def test_the_compensated_torch_lands_on_the_seam(paper_plan, static_plan):
    """At the tables' grid points: forward kinematics of the compensated joints q(s) (the plant's
    own) plus the full 132-DOF model's static deflection there (solved again here) is the seam's
    pose, to under 0.5 % of the sag the uncompensated torch has."""
    ev, evc = paper_plan, static_plan
    rigid, flex = evc.tables.rigid, evc.tables.flex
    sag0 = np.linalg.norm(ev.tables.flex.static_full[:, :3], axis=1)
    ctx = evc.dyn.plant.CreateDefaultContext()
    worst = 0.0
    for k, s in enumerate(flex.s[::5]):
        q = np.array([np.interp(s, rigid.s, rigid.q[:, j]) for j in range(evc.dyn.n)])
        S = evc.flex_model.matrices(q)
        u = np.linalg.solve(S.K, S.M @ evc.flex_model.gravity_field())
        d = S.torch_map @ u
        evc.dyn.set_state(ctx, q)
        p = evc.dyn.arm.pose(ctx).translation() + d[:3]
        worst = max(worst, float(np.linalg.norm(p - ev.path.position(np.array(s)))))
    assert worst < 5e-3 * sag0.min()                      # < 0.5 % of the smallest sag (3.6 mm)
    assert evc.compensation.static.converged and evc.compensation.static.iterations <= 6


def test_static_compensation_leaves_a_small_fraction_of_the_error_at_the_fastest_corner(paper_plan, static_plan):
    """On the fast diagram the maximum torch position error over the weld with static
    compensation is at most 2 % of the uncompensated (what is left is the motion's
    quasi-static deflection and ringing, micrometres), and the compensated plan stays feasible."""
    law = law_on(paper_plan, "double_s", *FASTEST)
    m0, _ = evaluate(paper_plan, [law])[0]
    m1, _ = evaluate(static_plan, [law_on(static_plan, "double_s", *FASTEST)])[0]
    assert m0.path_error["path_error_max_mm"] > 3.0                     # the sag: millimetres
    assert m1.path_error["path_error_max_mm"] <= 0.02 * m0.path_error["path_error_max_mm"]
    assert m1.feasible and m1.Ob1_s == m0.Ob1_s


@pytest.mark.parametrize("scale", [0.8, 1.2])
def test_a_wrong_stiffness_leaves_its_share_of_the_sag(paper_plan, scale):
    """Planned with the structure K times as stiff, the plan corrects sag / K: the torch is left
    |1 - 1/K| of the sag off the seam (25 % at 0.8, 17 % at 1.2), within the pose dependence."""
    evc = compensated(paper_plan, "static", scale)
    law = law_on(evc, "double_s", *FASTEST)
    m0, _ = evaluate(paper_plan, [law_on(paper_plan, "double_s", *FASTEST)])[0]
    m1, _ = evaluate(evc, [law])[0]
    ratio = m1.path_error["path_error_static_max_mm"] / m0.path_error["path_error_static_max_mm"]
    assert ratio == pytest.approx(abs(1 - 1 / scale), rel=0.05)


@pytest.fixture(scope="module")
def dynamic_plan(paper_plan):
    return compensated(paper_plan, "dynamic")


def test_the_dynamic_feedforward_cancels_the_ringing_at_the_fast_point(paper_plan, static_plan, dynamic_plan):
    """On the fast diagram, at (0.18, 0.8, 8): with the dynamic compensation the dual-S's
    maximum error over the weld is at most 5 % of the uncompensated, where the static one leaves
    more, mostly ringing.  The quasi-static part left is zero at the grid points for this 6-joint
    arm (J D = -Q) and within 1e-3 of the static plan's between them (the structure's tables are
    linear in s, the commanded correction a cubic spline), and the ringing falls to at most 15 %
    of the static plan's, not only the quasi-static part; the plan (its joints with the
    feed-forward) keeps Eq 58."""
    x = (0.18, 0.8, 8.0)
    m0, _ = evaluate(paper_plan, [law_on(paper_plan, "double_s", *x)])[0]
    ms, _ = evaluate(static_plan, [law_on(static_plan, "double_s", *x)])[0]
    md, rec = evaluate(dynamic_plan, [law_on(dynamic_plan, "double_s", *x)])[0]
    e0, es, ed = (m.path_error for m in (m0, ms, md))
    assert ed["path_error_max_mm"] <= 0.05 * e0["path_error_max_mm"] < es["path_error_max_mm"]
    assert ed["path_error_quasi_static_max_mm"] <= 1e-3 * es["path_error_quasi_static_max_mm"]
    assert ed["path_error_oscillation_max_mm"] <= 0.15 * es["path_error_oscillation_max_mm"]
    assert md.feasible
    # the record's joints are the static plan's plus D u, on the (averaged) law the dynamic plan follows
    _, rec_s = evaluate(static_plan, [law_on(dynamic_plan, "double_s", *x)])[0]      # the law the dynamic plan follows
    from weld_robot.along_path.feedforward import law_derivatives
    dq = dynamic_plan.feedforward.motion(law_derivatives(law_on(dynamic_plan, "double_s", *x), rec.t))[0]
    np.testing.assert_allclose(rec.q - rec_s.q, dq, atol=1e-12)
    assert np.abs(dq).max() > 1e-4


def test_the_dynamic_compensation_refuses_a_law_whose_acceleration_jumps(dynamic_plan):
    """A trapezoid's acceleration jumps, so D u would step the commanded joints: refused, naming the
    jump and what would do."""
    with pytest.raises(ValueError, match=r"acceleration is continuous: Trapezoid's jumps by 0.8 m/s\^2 at t = 0 s"):
        evaluate(dynamic_plan, [law_on(dynamic_plan, "trapezoid", 0.18, 0.8, 8.0)])[0]


def test_bad_compensation_is_refused(paper_plan, static_plan):
    with pytest.raises(ValueError, match="compensation 'quasi': choose one of none, static, dynamic"):
        compensated(paper_plan, "quasi")
    with pytest.raises(ValueError, match=r"already compensated \(static\)"):
        compensated(static_plan, "dynamic")
    with pytest.raises(ValueError, match="the joint feed-forward goes on the static compensation; this plan's is 'none'"):
        with_feedforward(paper_plan)
    with pytest.raises(ValueError, match="plan_stiffness_scale = 0 must be a finite number > 0"):
        compensated(paper_plan, "static", 0)


@pytest.mark.slow
def test_the_reference_diagram_confirms_the_compensation(paper_plan, static_plan):
    """The full reference diagram (CLIK on the commanded path, plant, 132-DOF structure, Newmark
    0.5 ms) at the paper bounds' fastest corner: uncompensated, its torch path error is the fast diagram's
    within 0.5 %; compensated, it keeps at most 2 % of it."""
    law = law_on(paper_plan, "double_s", *FASTEST)
    fast, _ = evaluate(paper_plan, [law])[0]
    ref, _ = evaluate(paper_plan, [law], reference=True)[0]
    assert fast.path_error["path_error_max_mm"] == pytest.approx(ref.path_error["path_error_max_mm"], rel=0.005)
    ref_c, _ = evaluate(static_plan, [law_on(static_plan, "double_s", *FASTEST)], reference=True)[0]
    assert ref_c.path_error["path_error_max_mm"] <= 0.02 * ref.path_error["path_error_max_mm"]


@pytest.mark.slow
def test_the_reference_diagram_confirms_the_dynamic_compensation(paper_plan, dynamic_plan):
    """At the fast point (0.18, 0.8, 8) the reference diagram (the plant's drives following the
    feed-forward through their loop, the structure riding on the plant's own acceleration) keeps
    at most 2 % of its uncompensated error with the dynamic compensation, the law averaged so that
    the commanded rates do not step (docs/results.md gives the figures; with the rate steps it
    kept more, its tracking loop realising each step late)."""
    x = (0.18, 0.8, 8.0)
    ref, _ = evaluate(paper_plan, [law_on(paper_plan, "double_s", *x)], reference=True)[0]
    ref_d, _ = evaluate(dynamic_plan, [law_on(dynamic_plan, "double_s", *x)], reference=True)[0]
    assert ref_d.path_error["path_error_max_mm"] <= 0.02 * ref.path_error["path_error_max_mm"]
    assert ref_d.feasible
