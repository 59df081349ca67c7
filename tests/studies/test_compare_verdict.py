"""compare's ranking near scheme B: a family's evaluation at B's limits counts among what was found
within +-1 % of B's duration when it is feasible and inside the window (a search need not sample
B's limits), so the verdict never ranks a family behind a point it lists beside it."""
from weld_robot.studies.compare_laws import _ranked_near_b


def fam(vibration_mm):
    return {"best_at_scheme_B_duration": None if vibration_mm is None else {"vibration_mm": vibration_mm}}


def at(T, cruise, feasible=True):
    return {"Ob1_s": T, "cruise_vibration_rms_mm": cruise, "feasible": feasible}


def test_the_point_at_b_counts_when_it_is_inside_the_window_and_feasible():
    fams = {"double_s": fam(5e-5), "zv_double_s": fam(7e-6), "quintic": fam(6.7e-6), "synced_double_s": fam(None)}
    b = {"double_s": at(10.0, 5.4e-5), "zv_double_s": at(10.09, 4.7e-6), "quintic": at(10.0, 9e-6),
         "synced_double_s": at(10.2, 1e-7)}                                     # 2 % slower: outside
    ranked = _ranked_near_b(fams, b, "cruise", 10.0)
    assert [(f, where) for _, f, where in ranked] == [("zv_double_s", True), ("quintic", False), ("double_s", False)]
    assert ranked[0][0] == 4.7e-6
    b["zv_double_s"] = at(10.09, 4.7e-6, feasible=False)
    assert [f for _, f, _ in _ranked_near_b(fams, b, "cruise", 10.0)][0] == "quintic"
