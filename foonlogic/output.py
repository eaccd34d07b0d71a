"""Writing output files safely: the one rule every foonlogic writer follows.

``merge -o``, ``generalize -o``, plots, CSV tables, caches and run
recordings all decide where and how to write with :func:`output_target`
and (except recordings, which rerun writes itself) write with
:func:`open_output`.  The Prolog writers follow the same rule in
``kb/core/output.pl``; ``docs/outputs.md`` states it for users:

- ``-`` is standard output (so are ``/dev/stdout`` and ``/dev/fd/1``,
  written through ``sys.stdout`` too);
- a regular file, or a new file in an existing folder, is written to a
  temporary file ``.NAME.PID.tmp`` beside it and renamed over it when
  complete: it appears whole or not at all, and an existing file keeps
  its permission bits and (where allowed) its owner and group;
- a symbolic link is followed: the file it points to is replaced, the
  link stays;
- a device, a FIFO, ``/dev/stdout`` (and any ``/dev/fd/N`` or
  ``/proc/self/fd/N``, whatever the descriptor is open on) is opened and
  written directly (renaming over it would replace the device node, the
  pipe or the file the shell opened);
- a folder, a dangling symbolic link or a socket is refused with a
  :class:`OutputError`;
- before writing, stale temporary files of the same name (same folder,
  a PID that no longer runs, left by a killed process) are removed; the
  temporary file is removed when writing fails or is interrupted
  (Ctrl-C, or SIGTERM/SIGHUP under :func:`foonlogic.serving.signals_as_interrupt`).

Examples
--------
>>> import tempfile, pathlib
>>> folder = pathlib.Path(tempfile.mkdtemp())
>>> with open_output(folder / "out.txt") as f:
...     _ = f.write("hello\\n")
>>> (folder / "out.txt").read_text(), sorted(p.name for p in folder.iterdir())
('hello\\n', ['out.txt'])
>>> output_target(folder).kind
Traceback (most recent call last):
...
foonlogic.output.OutputError: cannot write .../...: it is a folder
"""

from __future__ import annotations

import contextlib
import errno
import os
import re
import stat
import sys
from collections.abc import Iterator
from dataclasses import dataclass
from pathlib import Path
from typing import IO, TextIO

from .errors import FoonPathError

__all__ = [
    "STDOUT_NAMES",
    "OutputError",
    "OutputTarget",
    "output_target",
    "open_output",
    "temp_path",
    "clean_stale_temps",
    "is_stdout",
    "stdout_stream",
    "reserve_stdout",
]


class OutputError(FoonPathError):
    """A path cannot be written (a folder, a dangling link, no such folder, ...)."""

    def __init__(self, path: str, reason: str):
        super().__init__(path, f"cannot write {path}: {reason}")
        self.reason = reason


@dataclass(frozen=True)
class OutputTarget:
    """How a path is written.

    Attributes
    ----------
    kind : str
        ``stdout`` (the path is ``-`` or ``/dev/stdout``), ``direct`` (a device or FIFO,
        opened and written in place), ``replace`` (an existing regular
        file, replaced through a temporary file) or ``new`` (no file yet:
        written through a temporary file too).
    path : Path or None
        What is written: the path with symbolic links followed (None for
        ``stdout``).
    given : str
        The path as given.
    """

    kind: str
    path: Path | None
    given: str

    @property
    def atomic(self) -> bool:
        """Whether the file appears whole or not at all (``replace`` and ``new``)."""
        return self.kind in ("replace", "new")


STDOUT_NAMES = ("-", "/dev/stdout", "/dev/fd/1", "/proc/self/fd/1")
"""The paths that mean this process's standard output: written through ``sys.stdout``."""


def is_stdout(path: os.PathLike | str | None) -> bool:
    """Whether ``path`` means standard output (``-``, ``/dev/stdout``, ``/dev/fd/1``).

    Writing those through ``sys.stdout`` (rather than opening the path
    again) keeps what the shell redirected: ``> file`` is appended to in
    order, not truncated and overwritten by a second open.
    """
    return path is not None and os.fspath(path) in STDOUT_NAMES


