"""Vibration-aware trajectory planning for welding manipulators (reference implementation of
Ban et al., MSSP 2024).  Layers, bottom up: robot, trajectory, flex (physics, numpy), systems
(Drake), evaluation, optimisation, studies (output).  See README.md."""
from pathlib import Path

MODELS_DIR = Path(__file__).resolve().parent.parent / "models"
