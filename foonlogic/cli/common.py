"""Helpers shared by the command modules.

FOON paths and the compiled cache
---------------------------------
:func:`add_foon_option` gives a command ``--foon PATH...`` together with
``--cache DIR`` and ``--no-cache``; :func:`add_cache_options` gives the
last two alone (for commands whose FOON paths are positional).  The
cache is off unless ``--cache DIR`` is given or the environment variable
``FOONLOGIC_CACHE_DIR`` names a folder; ``--no-cache`` turns it off
again.  With a cache folder, loading goes through ``kb/core/cache.pl``: one
cache file per list of FOON paths, named by a hash of their absolute
paths, used when it is still valid (same files, sizes, times and
content) and rewritten otherwise.  The choice is ``args.cache_dir``,
which commands pass to :func:`open_kb` with their paths.

Warnings and ``--strict``
-------------------------
:func:`add_cache_options` (and so :func:`add_foon_option`) gives
``--strict`` (``args.strict``), which turns the warnings about a
command's input into errors: what loading would otherwise warn about and
go past -- a degenerate unit (no motion line, no output objects), a file
that looks cut off, a folder entry that is not a regular file -- and
kitchen items that match no FOON object (:func:`check_kitchen`).  Without
it each is one line ``foonlogic: warning: FILE:LINE: ...`` on stderr and
the work goes on.  Commands pass ``args.strict`` to :func:`open_kb`.
"""

from __future__ import annotations

import argparse
import hashlib
import json
import os
import sys
from collections.abc import Iterable
from pathlib import Path
from typing import Any

from ..errors import FoonSyntaxError, QueryLimitError
from ..kb import KnowledgeBase, default_kb_paths
from ..objects_io import ObjectsFile
from .progress import LoadProgress

__all__ = [
    "EXIT_NO_TREE",
    "goals_json",
    "percent",
    "add_unlimited_option",
    "CommandError",
    "report_error",
    "add_foon_option",
    "add_cache_options",
    "add_strict_option",
    "open_kb",
    "print_json",
    "foon_paths",
    "add_foon_paths",
    "given_paths",
    "default_cache_dir",
    "cache_file",
    "ready_cache_dir",
    "load_cached",
    "load_files",
    "check_kitchen",
    "warn_deprecated",
    "add_deprecated_alias",
    "GOAL_HELP",
    "CACHE_ENV",
    "MAX_WARNINGS",
    "DEFAULT_KB_HELP",
]

EXIT_NO_TREE = 2
"""Exit status of a command when some goal has no task tree (1 is for errors)."""


def add_unlimited_option(p) -> None:
    """``--unlimited LABEL`` (repeatable): kitchen items of that label never run out."""
    p.add_argument(
        "--unlimited",
        action="append",
        default=[],
        metavar="LABEL",
        help="kitchen items of this label never run out (faucet water, salt in a "
        "shaker); repeat for several (default: none, besides items marked "
        '"unlimited": true; see docs/semantics.md)',
    )


def percent(p: float) -> str:
    """A probability as the commands print it: ``80.75%``."""
    return f"{100 * p:.4g}%"


def goals_json(
    answers: list[dict], is_list: bool, unmatched_kitchen: list[dict] | None = None
) -> dict:
    """The top level of ``retrieve``/``plan --json``: one goal's object, or ``{"goals": [...]}``.

    Always an object (docs/cli.md): a goal file holding a list gives one
    entry per goal under ``"goals"``, in order.  ``unmatched_kitchen`` (the
    kitchen items that match no FOON object, :func:`.common.check_kitchen`)
    is said once, at the top level, as it is about the one kitchen of all
    the goals.
    """
    out = {"goals": answers} if is_list else dict(answers[0])
    if unmatched_kitchen is not None:
        out["unmatched_kitchen"] = unmatched_kitchen
    return out


DEFAULT_KB_HELP = (
    "default: the bundled examples, every FOON file of kb/examples/ and "
    "kb/examples/weighted/ (the same knowledge base for every command)"
)
"""How every ``--help`` states the default knowledge base."""

GOAL_HELP = (
    "the object to make: a JSON or FOON-text file, the same inline, or a bare label "
    "such as 'fork'; a goal given by its label alone stands for the one FOON object "
    "of that label (at --level 1, for any of them); when the FOON has several, the "
    'error lists them: give the states, e.g. \'{"label": "potato", '
    '"states": ["mashed"]}\''
)
"""The help of ``--goal``, the same for every command that takes one (:mod:`foonlogic.inputs`)."""

MAX_WARNINGS = 20
"""The most unmatched kitchen items warned about one by one (then one line for the rest)."""

CACHE_ENV = "FOONLOGIC_CACHE_DIR"
"""The environment variable naming the default cache folder."""


class CommandError(Exception):
    """A user error found by a command itself (bad option values and such)."""


