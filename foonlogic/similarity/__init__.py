"""Object similarity from pluggable, offline sources, cached into Prolog.

Section 6.1 of the dissertation measures how alike two object labels are
with a score from 0 to 1.  A *source* computes the score:

- ``wordnet``: Wu–Palmer over WordNet 3.0 senses of food, plants and
  artifacts (:mod:`foonlogic.similarity.wordnet`);
- ``glove``: cosine of GloVe 6B 50-d word vectors, token means for
  multi-word labels (:mod:`foonlogic.similarity.glove`);
- ``overrides``: only the user's overrides file
  (:mod:`foonlogic.similarity.overrides`).

Whatever the source, a label is 1 with itself, an override for the pair
wins, and a label the source does not know scores 0 (:func:`similarity`).
Expansion and query-time substitution run in Prolog; :func:`cache_pairs`
computes the scores they need once and stores them as facts
(``kb/generalize/similarity.pl``), so Prolog never calls Python in its inner loop.
Computed scores are also kept on disk (:mod:`foonlogic.similarity.cache`,
``~/.cache/foonlogic/similarity/`` by default), so the next process reads
them instead of scoring again; ``get_source(name, cache=False)`` turns
that off, ``cache=DIR`` picks the folder.

Examples
--------
>>> from foonlogic.similarity.overrides import Overrides
>>> ov = Overrides({("corn starch", "flour"): 0.8})
>>> src = get_source("overrides", overrides=ov)
>>> similarity("corn starch", "flour", src), similarity("flour", "corn starch", src)
(0.8, 0.8)
>>> similarity("kale", "kale", src), similarity("kale", "lettuce", src)
(1.0, 0.0)
"""

from __future__ import annotations

import copy
import itertools
import logging
import os
import re
from collections.abc import Callable, Iterable
from typing import TYPE_CHECKING

from ..errors import FoonError

if TYPE_CHECKING:
    from .cache import ScoreCache
    from .overrides import Overrides

__all__ = [
    "SimilarityDataError",
    "SimilaritySource",
    "SOURCES",
    "get_source",
    "similarity",
    "most_similar",
    "label_forms",
    "cache_pairs",
    "push_overrides",
]

log = logging.getLogger(__name__)

SOURCES = ("wordnet", "glove", "overrides")
"""The names :func:`get_source` knows."""


class SimilarityDataError(FoonError):
    """The data a similarity source needs is not installed."""


class SimilaritySource:
    """A way of scoring two labels from 0 to 1.

    Subclasses set :attr:`name` and implement :meth:`score`, which gives
    ``None`` for a pair the source cannot score (an unknown label), and
    :meth:`_knows` (whether a label is known, from the source's data), and
    count in :attr:`computed` the pairs they actually compute.  A source
    whose scores may be kept on disk gives a :meth:`fingerprint`.
    ``overrides`` (an :class:`~foonlogic.similarity.overrides.Overrides`)
    wins over the source in :func:`similarity`; ``disk_cache`` (a
    :class:`~foonlogic.similarity.cache.ScoreCache` or None) is what
    :meth:`scores` reads and fills.
    """

    name = "abstract"
    overrides: Overrides | None = None
    disk_cache: ScoreCache | None = None

    def __init__(self):
        self.computed = 0

    def score(self, a: str, b: str) -> float | None:  # pragma: no cover - abstract
        raise NotImplementedError

    def knows(self, label: str) -> bool:
        """Whether the source can score ``label`` at all.

        Answered from :attr:`disk_cache` when its scores tell (so a cached
        run need not open the source's data), else by :meth:`_knows`.
        """
        if self.disk_cache is not None:
            cached = self.disk_cache.knows(label)
            if cached is not None:
                return cached
        return self._knows(label)

    def _knows(self, label: str) -> bool:  # pragma: no cover - abstract
        raise NotImplementedError

    def fingerprint(self) -> dict | None:
        """The identity of the source's data and settings (JSON data), or
        None if its scores are not worth keeping on disk."""
        return None

    @property
    def cache_name(self) -> str:
        """The name of the source's disk cache file (without ``.json``)."""
        return self.name

    def scores(
        self,
        pairs: Iterable[tuple[str, str]],
        progress: Callable[[int], None] | None = None,
        step: int = 2000,
    ) -> dict[tuple[str, str], float | None]:
        """The source's own scores of ``pairs`` (no overrides), by pair.

        Pairs in :attr:`disk_cache` are read from it; the others are
        computed with :meth:`score` and saved to it.  ``progress``, if
        given, is called with the number of pairs computed, every ``step``
        pairs and at the end.
        """
        pairs = [p for p in dict.fromkeys(pairs) if p[0] != p[1]]
        cache = self.disk_cache
        if cache is not None:
            found, missing = cache.lookup(pairs)
        else:
            found, missing = {}, pairs
        new: dict[tuple[str, str], float | None] = {}
        for i, (a, b) in enumerate(missing, start=1):
            new[(a, b)] = self.score(a, b)
            if progress is not None and i % step == 0:
                progress(step)
        if progress is not None and len(missing) % step:
            progress(len(missing) % step)
        if cache is not None and new:
            cache.add(new)
            cache.save()
        found.update(new)
        return found


