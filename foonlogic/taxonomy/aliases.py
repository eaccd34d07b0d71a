"""Motion aliases (Table 3.2) and FOON motion labels seen through the taxonomy.

Both come from Prolog: the alias classes from ``kb/analysis/aliases.pl``, the
link from a FOON motion label to taxonomy motions from
``motion_taxon/3`` of ``kb/analysis/taxonomy.pl``.

Examples
--------
>>> alias_classes("sprinkle")
['place', 'shake']
>>> "stir" in alias_motions("mix")
True
>>> [(m.taxon, m.code) for m in motion_codes("dice")]
[('cut', '111001100100000001')]
>>> motion_codes("cook and stir")
[]
"""

from __future__ import annotations

from dataclasses import dataclass

from ..engine import get_engine
from ..engine.base import Engine
from ..errors import PrologError, UnknownLabelError
from .codes import _STORE, _version_number

__all__ = [
    "TaxonCode",
    "alias_classes",
    "alias_motions",
    "all_alias_classes",
    "motion_codes",
    "motion_code",
]


@dataclass(frozen=True)
class TaxonCode:
    """A FOON motion label, the taxonomy motion it stands for and that motion's code."""

    motion: str
    taxon: str
    code: str
    version: int

    def to_json(self) -> dict:
        """``{"motion", "taxon", "code", "version"}``."""
        return {
            "motion": self.motion,
            "taxon": self.taxon,
            "code": self.code,
            "version": self.version,
        }


def _call(name: str, engine: Engine | None, **args):
    return (engine or get_engine()).call(_STORE, name, args)


def alias_classes(label: str, *, engine: Engine | None = None) -> list[str]:
    """The alias classes of Table 3.2 that cover motion ``label`` (``[]`` if none).

    A bare label matches the table's qualified ones: ``"turn on"`` is in
    ``rotate`` (a knob) and ``press`` (a button).
    """
    return list(_call("motion_alias_classes", engine, label=str(label)))


def alias_motions(alias: str, *, engine: Engine | None = None) -> list[str]:
    """The motion types alias class ``alias`` covers, in table order.

    Raises
    ------
    UnknownLabelError
        If ``alias`` is not a class of Table 3.2.
    """
    try:
        return list(_call("alias_motions", engine, alias=str(alias)))
    except PrologError as exc:
        if "motion_alias" in str(exc.data.get("formal", "")) or "motion_alias" in str(exc):
            classes = [d["alias"] for d in all_alias_classes(engine=engine)]
            import difflib

            near = tuple(difflib.get_close_matches(alias, classes, n=3, cutoff=0.5))
            raise UnknownLabelError(alias, near, kind="alias class") from exc
        raise


def all_alias_classes(*, engine: Engine | None = None) -> list[dict]:
    """Every alias class as ``{"alias", "motions"}``, in table order."""
    return list(_call("alias_classes", engine))


def motion_codes(motion: str, version: int = 2, *, engine: Engine | None = None) -> list[TaxonCode]:
    """The taxonomy motions (and codes) FOON motion label ``motion`` stands for.

    The label itself if the table has it; else a synonym of
    ``kb/data/motion_codes.pl`` (``dice`` is ``cut``); else the table's
    qualified forms of the verb (``flip`` is ``flip (hand)``, ``flip
    (turner)``, ``flip (spatula)``).  The first is the preferred one;
    ``[]`` when the taxonomy does not cover the motion.
    """
    v = _version_number(version)
    rows = _call("motion_taxa", engine, motion=str(motion), version=v)
    return [TaxonCode(motion, r["taxon"], r["code"], v) for r in rows]


def motion_code(motion: str, version: int = 2, *, engine: Engine | None = None) -> str | None:
    """The preferred code of FOON motion label ``motion``, or ``None`` if it has none."""
    found = motion_codes(motion, version, engine=engine)
    return found[0].code if found else None
