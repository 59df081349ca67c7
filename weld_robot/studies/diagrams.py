"""The candidate diagrams as Graphviz text: the fast and the reference diagram of scheme B's
limits (Table 6) on a plan, and the reference's tracking subsystems."""
from __future__ import annotations

from weld_robot import paper
from weld_robot.evaluation.plan import Plan, law_on
from weld_robot.evaluation.simulate import fast_diagram, reference_diagram

SUBSYSTEMS = ("plant", "synchronous_controller", "inverse_dynamics_controller")


def diagram_graphs(plan: Plan) -> dict[str, str]:
    """{file stem: Graphviz text} of the fast candidate diagram, the reference diagram and its
    subsystems ``SUBSYSTEMS``."""
    b = paper.TABLE6["B"]
    the_law = law_on(plan, "double_s", b["v_max"], b["a_max"], b["j_max"])
    graphs = {"candidate": fast_diagram(plan, [the_law]).diagram.GetGraphvizString(max_depth=1)}
    d = reference_diagram(plan, the_law).diagram
    graphs["candidate_reference"] = d.GetGraphvizString(max_depth=1)
    for sub in d.GetSystems():
        if sub.get_name() in SUBSYSTEMS:
            graphs[f"candidate_reference_{sub.get_name()}"] = sub.GetGraphvizString(max_depth=1)
    return graphs
