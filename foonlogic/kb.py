"""The knowledge base: a universal FOON held in SWI-Prolog.

A :class:`KnowledgeBase` owns one Prolog store (see ``kb/core/store.pl``);
several can live in one process side by side.  Loading, merging,
statistics and enumeration all run in Prolog; this class turns the
answers into the values of :mod:`foonlogic.model`.

Examples
--------
>>> kb = KnowledgeBase()
>>> kb.load(EXAMPLES / "orange_juice_washing.txt")
4
>>> kb.load(EXAMPLES / "orange_juice_squeezing.txt")
4
>>> kb.stats(1)
Stats(level=1, object_nodes=9, motion_nodes=8, total_nodes=17, units=8)
>>> [u.motion for u in kb.units()][:3]
['pick-and-place', 'turn on', 'wash']
>>> kb.close()
"""

from __future__ import annotations

import itertools
import logging
import os
import re
import stat
from collections.abc import Iterable, Iterator
from pathlib import Path
from typing import TYPE_CHECKING

from .engine import get_engine
from .engine.base import Engine, NoSolution
from .errors import FoonError, FoonPathError, PrologError
from .load_report import FileLoad, LoadFailure, LoadReport, LoadWarning
from .model import Node, State, Stats, Unit

if TYPE_CHECKING:
    from .kitchen import Kitchen

__all__ = [
    "KnowledgeBase",
    "LoadReport",
    "LoadFailure",
    "LoadWarning",
    "FileLoad",
    "EXAMPLES",
    "default_kb_paths",
]

log = logging.getLogger(__name__)

EXAMPLES = Path(__file__).resolve().parents[1] / "kb" / "examples"
"""The folder of the example FOON files that ship with foonlogic."""

_counter = itertools.count(1)


def default_kb_paths() -> list[Path]:
    """The default knowledge base: every bundled example FOON file.

    The FOON files of ``kb/examples/`` and of ``kb/examples/weighted/``
    (the weighted FOONs of chapter 7), used by every command that is given
    no FOON path, and by ``foonlogic prolog`` and ``foonlogic run``.
    """
    return [EXAMPLES, EXAMPLES / "weighted"]


