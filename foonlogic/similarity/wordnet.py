"""Wu–Palmer similarity over WordNet 3.0, read offline through NLTK.

The WordNet data comes from Debian's ``wordnet-base`` and
``wordnet-sense-index`` packages, copied by ``scripts/setup_wordnet.sh``
into an NLTK data folder (``<project>/.cache/nltk_data`` by default).
Nothing is ever downloaded at run time: :func:`wordnet_data_dir` finds
the folder, or :class:`~foonlogic.similarity.SimilarityDataError` says
how to make it.

Only the senses of the food, plant and artifact lexicographer files
count (otherwise 'kale' and 'lettuce' are both slang for money and score
1.0); the score of two labels is the best Wu–Palmer score over those
senses.  Labels are looked up as written (spaces as underscores), then
joined ('corn starch' → 'cornstarch'), then by their head noun ('muffin
pan' → 'pan').

Speed: the scores are NLTK's ``Synset.wup_similarity`` exactly, computed
without its per-call costs.  NLTK re-reads the head of ``data.adj`` on
every call (``Synset._needs_root`` asks ``get_version()``) and walks the
hypernym graph anew for each pair; here the version is read once, the
hypernym distances of each sense are kept, and each pair of senses is
scored once.  That takes scoring the sample corpus's vocabulary (33 370
label pairs) from about 48 s to about a second.  The WordNet reader
itself (about 4 s) is opened only when a score is actually computed, so
a run whose scores all come from the disk cache
(:mod:`foonlogic.similarity.cache`) never opens it.
"""

from __future__ import annotations

import hashlib
import logging
import os
import re
import threading
import warnings
from collections import deque
from pathlib import Path

from . import SimilarityDataError, SimilaritySource, label_forms

__all__ = ["WordNetSource", "wordnet_data_dir", "wordnet_fingerprint", "LEXNAMES", "SCORER_VERSION"]

log = logging.getLogger(__name__)

LEXNAMES = frozenset({"noun.food", "noun.plant", "noun.artifact"})
"""The lexicographer files whose senses count."""

SCORER_VERSION = 1
"""Bumped whenever the scoring changes (label forms, senses, measure): it is
part of the disk cache's key, so older cached scores are not reused."""

_PROJECT = Path(__file__).resolve().parents[2]
_LOCK = threading.Lock()
_WN = None

# The files the noun scores are read from: the hash of their content is the
# data's identity in the disk cache's key.
_SCORED_FILES = ("data.noun", "index.noun", "noun.exc", "lexnames")
_VERSION_RE = re.compile(r"Word[nN]et (\d+\+?|\d+\.\d+) Copyright")
_FINGERPRINTS: dict[tuple, dict] = {}


def _has_wordnet(root: Path) -> bool:
    wn = root / "corpora" / "wordnet"
    return (wn / "data.noun").is_file() and (wn / "lexnames").is_file()


def wordnet_data_dir() -> Path:
    """The NLTK data folder that holds ``corpora/wordnet``.

    Looked for in ``$FOONLOGIC_NLTK_DATA``, then every folder of
    ``$NLTK_DATA``, then ``<project>/.cache/nltk_data``.

    Raises
    ------
    SimilarityDataError
        If none holds a complete WordNet (run ``scripts/setup_wordnet.sh``).
    """
    candidates: list[Path] = []
    if os.environ.get("FOONLOGIC_NLTK_DATA"):
        candidates.append(Path(os.environ["FOONLOGIC_NLTK_DATA"]))
    for part in os.environ.get("NLTK_DATA", "").split(os.pathsep):
        if part:
            candidates.append(Path(part))
    candidates.append(_PROJECT / ".cache" / "nltk_data")
    for root in candidates:
        if _has_wordnet(root):
            return root
    raise SimilarityDataError(
        "WordNet data not found (looked in "
        + ", ".join(str(c) for c in candidates)
        + "); run scripts/setup_wordnet.sh"
    )


