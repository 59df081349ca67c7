"""Laws one after another: positions joined, rests held, a delayed law the same motion later."""
import numpy as np
import pytest

from weld_robot.trajectory.double_s import DoubleS
from weld_robot.trajectory.sequence import Sequence, delayed


def test_sequence_joins_laws_with_rests():
    a, b = DoubleS(0, 0.3, 0.5, 2.0, 20.0), DoubleS(0, 0.02, 0.05, 0.25, 2.5)
    seq = Sequence([a, b], [0.0, 0.4])
    assert seq.duration == pytest.approx(a.duration + 0.4 + b.duration)
    t = np.linspace(0, a.duration, 50)
    assert np.allclose(np.array(seq.evaluate(t)[:3]), np.array(a.evaluate(t)[:3]), atol=1e-12)
    rest = np.linspace(a.duration, a.duration + 0.4, 20)
    s, v, acc, _ = seq.evaluate(rest)
    assert np.allclose(s, 0.3) and np.allclose(v, 0) and np.allclose(acc, 0)
    t2 = np.linspace(0, b.duration, 50)
    s2, v2, a2, j2 = seq.evaluate(a.duration + 0.4 + t2)
    sb, vb, ab, jb = b.evaluate(t2)
    assert np.allclose(s2, 0.3 + sb, atol=1e-12) and np.allclose(v2, vb, atol=1e-12) and np.allclose(a2, ab, atol=1e-10)
    assert seq.q1 == pytest.approx(0.32)


def test_delayed_is_the_law_later():
    law = DoubleS(0, 1.0, 1.0, 3.0, 30.0)
    late = delayed(law, 0.25)
    t = np.linspace(0, law.duration, 40)
    assert late.duration == pytest.approx(law.duration + 0.25)
    assert np.allclose(np.array(late.evaluate(t + 0.25)[:3]), np.array(law.evaluate(t)[:3]), atol=1e-12)
    assert delayed(law, 0.0) is law


def test_sequence_refuses_a_law_that_does_not_rest():
    class Moving(DoubleS):
        pass
    law = Moving(0, 1.0, 1.0, 3.0, 30.0)
    law.v1 = 0.5
    with pytest.raises(ValueError, match="rest-to-rest"):
        Sequence([law])
