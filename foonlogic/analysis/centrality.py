"""Object centrality in the one-mode projection (section 3.2 of the dissertation).

Three measures, for a :class:`~foonlogic.analysis.projection.Projection`:

- **degree**: the out-degree, the number of objects an object is turned
  into or used to make; the dissertation prioritises out-degree because
  an object matters as an *input*.
- **Katz**: ``x = β (I − α Aᵀ)⁻¹ · 1`` with β = 1 (eq. 3.2-3.3), where A
  is the adjacency matrix in Newman's convention (``A[i, j] = 1`` for an
  edge j → i).  The transpose is what section 3.2.1 asks for: with it,
  ``x_i = 1 + α Σ_{i→j} x_j``, so an object is central when it feeds
  central objects, and inputs get the higher values.  In code ``Aᵀ`` is
  :meth:`Projection.adjacency` (``M[i, j] = 1`` for i → j).
- **eigenvector**: ``Aᵀ x = κ₁ x`` with x > 0, normalised to unit length
  -- defined (unique and positive, by Perron-Frobenius) only when the
  projection is strongly connected.  A FOON's projection never is (raw
  ingredients have no input edges, served dishes no output edges), which
  is the zero-centrality problem that makes the dissertation prefer
  Katz; :func:`eigenvector_centrality` then returns ``None`` and says why,
  rather than a vector that is zero outside one component.

The Katz factor α must stay below 1/κ₁, κ₁ being the largest eigenvalue
of A by magnitude (its spectral radius), or the series behind the
inverse diverges.  By default α = 0.9/κ₁ (:data:`KATZ_FRACTION`): close
enough to the bound for far-reaching influence to count, far enough for
a well-conditioned solve.  The spectral radius of a 0/1 matrix is 0 when
the graph is acyclic and at least 1 otherwise (a directed cycle alone
has κ₁ = 1), so the default is written α = 0.9/max(κ₁, 1): for a DAG,
where every α gives a finite sum, α = 0.9, the value of the smallest
cyclic case.  An explicit α overrides the default and must be positive
and, when κ₁ > 0, below 1/κ₁.

κ₁ is computed per strongly connected component (the spectrum of a
graph is the union of its components' spectra; one-node components
without self-loops contribute 0), which keeps it cheap on FOON's mostly
acyclic projections.

Examples
--------
>>> from foonlogic.analysis.projection import Projection
>>> chain = Projection.from_edges(["a", "b", "c"], [("a", "b"), ("b", "c")])
>>> out_degree(chain).tolist()
[1, 1, 0]
>>> katz_centrality(chain, alpha=0.5).tolist()       # 1 + .5(1 + .5), 1 + .5, 1
[1.75, 1.5, 1.0]
>>> eigenvector_centrality(chain) is None
True
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..kb import KnowledgeBase
from ..model import Node
from .projection import Projection, projection

__all__ = [
    "KATZ_FRACTION",
    "DENSE_LIMIT",
    "SORT_KEYS",
    "ObjectCentrality",
    "CentralityReport",
    "out_degree",
    "in_degree",
    "strongly_connected_components",
    "spectral_radius",
    "katz_alpha",
    "katz_centrality",
    "eigenvector_centrality",
    "eigenvector_status",
    "centrality",
    "centrality_of",
]

KATZ_FRACTION = 0.9
"""The default Katz factor as a fraction of 1/κ₁: α = 0.9/max(κ₁, 1)."""

SORT_KEYS = ("katz", "degree", "eigenvector")
"""What a :class:`CentralityReport` can be ranked by."""


DENSE_LIMIT = 1500
"""Graphs (or components) up to this many nodes are solved with dense linear
algebra; larger ones by iteration over the edge list, which needs no n x n
matrix (a level-2 projection of 10,000 units has 20,000 objects)."""


def _edges(g: Projection) -> tuple[np.ndarray, np.ndarray]:
    if not g.edges:
        return np.zeros(0, dtype=np.int64), np.zeros(0, dtype=np.int64)
    e = np.asarray(g.edges, dtype=np.int64)
    return e[:, 0], e[:, 1]


def out_degree(g: Projection) -> np.ndarray:
    """The out-degree of every node (integers, in node order)."""
    src, _ = _edges(g)
    return np.bincount(src, minlength=len(g.nodes)).astype(np.int64)


def in_degree(g: Projection) -> np.ndarray:
    """The in-degree of every node (integers, in node order)."""
    _, dst = _edges(g)
    return np.bincount(dst, minlength=len(g.nodes)).astype(np.int64)


def _matvec(src: np.ndarray, dst: np.ndarray, x: np.ndarray, n: int) -> np.ndarray:
    """(Aᵀ x)_i = Σ_{i→j} x_j over an edge list."""
    return np.bincount(src, weights=x[dst], minlength=n)


def _perron(
    src: np.ndarray, dst: np.ndarray, n: int, tol: float = 1e-12, max_iter: int = 100_000
) -> tuple[float, np.ndarray]:
    """Spectral radius and Perron vector of a strongly connected graph's Aᵀ.

    Dense eigen-decomposition up to DENSE_LIMIT nodes; beyond, power
    iteration on Aᵀ + I, which is primitive (aperiodic) for an irreducible
    Aᵀ, so it converges even where Aᵀ alone would oscillate.
    """
    if n <= DENSE_LIMIT:
        m = np.zeros((n, n))
        m[src, dst] = 1.0
        vals, vecs = np.linalg.eig(m)
        i = int(np.argmax(vals.real))
        x = np.abs(vecs[:, i].real)
        return float(np.max(np.abs(vals))), x / np.linalg.norm(x)
    x = np.full(n, 1 / np.sqrt(n))
    lam = 0.0
    for _ in range(max_iter):
        y = _matvec(src, dst, x, n) + x
        norm = np.linalg.norm(y)
        y /= norm
        done = np.max(np.abs(y - x)) < tol
        x, lam = y, float(norm)
        if done:
            break
    return float(lam - 1.0), x


def strongly_connected_components(g: Projection) -> list[list[int]]:
    """The strongly connected components (lists of node indices), by Tarjan's algorithm.

    Iterative, so deep graphs do not hit Python's recursion limit.

    Examples
    --------
    >>> from foonlogic.analysis.projection import Projection
    >>> g = Projection.from_edges(["a", "b", "c"], [("a", "b"), ("b", "a"), ("b", "c")])
    >>> sorted(sorted(c) for c in strongly_connected_components(g))
    [[0, 1], [2]]
    """
    n = len(g.nodes)
    succ: list[list[int]] = [[] for _ in range(n)]
    for i, j in g.edges:
        succ[i].append(j)
    index = [-1] * n
    low = [0] * n
    on_stack = [False] * n
    stack: list[int] = []
    comps: list[list[int]] = []
    counter = 0
    for root in range(n):
        if index[root] != -1:
            continue
        work = [(root, 0)]
        index[root] = low[root] = counter
        counter += 1
        stack.append(root)
        on_stack[root] = True
        while work:
            v, k = work[-1]
            if k < len(succ[v]):
                work[-1] = (v, k + 1)
                w = succ[v][k]
                if index[w] == -1:
                    index[w] = low[w] = counter
                    counter += 1
                    stack.append(w)
                    on_stack[w] = True
                    work.append((w, 0))
                elif on_stack[w]:
                    low[v] = min(low[v], index[w])
            else:
                work.pop()
                if work:
                    u = work[-1][0]
                    low[u] = min(low[u], low[v])
                if low[v] == index[v]:
                    comp = []
                    while True:
                        w = stack.pop()
                        on_stack[w] = False
                        comp.append(w)
                        if w == v:
                            break
                    comps.append(comp)
    return comps


def spectral_radius(g: Projection) -> float:
    """κ₁: the largest magnitude of an eigenvalue of the adjacency matrix (0 for a DAG)."""
    src, dst = _edges(g)
    comp_of = np.full(len(g.nodes), -1, dtype=np.int64)
    comps = [c for c in strongly_connected_components(g) if len(c) > 1]
    for k, comp in enumerate(comps):
        comp_of[comp] = k
    best = 0.0
    inside = (comp_of[src] >= 0) & (comp_of[src] == comp_of[dst])
    for k, comp in enumerate(comps):
        local = np.full(len(g.nodes), -1, dtype=np.int64)
        local[comp] = np.arange(len(comp))
        mine = inside & (comp_of[src] == k)
        rho, _ = _perron(local[src[mine]], local[dst[mine]], len(comp))
        best = max(best, rho)
    return best


def katz_alpha(
    g: Projection, fraction: float = KATZ_FRACTION, *, kappa1: float | None = None
) -> float:
    """The default Katz factor α = ``fraction``/max(κ₁, 1).

    Raises
    ------
    ValueError
        Unless 0 < ``fraction`` < 1.
    """
    if not 0 < fraction < 1:
        raise ValueError(f"the Katz fraction of 1/κ₁ must be in (0, 1), not {fraction}")
    k = spectral_radius(g) if kappa1 is None else kappa1
    return fraction / max(k, 1.0)


def _check_alpha(alpha: float, kappa1: float) -> None:
    if not alpha > 0:
        raise ValueError(f"the Katz factor α must be positive, not {alpha}")
    if kappa1 > 0 and alpha * kappa1 >= 1 - 1e-12:
        raise ValueError(
            f"the Katz factor α = {alpha} is not below 1/κ₁ = {1 / kappa1:.6g} "
            f"(κ₁ = {kappa1:.6g}, the largest eigenvalue): the series diverges"
        )


def katz_centrality(
    g: Projection,
    alpha: float | None = None,
    beta: float = 1.0,
    *,
    kappa1: float | None = None,
    tol: float = 1e-13,
    max_iter: int = 1_000_000,
) -> np.ndarray:
    """Katz centrality ``x = β (I − α Aᵀ)⁻¹ · 1`` of every node.

    Parameters
    ----------
    g : Projection
    alpha : float, optional
        The factor α; default :func:`katz_alpha` (0.9/max(κ₁, 1)).
    beta : float
        The constant every node gets (1, the dissertation's choice).
    kappa1 : float, optional
        κ₁ if already known (saves computing it again).
    tol, max_iter
        For graphs above :data:`DENSE_LIMIT` nodes, the series is summed
        until a term is below ``tol`` times the sum (at most ``max_iter``
        terms); smaller graphs are solved exactly.

    Raises
    ------
    ValueError
        If ``alpha`` is not positive or not below 1/κ₁.
    """
    k = spectral_radius(g) if kappa1 is None else kappa1
    a = katz_alpha(g, kappa1=k) if alpha is None else float(alpha)
    _check_alpha(a, k)
    n = len(g.nodes)
    if n == 0:
        return np.zeros(0)
    if n <= DENSE_LIMIT:
        return beta * np.linalg.solve(np.eye(n) - a * g.adjacency(), np.ones(n))
    # x = β Σ_k (αAᵀ)^k 1, summed until the terms vanish (they shrink by
    # about ακ₁ per step; on the acyclic part they stop after the longest path)
    src, dst = _edges(g)
    term = np.full(n, float(beta))
    x = term.copy()
    for _ in range(max_iter):
        term = a * _matvec(src, dst, term, n)
        x += term
        if np.max(np.abs(term)) <= tol * np.max(np.abs(x)):
            return x
    raise ValueError(
        f"Katz centrality did not converge in {max_iter} steps "
        f"(α κ₁ = {a * k:.6g} is too close to 1)"
    )


def eigenvector_status(g: Projection) -> str | None:
    """Why eigenvector centrality is not defined for ``g``, or None if it is."""
    n = len(g.nodes)
    if n < 2:
        return "the projection has fewer than two objects"
    if not g.edges:
        return "the projection has no edges (κ₁ = 0)"
    comps = strongly_connected_components(g)
    if len(comps) > 1:
        big = max(len(c) for c in comps)
        return (
            f"the projection is not strongly connected ({len(comps)} strongly connected "
            f"components, the largest has {big} of {n} objects): the principal "
            f"eigenvector is zero or not unique outside one component"
        )
    return None


def eigenvector_centrality(g: Projection) -> np.ndarray | None:
    """Eigenvector centrality (``Aᵀ x = κ₁ x``, x > 0, ‖x‖ = 1), or None where undefined.

    Defined when the projection is strongly connected (and has two nodes
    or more); see :func:`eigenvector_status` for the reason otherwise.

    Examples
    --------
    >>> from foonlogic.analysis.projection import Projection
    >>> cycle = Projection.from_edges("abc", [("a", "b"), ("b", "c"), ("c", "a")])
    >>> np.round(eigenvector_centrality(cycle), 4).tolist()
    [0.5774, 0.5774, 0.5774]
    """
    if eigenvector_status(g) is not None:
        return None
    src, dst = _edges(g)
    return _perron(src, dst, len(g.nodes))[1]


@dataclass(frozen=True)
class ObjectCentrality:
    """One object and its centralities (eigenvector None where undefined)."""

    node: Node
    degree: int
    in_degree: int
    katz: float
    eigenvector: float | None

    def to_json(self) -> dict:
        """``{"label", "states", "ingredients", "degree", "katz", "eigenvector"}``."""
        d = self.node.to_json()
        return {
            "label": d["label"],
            "states": d["states"],
            "ingredients": d["ingredients"],
            "degree": self.degree,
            "katz": round(self.katz, 6),
            "eigenvector": None if self.eigenvector is None else round(self.eigenvector, 6),
        }


@dataclass(frozen=True)
class CentralityReport:
    """The centralities of every object of a projection, highest first.

    Attributes
    ----------
    level : int or None
        The hierarchy level of the projection.
    alpha : float
        The Katz factor used.
    kappa1 : float
        The spectral radius κ₁ of the projection.
    eigenvector_reason : str or None
        Why eigenvector centrality is undefined (None if it is defined).
    by : str
        What the rows are ranked by (``katz``, ``degree``, ``eigenvector``).
    rows : tuple of ObjectCentrality
        Highest first; ties by degree, then Katz, then label.
    edges : int
        The number of edges of the projection.
    """

    level: int | None
    alpha: float
    kappa1: float
    eigenvector_reason: str | None
    by: str
    rows: tuple[ObjectCentrality, ...]
    edges: int

    def top(self, n: int | None) -> tuple[ObjectCentrality, ...]:
        """The first ``n`` rows (all of them for None)."""
        return self.rows if n is None else self.rows[:n]

    def ranked(self, by: str) -> tuple[ObjectCentrality, ...]:
        """The rows ranked by ``by`` instead (same tie-breaks)."""
        return tuple(sorted(self.rows, key=_sort_key(by)))

    def to_json(self, top: int | None = None) -> list[dict]:
        """The rows (``top`` first) as the JSON objects of :meth:`ObjectCentrality.to_json`."""
        return [r.to_json() for r in self.top(top)]


def _sort_key(by: str):
    if by not in SORT_KEYS:
        raise ValueError(f"rank by one of {', '.join(SORT_KEYS)}, not {by!r}")

    def key(r: ObjectCentrality):
        main = {
            "katz": r.katz,
            "degree": r.degree,
            "eigenvector": r.eigenvector if r.eigenvector is not None else 0.0,
        }[by]
        return (-main, -r.degree, -r.katz, str(r.node))

    return key


def centrality_of(
    g: Projection, *, alpha: float | None = None, fraction: float = KATZ_FRACTION, by: str = "katz"
) -> CentralityReport:
    """Degree, Katz and eigenvector centrality of every object of ``g``.

    Parameters
    ----------
    g : Projection
    alpha : float, optional
        The Katz factor; default ``fraction``/max(κ₁, 1).
    fraction : float
        The default α as a fraction of 1/κ₁ (:data:`KATZ_FRACTION`).
    by : {"katz", "degree", "eigenvector"}
        What to rank the rows by.

    Raises
    ------
    ValueError
        For a bad α, fraction or ranking key.
    """
    key = _sort_key(by)
    k = spectral_radius(g)
    a = katz_alpha(g, fraction, kappa1=k) if alpha is None else float(alpha)
    katz = katz_centrality(g, a, kappa1=k)
    eig = eigenvector_centrality(g)
    outd, ind = out_degree(g), in_degree(g)
    rows = [
        ObjectCentrality(
            node, int(outd[i]), int(ind[i]), float(katz[i]), None if eig is None else float(eig[i])
        )
        for i, node in enumerate(g.nodes)
    ]
    rows.sort(key=key)
    return CentralityReport(g.level, a, k, eigenvector_status(g), by, tuple(rows), len(g.edges))


def centrality(
    kb: KnowledgeBase,
    level: int = 1,
    *,
    alpha: float | None = None,
    fraction: float = KATZ_FRACTION,
    by: str = "katz",
) -> CentralityReport:
    """Object centrality of ``kb``'s one-mode projection at hierarchy ``level``.

    See :func:`centrality_of`; the graph comes from the Prolog KB.

    Raises
    ------
    ValueError
        For a bad level, α, fraction or ranking key.
    """
    return centrality_of(projection(kb, level), alpha=alpha, fraction=fraction, by=by)
