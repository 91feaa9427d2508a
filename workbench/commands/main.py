"""The ``workbench`` command line: the table of commands and the dispatcher.

Each command is one module of this wing, ``workbench/commands/<command>.py``, with a
``register(subparsers)`` function; ``COMMANDS`` lists them (name, one-line help, the function
that imports the module and returns its ``register``). ``workbench.commands.run`` turns every
``WorkbenchError`` (and ``ValueError`` from validation) into a one-line message with a
non-zero exit code, never a traceback:

- exit 2: a refusal (bad input, a guard, a file-system fault such as ENOSPC,
  EACCES or ENOTDIR, named with its path);
- exit 130 / 143: interrupted by SIGINT / SIGTERM (the study's workers are
  stopped with it);
- exit 3: an unexpected internal error, one line (``-v`` shows the traceback).

The start is lazy: ``workbench --help`` imports no stage, ``workbench CMD ...`` imports only
the module of ``CMD`` (the other commands are listed by name and help, as the full parser
lists them; ``tests/test_cli_startup.py`` checks both parsers are the same). The imports
are plain ``from ... import`` statements, one function per module: a missing module is an
ImportError, never skipped.

``--force`` of the commands that have it sets ``WORKBENCH_FORCE=1`` so the
size guards (``workbench.guards``) let the request through, in worker
processes too. A command module run on its own (``python -m workbench.commands.simulate``, the
thin ``studies/NAME.py`` scripts) uses ``workbench.commands.run.run_registered``.
"""

from __future__ import annotations

import argparse
import sys
from collections.abc import Callable
from dataclasses import dataclass

from workbench import __version__
from workbench.commands.run import Terminated, new_parser, run

Register = Callable[[argparse._SubParsersAction], None]


# One loader per command: a plain import of its module in this wing (a missing module is an
# ImportError, never skipped), called only when the command is built.
def _mesh() -> Register:
    from workbench.commands import mesh as m

    return m.register


def _modes() -> Register:
    from workbench.commands import modes as m

    return m.register


def _specimen() -> Register:
    from workbench.commands import specimen as m

    return m.register


def _life() -> Register:
    from workbench.commands import life as m

    return m.register


def _grow() -> Register:
    from workbench.commands import grow as m

    return m.register


def _reduce() -> Register:
    from workbench.commands import reduce as m

    return m.register


def _simulate() -> Register:
    from workbench.commands import simulate as m

    return m.register


def _study() -> Register:
    from workbench.commands import study as m

    return m.register


def _converge() -> Register:
    from workbench.commands import converge as m

    return m.register


def _verify() -> Register:
    from workbench.commands import verify as m

    return m.register


def _cache() -> Register:
    from workbench.commands import cache as m

    return m.register


def _config() -> Register:
    from workbench.commands import config as m

    return m.register


@dataclass(frozen=True)
class Command:
    """One ``workbench`` sub-command: its name, the help line ``workbench --help`` shows, and
    the function that imports its module and returns the ``register`` that adds it."""

    name: str
    help: str
    load: Callable[[], Register]


# In the order ``workbench --help`` lists them. ``help`` is the text the module's own
# ``add_parser(..., help=...)`` gives (a test compares the two).
COMMANDS: tuple[Command, ...] = (
    Command("mesh", "build (or reuse) the cage mesh", _mesh),
    Command("modes", "free-free natural frequencies of the cage", _modes),
    Command("specimen", "stress intensity of a verification specimen vs the handbook", _specimen),
    Command(
        "life", "Paris-law crack-growth life; 'life calibrate FILE.csv'; 'life materials'", _life
    ),
    Command(
        "grow", "grow a crack step by step (K by interaction integral, MTS kink, remesh)", _grow
    ),
    Command("reduce", "Craig-Bampton reduction of the cage (cached)", _reduce),
    Command("simulate", "bearing dynamics with a rigid or flexible cracked cage", _simulate),
    Command(
        "study",
        "run a study (a sweep of cases through the whole chain) and write its tables, plots and report",
        _study,
    ),
    Command(
        "converge",
        "convergence protocol of the crack-loading statistic (rtol, duration, mode cutoff)",
        _converge,
    ),
    Command("verify", "run the verification cases against closed-form/handbook values", _verify),
    Command(
        "cache", "show or trim the stage caches (mesh, reduction, study dynamics/post)", _cache
    ),
    Command(
        "config",
        "write a commented configuration template, or check a configuration file",
        _config,
    ),
)
_BY_NAME = {c.name: c for c in COMMANDS}


def command_of(argv: list[str] | None) -> str | None:
    """The sub-command ``argv`` names (its first word that is not an option), or None."""
    for arg in sys.argv[1:] if argv is None else argv:
        if arg == "--":
            return None
        if not arg.startswith("-"):
            return arg if arg in _BY_NAME else None
    return None


def build_parser(only: str | None = "*") -> argparse.ArgumentParser:
    """The ``workbench`` parser.

    ``only="*"`` (the default) registers every command in full; ``only=NAME`` imports and
    registers only the command NAME and lists the others by name and help (what ``main``
    builds, so a command starts without importing the other stages); ``only=None`` lists
    every command by name and help (``workbench --help``)."""
    parser, sub = new_parser()
    parser.add_argument("--version", action="version", version=f"workbench {__version__}")
    for cmd in COMMANDS:
        if only == "*" or cmd.name == only:
            cmd.load()(sub)
        else:
            sub.add_parser(cmd.name, help=cmd.help)
    return parser


def main(argv: list[str] | None = None) -> int:
    """``workbench ARGS``: every command of ``COMMANDS``, run by ``workbench.commands.run.run``."""
    only = command_of(argv)
    return run(lambda: build_parser(only), argv)  # looked up at the call: a test may replace it


__all__ = ["COMMANDS", "Command", "Terminated", "build_parser", "command_of", "main"]


if __name__ == "__main__":
    sys.exit(main())
