"""The files of run recordings: new names under ``logs/``, claimed paths, the format's mark.

A recording never overwrites a file: :func:`new_log_path` reserves a
fresh ``<folder>/<goal>-<UTC timestamp>.rrd`` and :func:`claim_log_path`
creates a path given by the user exclusively (a device or FIFO is
written directly).  :func:`check_recording_file` refuses, from its first
bytes, a file that is not a recording of the rerun format this SDK reads
(:data:`RRD_MAGIC`); :func:`foonlogic.recordings.read_recording` reads
one back.

Examples
--------
>>> import tempfile, pathlib
>>> folder = pathlib.Path(tempfile.mkdtemp())
>>> new_log_path("orange juice / fresh?", folder).name.startswith("orange_juice_fresh-")
True
>>> check_recording_file(folder / "none.rrd")
Traceback (most recent call last):
...
foonlogic.log_files.RecordingError: no such recording: .../none.rrd
"""

from __future__ import annotations

import os
import re
from datetime import datetime, timezone
from pathlib import Path

from .errors import FoonError, FoonPathError
from .model import Node

__all__ = [
    "RecordingError",
    "RecordingExistsError",
    "RRD_MAGIC",
    "check_recording_file",
    "claim_log_path",
    "new_log_path",
]

RRD_MAGIC = b"RRF2"
"""The first bytes of a recording file of the rerun format this SDK reads."""


class RecordingError(FoonError):
    """A file is not a readable foonlogic run recording."""


class RecordingExistsError(RecordingError):
    """A recording would overwrite a file (recordings never do)."""


def check_recording_file(path: os.PathLike | str) -> None:
    """Refuse, in one line, a file that is not a recording this rerun can read.

    Only the first bytes are read (a recording of the current format starts
    with :data:`RRD_MAGIC`); :func:`foonlogic.recordings.read_recording` reads it all.

    Raises
    ------
    RecordingError
        If there is no such file or it is not such a recording.
    """
    path = Path(path)
    if not path.is_file():
        raise RecordingError(f"no such recording: {path}")
    try:
        with open(path, "rb") as f:
            head = f.read(len(RRD_MAGIC))
    except OSError as exc:
        raise RecordingError(f"cannot read {path} ({exc.strerror or exc})") from None
    if head == RRD_MAGIC:
        return
    if head in (b"RRF0", b"RRF1"):
        raise RecordingError(
            f"{path}: a recording of an older rerun format, which this rerun cannot open"
        )
    what = "an empty file" if not head else "not a rerun recording (.rrd)"
    raise RecordingError(f"{path}: {what}")


_UNSAFE = re.compile(r"[^A-Za-z0-9._-]+")


def claim_log_path(path: os.PathLike | str) -> tuple[Path, bool]:
    """Claim ``path`` for a new recording; return it and whether it was created.

    A new file is created empty and exclusively (``O_EXCL``): of two runs
    given the same path, one gets it and the other a
    :class:`RecordingExistsError`, never both.  An existing file (or a
    link to one) is refused, as recordings never overwrite.  A device or
    FIFO (``/dev/null``, a pipe to ``rerun -``) is written directly and
    not created (the second value is False).

    Raises
    ------
    RecordingExistsError
        If a file is there already.
    FoonPathError
        If ``path`` is a folder, a dangling symbolic link, a socket, or
        its folder does not exist (an :class:`~foonlogic.output.OutputError`).
    """
    from .output import output_target

    target = output_target(path)
    if target.kind == "stdout":
        raise FoonPathError(
            str(path),
            "a recording to standard output is written by the run "
            "itself (foonlogic execute --stdout)",
        )
    if target.kind == "direct":
        return Path(path), False
    exists = RecordingExistsError(
        f"{path} exists; a recording never overwrites a file (give another --log path)"
    )
    if target.kind == "replace":
        raise exists
    try:
        os.close(os.open(path, os.O_WRONLY | os.O_CREAT | os.O_EXCL, 0o666))
    except FileExistsError:
        raise exists from None
    except OSError as exc:
        raise FoonPathError(str(path), f"cannot write {path}: {exc.strerror or exc}") from None
    return Path(path), True


def new_log_path(
    goal: Node | str, folder: os.PathLike | str = "logs", *, now: datetime | None = None
) -> Path:
    """A fresh path ``<folder>/<goal>-<UTC timestamp>.rrd``, reserved on disk.

    The file is created empty (exclusively, so two runs never share one);
    when the name is taken a counter is appended.  The folder is created
    if needed.

    Parameters
    ----------
    goal : Node or str
        The goal; its label names the file (unsafe characters become ``_``).
    folder : path-like
        Where recordings go (``logs`` by default).
    now : datetime, optional
        The time to stamp (the current UTC time by default).
    """
    label = goal.label if isinstance(goal, Node) else str(goal)
    slug = _UNSAFE.sub("_", label).strip("_") or "goal"
    stamp = (now or datetime.now(timezone.utc)).astimezone(timezone.utc).strftime("%Y%m%dT%H%M%SZ")
    folder = Path(folder)
    folder.mkdir(parents=True, exist_ok=True)
    n = 1
    while True:
        name = f"{slug}-{stamp}.rrd" if n == 1 else f"{slug}-{stamp}-{n}.rrd"
        candidate = folder / name
        try:
            with open(candidate, "x"):
                pass
            return candidate
        except FileExistsError:
            n += 1
