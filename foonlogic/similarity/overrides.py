"""The user's similarity overrides: pairs and scores that win over every source.

An overrides file is text, one pair a line, tab- or comma-separated::

    # label a <TAB> label b <TAB> score
    corn starch	flour	0.8
    protein powder	milk powder	0.7

Blank lines and ``#`` comments are skipped.  The shipped file is
``kb/data/similarity_overrides.tsv``; ``$FOONLOGIC_SIMILARITY_OVERRIDES``
names another.

Examples
--------
>>> ov = Overrides.from_text("a\\tb\\t0.5\\n# note\\n")
>>> ov.get("b", "a"), ov.get("a", "c")
(0.5, None)
"""

from __future__ import annotations

import os
from collections.abc import Iterator, Mapping
from pathlib import Path

from ..errors import FoonError

__all__ = ["Overrides", "load_overrides", "default_overrides", "DEFAULT_OVERRIDES"]

DEFAULT_OVERRIDES = Path(__file__).resolve().parents[2] / "kb" / "data" / "similarity_overrides.tsv"
"""The overrides file that ships with foonlogic."""


class OverridesError(FoonError):
    """An overrides file is malformed."""


class Overrides:
    """A symmetric map from label pairs to scores.

    Parameters
    ----------
    scores : mapping of (str, str) to float, optional
        The pairs; the order within a pair does not matter.
    """

    def __init__(self, scores: Mapping[tuple[str, str], float] | None = None):
        self._scores: dict[tuple[str, str], float] = {}
        for (a, b), s in dict(scores or {}).items():
            s = float(s)
            if not 0.0 <= s <= 1.0:
                raise ValueError(
                    f"a similarity score is between 0 and 1, not {s!r} for {a!r}/{b!r}"
                )
            if a != b:
                self._scores[_key(a, b)] = s

    @classmethod
    def from_text(cls, text: str, path: str = "<text>") -> Overrides:
        """Read the overrides file format from ``text``.

        Raises
        ------
        OverridesError
            For a line that is not two labels and a score in [0, 1].
        """
        scores = {}
        for n, line in enumerate(text.splitlines(), start=1):
            line = line.split("#", 1)[0].strip()
            if not line:
                continue
            parts = [p.strip() for p in (line.split("\t") if "\t" in line else line.split(","))]
            try:
                a, b, s = parts
                score = float(s)
            except ValueError:
                raise OverridesError(
                    f"{path}:{n}: expected 'label<TAB>label<TAB>score', got {line!r}"
                ) from None
            if not 0.0 <= score <= 1.0:
                raise OverridesError(f"{path}:{n}: a score is between 0 and 1, not {score}")
            scores[(a, b)] = score
        return cls(scores)

    def get(self, a: str, b: str) -> float | None:
        """The override for the pair, or None."""
        return self._scores.get(_key(a, b))

    def items(self) -> Iterator[tuple[tuple[str, str], float]]:
        return iter(self._scores.items())

    def labels(self) -> set[str]:
        """Every label some override mentions."""
        return {x for pair in self._scores for x in pair}

    def __len__(self) -> int:
        return len(self._scores)


def _key(a: str, b: str) -> tuple[str, str]:
    return (a, b) if a <= b else (b, a)


def load_overrides(path: os.PathLike | str) -> Overrides:
    """Read an overrides file.

    Raises
    ------
    FoonPathError
        If the file does not exist.
    OverridesError
        If a line is malformed.
    """
    from ..errors import FoonPathError

    p = Path(path)
    if not p.is_file():
        raise FoonPathError(str(path))
    return Overrides.from_text(p.read_text(encoding="utf-8"), str(path))


_DEFAULT: Overrides | None = None


def default_overrides() -> Overrides:
    """The overrides of ``$FOONLOGIC_SIMILARITY_OVERRIDES`` or the shipped file (read once)."""
    global _DEFAULT
    if _DEFAULT is None:
        path = os.environ.get("FOONLOGIC_SIMILARITY_OVERRIDES") or DEFAULT_OVERRIDES
        _DEFAULT = load_overrides(path) if Path(path).is_file() else Overrides()
    return _DEFAULT
