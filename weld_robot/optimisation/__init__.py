"""NSGA-II: the problem (evaluates only) and the run (algorithm, seed, runner, checkpoints)."""
