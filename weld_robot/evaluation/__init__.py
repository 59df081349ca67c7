"""Candidates on a plan: the plan as a value (:mod:`.plan`, with the compensation's record), laws
simulated and scored (:mod:`.simulate`), the candidate record, the metrics and objectives (Eq 55-58,
the weld quality, the torch path error), the step guard (:mod:`.fidelity`) and the plans of a
model with a frequency error (:mod:`.robust`)."""