class KnowledgeBase:
    """A universal FOON in a Prolog store of its own.

    Parameters
    ----------
    paths : path-like or iterable of path-like, optional
        FOON files or folders to load right away (see :meth:`load`); one
        path alone may be given as it is.
    store : str, optional
        The Prolog store's name; a fresh unique one by default.
    engine : Engine, optional
        The Prolog bridge; the process's engine by default.
    strict : bool, optional
        Load ``paths`` strictly (see :meth:`load`).
    """

    generalized_from: KnowledgeBase | None = None
    """For a FOON-GEN (:func:`~foonlogic.generalize.generalize`): the FOON it was made from."""

    def __init__(
        self,
        paths: Iterable[os.PathLike | str] = (),
        *,
        store: str | None = None,
        engine: Engine | None = None,
        strict: bool = False,
    ):
        self.engine = engine or get_engine()
        self.store = store or f"foonlogic_kb_{os.getpid()}_{next(_counter)}"
        self._entry_warnings: list[LoadWarning] = []
        self.engine.call(self.store, "clear")
        if isinstance(paths, (str, os.PathLike)):
            paths = (paths,)
        for path in paths:
            self.load(path, strict=strict)

    # -- calling Prolog ----------------------------------------------------

    def call(self, name: str, **args):
        """Run py_api endpoint ``name`` in this KB's store and return its value."""
        return self.engine.call(self.store, name, args)

    def call_all(self, name: str, offset: int = 0, limit: int = -1, **args) -> list:
        """All (or a page of) the solutions of a nondeterministic endpoint."""
        return self.engine.call_all(self.store, name, args, offset, limit)

    # -- loading -----------------------------------------------------------

    def files(self, path: os.PathLike | str, *, strict: bool = False) -> list[str]:
        """The FOON files ``path`` stands for: itself, or a folder's FOON files sorted.

        A folder's FOON files are its ``*.txt`` files and its ``*.json``
        files that hold a unit list.  A ``*.txt`` or ``*.json`` entry that
        is not a regular file (a FIFO, a device, a broken or looping
        link) is left out with a warning (logged, and kept in
        :meth:`warnings`), or with ``strict`` raises :class:`FoonPathError`.

        Raises
        ------
        FoonPathError
            If ``path`` does not exist or is no file one can read (the
            message says why: a FIFO, a device, a symbolic-link loop, ...).
        """
        try:
            reply = self.call("files", path=str(path))
        except FoonPathError as exc:
            raise _precise_path_error(exc) from None
        for entry in reply["skipped"]:
            message = _special_file_text(entry["path"]) or str(entry["message"])
            if strict:
                raise FoonPathError(
                    str(entry["path"]),
                    f"cannot read {entry['path']}: {message.removeprefix('not read: ')}",
                )
            warning = LoadWarning(str(entry["path"]), None, message)
            if warning not in self._entry_warnings:
                self._entry_warnings.append(warning)
                log.warning("%s", warning)
        return list(reply["files"])

    def warnings(self) -> list[LoadWarning]:
        """What loading the files now in the KB warned about, file by file.

        Degenerate units skipped, files that look cut off, and folder
        entries that are not regular files; a file's warnings go when it
        is reloaded.
        """
        return list(self._entry_warnings) + [
            LoadWarning.from_json(d) for d in self.call("warnings")
        ]

    def load(
        self,
        path: os.PathLike | str,
        *,
        cache: os.PathLike | str | None = None,
        strict: bool = False,
    ) -> int:
        """Load a FOON file, or every FOON file of a folder, and merge it in.

        Each file is atomic: a file that fails adds nothing, and the files
        loaded before it stay.  Returns the number of new units.

        Loading is make-like: a file loaded before whose content is
        unchanged is skipped (0 new units, logged at INFO); one whose
        content changed replaces what it gave before (see
        :meth:`load_file_report`).

        A FOON file is FOON text (either dialect) or the JSON unit list
        of FOON course tools (a ``*.json`` file, or text starting with
        ``[``).  Degenerate units (no motion line, no output objects) are
        skipped with a warning naming the file, line and reason, as is a
        file that looks cut off; warnings are logged (``foonlogic``
        logger, WARNING) and kept (:meth:`warnings`).

        Parameters
        ----------
        path : path-like
            A FOON file or a folder of them.
        cache : path-like, optional
            A compiled cache file (see :meth:`load_cached`): when the KB is
            empty and the cache is valid for ``path``, the units come from
            it (about ten times faster than reading the text); otherwise
            ``path`` is read and, if the KB was empty, the cache is written.
        strict : bool, optional
            Make every warning an error (:class:`FoonSyntaxError`, or
            :class:`FoonPathError` for a folder entry).

        Raises
        ------
        FoonSyntaxError
            For a malformed file (with its path, line, text and reason).
        FoonPathError
            If ``path`` does not exist.
        """
        if cache is not None:
            before = len(self)
            self.load_cached([path], cache, strict=strict)
            return len(self) - before
        return sum(self.load_file(f, strict=strict) for f in self.files(path, strict=strict))

    def load_cached(
        self, paths: Iterable[os.PathLike | str], cache: os.PathLike | str, *, strict: bool = False
    ) -> str:
        """Load ``paths`` through the compiled cache file ``cache``.

        The cache (``kb/core/cache.pl``) holds the facts that loading ``paths``
        into an empty KB gives, keyed by the files' paths, sizes,
        modification times and content hashes (SHA-1), the code of the
        reader and the SWI-Prolog version.  It is used only when the KB is empty and the key still
        matches; otherwise the files are read (and the cache rewritten if
        the KB was empty).  A cache file that cannot be read counts as stale.

        Returns
        -------
        str
            ``"cache"`` if the units came from the cache, ``"sources"`` if
            the FOON files were read.

        Raises
        ------
        FoonSyntaxError
            For a malformed file (no cache is written then).
        FoonPathError
            If a path does not exist.
        """
        paths = list(paths)
        empty = len(self) == 0
        for p in paths:
            self.files(p, strict=strict)  # notes folder entries it cannot read
        reply = self.call(
            "load_cached",
            paths=[str(Path(p).absolute()) for p in paths],
            cache=str(Path(cache).absolute()),
            strict=bool(strict),
        )
        if empty:
            for warning in self.warnings():
                if warning not in self._entry_warnings:
                    log.warning("%s", warning)
        return str(reply["how"])

    def load_file(self, path: os.PathLike | str, *, strict: bool = False) -> int:
        """Load one FOON file atomically; return the number of new units."""
        return self.load_file_report(path, strict=strict).new_units

    def load_file_report(self, path: os.PathLike | str, *, strict: bool = False) -> FileLoad:
        """Load one FOON file atomically and say what it did.

        A file not loaded into this KB before is ``"loaded"``.  A file
        loaded before is ``"unchanged"`` when its content (SHA-1) is the
        same, and nothing happens; otherwise it is ``"reloaded"``: in one
        transaction its earlier contribution is replaced by what it holds
        now, units that only it held and no longer holds are retracted
        (``removed_units``), and units shared with other files keep the
        other files as sources.

        Raises
        ------
        FoonSyntaxError
            For a malformed file; the KB is as before (also on a reload).
        FoonPathError
            If ``path`` does not exist.

        Examples
        --------
        >>> kb = KnowledgeBase()
        >>> kb.load_file_report(EXAMPLES / "orange_juice_washing.txt").status
        'loaded'
        >>> kb.load_file_report(EXAMPLES / "orange_juice_washing.txt")  # doctest: +ELLIPSIS
        FileLoad(path='.../orange_juice_washing.txt', status='unchanged', new_units=0, ...)
        >>> kb.close()
        """
        try:
            reply = self.call("load_file", path=str(path), strict=bool(strict))
        except FoonPathError as exc:
            raise _precise_path_error(exc) from None
        warnings = tuple(LoadWarning.from_json(d) for d in reply.get("warnings") or ())
        load = FileLoad(
            str(reply["path"]),
            str(reply["status"]),
            int(reply["new_units"]),
            int(reply["removed_units"]),
            warnings,
        )
        if load.status != "unchanged":
            for warning in warnings:
                log.warning("%s", warning)
        if load.status == "unchanged":
            log.info("%s: unchanged since it was loaded, 0 new units", load.path)
        elif load.status == "reloaded":
            log.info(
                "%s: changed since it was loaded, reloaded: %d new units, %d removed",
                load.path,
                load.new_units,
                load.removed_units,
            )
        return load

    def load_many(
        self,
        paths: Iterable[os.PathLike | str],
        keep_going: bool = False,
        progress=None,
        *,
        strict: bool = False,
    ) -> LoadReport:
        """Load several files and folders, in order.

        With ``keep_going`` every bad file is recorded in the report's
        ``failures`` and the others load; without it the first error is
        raised.  ``progress``, if given, is called with each file's path
        after it is read.  ``strict`` as for :meth:`load`.
        """
        report = LoadReport()
        for path in paths:
            seen = len(self._entry_warnings)
            try:
                files = self.files(path, strict=strict)
            except FoonPathError as exc:
                if not keep_going:
                    raise
                report.failures.append(LoadFailure(str(path), exc))
                continue
            report.warnings.extend(self._entry_warnings[seen:])
            for f in files:
                try:
                    report.add(self.load_file_report(f, strict=strict))
                except FoonError as exc:
                    if not keep_going:
                        raise
                    report.failures.append(LoadFailure(f, exc))
                if progress is not None:
                    progress(f)
        return report

    def kitchen(
        self,
        items: Iterable,
        *,
        level: int = 3,
        robot: str | None = None,
        human: str | None = None,
        timeout: float | None = 10.0,
    ) -> Kitchen:
        """A kitchen prepared once for retrieval in this KB.

        The items (nodes, course-form objects, their JSON dicts or labels)
        are matched against the FOON at ``level``, and the FOON's graph for
        them is built for the ``robot`` and ``human`` profiles; the
        :class:`~foonlogic.kitchen.Kitchen` is then accepted wherever a
        list of kitchen items is, with the same answers, and each query
        pays for its own search only.  Its ``unmatched`` items stand for
        no FOON object.
        """
        from .kitchen import Kitchen

        return Kitchen(self, items, level=level, robot=robot, human=human, timeout=timeout)

    def clear(self) -> None:
        """Remove every unit: the KB is empty again."""
        self.call("clear")
        self._entry_warnings.clear()

    def close(self) -> None:
        """Drop the Prolog store; the KB cannot be used afterwards."""
        try:
            self.call("drop_store")
        except NoSolution:
            pass

    def __enter__(self) -> KnowledgeBase:
        return self

    def __exit__(self, *exc) -> None:
        self.close()

    # -- writing -----------------------------------------------------------

    def write(self, path: os.PathLike | str) -> None:
        """Write the universal FOON in the id dialect, atomically.

        ``path`` follows the rules of :mod:`foonlogic.output`: ``-`` is
        standard output, a regular file is replaced whole (keeping its mode
        and owner), a symbolic link's target is replaced, a device or FIFO
        is written directly.
        A path ending in ``.json`` gets the JSON unit list of FOON course
        tools instead (``[{"input_nodes", "motion_node", "output_nodes"}]``,
        objects in the course form), which reads back to the same units
        at all three levels.

        Raises
        ------
        FoonPathError
            If ``path`` cannot be written (nothing is left behind); an
            :class:`~foonlogic.output.OutputError` for a folder or a
            dangling symbolic link.
        """
        self._write("write_foon", path)

    def write_json(self, path: os.PathLike | str) -> None:
        """Write the JSON export (schema in ``docs/formats.md``), atomically.

        ``path`` follows the same rules as in :meth:`write`.

        Raises
        ------
        FoonPathError
            If ``path`` cannot be written (nothing is left behind).
        """
        self._write("write_json", path)

    def _write(self, endpoint: str, path: os.PathLike | str) -> None:
        from .output import output_target, stdout_stream

        target = output_target(path)
        if target.kind == "stdout":
            out = stdout_stream()
            out.write(self.call("foon_text" if endpoint == "write_foon" else "json_text"))
            out.flush()
            return
        absolute = Path(target.given).absolute()
        try:
            self.call(endpoint, path=str(absolute))
        except (FoonPathError, PrologError) as exc:
            if isinstance(exc, PrologError) and exc.type == "io_error":
                found = re.search(r"\(([^()]*)\)\s*$", str(exc))  # the system's reason
                reason = found.group(1) if found else "input/output error"
                raise FoonPathError(str(path), f"cannot write {path}: {reason}") from None
            if isinstance(exc, PrologError) and exc.type not in ("existence", "permission"):
                raise
            folder = (target.path or absolute).parent
            if not folder.is_dir():
                reason = f"no such folder {folder}"
            else:
                reason = f"its folder {folder} cannot be written to"
            raise FoonPathError(str(path), f"cannot write {path}: {reason}") from None

    # -- reading -----------------------------------------------------------

    def stats(self, level: int = 3) -> Stats:
        """Object nodes, motion nodes, total nodes and units at ``level``."""
        d = self.call("stats", level=_level(level))
        return Stats(d["level"], d["object_nodes"], d["motion_nodes"], d["total_nodes"], d["units"])

    def __len__(self) -> int:
        return int(self.call("unit_count"))

    def units(self, level: int = 3) -> list[Unit]:
        """The distinct units at ``level``, each represented by its first-loaded unit."""
        return [Unit.from_json(d) for d in self.call("units", level=_level(level))]

    def unit(self, unit_id: int) -> Unit:
        """The unit with id ``unit_id``.

        Raises
        ------
        KeyError
            If there is no such unit.
        """
        try:
            return Unit.from_json(self.call("unit", id=int(unit_id)))
        except NoSolution:
            raise KeyError(unit_id) from None

    def unit_classes(self, level: int) -> dict[int, int]:
        """Map every unit id to the id of its class representative at ``level``."""
        return {u: rep for u, rep in self.call("unit_classes", level=_level(level))}

    def objects(self, level: int = 3) -> list[Node]:
        """The distinct object nodes at ``level``, as nodes cut to that level."""
        out = []
        for d in self.call("objects", level=_level(level)):
            out.append(
                Node(
                    d["label"],
                    tuple(State.from_json(s) for s in d.get("states", ())),
                    tuple(d.get("ingredients", ())),
                )
            )
        return out

    def sources(self) -> list[dict]:
        """The files loaded: ``{"path", "units", "urls"}`` each, in load order."""
        return list(self.call("sources"))

    def iter_units(self, level: int = 3) -> Iterator[Unit]:
        """Yield the units at ``level`` (see :meth:`units`)."""
        yield from self.units(level)


_SPECIAL = (
    (stat.S_ISFIFO, "a FIFO (named pipe)"),
    (stat.S_ISCHR, "a character device"),
    (stat.S_ISBLK, "a block device"),
    (stat.S_ISSOCK, "a socket"),
)


def _special_file_text(path: str) -> str | None:
    """What ``path`` is when it is a FIFO, a device or a socket (None otherwise)."""
    try:
        mode = os.stat(path).st_mode
    except OSError:
        return None
    for test, what in _SPECIAL:
        if test(mode):
            return f"not read: it is {what}, not a regular file"
    return None


def _precise_path_error(exc: FoonPathError) -> FoonPathError:
    """``exc`` with the kind of special file named, when the file system says it."""
    text = _special_file_text(exc.path)
    if text is None:
        return exc
    return FoonPathError(exc.path, f"cannot read {exc.path}: {text.removeprefix('not read: ')}")


def _level(level: int) -> int:
    if level not in (1, 2, 3):
        raise ValueError(f"hierarchy level must be 1, 2 or 3, not {level!r}")
    return int(level)
