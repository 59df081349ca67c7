"""The structure as data: the welding robot's file against the hand-written model it replaced."""
import dataclasses as dc

import numpy as np
import pytest

from weld_robot.flex.layout import weld_robot_structure
from weld_robot.flex.model import FlexModel
from weld_robot.flex.structure import load_structure, validate_structure
from weld_robot.robot.dynamics import weld_robot_dynamics
from weld_robot.robot.params import load_params
from weld_robot.reports.model_files import DEFAULT_STRUCTURE, structure_text, write_structure

from conftest import ROOT

DATA = ROOT / "tests" / "data"


def test_the_file_built_model_equals_the_hand_written_one(tmp_path):
    """M, C, K, the load and the torch map of the model built from a structure file equal those of
    the hand-written layout it replaced (tests/data/flex_matrices_before_structure_file.npz,
    computed with that code from the parameters of that day), to 1e-12 relative."""
    params = load_params(DATA / "params_before_structure_file.yaml")
    path = write_structure(weld_robot_structure(params), tmp_path / "structure.yaml")
    model = FlexModel(weld_robot_dynamics(params), load_structure(path))
    ref = np.load(DATA / "flex_matrices_before_structure_file.npz")
    for tag, q, v, a in (("test_pose", np.radians([0, 90, 0, 0, 0, 0]), None, None),
                         ("moving", ref["q_moving"], ref["v_moving"], ref["a_moving"])):
        S = model.matrices(q, v, a)
        for key in ("M", "C", "K", "load", "torch_map"):
            R = ref[f"{tag}_{key}"]
            assert np.abs(getattr(S, key) - R).max() <= 1e-12 * np.abs(R).max(), (tag, key)


def test_the_committed_structure_file_is_up_to_date(params):
    """models/weld_robot_structure.yaml is generated from models/params.yaml."""
    assert DEFAULT_STRUCTURE.read_text() == structure_text(weld_robot_structure(params)), \
        "run: python -m weld_robot.reports.model_files"


def test_a_structure_file_round_trips(params, tmp_path):
    s = weld_robot_structure(params)
    assert load_structure(write_structure(s, tmp_path / "s.yaml")) == s


@pytest.mark.parametrize("change, message", [
    (lambda s: dc.replace(s, torch_node="nowhere"), "torch_node = 'nowhere' is not a node"),
    (lambda s: dc.replace(s, beams=[dc.replace(s.beams[0], b="X")] + s.beams[1:]), r"beams\[0\].b = 'X' is not a node"),
    (lambda s: dc.replace(s, beams=[dc.replace(s.beams[0], density=-1.0)] + s.beams[1:]), r"beams\[0\].density = -1.0 must be > 0"),
    (lambda s: dc.replace(s, nodes=s.nodes + [s.nodes[0]]), "nodes: 'W0' is defined twice"),
])
def test_an_inconsistent_structure_is_refused(params, change, message):
    with pytest.raises(ValueError, match=message):
        validate_structure(change(weld_robot_structure(params)))
