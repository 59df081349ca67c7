"""The diagrams/ folder holds what `weld-robot diagrams` writes today: each committed .dot file is
the library's Graphviz text of the candidate diagrams, line for line (run `weld-robot diagrams` after changing
a diagram)."""
import re
from pathlib import Path

import pytest

from weld_robot.evaluation.plan import make_plan
from weld_robot.studies.diagrams import diagram_graphs

DIAGRAMS = Path(__file__).resolve().parents[2] / "diagrams"


@pytest.fixture(scope="module")
def graphs():
    return diagram_graphs(make_plan())


ID = re.compile(r"(\bs|\b_|\bcluster|\bclusters)(\d+)")


def canonical(text: str) -> list[str]:
    """The Graphviz text's lines, sorted (Drake lists some edges in no fixed order), its system ids
    (which count the systems the process made before) renumbered in order of first appearance."""
    ids: dict[str, str] = {}
    for m in ID.finditer(text):
        ids.setdefault(m.group(2), str(len(ids)))
    return sorted(ID.sub(lambda m: m.group(1) + ids[m.group(2)], text).splitlines())


def test_every_committed_dot_file_is_current(graphs):
    committed = {p.stem: p.read_text() for p in DIAGRAMS.glob("*.dot")}
    assert set(committed) == set(graphs)
    stale = [name for name, text in graphs.items() if canonical(committed[name]) != canonical(text)]
    assert not stale, f"diagrams/ is stale for {stale}: run `weld-robot diagrams`"
