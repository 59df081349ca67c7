"""Paths and their timing: timing laws, pose paths, the task, the synchronous controller's maths."""
