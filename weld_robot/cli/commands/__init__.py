"""The `weld-robot` subcommands, one module each: ``main(argv, prog) -> exit status``.

The experiment scripts (experiments/*.py) call the same ``main`` with their own program name."""