def report_error(exc: BaseException) -> None:
    """Print ``exc`` for a user: ``foonlogic: error: ...`` on stderr."""
    if isinstance(exc, FoonSyntaxError):
        print(f"foonlogic: error: {exc.path}:{exc.line}: {exc.reason}", file=sys.stderr)
        if exc.text.strip():  # an empty file has no line to show
            print(f"    {exc.text}", file=sys.stderr)
    elif isinstance(exc, QueryLimitError) and exc.limit == "time":
        print(f"foonlogic: error: {exc}; give more time with --timeout SECONDS", file=sys.stderr)
    else:
        print(f"foonlogic: error: {exc}", file=sys.stderr)


def warn_deprecated(old: str, new: str) -> None:
    """Say on stderr that ``old`` still works in this release only; ``new`` replaces it."""
    print(
        f"foonlogic: warning: {old} is deprecated and goes away in the next release; use {new}",
        file=sys.stderr,
    )


class _DeprecatedStore(argparse.Action):
    """Stores like ``store`` (or ``store_const``) and warns that the option is deprecated."""

    def __init__(
        self, option_strings, dest, replacement: str = "", const=None, nargs=None, **kwargs
    ):
        self.replacement = replacement
        if const is not None:
            nargs = 0
        super().__init__(option_strings, dest, nargs=nargs, const=const, **kwargs)

    def __call__(self, parser, namespace, values, option_string=None):
        warn_deprecated(option_string, self.replacement)
        setattr(namespace, self.dest, self.const if self.nargs == 0 else values)


def add_deprecated_alias(parser, flag: str, dest: str, replacement: str, **kwargs) -> None:
    """Keep the old option ``flag`` working into ``dest`` for one release, hidden from --help.

    Giving it prints one warning naming ``replacement``.
    """
    parser.add_argument(
        flag,
        dest=dest,
        action=_DeprecatedStore,
        replacement=replacement,
        help=argparse.SUPPRESS,
        default=argparse.SUPPRESS,
        **kwargs,
    )


def default_cache_dir() -> Path | None:
    """The cache folder without ``--cache``/``--no-cache``: ``$FOONLOGIC_CACHE_DIR`` or none."""
    value = os.environ.get(CACHE_ENV, "").strip()
    return Path(value) if value else None


def add_strict_option(parser: argparse.ArgumentParser) -> None:
    """Add ``--strict`` (result in ``args.strict``): loading warnings become errors."""
    parser.add_argument(
        "--strict",
        action="store_true",
        dest="strict",
        help="treat warnings about the input as errors (exit status 1): what "
        "loading would warn about and go past (a unit without a motion line "
        "or without outputs, a file cut off, a folder entry that is not a "
        "regular file), and kitchen items that match no FOON object",
    )


def add_cache_options(parser: argparse.ArgumentParser) -> None:
    """The loading options: ``--cache DIR``, ``--no-cache`` (``args.cache_dir``), ``--strict``."""
    group = parser.add_mutually_exclusive_group()
    group.add_argument(
        "--cache",
        metavar="DIR",
        type=Path,
        dest="cache_dir",
        default=default_cache_dir(),
        help="load through a compiled cache kept in DIR (made if missing): a "
        "valid cache reloads a large FOON about ten times faster; stale "
        "caches are rewritten (default: $" + CACHE_ENV + ", else no cache)",
    )
    group.add_argument(
        "--no-cache",
        action="store_const",
        const=None,
        dest="cache_dir",
        help="read the FOON text even if $" + CACHE_ENV + " names a cache folder",
    )
    add_strict_option(parser)


def add_foon_paths(parser: argparse.ArgumentParser, *, required: bool = False) -> None:
    """Add FOON paths as ``PATH...`` arguments and as ``--foon PATH...``, and the cache options.

    For commands whose only input is FOON files (stats, merge, prolog,
    expand, generalize, experiment): the paths may be given positionally,
    and ``--foon`` works too, as on every command that reads FOON files.
    :func:`given_paths` joins the two.
    """
    parser.add_argument(
        "paths",
        nargs="*",
        metavar="PATH",
        help="FOON files or folders (text or the JSON unit list; a folder means "
        "its *.txt and *.json FOON files); " + ("at least one" if required else DEFAULT_KB_HELP),
    )
    parser.add_argument(
        "--foon",
        nargs="+",
        metavar="PATH",
        default=None,
        help="more FOON files or folders, the same as PATH arguments (every "
        "command that reads FOON files takes --foon; default: none more)",
    )
    add_cache_options(parser)


def given_paths(args: argparse.Namespace) -> list[str] | None:
    """The FOON paths of ``args``: its PATH arguments, then its ``--foon`` ones; None if neither."""
    paths = list(getattr(args, "paths", None) or []) + list(getattr(args, "foon", None) or [])
    return paths or None


