"""Distances between motion codes and the motions nearest a code or label.

Two metrics of section 4.4.3.1 of the dissertation: the Hamming distance
(how many bits differ) and a weighted distance that charges each
differing bit by what it means.  The weights come from
``kb/analysis/taxonomy.pl`` (``motion_weight/4``), with α = 5 and β = 2:

================  ==============  =======  =======  ==========  ========
attribute class   v2 bits         v1 bits  contact  trajectory  combined
================  ==============  =======  =======  ==========  ========
interaction       1               1        α        1           α
contact sub-attr  2-7             2-4, 7   β        1           β
recurrence        8, 13           --       1        β           β
trajectory type   9-12, 14-17     5-6      1        α           α
descriptor        18              8        1        1           β
================  ==============  =======  =======  ==========  ========

``combined`` is the paragraph of section 4.4.3.1 read literally (α for a
different interaction type or trajectory type, β for the contact
sub-attributes, recurrence and the active-object descriptor); its
positions are those of the 11-bit code the paragraph counts (1st MSB
interaction, 2nd-5th contact, 6th recurrence, 7th-10th trajectory, 11th
descriptor) carried over to the active *and* passive halves of the 18-bit
code, with the passive structure bits joining the contact sub-attributes.
``contact`` and ``trajectory`` are the two emphases of Figs. 4.7a and
4.7b: the named classes weighted, every other bit 1.  Each is a weighted
Hamming distance with positive weights, hence a metric.

Positions that hold ``?`` in either code (a partial code) are skipped.

Examples
--------
>>> distance("000000000001000001", "000000010100000001")          # pour, sprinkle
3
>>> [n.label for n in nearest("pour", metric="contact")][:1]
['sprinkle']
"""

from __future__ import annotations

from collections.abc import Iterable, Sequence
from dataclasses import dataclass

import numpy as np

from ..engine.base import Engine
from .codes import call_taxonomy, code_version, is_code, load_layout, load_taxonomy

__all__ = ["METRICS", "Neighbour", "weights", "distance", "distance_matrix", "nearest"]

METRICS = ("hamming", "contact", "trajectory", "combined")
"""The metrics :func:`distance` knows."""


@dataclass(frozen=True)
class Neighbour:
    """A motion of the table and its distance to a query."""

    label: str
    code: str
    distance: int

    def to_json(self) -> dict:
        """``{"label", "code", "distance"}``."""
        return {"label": self.label, "code": self.code, "distance": self.distance}


def weights(
    version: int = 2, metric: str = "hamming", *, engine: Engine | None = None
) -> np.ndarray:
    """The weight of a differing bit at each position under ``metric``.

    Raises
    ------
    ValueError
        For an unknown metric or version.
    """
    _check_metric(metric)
    return np.asarray(load_layout(version, engine).weights[metric], dtype=np.int64)


def _check_metric(metric: str) -> None:
    if metric not in METRICS:
        raise ValueError(f"unknown metric {metric!r}; use one of {', '.join(METRICS)}")


def distance(
    code1: str, code2: str, metric: str = "hamming", *, engine: Engine | None = None
) -> int:
    """The ``metric`` distance between two codes of one version (``motion_distance/4``).

    Raises
    ------
    ValueError
        If a code is malformed, the versions differ, or the metric is unknown.
    """
    return int(
        call_taxonomy("motion_distance", {"metric": metric, "code1": code1, "code2": code2}, engine)
    )


def distance_matrix(
    codes: Sequence[str], metric: str = "hamming", *, engine: Engine | None = None
) -> np.ndarray:
    """The matrix of pairwise ``metric`` distances between ``codes`` (one version).

    Computed by ``motion_distance_matrix/3`` in Prolog.

    Raises
    ------
    ValueError
        As :func:`distance`.
    """
    if not codes:
        return np.zeros((0, 0), dtype=np.int64)
    rows = call_taxonomy("motion_distance_matrix", {"metric": metric, "codes": list(codes)}, engine)
    return np.asarray(rows, dtype=np.int64).reshape(len(codes), len(codes))


def nearest(
    query: str,
    metric: str = "hamming",
    *,
    version: int | None = None,
    top: int | None = None,
    include_self: bool = False,
    labels: Iterable[str] | None = None,
    engine: Engine | None = None,
) -> list[Neighbour]:
    """The motions of a table nearest ``query``, nearest first (ties in table order).

    The ranking is Prolog's ``nearest_motions/5``.

    Parameters
    ----------
    query : str
        A (possibly partial) code, or a motion label of the table.
    metric : str
        One of :data:`METRICS`.
    version : {1, 2}, optional
        The table; by default the query code's version, or 2 for a label.
    top : int, optional
        Only the first ``top`` neighbours.
    include_self : bool
        For a label query, keep the label itself (at distance 0).
    labels : iterable of str, optional
        Rank only these labels of the table.

    Raises
    ------
    UnknownLabelError
        If ``query`` is neither a code nor a label of the table.
    """
    from ..errors import UnknownLabelError

    if is_code(query, engine=engine):
        version = version or code_version(query, engine=engine)
        if code_version(query, engine=engine) != version:
            raise ValueError(f"{query!r} is not a version {version} code")
    else:
        version = version or 2
        tax = load_taxonomy(version, engine)
        if query not in tax:
            near = _spelled_like(query, tax.labels())
            raise UnknownLabelError(query, near, kind=f"version {version} taxonomy motion")
    ranked = call_taxonomy(
        "motion_nearest",
        {"version": version, "query": query, "metric": metric, "include_self": include_self},
        engine,
    )
    wanted = None if labels is None else set(labels)
    out = [
        Neighbour(r["label"], r["code"], int(r["distance"]))
        for r in ranked
        if wanted is None or r["label"] in wanted
    ]
    return out[:top] if top is not None else out


def _spelled_like(word: str, labels: list[str], n: int = 3) -> tuple[str, ...]:
    import difflib

    return tuple(difflib.get_close_matches(word, labels, n=n, cutoff=0.6))