_WRITE_ERRORS = {errno.ENOSPC, errno.EIO, errno.EDQUOT, errno.EFBIG, errno.EROFS}
"""Errors of writing itself (a full disk or device), reported as :class:`OutputError`."""

_reserved: list[TextIO] = []


def stdout_stream() -> TextIO:
    """The stream that ``-`` writes to: ``sys.stdout``, or the one :func:`reserve_stdout` kept."""
    return _reserved[-1] if _reserved else sys.stdout


@contextlib.contextmanager
def reserve_stdout() -> Iterator[TextIO]:
    """Keep standard output for a file written to ``-``; ``print`` goes to stderr meanwhile.

    A command that writes its result file to ``-`` uses this so that its
    messages (``wrote ...``, tables, progress) cannot mix with the file.
    """
    _reserved.append(sys.stdout)
    saved, sys.stdout = sys.stdout, sys.stderr
    try:
        yield _reserved[-1]
    finally:
        sys.stdout = saved
        _reserved.pop()


def output_target(path: os.PathLike | str) -> OutputTarget:
    """Decide how ``path`` is written (see the module's rules).

    Raises
    ------
    OutputError
        For a folder, a dangling symbolic link (or a loop), a socket, or a
        path whose folder does not exist.
    """
    given = os.fspath(path)
    if is_stdout(given):
        return OutputTarget("stdout", None, given)
    p = Path(given)
    if _is_descriptor(p):
        return OutputTarget("direct", p, given)
    try:
        st = os.stat(p)  # follows links, /dev/stdout's /proc magic too
    except FileNotFoundError:
        if p.is_symlink():
            raise OutputError(
                given, f"it is a symbolic link to nothing ({os.readlink(given)})"
            ) from None
        if not p.parent.is_dir():
            raise OutputError(given, f"no such folder {p.parent}") from None
        return OutputTarget("new", p, given)
    except OSError as exc:
        if p.is_symlink():
            raise OutputError(
                given, f"it is a symbolic link that cannot be followed ({exc.strerror or exc})"
            ) from None
        raise OutputError(given, exc.strerror or str(exc)) from None
    if stat.S_ISREG(st.st_mode) and p.is_symlink():
        p = Path(os.path.realpath(p))  # replace the file the link points to, not the link
    if stat.S_ISDIR(st.st_mode):
        raise OutputError(given, "it is a folder")
    if stat.S_ISREG(st.st_mode):
        return OutputTarget("replace", p, given)
    if stat.S_ISSOCK(st.st_mode):
        raise OutputError(given, "it is a socket")
    return OutputTarget("direct", p, given)  # character or block device, FIFO


_DESCRIPTOR = re.compile(r"^/(?:dev/(?:stdout|stderr|fd/\d+)|proc/(?:self|\d+)/fd/\d+)$")


def _is_descriptor(path: Path) -> bool:
    """Whether ``path`` is, or links to, an open descriptor (``/dev/stdout``, ``/proc/self/fd/1``).

    Such a path names whatever the descriptor is open on (a terminal, a
    pipe, a file the shell opened with ``>``): it is written in place,
    never renamed over, whatever the descriptor points to.
    """
    p = str(path.absolute())
    for _ in range(40):  # as the kernel's limit of links followed
        if _DESCRIPTOR.match(p):
            return True
        try:
            link = os.readlink(p)
        except OSError:
            return False
        p = os.path.normpath(os.path.join(os.path.dirname(p), link))
    return False


def temp_path(path: os.PathLike | str, pid: int | None = None) -> Path:
    """The temporary file ``.NAME.PID.tmp`` beside ``path`` used while writing it."""
    p = Path(path)
    return p.with_name(f".{p.name}.{os.getpid() if pid is None else pid}.tmp")


def _running(pid: int) -> bool:
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    except (PermissionError, OverflowError, ValueError):
        return pid > 0
    return True