def add_foon_option(parser: argparse.ArgumentParser) -> None:
    """Add ``--foon PATH...`` (default: the default knowledge base) and the cache options."""
    parser.add_argument(
        "--foon",
        nargs="+",
        metavar="PATH",
        default=None,
        help="FOON files or folders (text or the JSON unit list; a folder means "
        "its *.txt and *.json FOON files); " + DEFAULT_KB_HELP,
    )
    add_cache_options(parser)


def foon_paths(values: Iterable[str] | None) -> list[Path]:
    """The FOON paths a command works on (the default knowledge base: :data:`DEFAULT_KB_HELP`)."""
    return [Path(v) for v in values] if values else default_kb_paths()


def cache_file(cache_dir: Path, paths: Iterable[Path]) -> Path:
    """The cache file in ``cache_dir`` for the FOON ``paths`` (named from their absolute paths)."""
    key = "\n".join(str(Path(p).absolute()) for p in paths)
    return Path(cache_dir) / f"foon-{hashlib.sha1(key.encode()).hexdigest()[:16]}.cache"


def ready_cache_dir(cache_dir: Path) -> Path:
    """``cache_dir``, made if missing.

    Raises
    ------
    CommandError
        If it cannot be made or written to.
    """
    if Path(cache_dir).exists() and not Path(cache_dir).is_dir():
        raise CommandError(f"cannot use the cache folder {cache_dir}: not a folder")
    try:
        Path(cache_dir).mkdir(parents=True, exist_ok=True)
    except OSError as exc:
        raise CommandError(f"cannot use the cache folder {cache_dir}: {exc.strerror}") from None
    if not os.access(cache_dir, os.W_OK):
        raise CommandError(f"cannot use the cache folder {cache_dir}: not writable")
    return Path(cache_dir)


def load_cached(
    kb: KnowledgeBase, paths: list[Path], cache_dir: Path, strict: bool = False
) -> None:
    """Load ``paths`` into the empty ``kb`` through the cache file for them in ``cache_dir``."""
    kb.load_cached(paths, cache_file(ready_cache_dir(Path(cache_dir)), paths), strict=strict)


def open_kb(
    paths: Iterable[str] | None, cache_dir: Path | None = None, strict: bool = False
) -> KnowledgeBase:
    """A knowledge base loaded from ``paths`` (or the default one: every bundled example).

    ``cache_dir`` is the compiled cache folder (``args.cache_dir``);
    ``None`` reads the text.  ``strict`` is ``args.strict``.
    """
    found = foon_paths(paths)
    kb = KnowledgeBase()
    if cache_dir is not None:
        load_cached(kb, found, cache_dir, strict)
    else:
        load_files(kb, [Path(f) for p in found for f in kb.files(p, strict=strict)], strict=strict)
    return kb


def load_files(
    kb: KnowledgeBase, files: list[Path], keep_going: bool = False, strict: bool = False
):
    """``kb.load_many(files)`` with the loading bar (bytes read; see :mod:`.progress`)."""
    with LoadProgress(files) as bar:
        return kb.load_many(files, keep_going=keep_going, progress=bar.step, strict=strict)


def print_json(value: Any) -> None:
    """Print ``value`` as indented JSON on stdout."""
    json.dump(value, sys.stdout, indent=2, ensure_ascii=False)
    sys.stdout.write("\n")


def check_kitchen(args: argparse.Namespace, kb: KnowledgeBase, kitchen: ObjectsFile) -> list[dict]:
    """Warn about the kitchen items that match no FOON object; with ``--strict``, refuse them.

    Each is one line on stderr, ``foonlogic: warning: KITCHEN: item N:
    'mashr' matches no FOON object (nearest: masher, ...)`` (at most
    :data:`MAX_WARNINGS`, then one line for the rest).

    Returns
    -------
    list of dict
        The unmatched items as ``--json`` outputs list them
        (``"unmatched_kitchen"``): ``{"item", "label", "nearest"}``.

    Raises
    ------
    CommandError
        With ``--strict``, if any item matches no FOON object.
    """
    from ..inputs import unmatched_kitchen

    unmatched = unmatched_kitchen(kb, kitchen.items)
    strict = bool(getattr(args, "strict", False))
    if strict and len(unmatched) == 1:
        raise CommandError(f"{unmatched[0].message(kitchen.name)} (an error with --strict)")
    kind = "error" if strict else "warning"
    for u in unmatched[:MAX_WARNINGS]:
        print(f"foonlogic: {kind}: {u.message(kitchen.name)}", file=sys.stderr)
    if len(unmatched) > MAX_WARNINGS:
        more = len(unmatched) - MAX_WARNINGS
        print(
            f"foonlogic: {kind}: {kitchen.name}: {more} more item(s) match no FOON object"
            + ("" if strict else " (all listed in --json output as unmatched_kitchen)"),
            file=sys.stderr,
        )
    if strict and unmatched:
        raise CommandError(
            f"{kitchen.name}: {len(unmatched)} item(s) match no FOON object "
            "(--strict; without it they are warnings)"
        )
    return [u.to_json() for u in unmatched]
