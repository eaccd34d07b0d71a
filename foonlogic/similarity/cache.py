"""A disk cache of similarity scores, shared by every foonlogic process.

Scoring a corpus's vocabulary takes a second or so with WordNet (and
opening WordNet four more); a cached run reads the scores back in a few
milliseconds and never opens WordNet.  One JSON file per source, in the
folder :func:`default_cache_dir` names:

1. ``$FOONLOGIC_SIMILARITY_CACHE`` if set (``off``, ``0``, ``no`` or
   ``false`` there turn the cache off);
2. else ``$XDG_CACHE_HOME/foonlogic/similarity``;
3. else ``~/.cache/foonlogic/similarity``.

The commands that score take ``--similarity-cache DIR`` and
``--no-similarity-cache``.

A file (``wordnet.json``, ``glove.json``) holds the source's *own* scores
of the label pairs scored so far, with the source's fingerprint: the
scorer's version, the data's identity (WordNet's version and the SHA-256
of its noun files; the GloVe package's version and files) and the
source's settings (the food/plant/artifact sense restriction).  A file
whose fingerprint differs is stale: it is ignored with a warning and
replaced on the next save.  An unreadable or malformed file is ignored
the same way.  The user's overrides are *not* in the file: they are
applied on top of the source's scores when a score is looked up (in
``kb/generalize/similarity.pl`` and :func:`~foonlogic.similarity.similarity`), so
editing the overrides file takes effect at once and costs no re-scoring.

Files are written atomically through :func:`foonlogic.output.open_output`
(a temporary file ``.NAME.PID.tmp`` in the same folder, then
``os.replace``), so a reader never sees half a file.  A writer holds a
lock file (``.wordnet.lock``, POSIX ``flock``) while it merges what other
processes saved meanwhile and replaces the file, so concurrent runs do not
drop each other's scores (without ``flock``, as on Windows, they may: the
file stays whole either way).

Examples
--------
>>> import tempfile
>>> folder = tempfile.mkdtemp()
>>> cache = ScoreCache(folder, "toy", {"scorer": 1})
>>> cache.lookup([("kale", "lettuce")])
({}, [('kale', 'lettuce')])
>>> cache.add({("lettuce", "kale"): 0.86}); cache.save()
True
>>> ScoreCache(folder, "toy", {"scorer": 1}).lookup([("kale", "lettuce")])[0]
{('kale', 'lettuce'): 0.86}
"""

from __future__ import annotations

import json
import logging
import os
from collections.abc import Iterable, Mapping
from contextlib import contextmanager
from pathlib import Path

from ..errors import FoonPathError
from ..output import open_output

__all__ = ["ScoreCache", "default_cache_dir", "CACHE_ENV", "FORMAT"]

log = logging.getLogger(__name__)

CACHE_ENV = "FOONLOGIC_SIMILARITY_CACHE"
"""The environment variable naming the cache folder (or ``off``)."""

FORMAT = "foonlogic-similarity-cache/1"
"""The format tag every cache file starts with; another tag is ignored."""

_OFF = ("off", "0", "no", "false", "none")


def default_cache_dir() -> Path | None:
    """The folder the similarity cache lives in, or None when it is turned off.

    ``$FOONLOGIC_SIMILARITY_CACHE``, else ``$XDG_CACHE_HOME/foonlogic/similarity``,
    else ``~/.cache/foonlogic/similarity``; ``FOONLOGIC_SIMILARITY_CACHE=off``
    turns the cache off.
    """
    env = os.environ.get(CACHE_ENV)
    if env is not None and env.strip():
        if env.strip().lower() in _OFF:
            return None
        return Path(env).expanduser()
    xdg = os.environ.get("XDG_CACHE_HOME", "").strip()
    base = Path(xdg).expanduser() if xdg else Path.home() / ".cache"
    return base / "foonlogic" / "similarity"


def _key(a: str, b: str) -> tuple[str, str]:
    return (a, b) if a <= b else (b, a)


