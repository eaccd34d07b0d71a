"""Motion codes: the tables of chapter 4, decoding and encoding.

The motion taxonomy (chapter 4 of the dissertation) writes a manipulation
as a binary *motion code*: version 1 codes (Table 4.1) have 8 bits,
version 2 codes (Table 4.2) 18.  The tables, the bit layout and the
meaning of every field's bits live in Prolog (``kb/analysis/taxonomy.pl`` and
``kb/data/motion_codes.pl``), and so does the logic: decoding, encoding
and distances are Prolog's (``decode_motion_code/2``,
``encode_motion_code/4``, ``motion_distance/4``), which the functions
here call, so Python and Prolog cannot disagree about a code.
:func:`load_taxonomy` fetches the tables once per process.

A code is a string of ``0``/``1`` characters, most significant bit first.
A *partial* code may hold ``?`` where an attribute is not known (a code
estimated from a trajectory knows only its trajectory bits); distances
skip those positions.

Corrections: the seed text was extracted from a PDF, and a few printed
codes are not valid codes of their table (the worked example of section
4.3.4 has 17 bits; so has *grate*; Table 4.1 swaps the labels of its two
non-contact rows).  :attr:`Taxonomy.corrections` lists each with the
printed and the corrected code and the reason; ``docs/taxonomy.md``
explains them.

Examples
--------
>>> tax = load_taxonomy(2)
>>> tax.code_of("cut")
'111001100100000001'
>>> attrs = decode("111001100100000001")
>>> attrs["interaction"], attrs["passive_structure"], attrs["active_prismatic"]
('contact', 'permanent', 1)
>>> encode(attrs) == "111001100100000001"
True
>>> encode({"active_recurrence": "cyclical", "active_prismatic": 2, "active_revolute": 0},
...        version=2, partial=True)
'???????11000??????'
"""

from __future__ import annotations

import functools
from collections.abc import Mapping
from dataclasses import dataclass
from typing import Any

from ..engine import get_engine
from ..engine.base import Engine
from ..errors import PrologError

__all__ = [
    "Field",
    "Layout",
    "MotionEntry",
    "Correction",
    "Taxonomy",
    "load_taxonomy",
    "load_layout",
    "code_version",
    "decode",
    "encode",
    "is_code",
    "UNKNOWN",
    "call_taxonomy",
]

UNKNOWN = "?"
"""The character of an unknown bit in a partial code."""

# Prolog answers taxonomy questions in a store of its own (it needs no FOON).
_STORE = "foonlogic_taxonomy"


def call_taxonomy(name: str, args: dict | None = None, engine: Engine | None = None) -> Any:
    """Call the taxonomy endpoint ``name``; Prolog's complaints become ``ValueError``.

    The taxonomy's predicates say in their error's context what was wrong
    with a code or an attribute (``kb/analysis/taxonomy.pl``); that text is the
    ``ValueError``'s message.
    """
    try:
        return (engine or get_engine()).call(_STORE, name, args or {})
    except PrologError as exc:
        if exc.type in ("domain_error", "type_error", "existence"):
            raise ValueError(exc.data.get("detail") or str(exc)) from None
        raise


@dataclass(frozen=True)
class Field:
    """One attribute of a motion code: its bits and what they mean.

    Attributes
    ----------
    name : str
        The attribute (``interaction``, ``active_prismatic``, ...).
    start : int
        Its first bit, counting from 1 at the most significant bit.
    width : int
        How many bits it has.
    contact_only : bool
        The attribute describes contact (engagement, duration): it is
        ``"none"``, with zero bits, exactly when the motion is non-contact.
    values : tuple of (str, object)
        ``(bits, value)`` pairs; a value may appear under one bits string only.
    """

    name: str
    start: int
    width: int
    contact_only: bool
    values: tuple[tuple[str, Any], ...]

    @property
    def slice(self) -> slice:
        """The field's characters in a code string."""
        return slice(self.start - 1, self.start - 1 + self.width)