class _OverridesOnly(SimilaritySource):
    name = "overrides"  # nothing to keep on disk: fingerprint() is None

    def score(self, a: str, b: str) -> float | None:
        return 1.0 if a == b else None

    def _knows(self, label: str) -> bool:
        return False


_SOURCE_CACHE: dict[str, SimilaritySource] = {}
_DISK_CACHES: dict[tuple, object] = {}


def _disk_cache_for(source: SimilaritySource, cache):
    """The ScoreCache ``cache`` asks for ``source`` (one object per file), or None."""
    from .cache import ScoreCache, default_cache_dir

    if cache is False:
        return None
    folder = (
        default_cache_dir()
        if cache is None or cache is True
        else os.path.expanduser(os.fspath(cache))
    )
    if folder is None:
        return None
    fp = source.fingerprint()
    if fp is None:
        return None
    key = (os.path.abspath(folder), source.cache_name, repr(sorted(fp.items())))
    if key not in _DISK_CACHES:
        _DISK_CACHES[key] = ScoreCache(folder, source.cache_name, fp)
    return _DISK_CACHES[key]


def get_source(name: str, overrides=None, cache=None) -> SimilaritySource:
    """The similarity source called ``name``, made once per process.

    Parameters
    ----------
    name : {"wordnet", "glove", "overrides"}
    overrides : Overrides, optional
        The user's scores; the shipped ``kb/data/similarity_overrides.tsv``
        by default (see :func:`~foonlogic.similarity.overrides.load_overrides`).
    cache : None, False or path
        Where computed scores are kept between processes: None for the
        default folder (:func:`~foonlogic.similarity.cache.default_cache_dir`,
        which ``$FOONLOGIC_SIMILARITY_CACHE`` sets or turns off), False for
        no disk cache, or a folder.

    Raises
    ------
    ValueError
        For an unknown source name.
    SimilarityDataError
        If the source's data is not installed.
    """
    from .overrides import default_overrides

    if name not in SOURCES:
        raise ValueError(f"similarity source must be one of {', '.join(SOURCES)}, not {name!r}")
    if name not in _SOURCE_CACHE:
        if name == "wordnet":
            from .wordnet import WordNetSource

            _SOURCE_CACHE[name] = WordNetSource()
        elif name == "glove":
            from .glove import GloveSource

            _SOURCE_CACHE[name] = GloveSource()
        else:
            _SOURCE_CACHE[name] = _OverridesOnly()
    base = _SOURCE_CACHE[name]
    if base.overrides is None:
        base.overrides = default_overrides()
    disk = _disk_cache_for(base, cache)
    if (overrides is None or overrides is base.overrides) and disk is base.disk_cache:
        return base
    src = copy.copy(base)
    if overrides is not None:
        src.overrides = overrides
    src.disk_cache = disk
    return src


def similarity(a: str, b: str, source: SimilaritySource) -> float:
    """The score of ``a`` and ``b``: 1 for equal labels, an override wins,
    else the source's score, and 0 for what the source does not know.

    Symmetric.  This is the rule ``kb/generalize/similarity.pl`` applies to the
    cached scores.
    """
    if a == b:
        return 1.0
    ov = source.overrides
    if ov is not None:
        s = ov.get(a, b)
        if s is not None:
            return s
    s = source.score(a, b)
    return 0.0 if s is None else float(s)


