"""Command-line helpers and, beyond them, the `weld-robot` command."""
