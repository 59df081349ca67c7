"""Output: tables, figures, summaries and command-line helpers (the only layer that plots or
writes JSON/CSV/YAML; everything below it is physics and simulation)."""
