"""Vibration-aware trajectory planning for welding manipulators (reference implementation of
Ban et al., MSSP 2024).  Layers, bottom up (each imports only those below it; pyproject.toml's
import-linter contract holds it): typed_yaml, atomic, paper, progress; robot; flex, trajectory,
identification (physics, numpy); scenario (the configuration tree); task; along_path (the path
tables and their stepping); systems (Drake); evaluation (the plan, simulated and scored);
optimisation; studies (results computed, no files); reports (files only); cli.  See README.md
and docs/architecture.md."""
from pathlib import Path

MODELS_DIR = Path(__file__).resolve().parent.parent / "models"
