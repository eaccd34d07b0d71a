"""FOON expansion (FOON-EXP, section 6.2 of the dissertation).

:func:`expand` copies a knowledge base into a new one and adds, for each
unit, the units made by replacing one of its labels with a similar label
(similarity at least ``threshold``).  A substitute is used only in states
observed for it in the knowledge base (``kb/generalize/expansion.pl``: honey is
never granulated).  :func:`expansion_table` gives the node counts per
level for several thresholds, like Tables 6.1 and 6.2.

Examples
--------
>>> from foonlogic.similarity.overrides import Overrides
>>> from foonlogic.similarity import get_source
>>> from foonlogic.kb import EXAMPLES
>>> src = get_source("overrides", overrides=Overrides({("kale", "lettuce"): 0.86}))
>>> kb = KnowledgeBase([EXAMPLES / "kale_salad.txt"])
>>> result = expand(kb, 0.85, src)
>>> len(kb), len(result.kb), result.new_units
(3, 6, 3)
>>> result.kb.close(); kb.close()
"""

from __future__ import annotations

import logging
import time
from collections.abc import Callable, Iterable, Sequence
from dataclasses import dataclass

from .kb import KnowledgeBase
from .model import Stats
from .similarity import SimilaritySource, cache_pairs, get_source

__all__ = [
    "ExpansionResult",
    "ExpansionRow",
    "Substitution",
    "expand",
    "expansion_table",
    "expansion_origins",
    "vocabulary_of",
]

log = logging.getLogger(__name__)


@dataclass(frozen=True)
class Substitution:
    """``used`` stands for ``original`` with similarity ``score``."""

    original: str
    used: str
    score: float | None = None
    category: str | None = None

    def __str__(self) -> str:
        why = f"{self.score:.2f}" if self.score is not None else f"same category: {self.category}"
        return f"used {self.used} for {self.original} ({why})"

    def to_json(self) -> dict:
        return {
            "original": self.original,
            "used": self.used,
            "score": self.score,
            "category": self.category,
        }


@dataclass(frozen=True)
class ExpansionResult:
    """What :func:`expand` made: the expanded KB, its new units and the time taken."""

    kb: KnowledgeBase
    threshold: float
    source: str
    regular_units: int
    new_units: int
    seconds: float


@dataclass(frozen=True)
class ExpansionRow:
    """One line of a Table 6.1-like table: a threshold and a level's counts."""

    threshold: float
    level: int
    object_nodes: int
    motion_nodes: int
    total_nodes: int
    units: int
    seconds: float

    def to_json(self) -> dict:
        return {
            "threshold": self.threshold,
            "level": self.level,
            "object_nodes": self.object_nodes,
            "motion_nodes": self.motion_nodes,
            "total_nodes": self.total_nodes,
            "units": self.units,
            "seconds": self.seconds,
        }


def _source(source: str | SimilaritySource) -> SimilaritySource:
    return get_source(source) if isinstance(source, str) else source


def vocabulary_of(kb: KnowledgeBase, extra: Iterable[str] = ()) -> list[str]:
    """The labels that may substitute in ``kb``: its own, the category file's and ``extra``."""
    labels = set(kb.call("store_labels"))
    labels.update(label for label, _ in kb.call("categories"))
    labels.update(extra)
    return sorted(labels)


