"""Output: result files (JSON, CSV), figures, summaries and model files: the only layer that plots
or writes results; everything below it is physics, simulation, optimisation and the studies that
compute what it writes."""