def clean_stale_temps(path: os.PathLike | str) -> list[Path]:
    """Remove the temporary files of ``path`` left by processes that no longer run.

    Only files named ``.NAME.PID.tmp`` (NAME the base name of ``path``) in
    its folder are considered; those of running processes, this one
    included, are kept.  Returns the files removed.
    """
    p = Path(path)
    prefix = f".{p.name}."
    removed: list[Path] = []
    try:
        entries = list(os.scandir(p.parent))
    except OSError:
        return removed
    for entry in entries:
        name = entry.name
        if not (name.startswith(prefix) and name.endswith(".tmp")):
            continue
        digits = name[len(prefix) : -len(".tmp")]
        if not digits.isdigit() or not digits.isascii():
            continue
        pid = int(digits)
        if pid == os.getpid() or _running(pid):
            continue
        try:
            os.unlink(entry.path)
            removed.append(Path(entry.path))
        except OSError:
            pass
    return removed


def _keep_mode_and_owner(original: os.stat_result, tmp: Path) -> None:
    os.chmod(tmp, stat.S_IMODE(original.st_mode))
    if hasattr(os, "chown"):
        try:
            os.chown(tmp, original.st_uid, original.st_gid)
        except PermissionError:  # only root may give a file away; the group may still fit
            with contextlib.suppress(OSError):
                os.chown(tmp, -1, original.st_gid)
        except OSError:
            pass


@contextlib.contextmanager
def open_output(
    path: os.PathLike | str,
    mode: str = "w",
    *,
    encoding: str | None = "utf-8",
    newline: str | None = None,
) -> Iterator[IO]:
    """Open ``path`` to write, following the module's rules; a ``with`` block.

    Parameters
    ----------
    path : path-like
        Where to write; ``-`` is standard output.
    mode : str
        ``"w"`` (text) or ``"wb"`` (bytes).
    encoding, newline : str, optional
        As :func:`open` (text mode only).

    Yields
    ------
    file object
        Written to ``path`` (a temporary file beside it for regular files,
        renamed over it when the block ends without an exception; removed
        when it ends with one).  For ``-``, ``sys.stdout`` (or its binary
        buffer), flushed at the end and left open.

    Raises
    ------
    OutputError
        If ``path`` cannot be written (see :func:`output_target`).
    """
    if mode not in ("w", "wb"):
        raise ValueError(f"mode must be 'w' or 'wb', not {mode!r}")
    binary = mode == "wb"
    if binary:
        encoding = newline = None
    target = output_target(path)
    if target.kind == "stdout":
        stream = stdout_stream().buffer if binary else stdout_stream()
        yield stream
        stream.flush()
        return
    assert target.path is not None
    if target.kind == "direct":
        try:
            f = open(target.path, mode, encoding=encoding, newline=newline)
        except OSError as exc:
            raise OutputError(target.given, exc.strerror or str(exc)) from None
        try:
            with f:
                yield f
        except OSError as exc:
            if exc.errno not in _WRITE_ERRORS:
                raise
            raise OutputError(target.given, exc.strerror or str(exc)) from None
        return
    original = target.path.stat() if target.kind == "replace" else None
    clean_stale_temps(target.path)
    tmp = temp_path(target.path)
    try:
        with contextlib.suppress(FileNotFoundError):
            tmp.unlink()  # ours, from an earlier write that was cut short
        fd = os.open(tmp, os.O_WRONLY | os.O_CREAT | os.O_EXCL, 0o666)
    except OSError as exc:
        raise OutputError(target.given, exc.strerror or str(exc)) from None
    try:
        with open(fd, mode, encoding=encoding, newline=newline) as f:
            yield f
            f.flush()
            os.fsync(f.fileno())
        if original is not None:
            _keep_mode_and_owner(original, tmp)
        os.replace(tmp, target.path)
    except BaseException as exc:
        with contextlib.suppress(OSError):
            tmp.unlink()
        if isinstance(exc, OSError) and exc.errno in _WRITE_ERRORS:
            raise OutputError(target.given, exc.strerror or str(exc)) from None
        raise