def expand(
    kb: KnowledgeBase,
    threshold: float,
    source: str | SimilaritySource = "wordnet",
    *,
    vocabulary: Iterable[str] = (),
    unseen: str = "allow",
    combine: bool = False,
    target: KnowledgeBase | None = None,
    progress: Callable[[int], None] | None = None,
    batch: int = 25,
) -> ExpansionResult:
    """Expand ``kb`` into a new knowledge base (FOON-EXP).

    Parameters
    ----------
    kb : KnowledgeBase
        The regular FOON; it is not changed.
    threshold : float
        The least similarity, 0 to 1, for a label to substitute another.
    source : str or SimilaritySource
        Where the similarity scores come from (``"wordnet"``, ``"glove"``,
        ``"overrides"``); the overrides always win.  Scores computed before,
        in any process, are read from the source's disk cache
        (``get_source(name, cache=False)`` for none; see
        :mod:`foonlogic.similarity.cache`).
    vocabulary : iterable of str
        More labels that may substitute (a kitchen's objects, say); the
        labels of ``kb`` and of the category file always may.
    unseen : {"allow", "reject"}
        Whether a substitute never seen in ``kb`` (no observed states) may
        be used.
    combine : bool
        Substitute every combination of labels of a unit at once (the
        dissertation's full expansion, much larger) instead of one label
        per new unit.
    target : KnowledgeBase, optional
        The knowledge base to fill (emptied first); a new one by default.
    progress : callable, optional
        Called with the number of units expanded after each batch.
    batch : int
        Units expanded per call into Prolog.

    Returns
    -------
    ExpansionResult

    Raises
    ------
    ValueError
        For a threshold outside [0, 1] or a bad ``unseen``.
    SimilarityDataError
        If the source's data is not installed.
    """
    if not 0.0 <= float(threshold) <= 1.0:
        raise ValueError(f"the similarity threshold is between 0 and 1, not {threshold!r}")
    if unseen not in ("allow", "reject"):
        raise ValueError(f"unseen must be 'allow' or 'reject', not {unseen!r}")
    src = _source(source)
    start = time.perf_counter()
    extra = sorted(set(vocabulary))
    vocab = vocabulary_of(kb, extra)
    cache_pairs(kb, src, kb.call("store_labels"), vocab)
    out = target if target is not None else KnowledgeBase(engine=kb.engine)
    n = int(
        kb.call(
            "expansion_begin",
            target=out.store,
            threshold=float(threshold),
            source=src.name,
            vocabulary=extra,
            unseen=unseen,
            combine=bool(combine),
        )
    )
    new = 0
    try:
        for lo in range(0, n, max(1, batch)):
            hi = min(n, lo + max(1, batch))
            new += int(kb.call("expansion_step", target=out.store, **{"from": lo, "to": hi}))
            if progress is not None:
                progress(hi - lo)
    finally:
        kb.call("expansion_end", target=out.store)
    seconds = time.perf_counter() - start
    log.info("expanded %d units by %d at threshold %s in %.1f s", n, new, threshold, seconds)
    return ExpansionResult(out, float(threshold), src.name, n, new, seconds)


def expansion_origins(exp: KnowledgeBase) -> dict[int, tuple[int, tuple[Substitution, ...]]]:
    """For each new unit of an expanded KB: the regular unit it came from and the substitutions."""
    out = {}
    for row in exp.call("expansion_origins"):
        subs = tuple(Substitution(a, b, float(s)) for a, b, s in row["substitutions"])
        out[int(row["unit"])] = (int(row["origin"]), subs)
    return out


def expansion_table(
    kb: KnowledgeBase,
    thresholds: Sequence[float],
    source: str | SimilaritySource = "wordnet",
    *,
    progress: Callable[[int], None] | None = None,
    **options,
) -> list[ExpansionRow]:
    """Node counts per level of the expansions of ``kb`` at each threshold (Tables 6.1/6.2).

    Each expansion is made, counted and dropped in turn; ``progress`` is
    called with the units expanded, over all thresholds
    (``len(kb) * len(thresholds)`` in all).
    """
    rows = []
    for t in thresholds:
        result = expand(kb, t, source, progress=progress, **options)
        try:
            for level in (1, 2, 3):
                s: Stats = result.kb.stats(level)
                rows.append(
                    ExpansionRow(
                        float(t),
                        level,
                        s.object_nodes,
                        s.motion_nodes,
                        s.total_nodes,
                        s.units,
                        result.seconds,
                    )
                )
        finally:
            result.kb.close()
    return rows
