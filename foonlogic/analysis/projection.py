"""The one-mode projection of a FOON's objects (section 3.2, Fig. 3.1).

A FOON is bipartite: object nodes and motion nodes.  Its one-mode
projection keeps only the objects and makes every input object of a
functional unit point straight at every output object of that unit.
Objects are identified as the hierarchy level says (label only at level
1; label and states at level 2; label, states and ingredients at level
3).  The graph is simple and directed: an edge is there once however
many units give it, and an object never points at itself (at level 1 the
bowl that goes in and comes out of most units would otherwise get a
self-loop from each).

The graph comes from Prolog (``projection/3`` of ``kb/analysis/network.pl``),
nodes in Prolog's standard order.

Examples
--------
>>> g = Projection.from_edges(["a", "b", "c"], [("a", "b"), ("b", "c")])
>>> g.adjacency().astype(int).tolist()
[[0, 1, 0], [0, 0, 1], [0, 0, 0]]
"""

from __future__ import annotations

from collections.abc import Iterable
from dataclasses import dataclass

import numpy as np

from ..kb import KnowledgeBase, _level
from ..model import Node, node_from_any

__all__ = ["Projection", "projection"]


@dataclass(frozen=True)
class Projection:
    """A one-mode projection: object nodes and directed edges between them.

    Attributes
    ----------
    nodes : tuple of Node
        The objects, cut to ``level`` (:meth:`Node.at_level`).
    edges : tuple of (int, int)
        ``(i, j)`` for an edge from ``nodes[i]`` to ``nodes[j]``; sorted,
        without duplicates or self-loops.
    level : int or None
        The hierarchy level the graph was made at (None for a toy graph).
    """

    nodes: tuple[Node, ...]
    edges: tuple[tuple[int, int], ...]
    level: int | None = None

    def __post_init__(self) -> None:
        n = len(self.nodes)
        for i, j in self.edges:
            if not (0 <= i < n and 0 <= j < n):
                raise ValueError(f"edge ({i}, {j}) names a node outside 0..{n - 1}")
            if i == j:
                raise ValueError(f"the projection has no self-loops, but got ({i}, {j})")

    @classmethod
    def from_edges(
        cls, nodes: Iterable, edges: Iterable[tuple], level: int | None = None
    ) -> Projection:
        """A projection from nodes (Nodes, labels or JSON dicts) and edges between them.

        Edges name nodes by index or by the same value as in ``nodes``;
        duplicates and self-loops are dropped.
        """
        node_list = [node_from_any(n) for n in nodes]
        index = {n: i for i, n in enumerate(node_list)}
        out = set()
        for a, b in edges:
            i = a if isinstance(a, int) else index[node_from_any(a)]
            j = b if isinstance(b, int) else index[node_from_any(b)]
            if i != j:
                out.add((i, j))
        return cls(tuple(node_list), tuple(sorted(out)), level)

    def __len__(self) -> int:
        return len(self.nodes)

    def index(self, node) -> int:
        """The index of ``node`` (a Node, label or JSON dict).

        Raises
        ------
        KeyError
            If the projection has no such node.
        """
        want = node_from_any(node)
        for i, n in enumerate(self.nodes):
            if n == want:
                return i
        raise KeyError(str(want))

    def adjacency(self) -> np.ndarray:
        """The matrix ``M`` (float) with ``M[i, j] = 1`` for an edge ``i -> j``.

        This is the *transpose* of the adjacency matrix of Newman's
        convention (``A[i, j] = 1`` for an edge ``j -> i``) that the
        dissertation's equation 3.1 uses: ``M = Aᵀ``.
        """
        m = np.zeros((len(self.nodes), len(self.nodes)))
        if self.edges:
            ij = np.asarray(self.edges)
            m[ij[:, 0], ij[:, 1]] = 1.0
        return m


def projection(kb: KnowledgeBase, level: int = 1) -> Projection:
    """The one-mode projection of ``kb``'s objects at hierarchy ``level``.

    Raises
    ------
    ValueError
        For a level other than 1, 2 and 3.
    """
    d = kb.call("projection", level=_level(level))
    nodes = tuple(Node.from_json(n).at_level(level) for n in d["nodes"])
    return Projection(nodes, tuple((int(i), int(j)) for i, j in d["edges"]), level)
