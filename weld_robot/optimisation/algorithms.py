"""The optimisation algorithms: NSGA-II with SBX and polynomial mutation, distribution index 20
(as the paper), or, beyond the paper, SMS-EMOA with the same operators, which keeps the
population that adds the most hypervolume in the run's fixed frame instead of NSGA-II's crowding
distance."""
from __future__ import annotations

from pymoo.algorithms.moo.nsga2 import NSGA2
from pymoo.algorithms.moo.sms import SMSEMOA, cv_and_dom_tournament
from pymoo.core.algorithm import Algorithm
from pymoo.operators.crossover.sbx import SBX
from pymoo.operators.mutation.pm import PM
from pymoo.operators.selection.tournament import TournamentSelection

from weld_robot.optimisation.frame import FrameHypervolumeSurvival, ObjectiveFrame

ALGORITHM_NAMES = {"nsga2": "NSGA-II", "sms-emoa": "SMS-EMOA"}    # what --algorithm takes, and its name
ALGORITHMS = tuple(ALGORITHM_NAMES)


def check_algorithm(algorithm: str) -> None:
    """ValueError unless ``algorithm`` is one of ALGORITHMS."""
    if algorithm not in ALGORITHMS:
        raise ValueError(f"algorithm {algorithm!r} does not exist; choose one of {', '.join(ALGORITHMS)}")


def make_algorithm(pop: int, algorithm: str = "nsga2", frame: ObjectiveFrame | None = None) -> Algorithm:
    """The paper's operators (SBX and polynomial mutation, distribution index 20) in NSGA-II, or
    in SMS-EMOA (as many offspring per generation as the population, like NSGA-II; its survival
    measures the hypervolume in ``frame``, which it needs)."""
    check_algorithm(algorithm)
    operators = {"crossover": SBX(eta=20, prob=0.9), "mutation": PM(eta=20), "eliminate_duplicates": True}
    if algorithm == "sms-emoa":
        if frame is None:
            raise ValueError("SMS-EMOA needs the run's objective frame (its survival measures hypervolume in it)")
        return SMSEMOA(pop_size=pop, n_offsprings=pop, selection=TournamentSelection(func_comp=_sms_tournament),
                       survival=FrameHypervolumeSurvival(frame), normalize=False, **operators)
    return NSGA2(pop_size=pop, **operators)


def _sms_tournament(pop, P, *args, **kwargs):
    """SMS-EMOA's own binary tournament (feasibility, then dominance), through a module-level
    function: pymoo's is wrapped in a local closure, which the checkpoint could not pickle."""
    return cv_and_dom_tournament(pop, P, *args, **kwargs)