def most_similar(
    label: str,
    candidates: Iterable[str],
    source: SimilaritySource,
    top: int = 10,
    progress: Callable[[int], None] | None = None,
) -> list[tuple[str, float]]:
    """The ``top`` candidates most similar to ``label``, best first.

    Ties are broken by label so the answer is stable; ``label`` itself is
    left out.  The source's scores come through :meth:`SimilaritySource.scores`
    (the disk cache); ``progress``, if given, is called with the number of
    pairs scored as scoring goes on.
    """
    others = sorted(set(candidates) - {label})
    ov = source.overrides
    todo = [(label, c) for c in others if ov is None or ov.get(label, c) is None]
    raw = source.scores(todo, progress=progress, step=20)
    scored = []
    for c in others:
        s = ov.get(label, c) if ov is not None else None
        if s is None:
            s = raw.get((label, c))
        scored.append((c, 0.0 if s is None else float(s)))
    scored.sort(key=lambda p: (-p[1], p[0]))
    return scored[: max(0, int(top))]


_WORD = re.compile(r"[a-z0-9]+")


def label_forms(label: str) -> list[str]:
    """The forms to look ``label`` up under, most faithful first.

    Lower case with spaces and hyphens as underscores, then the words
    joined (``'corn starch'`` → ``'cornstarch'``), then the head noun
    (the last word: ``'muffin pan'`` → ``'pan'``).

    >>> label_forms("Muffin pan")
    ['muffin_pan', 'muffinpan', 'pan']
    >>> label_forms("kale")
    ['kale']
    """
    words = _WORD.findall(label.lower())
    if not words:
        return []
    forms = ["_".join(words)]
    if len(words) > 1:
        forms.append("".join(words))
        forms.append(words[-1])
    return list(dict.fromkeys(forms))


# Which pairs were pushed into which engine's Prolog, per source: the
# facts are global to a Prolog process, shared by every KnowledgeBase.
_PUSHED: dict[tuple[int, str], set[tuple[str, str]]] = {}
_OVERRIDES_PUSHED: dict[int, object] = {}


def push_overrides(kb, overrides) -> int:
    """Replace the overrides held in ``kb``'s Prolog with ``overrides``."""
    engine_id = id(kb.engine)
    if _OVERRIDES_PUSHED.get(engine_id) is overrides:
        return 0
    kb.call("similarity_overrides_clear")
    triples = [[a, b, s] for (a, b), s in overrides.items()]
    if triples:
        kb.call("similarity_override_add", triples=triples)
    _OVERRIDES_PUSHED[engine_id] = overrides
    return len(triples)


def cache_pairs(
    kb,
    source: SimilaritySource,
    labels: Iterable[str],
    others: Iterable[str] | None = None,
    progress: Callable[[int], None] | None = None,
    batch: int = 2000,
) -> int:
    """Score label pairs with ``source`` and cache them as Prolog facts.

    Scores every pair of ``labels`` (or every ``labels`` × ``others``
    pair) not cached before in this Prolog process, and sends the scores
    above 0 to ``kb/generalize/similarity.pl`` under ``source.name`` (``batch``
    scores per call: calls of about 2000 measured faster on both bridges
    than one call of all 33 000 scores of the sample corpus); also
    installs the source's overrides.  The scores come from the source's
    disk cache where it has them
    (:meth:`SimilaritySource.scores`).  Returns the number of pairs
    scored or read.  ``progress``, if given, is called with the number of
    pairs computed as scoring goes on.
    """
    if source.overrides is not None:
        push_overrides(kb, source.overrides)
    labels = sorted(set(labels))
    pairs: Iterable[tuple[str, str]]
    if others is None:
        pairs = itertools.combinations(labels, 2)
    else:
        others = sorted(set(others))
        pairs = ((a, b) for a in labels for b in others if a != b)
    done = _PUSHED.setdefault((id(kb.engine), source.name), set())
    todo = list(
        dict.fromkeys(key for a, b in pairs if (key := (a, b) if a <= b else (b, a)) not in done)
    )
    scores = source.scores(todo, progress=progress)
    triples = [
        [a, b, round(float(s), 6)] for (a, b), s in scores.items() if s is not None and s > 0
    ]
    for lo in range(0, len(triples), max(1, batch)):
        kb.call("similarity_add", source=source.name, triples=triples[lo : lo + max(1, batch)])
    done.update(todo)
    return len(todo)
