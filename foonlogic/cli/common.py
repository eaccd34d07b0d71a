"""Helpers shared by the command modules.

FOON paths and the compiled cache
---------------------------------
:func:`add_foon_option` gives a command ``--foon PATH...`` together with
``--cache DIR`` and ``--no-cache``; :func:`add_cache_options` gives the
last two alone (for commands whose FOON paths are positional).  The
cache is off unless ``--cache DIR`` is given or the environment variable
``FOONLOGIC_CACHE_DIR`` names a folder; ``--no-cache`` turns it off
again.  With a cache folder, loading goes through ``kb/cache.pl``: one
cache file per list of FOON paths, named by a hash of their absolute
paths, used when it is still valid (same files, sizes, times and
content) and rewritten otherwise.

The three options keep the choice on the parsed ``--foon`` value (a
:class:`FoonPaths`, a list of paths with a ``cache_dir``) and in
``args.cache_dir``, so :func:`open_kb` honours it for every command that
calls it with ``args.foon``, whatever the order of the options.
"""

from __future__ import annotations

import argparse
import hashlib
import json
import os
import sys
from pathlib import Path
from typing import Any, Iterable

from ..errors import FoonSyntaxError
from ..kb import KnowledgeBase, default_kb_paths
from .progress import file_progress

__all__ = ["CommandError", "report_error", "add_foon_option", "add_cache_options", "open_kb",
           "print_json", "foon_paths", "FoonPaths", "default_cache_dir", "cache_file",
           "ready_cache_dir", "CACHE_ENV"]

CACHE_ENV = "FOONLOGIC_CACHE_DIR"
"""The environment variable naming the default cache folder."""


class CommandError(Exception):
    """A user error found by a command itself (bad option values and such)."""


def report_error(exc: BaseException) -> None:
    """Print ``exc`` for a user: ``foonlogic: error: ...`` on stderr."""
    if isinstance(exc, FoonSyntaxError):
        print(f"foonlogic: error: {exc.path}:{exc.line}: {exc.reason}", file=sys.stderr)
        if exc.text.strip():                # an empty file has no line to show
            print(f"    {exc.text}", file=sys.stderr)
    else:
        print(f"foonlogic: error: {exc}", file=sys.stderr)


class FoonPaths(list):
    """The ``--foon`` paths as parsed, with the cache folder chosen for them.

    A list of strings (empty: the embedded examples) whose ``cache_dir`` is
    the cache folder (``None``: no cache).
    """

    def __init__(self, paths: Iterable[str] = (), cache_dir: Path | None = None):
        super().__init__(paths)
        self.cache_dir = cache_dir


def default_cache_dir() -> Path | None:
    """The cache folder used without ``--cache``/``--no-cache``: ``$FOONLOGIC_CACHE_DIR`` or none."""
    value = os.environ.get(CACHE_ENV, "").strip()
    return Path(value) if value else None


class _FoonAction(argparse.Action):
    def __call__(self, parser, namespace, values, option_string=None):
        setattr(namespace, self.dest, FoonPaths(values, getattr(namespace, "cache_dir", None)))


class _CacheAction(argparse.Action):
    def __call__(self, parser, namespace, values, option_string=None):
        cache_dir = Path(values) if isinstance(values, str) else None     # --no-cache: []
        namespace.cache_dir = cache_dir
        foon = getattr(namespace, "foon", None)
        if isinstance(foon, FoonPaths):
            namespace.foon = FoonPaths(foon, cache_dir)


def add_cache_options(parser: argparse.ArgumentParser) -> None:
    """Add ``--cache DIR`` and ``--no-cache`` (result in ``args.cache_dir``)."""
    group = parser.add_mutually_exclusive_group()
    group.add_argument("--cache", metavar="DIR", action=_CacheAction, dest="cache_dir",
                       default=default_cache_dir(),
                       help="load through a compiled cache kept in DIR (made if missing): a "
                            "valid cache reloads a large FOON about ten times faster; stale "
                            "caches are rewritten (default: $" + CACHE_ENV + ", else no cache)")
    group.add_argument("--no-cache", nargs=0, action=_CacheAction, dest="cache_dir",
                       help="read the FOON text even if $" + CACHE_ENV + " names a cache folder")


def add_foon_option(parser: argparse.ArgumentParser) -> None:
    """Add ``--foon PATH...`` (default: the embedded example FOONs) and the cache options."""
    parser.add_argument("--foon", nargs="+", metavar="PATH", action=_FoonAction,
                        default=FoonPaths((), default_cache_dir()),
                        help="FOON files or folders (a folder means its *.txt files); "
                             "default: the embedded examples in kb/examples/")
    add_cache_options(parser)


def foon_paths(values: Iterable[str] | None) -> list[Path]:
    """The FOON paths a command works on (the embedded examples by default)."""
    return [Path(v) for v in values] if values else default_kb_paths()


def cache_file(cache_dir: Path, paths: Iterable[Path]) -> Path:
    """The cache file in ``cache_dir`` for the list of FOON ``paths`` (made of their absolute paths)."""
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


def open_kb(paths: Iterable[str] | None, cache_dir: Path | None | str = "args") -> KnowledgeBase:
    """A knowledge base loaded from ``paths`` (or the embedded examples).

    ``cache_dir`` is the compiled cache folder; by default the one chosen on
    the command line for ``paths`` (a :class:`FoonPaths`), else
    ``$FOONLOGIC_CACHE_DIR``; ``None`` reads the text.
    """
    if cache_dir == "args":
        cache_dir = paths.cache_dir if isinstance(paths, FoonPaths) else default_cache_dir()
    paths = foon_paths(paths)
    kb = KnowledgeBase()
    if cache_dir is not None:
        kb.load_cached(paths, cache_file(ready_cache_dir(Path(cache_dir)), paths))
    else:
        files = [Path(f) for p in paths for f in kb.files(p)]
        kb.load_many(files, progress=file_progress(len(files)))
    return kb


def print_json(value: Any) -> None:
    """Print ``value`` as indented JSON on stdout."""
    json.dump(value, sys.stdout, indent=2, ensure_ascii=False)
    sys.stdout.write("\n")
