"""The ``foonlogic`` command line.

Each command group lives in a module of this package that defines
``register(subparsers)``; :data:`COMMAND_MODULES` lists them in the order
``foonlogic --help`` shows them.  Errors that users cause (bad files,
unknown labels, missing paths) print one clear message on stderr and
exit with status 1, never a traceback.
"""

from __future__ import annotations

import argparse
import contextlib
import importlib
import logging
import os
import sys

from ..errors import FoonError
from ..output import is_stdout, reserve_stdout
from ..serving import Stopped, signals_as_interrupt
from .common import CommandError, report_error
from .progress import set_quiet

__all__ = ["main", "build_parser", "COMMAND_MODULES"]

COMMAND_MODULES = [
    "kb_commands",
    "retrieve",
    "pddl",
    "execute",
    "replay",
    "learn",
    "schedule",
    "generalize",
    "experiment",
    "analyze",
    "motion",
    "completion",
    "explore",
]

_QUIET_HELP = "show no progress bars (they are shown only on a terminal anyway)"


def version_text() -> str:
    """What ``foonlogic --version`` prints: the package's version and its Python."""
    from importlib import metadata

    try:
        version = metadata.version("foonlogic")
    except metadata.PackageNotFoundError:
        version = "unknown (not installed)"
    return f"foonlogic {version} (Python {sys.version.split()[0]})"


def build_parser() -> argparse.ArgumentParser:
    """The argument parser with every command registered."""
    parser = argparse.ArgumentParser(
        prog="foonlogic",
        description="A logical knowledge base for robot task planning built on FOON "
        "(the functional object-oriented network).",
        epilog="Commands that read FOON files and are given none use the bundled examples "
        "(kb/examples/ and kb/examples/weighted/). Progress bars go to stderr, only on "
        "a terminal; -q/--quiet turns them off. Conventions: docs/cli.md.",
    )
    parser.add_argument(
        "--version",
        action="version",
        version=version_text(),
        help="print the version of foonlogic and exit",
    )
    parser.add_argument("-q", "--quiet", action="store_true", default=False, help=_QUIET_HELP)
    sub = parser.add_subparsers(dest="command", metavar="COMMAND")
    sub.required = True
    for name in COMMAND_MODULES:
        importlib.import_module(f"{__name__}.{name}").register(sub)
    for command in _leaf_parsers(parser):
        if command is not parser and "--quiet" not in command._option_string_actions:
            # SUPPRESS: a command's default must not undo `foonlogic --quiet COMMAND`
            command.add_argument(
                "-q", "--quiet", action="store_true", default=argparse.SUPPRESS, help=_QUIET_HELP
            )
    return parser


def _leaf_parsers(parser: argparse.ArgumentParser):
    """``parser`` and every (sub)command parser under it."""
    yield parser
    for action in parser._actions:
        if isinstance(action, argparse._SubParsersAction):
            for child in dict.fromkeys(action.choices.values()):
                yield from _leaf_parsers(child)


class _StderrHandler(logging.Handler):
    """Writes each record as ``foonlogic: warning: message`` to the current stderr."""

    def emit(self, record: logging.LogRecord) -> None:
        try:
            print(f"foonlogic: {record.levelname.lower()}: {record.getMessage()}", file=sys.stderr)
        except Exception:  # noqa: BLE001 - logging must never raise
            self.handleError(record)


def _log_to_stderr() -> None:
    """Warnings of the library go to stderr as one prefixed line each, like errors."""
    logger = logging.getLogger("foonlogic")
    if not any(isinstance(h, _StderrHandler) for h in logger.handlers):
        logger.addHandler(_StderrHandler(logging.WARNING))


def _complete(parser: argparse.ArgumentParser) -> None:
    """Answer a shell's completion request (``foonlogic completion``) if this is one."""
    import os

    if "_ARGCOMPLETE" not in os.environ:
        return
    try:
        import argcomplete
    except ImportError:
        return
    argcomplete.autocomplete(parser)


OUTPUT_OPTIONS = {
    "output": "-o",
    "export": "--export",
    "json": "--json",
    "csv": "--csv",
    "plot": "--plot",
}
"""The options (by dest) that name a file to write; ``-`` writes it to standard output."""


def _stdout_outputs(args) -> list[str]:
    """The output options of ``args`` given as ``-``; a CommandError if two compete for stdout."""

    def given(value) -> list:
        return list(value) if isinstance(value, (list, tuple)) else [value]

    taken = [
        flag
        for dest, flag in OUTPUT_OPTIONS.items()
        for value in given(getattr(args, dest, None))
        if isinstance(value, (str, os.PathLike)) and is_stdout(value)
    ]
    if len(taken) > 1:
        raise CommandError(f"{' and '.join(taken)} all name standard output; give one")
    if taken and getattr(args, "json", None) is True:
        raise CommandError(f"{taken[0]} - and --json both write to standard output; give one")
    return taken


def main(argv: list[str] | None = None) -> int:
    """Run the command line; returns the exit status."""
    argv = list(sys.argv[1:] if argv is None else argv)
    _log_to_stderr()
    passthrough: list[str] = []
    if argv[:1] == ["prolog"] and "--" in argv:
        cut = argv.index("--")
        argv, passthrough = argv[:cut], argv[cut + 1 :]
    parser = build_parser()
    _complete(parser)
    args = parser.parse_args(argv)
    args.passthrough = passthrough
    set_quiet(bool(getattr(args, "quiet", False)))
    try:
        # SIGTERM and SIGHUP end a command as Ctrl-C does: files are finished or
        # removed, recordings closed, servers stopped (see foonlogic.serving)
        with signals_as_interrupt(), contextlib.ExitStack() as stack:
            if _stdout_outputs(args):
                stack.enter_context(reserve_stdout())  # the file owns stdout; messages: stderr
            return int(args.func(args) or 0)
    except (FoonError, CommandError) as exc:
        report_error(exc)
        return 1
    except Stopped as exc:
        print(f"stopped by {exc.name}", file=sys.stderr)
        return 128 + exc.signum
    except KeyboardInterrupt:
        print("foonlogic: interrupted", file=sys.stderr)
        return 130
    except BrokenPipeError:
        return 0
