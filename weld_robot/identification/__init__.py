"""Identification of the structure's modes from measurements at the torch (accelerometer tap tests)."""
