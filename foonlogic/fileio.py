"""Writing output files whole or not at all.

:func:`atomic_output` gives a temporary path beside the target; when the
block ends without an error the temporary file replaces the target
(``os.replace``), otherwise it is removed, so a reader never sees half a
file and a failed run leaves the old file as it was.  A target that
exists and is not a regular file (a folder, a device, a pipe) is
refused: nothing is ever renamed over it.

Examples
--------
>>> import tempfile, pathlib
>>> target = pathlib.Path(tempfile.mkdtemp()) / "out.txt"
>>> write_atomic(target, "hello\\n")
>>> target.read_text()
'hello\\n'
"""

from __future__ import annotations

import os
import tempfile
from contextlib import contextmanager
from pathlib import Path
from collections.abc import Iterator

__all__ = ["atomic_output", "write_atomic"]


@contextmanager
def atomic_output(path: os.PathLike | str, suffix: str = "") -> Iterator[Path]:
    """A temporary path that becomes ``path`` when the block succeeds.

    Parameters
    ----------
    path : path-like
        The file to write.
    suffix : str
        The temporary file's suffix (matplotlib picks a format by it).

    Raises
    ------
    OSError
        If ``path`` exists and is not a regular file (``errno`` EISDIR or
        EEXIST), or its folder cannot be written.
    """
    path = Path(path)
    if path.exists() and not path.is_file():
        raise IsADirectoryError(21, "not a regular file", str(path)) if path.is_dir() \
            else FileExistsError(17, "not a regular file", str(path))
    fd, tmp = tempfile.mkstemp(prefix=f".{path.name}.", suffix=suffix or ".tmp",
                               dir=path.parent if str(path.parent) else ".")
    os.close(fd)
    try:
        yield Path(tmp)
        os.replace(tmp, path)
    except BaseException:
        try:
            os.unlink(tmp)
        except FileNotFoundError:
            pass
        raise


def write_atomic(path: os.PathLike | str, text: str) -> None:
    """Write ``text`` (UTF-8) to ``path`` atomically (see :func:`atomic_output`)."""
    with atomic_output(path) as tmp:
        tmp.write_text(text, encoding="utf-8")
