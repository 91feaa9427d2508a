"""The commands wing: every ``workbench`` sub-command, on top of all the stages.

One module per command (``workbench/commands/<command>.py``, each with a ``register(subparsers)``),
listed in one explicit table, ``workbench.commands.main.COMMANDS``; the options several commands
share (case/crack/mesh, cache folders, ``--json``, ``--no-progress``, ``--force``) are
``workbench.commands.options``; the running itself (one-line errors, exit codes, signals) is
``workbench.commands.run``.

A command parses its options, calls the public API of the stages and prints. Imports flow one
way: this wing imports the stages (any of them, post included), and no module outside it imports
it (``tests/test_layering_commands.py``). This package module imports nothing, so that
``workbench --help`` loads only the dispatcher.

    workbench ARGS                     the console script (pyproject ``[project.scripts]``)
    python -m workbench.commands ARGS  the same, from a source tree
"""