def wordnet_fingerprint(root: Path | None = None) -> dict:
    """The identity of the WordNet data under ``root`` (an NLTK data folder).

    The version its files state (``'3.0'``) and the SHA-256 of the files
    noun scores are read from; computed once per process and folder (the
    files are not re-read while their sizes and times stay the same).

    Raises
    ------
    SimilarityDataError
        If no WordNet is found (see :func:`wordnet_data_dir`).
    """
    wn = (root or wordnet_data_dir()) / "corpora" / "wordnet"
    stats = []
    for name in _SCORED_FILES:
        st = (wn / name).stat()
        stats.append((name, st.st_size, st.st_mtime_ns, st.st_ino))
    key = (str(wn), tuple(stats))
    if key not in _FINGERPRINTS:
        h = hashlib.sha256()
        for name in _SCORED_FILES:
            h.update(name.encode() + b"\0")
            h.update((wn / name).read_bytes())
        _FINGERPRINTS[key] = {"wordnet_version": _data_version(wn), "data_sha256": h.hexdigest()}
    return dict(_FINGERPRINTS[key])


def _data_version(wn: Path) -> str | None:
    """The version named in the licence head of ``data.adj``, as NLTK's ``get_version``."""
    path = wn / "data.adj"
    if not path.is_file():
        path = wn / "data.noun"
    with path.open(encoding="utf-8", errors="replace") as f:
        for n, line in enumerate(f):
            m = _VERSION_RE.search(line)
            if m:
                return m.group(1)
            if n > 100:
                break
    return None


def _wordnet():
    """The NLTK WordNet reader, made once per process."""
    global _WN
    with _LOCK:
        if _WN is None:
            root = wordnet_data_dir()
            try:
                import nltk.data
                from nltk.corpus.reader.wordnet import WordNetCorpusReader
            except ImportError as exc:  # pragma: no cover - nltk is a dependency
                raise SimilarityDataError(f"NLTK is not installed: {exc}") from exc
            # NLTK reads corpora only from its data path (its path sandbox):
            # put the folder found first on it, as NLTK_DATA would.
            if str(root) not in nltk.data.path:
                nltk.data.path.insert(0, str(root))
            log.info("reading WordNet from %s", root)
            with warnings.catch_warnings():
                warnings.simplefilter("ignore", UserWarning)  # "no multilingual functions"
                _WN = WordNetCorpusReader(nltk.data.find("corpora/wordnet"), None)
        return _WN