@dataclass(frozen=True)
class Layout:
    """The bit layout of one version of the motion codes, with distance weights.

    Attributes
    ----------
    version : int
        1 or 2.
    length : int
        The number of bits of a code (8 or 18).
    fields : tuple of Field
        The attributes in code order.
    weights : dict
        For each metric (``hamming``, ``contact``, ``trajectory``,
        ``combined``), the weight of a differing bit at each position.
    """

    version: int
    length: int
    fields: tuple[Field, ...]
    weights: Mapping[str, tuple[int, ...]]

    def field(self, name: str) -> Field:
        """The field called ``name``.

        Raises
        ------
        KeyError
            If the layout has no such field.
        """
        for f in self.fields:
            if f.name == name:
                return f
        raise KeyError(name)

    def __hash__(self) -> int:
        return hash((self.version, self.length, self.fields))


@dataclass(frozen=True)
class MotionEntry:
    """A motion of a taxonomy table: its label and its code."""

    label: str
    code: str
    version: int


@dataclass(frozen=True)
class Correction:
    """A code the seed prints that is not a valid code, and what is used instead."""

    version: int
    labels: tuple[str, ...]
    printed: str
    corrected: str
    reason: str

    def to_json(self) -> dict:
        """``{"version", "labels", "printed", "corrected", "reason"}``."""
        return {
            "version": self.version,
            "labels": list(self.labels),
            "printed": self.printed,
            "corrected": self.corrected,
            "reason": self.reason,
        }


@dataclass(frozen=True)
class Taxonomy:
    """One version's table of motion codes (Table 4.1 or 4.2), in table order.

    Attributes
    ----------
    layout : Layout
        The version's bit layout.
    entries : tuple of MotionEntry
        One per motion label, in table order (labels are unique).
    corrections : tuple of Correction
        Where the seed prints something else (for this version).
    """

    layout: Layout
    entries: tuple[MotionEntry, ...]
    corrections: tuple[Correction, ...]

    @property
    def version(self) -> int:
        return self.layout.version

    def labels(self) -> list[str]:
        """Every motion label, in table order."""
        return [e.label for e in self.entries]

    def codes(self) -> list[str]:
        """Every distinct code, in table order."""
        return list(dict.fromkeys(e.code for e in self.entries))

    def code_of(self, label: str) -> str:
        """The code of motion ``label`` as the table writes it.

        Raises
        ------
        KeyError
            If the table has no such label (see :func:`motion_codes` in
            :mod:`foonlogic.taxonomy` for FOON labels).
        """
        for e in self.entries:
            if e.label == label:
                return e.code
        raise KeyError(label)

    def labels_of(self, code: str) -> list[str]:
        """The labels that share ``code``, in table order (``[]`` if none)."""
        return [e.label for e in self.entries if e.code == code]

    def __contains__(self, label: object) -> bool:
        return any(e.label == label for e in self.entries)


def _version_number(version: int | str) -> int:
    if isinstance(version, str) and version.lower().lstrip("v") in ("1", "2"):
        return int(version.lower().lstrip("v"))
    if version in (1, 2) and not isinstance(version, bool):
        return int(version)
    raise ValueError(f"motion code version must be 1 or 2, not {version!r}")


@functools.cache
def _layout(version: int, engine: Engine) -> Layout:
    d = engine.call(_STORE, "motion_layout", {"version": version})
    fields = tuple(
        Field(
            f["name"],
            int(f["start"]),
            int(f["width"]),
            bool(f["contact_only"]),
            tuple((v["bits"], v["value"]) for v in f["values"]),
        )
        for f in d["fields"]
    )
    weights = {k: tuple(int(w) for w in ws) for k, ws in d["weights"].items()}
    return Layout(version, int(d["length"]), fields, weights)


