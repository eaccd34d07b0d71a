"""Progress bars for long work, on stderr, only when it is a terminal.

Every bar is a tqdm bar on stderr.  It is shown only when stderr is a
terminal and ``--quiet`` was not given (:func:`set_quiet`): piped or
redirected output, and scripts, never see one.  A bar is removed when
its work ends (nothing is left on the screen).

- :func:`progress_bar` counts items (files, units, pairs, goals, steps);
- :func:`busy` is a bar for one long call that cannot count (a t-SNE fit,
  one search): it shows the elapsed time, ticking;
- :class:`LoadProgress` is the loading bar: the bytes of the FOON files
  read so far, over all of them, so that one large file moves too (on
  Linux the position in the file being read is polled from ``/proc``;
  elsewhere the bar moves file by file).

Bars tick on their own (a daemon thread refreshes them twice a second),
so the elapsed time moves while Prolog works: both bridges release the
GIL during a query.
"""

from __future__ import annotations

import contextlib
import os
import sys
import threading
from collections.abc import Callable, Iterator, Sequence
from pathlib import Path

__all__ = [
    "set_quiet",
    "is_quiet",
    "progress_enabled",
    "progress_bar",
    "busy",
    "LoadProgress",
    "file_progress",
]

_QUIET = False
_TICK = 0.5  # seconds between refreshes of a bar that is waiting


def set_quiet(quiet: bool) -> None:
    """Turn every progress bar off (``--quiet``) or back on."""
    global _QUIET
    _QUIET = bool(quiet)


def is_quiet() -> bool:
    """Whether ``--quiet`` was given."""
    return _QUIET


def progress_enabled() -> bool:
    """Whether bars are shown: stderr is a terminal and not ``--quiet``."""
    try:
        return not _QUIET and sys.stderr.isatty()
    except (AttributeError, ValueError):  # no stderr, or a closed one
        return False


def _columns() -> int:
    try:
        return os.get_terminal_size(sys.stderr.fileno()).columns
    except (OSError, ValueError, AttributeError):
        return 0


class _Ticker:
    """Refreshes a bar every ``_TICK`` seconds until stopped (elapsed time keeps moving)."""

    def __init__(self, bar, poll: Callable[[], None] | None = None):
        self.bar, self.poll = bar, poll
        self.stop = threading.Event()
        self.thread = threading.Thread(target=self._run, name="foonlogic-progress", daemon=True)
        self.thread.start()

    def _run(self) -> None:
        while not self.stop.wait(_TICK):
            try:
                if self.poll is not None:
                    self.poll()
                self.bar.refresh()
            except Exception:  # noqa: BLE001 - a bar must never break the work
                return

    def close(self) -> None:
        self.stop.set()
        self.thread.join(timeout=2 * _TICK)


class _Bar:
    """A tqdm bar that ticks while shown; ``update``, ``close`` and a context manager."""

    def __init__(self, total: int | None, desc: str, unit: str, poll=None, **options):
        from tqdm import tqdm

        enabled = progress_enabled()
        if enabled and _columns() == 0:  # a terminal that gives no size: tqdm would
            options.setdefault("ncols", 80)  # draw nothing at 0 columns
        else:
            options.setdefault("dynamic_ncols", True)
        self.bar = tqdm(
            total=total,
            desc=desc,
            unit=unit,
            file=sys.stderr,
            disable=not enabled,
            leave=False,
            **options,
        )
        self._ticker = _Ticker(self.bar, poll) if enabled else None
        self.closed = False

    @property
    def n(self) -> float:
        return self.bar.n

    @property
    def disabled(self) -> bool:
        return self.bar.disable

    def update(self, n: float = 1) -> None:
        self.bar.update(n)

    def set_description(self, desc: str) -> None:
        self.bar.set_description_str(desc, refresh=False)

    def close(self) -> None:
        if self.closed:
            return
        self.closed = True
        if self._ticker is not None:
            self._ticker.close()
        self.bar.close()

    def __enter__(self) -> _Bar:
        return self

    def __exit__(self, *exc) -> None:
        self.close()


def progress_bar(total: int | None, desc: str, unit: str = "it") -> _Bar:
    """A bar counting ``total`` items (None: count without a total), shown as the module says."""
    return _Bar(total, desc, unit)


@contextlib.contextmanager
def busy(desc: str) -> Iterator[_Bar]:
    """A bar for one long call: its description and the time elapsed, until the block ends."""
    bar = _Bar(None, desc, "", bar_format="{desc}: {elapsed}")
    try:
        yield bar
    finally:
        bar.close()


def _read_position(path: str) -> int | None:
    """Where this process is in ``path`` (the offset of a descriptor open on it), on Linux."""
    try:
        fds = os.listdir("/proc/self/fd")
    except OSError:
        return None
    for fd in fds:
        try:
            if os.readlink(f"/proc/self/fd/{fd}") != path:
                continue
            with open(f"/proc/self/fdinfo/{fd}", encoding="ascii") as info:
                return int(info.readline().split()[1])
        except (OSError, ValueError, IndexError):
            continue
    return None


class LoadProgress:
    """The loading bar: bytes of ``files`` read, for :meth:`KnowledgeBase.load_many`.

    Use :meth:`step` as ``load_many``'s ``progress`` callback (called after
    each file); while a file is read, a thread polls how far Prolog is
    into it.  Without a terminal nothing is shown and nothing polls.
    """

    def __init__(self, files: Sequence[str | os.PathLike], desc: str = "loading"):
        self.files = [os.path.realpath(f) for f in files]
        self.sizes = [_size(f) for f in self.files]
        self.done = 0  # files finished
        self.base = 0  # their bytes
        self.bar = _Bar(
            sum(self.sizes),
            desc,
            "B",
            poll=self._poll,
            unit_scale=True,
            unit_divisor=1024,
            bar_format="{desc}: {percentage:3.0f}%|{bar}| "
            "{n_fmt}/{total_fmt} [{elapsed}<{remaining}]{postfix}",
        )
        self._lock = threading.Lock()
        self._show_file()

    def _show_file(self) -> None:
        if self.done < len(self.files) and len(self.files) > 1:
            self.bar.bar.set_postfix_str(f"file {self.done + 1}/{len(self.files)}", refresh=False)

    def _poll(self) -> None:
        with self._lock:
            if self.done >= len(self.files):
                return
            pos = _read_position(self.files[self.done])
            if pos is not None:
                pos = min(pos, self.sizes[self.done])
                target = self.base + pos
                if target > self.bar.n:
                    self.bar.update(target - self.bar.n)

    def step(self, _path: str | None = None) -> None:
        """One more file is loaded."""
        with self._lock:
            if self.done < len(self.files):
                self.base += self.sizes[self.done]
                self.done += 1
            if self.base > self.bar.n:
                self.bar.update(self.base - self.bar.n)
            self._show_file()
        if self.done >= len(self.files):
            self.close()

    def close(self) -> None:
        self.bar.close()

    def __enter__(self) -> LoadProgress:
        return self

    def __exit__(self, *exc) -> None:
        self.close()


def _size(path: str) -> int:
    try:
        return Path(path).stat().st_size
    except OSError:
        return 0


def file_progress(total: int) -> Callable[[str], None] | None:
    """A callback that advances a "loading" bar per file (kept for callers that count files)."""
    bar = progress_bar(total, "loading", "file")

    def step(_path: str) -> None:
        bar.update(1)
        if bar.n >= total:
            bar.close()

    return step