class WordNetSource(SimilaritySource):
    """Wu–Palmer similarity of the best pair of food, plant or artifact senses.

    Parameters
    ----------
    lexnames : iterable of str, optional
        The lexicographer files whose senses count (default :data:`LEXNAMES`).

    Raises
    ------
    SimilarityDataError
        If WordNet is not installed.

    Examples
    --------
    >>> wn = WordNetSource()                       # doctest: +SKIP
    >>> wn.score("kale", "lettuce") > wn.score("kale", "scissors")   # doctest: +SKIP
    True
    """

    name = "wordnet"

    def __init__(self, lexnames=LEXNAMES):
        super().__init__()
        self.lexnames = frozenset(lexnames)
        self._root = wordnet_data_dir()
        self._wn_reader = None
        self._need_root: bool | None = None
        self._synset_memo: dict[str, tuple] = {}
        self._pair_memo: dict[tuple[str, str], float | None] = {}
        self._sense_memo: dict[tuple[str, str], float | None] = {}
        self._paths: dict[str, dict[str, int]] = {}
        self._parent_memo: dict[str, tuple] = {}
        self._synset_of: dict[str, object] = {}
        self._min_memo: dict[str, int] = {}
        self._max_memo: dict[str, int] = {}

    @property
    def _wn(self):
        if self._wn_reader is None:
            self._wn_reader = _wordnet()
            # NLTK adds a fake root to the noun taxonomy only for WordNet 1.6;
            # asked once here instead of on every wup_similarity call.
            self._need_root = self._wn_reader.get_version() == "1.6"
        return self._wn_reader

    def fingerprint(self) -> dict:
        fp = wordnet_fingerprint(self._root)
        fp.update(scorer=SCORER_VERSION, lexnames=sorted(self.lexnames))
        return fp

    @property
    def cache_name(self) -> str:
        if self.lexnames == LEXNAMES:
            return self.name
        h = hashlib.sha256("\n".join(sorted(self.lexnames)).encode()).hexdigest()[:10]
        return f"{self.name}-{h}"

    def synsets(self, label: str) -> tuple:
        """The senses that stand for ``label`` (empty if WordNet lacks it)."""
        found = self._synset_memo.get(label)
        if found is None:
            found = self._synset_memo[label] = self._synsets_uncached(label)
        return found

    def _synsets_uncached(self, label: str) -> tuple:
        for form in label_forms(label):
            found = tuple(
                s for s in self._wn.synsets(form, pos="n") if s.lexname() in self.lexnames
            )
            if found:
                return found
        return ()

    def _knows(self, label: str) -> bool:
        return bool(self.synsets(label))

    def score(self, a: str, b: str) -> float | None:
        if a == b:
            return 1.0
        key = (a, b) if a <= b else (b, a)
        try:
            return self._pair_memo[key]
        except KeyError:
            s = self._pair_memo[key] = self._pair_uncached(*key)
            self.computed += 1
            return s

    def _pair_uncached(self, a: str, b: str) -> float | None:
        sa, sb = self.synsets(a), self.synsets(b)
        if not sa or not sb:
            return None
        best = 0.0
        for x in sa:
            for y in sb:
                s = self._wup(x, y)
                if s is not None and s > best:
                    best = s
        return float(min(best, 1.0))

    # -- Wu-Palmer, as nltk's Synset.wup_similarity(simulate_root=True) ------
    #
    # The same arithmetic as NLTK on the same graph, over synset names
    # (NLTK orders and compares synsets by name) with every walk memoised:
    # the ancestors of a sense and their shortest distances, and the
    # shortest and longest path of a synset to the root.

    def _wup(self, x, y) -> float | None:
        """``x.wup_similarity(y)``, the same number."""
        key = (x._name, y._name)
        try:
            return self._sense_memo[key]
        except KeyError:
            pass
        if self._need_root or x._pos != "n" or y._pos != "n":
            s = x.wup_similarity(y)  # a fake root is involved: NLTK's own code
        else:
            s = self._wup_nouns(x, y)
        self._sense_memo[key] = s
        return s

    def _parents(self, s) -> tuple:
        """The hypernyms and instance hypernyms of ``s``, as NLTK walks them."""
        p = self._parent_memo.get(s._name)
        if p is None:
            p = self._parent_memo[s._name] = tuple(s.hypernyms() + s.instance_hypernyms())
        return p

    def _ancestors(self, s) -> dict[str, int]:
        """``s._shortest_hypernym_paths(False)`` by name: s and each ancestor, with its distance."""
        d = self._paths.get(s._name)
        if d is None:
            d = {}
            queue = deque([(s, 0)])
            while queue:
                t, n = queue.popleft()
                if t._name in d:
                    continue
                d[t._name] = n
                self._synset_of[t._name] = t
                queue.extend((h, n + 1) for h in self._parents(t))
            self._paths[s._name] = d
        return d

    def _min_depth(self, name: str) -> int:
        """``Synset.min_depth()``: the shortest path to the root."""
        return self._depth(name, min, self._min_memo)

    def _max_depth(self, name: str) -> int:
        """``Synset.max_depth()``: the longest path to the root."""
        return self._depth(name, max, self._max_memo)

    def _depth(self, name: str, pick, memo: dict[str, int]) -> int:
        """The depth of ``name`` over its hypernym paths, ``pick`` (min or max) choosing one."""
        v = memo.get(name)
        if v is None:
            parents = self._parents(self._synset_of[name])
            for h in parents:
                self._synset_of.setdefault(h._name, h)
            v = 1 + pick(self._depth(h._name, pick, memo) for h in parents) if parents else 0
            memo[name] = v
        return v

    def _distance(self, x: str, dx: dict[str, int], y: str) -> int:
        """``shortest_path_distance`` of x and its ancestor y.

        NLTK takes the least ``dx[t] + dy[t]`` over the common ancestors t;
        every ancestor of y is one of x, so the loop runs over y's only.
        """
        if x == y:
            return 0
        return min(n + dx[t] for t, n in self._paths[y].items())

    def _wup_nouns(self, x, y) -> float | None:
        dx, dy = self._ancestors(x), self._ancestors(y)
        # lowest_common_hypernyms(use_min_depth=True): the deepest common ones
        common = dx.keys() & dy.keys()
        if not common:
            return None
        depths = {t: self._min_depth(t) for t in common}
        deepest = max(depths.values())
        lch = [t for t, d in depths.items() if d == deepest]
        sub = x._name if x._name in lch else min(lch)  # sorted(lch)[0]
        self._ancestors(self._synset_of[sub])
        depth = self._max_depth(sub) + 1
        len1 = self._distance(x._name, dx, sub) + depth
        len2 = self._distance(y._name, dy, sub) + depth
        return (2.0 * depth) / (len1 + len2)