class ScoreCache:
    """The cached scores of one source, read from and saved to one file.

    Parameters
    ----------
    directory : path
        The cache folder (made on the first save).
    name : str
        The file's name without ``.json`` (the source's ``cache_name``).
    fingerprint : dict
        The source's identity (JSON data); a file with another one is stale.

    Attributes
    ----------
    hits, misses : int
        Pairs :meth:`lookup` found and did not find, since creation.
    """

    def __init__(self, directory: os.PathLike | str, name: str, fingerprint: Mapping):
        self.directory = Path(directory)
        self.path = self.directory / f"{name}.json"
        self.name = name
        self.fingerprint = json.loads(json.dumps(fingerprint, sort_keys=True))
        self.hits = 0
        self.misses = 0
        self._scores: dict[tuple[str, str], float | None] | None = None
        self._new: dict[tuple[str, str], float | None] = {}
        self._known: set[str] | None = None  # labels in a pair with a score
        self._stamp = None

    # -- reading ------------------------------------------------------------

    def _file_stamp(self):
        try:
            st = self.path.stat()
        except OSError:
            return None
        return (st.st_ino, st.st_size, st.st_mtime_ns)

    def _read(self) -> dict[tuple[str, str], float | None]:
        """The scores of the file, or {} (with a warning) if it is unusable."""
        try:
            raw = self.path.read_bytes()
        except FileNotFoundError:
            return {}
        except OSError as exc:
            log.warning("similarity cache %s unreadable (%s); scoring anew", self.path, exc)
            return {}
        try:
            data = json.loads(raw.decode("utf-8"))  # UnicodeDecodeError is a ValueError
            if not isinstance(data, dict) or data.get("format") != FORMAT:
                raise ValueError(f"not a {FORMAT} file")
            if data.get("fingerprint") != self.fingerprint:
                log.warning(
                    "similarity cache %s is stale (made for other %s data or settings); "
                    "scoring anew and replacing it",
                    self.path,
                    self.name,
                )
                return {}
            labels = data["labels"]
            if not all(isinstance(x, str) for x in labels):
                raise ValueError("labels are not strings")
            scores: dict[tuple[str, str], float | None] = {}
            for i, j, s in data["pairs"]:
                if s is not None and not (isinstance(s, (int, float)) and 0.0 <= s <= 1.0):
                    raise ValueError(f"bad score {s!r}")
                scores[_key(labels[i], labels[j])] = None if s is None else float(s)
        except (ValueError, KeyError, TypeError, IndexError) as exc:
            log.warning(
                "similarity cache %s is corrupt (%s); ignoring it, it will be rebuilt",
                self.path,
                exc,
            )
            return {}
        return scores

    def _ensure(self) -> dict[tuple[str, str], float | None]:
        if self._scores is None:
            self._stamp = self._file_stamp()
            self._scores = self._read()
            if self._scores:
                log.info("similarity cache %s: %d pairs", self.path, len(self._scores))
        return self._scores

    def lookup(
        self, pairs: Iterable[tuple[str, str]]
    ) -> tuple[dict[tuple[str, str], float | None], list[tuple[str, str]]]:
        """The cached scores of ``pairs`` and the pairs not cached.

        A cached score may be None (the source does not know a label).
        Pairs keep the order they are given in; the cache is symmetric.
        """
        scores = self._ensure()
        found: dict[tuple[str, str], float | None] = {}
        missing: list[tuple[str, str]] = []
        for a, b in pairs:
            k = _key(a, b)
            if k in scores:
                found[(a, b)] = scores[k]
            else:
                missing.append((a, b))
        self.hits += len(found)
        self.misses += len(missing)
        return found, missing

    def __len__(self) -> int:
        return len(self._ensure())

    def knows(self, label: str) -> bool | None:
        """Whether the source knows ``label``, as far as the cached scores tell.

        True if some cached pair of ``label`` has a score (a source scores a
        pair only when it knows both labels); False if a pair of ``label``
        with a label the source knows has none; None if the cache cannot
        tell (the label is in no cached pair, or only with unknown ones).
        """
        if self._known is None:
            known: set[str] = set()
            for (a, b), s in self._ensure().items():
                if s is not None:
                    known.update((a, b))
            self._known = known
        if label in self._known:
            return True
        for (a, b), s in self._ensure().items():
            if s is None and label in (a, b) and (b if a == label else a) in self._known:
                return False
        return None

    # -- writing ------------------------------------------------------------

    def add(self, scores: Mapping[tuple[str, str], float | None]) -> None:
        """Remember ``scores`` (pairs to a score or None); :meth:`save` writes them."""
        known = self._ensure()
        self._known = None
        for (a, b), s in scores.items():
            if a == b:
                continue
            k = _key(a, b)
            v = None if s is None else float(s)
            known[k] = v
            self._new[k] = v

    def save(self) -> bool:
        """Write the scores added since the last save, merged with the file's.

        Atomic: a temporary file in the cache folder replaces the old file.
        Returns False (with a warning) if the folder cannot be written; the
        cache is an optimisation, never a reason to fail.
        """
        if not self._new:
            return False
        known = self._ensure()
        try:
            self.directory.mkdir(parents=True, exist_ok=True)
            with _locked(self.directory / f".{self.name}.lock"):
                if self._file_stamp() != self._stamp:
                    # another process saved meanwhile: keep its pairs too
                    for k, v in self._read().items():
                        known.setdefault(k, v)
                    self._known = None
                with open_output(self.path) as f:  # whole or not at all (foonlogic.output)
                    self._write(known, f)
                self._stamp = self._file_stamp()
        except (OSError, FoonPathError) as exc:
            log.warning(
                "cannot write the similarity cache %s (%s); going on without it", self.path, exc
            )
            return False
        log.info(
            "similarity cache %s: saved %d new pairs (%d in all)",
            self.path,
            len(self._new),
            len(known),
        )
        self._new = {}
        return True

    def _write(self, known, f) -> None:
        """Write ``known`` as JSON to the text stream ``f``."""
        labels = sorted({x for k in known for x in k})
        index = {x: i for i, x in enumerate(labels)}
        data = {
            "format": FORMAT,
            "source": self.name,
            "fingerprint": self.fingerprint,
            "labels": labels,
            "pairs": [[index[a], index[b], s] for (a, b), s in sorted(known.items())],
        }
        json.dump(data, f, separators=(",", ":"))


@contextmanager
def _locked(path: Path):
    """Hold an exclusive advisory lock on ``path`` (POSIX ``flock``; none elsewhere).

    Only writers take it, around read-merge-replace, so two saves at once
    do not drop each other's pairs; readers need no lock (the replace is
    atomic).  The lock goes with the process if it dies.
    """
    try:
        import fcntl
    except ImportError:  # pragma: no cover - not POSIX: atomic replace only
        yield
        return
    fd = os.open(path, os.O_RDWR | os.O_CREAT, 0o644)
    try:
        fcntl.flock(fd, fcntl.LOCK_EX)
        yield
    finally:
        os.close(fd)  # closing releases the lock
