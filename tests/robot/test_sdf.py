import numpy as np
import pytest

from weld_robot.robot.sdf import DEFAULT_SDF, TORCH_FRAME, equivalent_cylinder, sdf_text


def test_committed_sdf_matches_the_parameters(params):
    """models/weld_robot.sdf is generated from models/params.yaml; regenerate it after edits."""
    assert DEFAULT_SDF.read_text() == sdf_text(params), "run: python -m weld_robot.robot.sdf"


def test_plant_carries_table_masses_and_reflected_rotor_inertia(params, dyn):
    plant = dyn.plant
    masses = {plant.get_body(i).name(): plant.get_body(i).default_mass()
              for i in plant.GetBodyIndices(plant.GetModelInstanceByName("weld_robot"))}
    L = params.links
    assert masses["rear_arm"] == pytest.approx(L.rear_arm.mass)
    assert masses["rotating_arm"] == pytest.approx(L.rotating_arm_rear.mass + L.rotating_arm_front.mass)
    assert masses["forearm"] == pytest.approx(L.forearm.mass)
    assert masses["wrist"] == pytest.approx(L.wrist.mass)
    # At q = 0 joint 6 turns only the lumped torch about its own axis: M66 = I_torch + I_m i^2.
    M = plant.CalcMassMatrix(dyn.context(np.zeros(6)))
    d6 = params.drives[5]
    torch_axial = 0.4 * params.geometry.torch_mass * 0.03**2
    assert M[5, 5] == pytest.approx(torch_axial + d6.rotor_inertia * d6.gear_ratio**2, rel=1e-12)


def test_equivalent_cylinder_round_trip():
    ax, tr = equivalent_cylinder(2.0, 0.5, 0.05)
    r2 = 2 * ax / 2.0
    assert tr == pytest.approx(2.0 * (3 * r2 + 0.25) / 12)
    with pytest.raises(ValueError, match="below a slender rod"):
        equivalent_cylinder(2.0, 0.5, 0.01)


def test_the_torch_frame_is_at_the_torch_tip(params, dyn):
    """The SDF's torch frame sits torch_length beyond joint 6 along the flange's axis, z along it."""
    ctx = dyn.context(np.zeros(6))
    X = dyn.plant.GetFrameByName(TORCH_FRAME).CalcPoseInWorld(ctx)
    W6 = dyn.plant.GetBodyByName("flange").EvalPoseInWorld(ctx).translation()
    np.testing.assert_allclose(X.translation(), W6 - [0, 0, params.geometry.torch_length], atol=1e-12)
    np.testing.assert_allclose(X.rotation().matrix()[:, 2], [0, 0, -1], atol=1e-12)
