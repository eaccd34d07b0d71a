"""Progress bars for long work, shown on stderr only when it is a terminal."""

from __future__ import annotations

import sys
from collections.abc import Callable

__all__ = ["file_progress", "progress_bar"]


def progress_bar(total: int, desc: str, unit: str = "it"):
    """A tqdm bar on stderr (disabled when stderr is not a terminal)."""
    from tqdm import tqdm
    return tqdm(total=total, desc=desc, unit=unit, file=sys.stderr,
                disable=not sys.stderr.isatty(), leave=False)


def file_progress(total: int) -> Callable[[str], None] | None:
    """A callback that advances a "loading" bar per file, for many files."""
    if total < 5:
        return None
    bar = progress_bar(total, "loading", "file")

    def step(_path: str) -> None:
        bar.update(1)
        if bar.n >= total:
            bar.close()
    return step
