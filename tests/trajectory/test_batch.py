"""Many laws evaluated together (weld_robot.trajectory.batch)."""
import numpy as np

from weld_robot.trajectory.batch import LawBatch
from weld_robot.trajectory.double_s import DoubleS
from weld_robot.trajectory.polynomial import Quintic, Trapezoid
from weld_robot.trajectory.shapers import Shaped


def test_a_batch_of_laws_reproduces_every_law():
    """Laws of different families and durations evaluated together: each as alone, held at its
    end values before 0 and after its duration."""
    laws = [DoubleS(0, 0.2913, 0.035, 0.036, 0.016), DoubleS(0, 0.2913, 0.044, 0.037, 0.045),
            Trapezoid(0, 0.2913, 0.04, 0.03), Quintic(0, 0.2913, 9.0),
            Shaped(DoubleS(0, 0.2913, 0.035, 0.036, 0.016), [0.5, 0.5], [0, 0.07])]
    batch = LawBatch(laws)
    for t in np.linspace(-1.0, 15.0, 641):
        s, sd, sdd = batch.evaluate(t)
        for k, law in enumerate(laws):
            np.testing.assert_allclose([s[k], sd[k], sdd[k]], law.evaluate(t)[:3], atol=1e-13)
    alone = LawBatch(laws[3:4]).evaluate(4.2)
    np.testing.assert_array_equal([x[3] for x in batch.evaluate(4.2)], [x[0] for x in alone])   # bit for bit
