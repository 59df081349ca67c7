import numpy as np
import pytest

from weld_robot.robot.parallelogram import drive_map

from conftest import random_configuration


def test_parallelograms_close_over_random_configurations(params, dyn, rng):
    L, d = params.links, params.geometry.side_offset
    plant, par = dyn.plant, dyn.parallelogram
    for _ in range(25):
        ctx = dyn.context(random_configuration(rng, dyn, scale=1.0))
        X = {n: plant.GetBodyByName(n).EvalPoseInWorld(ctx) for n in ("waist", "rear_arm", "rotating_arm")}
        pins = par.pin_positions(ctx)
        ex_rear = X["rear_arm"].rotation().matrix()[:, 0]        # along the rear arm
        ez_rot = X["rotating_arm"].rotation().matrix()[:, 2]     # rotating arm, towards its rear pin F
        # left loop: crank tip -> pull rod -> the rotating arm's rear pin F
        G0, G1 = pins["left_crank"]
        P0, P1 = pins["pull_rod"]
        np.testing.assert_allclose(P0, G1, atol=1e-12)
        np.testing.assert_allclose(P1, X["rotating_arm"].multiply([0, d, L.rotating_arm_rear.length]), atol=1e-12)
        np.testing.assert_allclose(P1 - P0, L.rear_arm.length * ex_rear, atol=1e-12)   # pull rod || rear arm
        np.testing.assert_allclose(G1 - G0, L.left_crank.length * ez_rot, atol=1e-12)  # crank || rotating arm
        # right loop: right crank -> auxiliary rod -> the rear arm's midpoint
        R0, R1 = pins["right_crank"]
        A0, A1 = pins["auxiliary_rod"]
        np.testing.assert_allclose(A0, R1, atol=1e-12)
        np.testing.assert_allclose(A1, X["rear_arm"].multiply([L.right_crank.length, -d, 0]), atol=1e-12)
        np.testing.assert_allclose(R1 - R0, L.right_crank.length * ex_rear, atol=1e-12)
        ex_waist = X["waist"].rotation().matrix()[:, 0]
        np.testing.assert_allclose(A1 - A0, L.auxiliary_rod.length * ex_waist, atol=1e-12)
        for name, (a, b) in pins.items():
            assert np.linalg.norm(b - a) == pytest.approx(getattr(L, name).length)


def test_drive_map_matches_the_crank_angles(dyn, rng):
    """phi = G q: the left crank turns with q2 + q3, the right crank with q2 (finite differences)."""
    G, par, h = drive_map(), dyn.parallelogram, 1e-6
    for _ in range(5):
        q = random_configuration(rng, dyn)
        for j in range(6):
            e = np.zeros(6); e[j] = h
            ang = []
            for s in (1, -1):
                ctx = dyn.context(q + s * e)
                m = par.motions(ctx)
                w = dyn.plant.GetBodyByName("waist").EvalPoseInWorld(ctx).rotation().matrix()
                # crank angle about the waist's -y axis, from the crank's direction in the waist frame
                lc = w.T @ m["left_crank"].R[:, 2]
                rc = w.T @ m["right_crank"].R[:, 0]
                ang.append([np.arctan2(lc[2], lc[0]), np.arctan2(rc[2], rc[0])])
            d_lc, d_rc = (np.array(ang[0]) - np.array(ang[1])) / (2 * h)
            assert d_lc == pytest.approx(G[2, j], abs=1e-6)
            assert d_rc == pytest.approx(G[1, j], abs=1e-6)
