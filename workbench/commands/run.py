"""Running a ``workbench`` command: the top-level parser, one-line errors, exit codes, signals.

``workbench.commands.main`` collects every command's ``register`` into ``new_parser()`` and runs
them with ``run``. A command module run by itself (``python -m workbench.commands.simulate``,
the thin ``studies/NAME.py`` scripts) runs its own ``register`` with ``run_registered``, under
the same rules, without importing the dispatcher: imports flow one way
(``workbench.commands.main`` -> the command modules -> this module).
"""

from __future__ import annotations

import argparse
import logging
import os
import re
import signal
import sys
from collections.abc import Callable, Iterable

from workbench.errors import WorkbenchError

# a negative number as an option's value, scientific notation and -inf/-nan included (argparse's
# own pattern takes ``-1e8`` for an option and refuses ``--sigma -1e8`` as "expected one argument")
NEGATIVE_NUMBER = re.compile(r"^-((\d+\.?\d*|\.\d+)([eE][+-]?\d+)?|inf|infinity|nan)$", re.I)


class CommandParser(argparse.ArgumentParser):
    def __init__(self, *args, **kwargs):
        super().__init__(*args, **kwargs)
        self._negative_number_matcher = NEGATIVE_NUMBER

    def error(self, message):  # one line, exit code 2, as argparse does, without usage spam
        self.exit(2, f"workbench: error: {message}\n")


def new_parser() -> tuple[CommandParser, argparse._SubParsersAction]:
    """The ``workbench`` parser (``--verbose``) and its sub-command action, for ``register``s."""
    parser = CommandParser(prog="workbench", description="Cage-crack fracture workbench")
    parser.add_argument("--verbose", "-v", action="store_true", help="detailed logs")
    sub = parser.add_subparsers(dest="command", required=True, parser_class=CommandParser)
    return parser, sub


def run_registered(
    registers: Iterable[Callable[[argparse._SubParsersAction], None]], argv: list[str]
) -> int:
    """``run`` with a parser of only the sub-commands that ``registers`` add (a stage's own)."""
    registers = list(registers)

    def build() -> argparse.ArgumentParser:
        parser, sub = new_parser()
        for register in registers:
            register(sub)
        return parser

    return run(build, argv)


class Terminated(KeyboardInterrupt):
    """SIGTERM, raised like Ctrl-C so that every ``finally`` and worker shutdown runs."""


def _raise_terminated(signum, frame):
    raise Terminated()


def _one_line(err: BaseException) -> str:
    return " ".join(str(err).split()) or type(err).__name__


def run(build_parser: Callable[[], argparse.ArgumentParser], argv: list[str] | None = None) -> int:
    """Parse ``argv`` with the parser ``build_parser()`` makes and run the command it names.

    The exit codes and messages are those of ``workbench`` (see ``workbench.commands.main``): 0 or the
    command's own code; 2 with one line for a refusal (``WorkbenchError``, ``ValueError``, an
    ``OSError`` named with its path, ``MemoryError``); 130 / 143 on SIGINT / SIGTERM; 3 with
    one line for an unexpected error (``-v``: the traceback).
    """
    # SIGTERM is caught from the start: building the parser imports the stages (seconds on
    # a loaded machine), and a signal then must end the command as cleanly as later on
    previous = None
    try:
        previous = signal.signal(signal.SIGTERM, _raise_terminated)
    except ValueError:  # not the main thread (main() called from a thread): keep the default
        pass
    try:
        return _main(build_parser, argv)
    except Terminated:
        print("workbench: terminated", file=sys.stderr)
        return 143
    except KeyboardInterrupt:
        print("workbench: interrupted", file=sys.stderr)
        return 130
    finally:
        if previous is not None:
            signal.signal(signal.SIGTERM, previous)


def _main(build_parser, argv: list[str] | None) -> int:
    parser = build_parser()
    args = parser.parse_args(argv)
    logging.basicConfig(
        level=logging.INFO if args.verbose else logging.WARNING,
        format="%(levelname)s %(name)s: %(message)s",
    )
    from workbench.guards import FORCE_ENV

    saved_force = os.environ.get(FORCE_ENV)
    if getattr(args, "force", False):
        os.environ[FORCE_ENV] = "1"  # inherited by worker processes
    try:
        rc = args.func(args)
    except (WorkbenchError, ValueError) as err:
        print(f"workbench {args.command}: error: {_one_line(err)}", file=sys.stderr)
        return 2
    except OSError as err:
        from workbench.storage import os_error_line

        line = os_error_line(err)
        if err.filename is None:  # a writer that lost the path: name the output the user gave
            given = [
                getattr(args, a)
                for a in ("export", "output", "write_docs", "write_parameters", "results")
                if getattr(args, a, None)
            ]
            if given:
                line = f"writing {given[0]}: {line}"
        print(f"workbench {args.command}: error: {line}", file=sys.stderr)
        return 2
    except MemoryError:
        print(
            f"workbench {args.command}: error: out of memory; use a coarser mesh, fewer modes"
            " or a lower output rate",
            file=sys.stderr,
        )
        return 2
    except Exception as err:
        if args.verbose:
            raise
        print(
            f"workbench {args.command}: internal error: {type(err).__name__}: {_one_line(err)}"
            " (run with -v for the traceback and report it)",
            file=sys.stderr,
        )
        return 3
    finally:
        if saved_force is None:
            os.environ.pop(FORCE_ENV, None)
        else:
            os.environ[FORCE_ENV] = saved_force
    return int(rc or 0)
