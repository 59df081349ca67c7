"""Paths and their timing: timing laws, pose paths, the synchronous controller's maths."""