@functools.cache
def _taxonomy(version: int, engine: Engine) -> Taxonomy:
    layout = _layout(version, engine)
    entries = tuple(
        MotionEntry(label, row["code"], version)
        for row in engine.call(_STORE, "motion_codes", {"version": version})
        for label in row["labels"]
    )
    corrections = tuple(
        Correction(
            int(c["version"].lstrip("v")),
            tuple(c["labels"]),
            c["printed"],
            c["corrected"],
            c["reason"],
        )
        for c in engine.call(_STORE, "motion_code_corrections", {})
        if int(c["version"].lstrip("v")) == version
    )
    return Taxonomy(layout, entries, corrections)


def load_layout(version: int | str = 2, engine: Engine | None = None) -> Layout:
    """The bit layout of ``version`` codes, from ``kb/analysis/taxonomy.pl`` (cached).

    Raises
    ------
    ValueError
        For a version other than 1 and 2.
    """
    return _layout(_version_number(version), engine or get_engine())


def load_taxonomy(version: int | str = 2, engine: Engine | None = None) -> Taxonomy:
    """The table of ``version`` motion codes, from the Prolog facts (cached).

    Parameters
    ----------
    version : {1, 2}
        Table 4.1 (1) or Table 4.2 (2).
    engine : Engine, optional
        The Prolog bridge; the process's engine by default.

    Raises
    ------
    ValueError
        For a version other than 1 and 2.
    """
    return _taxonomy(_version_number(version), engine or get_engine())


def code_version(code: str, *, engine: Engine | None = None) -> int:
    """The version of ``code`` by its length: 1 for 8 characters, 2 for 18.

    Raises
    ------
    ValueError
        For another length, or characters other than ``0``, ``1`` and ``?``.
    """
    if not isinstance(code, str):
        raise TypeError(f"a motion code is a string, not {type(code).__name__}")
    return int(call_taxonomy("motion_code_version", {"code": code}, engine))


def is_code(text: str, *, engine: Engine | None = None) -> bool:
    """Whether ``text`` is a (possibly partial) motion code of either version."""
    try:
        code_version(text, engine=engine)
    except (TypeError, ValueError):
        return False
    return True


def decode(code: str, *, engine: Engine | None = None) -> dict[str, Any]:
    """The named attributes of ``code``, in code order, plus ``version``.

    A partial code decodes its unknown fields (any ``?`` among their bits)
    to ``None``.

    Raises
    ------
    ValueError
        If ``code`` is not a code, or a field's bits are no branch of the
        taxonomy tree (a structure ``01``; contact bits in a non-contact code).

    Examples
    --------
    >>> decode("000000000001000001")["active_revolute"]
    1
    >>> decode("000000000001000001")["engagement"]
    'none'
    """
    if not isinstance(code, str):
        raise TypeError(f"a motion code is a string, not {type(code).__name__}")
    return {name: value for name, value in call_taxonomy("motion_decode", {"code": code}, engine)}


def encode(
    attributes: Mapping[str, Any],
    version: int | str | None = None,
    *,
    partial: bool = False,
    engine: Engine | None = None,
) -> str:
    """The code of ``attributes``: the inverse of :func:`decode`.

    Parameters
    ----------
    attributes : mapping
        A value per field (``decode``'s keys; ``version`` is allowed).  For
        a non-contact motion the contact-only fields may be left out.
    version : {1, 2}, optional
        The code version; default ``attributes["version"]``, else 2.
    partial : bool
        Allow missing fields (or ``None`` values): their bits become ``?``.

    Raises
    ------
    ValueError
        If a name is not a field of the code, a value is not one its field
        can take, or (unless ``partial``) a field is missing.
    """
    if version is None:
        version = attributes.get("version") or 2
    version = _version_number(version)
    attrs = dict(attributes)
    if attrs.get("version") is not None:
        attrs["version"] = f"v{_version_number(attrs['version'])}"
    return str(
        call_taxonomy(
            "motion_encode",
            {"version": version, "attributes": attrs, "partial": bool(partial)},
            engine,
        )
    )
