"""A 2D map of the motion taxonomy (Fig. 4.7 of the dissertation).

Each distinct code of a table becomes a point, so motions that share a
code (chop, cut, slice, ...) share a point and are listed together.
Points are placed from the matrix of pairwise code distances (any metric
of :mod:`foonlogic.taxonomy.distance`) by

- ``"tsne"``: t-SNE with a precomputed distance matrix and perplexity 15
  as in section 4.4.3.1 (scikit-learn, the ``ml`` extra), or
- ``"mds"``: classical multidimensional scaling (numpy only): the two
  leading eigenvectors of the double-centred squared distances.

The seed of t-SNE comes from the caller (``seed``), so a map can be
reproduced.

Examples
--------
>>> emb = embed_motions(metric="contact", method="mds")
>>> point = emb.point_of("pour")
>>> "pour" in point.labels and len(emb.points) == len(load_taxonomy(2).codes())
True
"""

from __future__ import annotations

import textwrap
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from ..engine.base import Engine
from ..errors import FoonError
from ..output import open_output
from .codes import load_taxonomy
from .distance import distance_matrix

__all__ = ["EmbeddedCode", "Embedding", "embed_motions", "classical_mds", "plot_embedding"]


@dataclass(frozen=True)
class EmbeddedCode:
    """One code of the table, the motions that have it, and its place on the map."""

    code: str
    labels: tuple[str, ...]
    x: float
    y: float

    def to_json(self) -> dict:
        """``{"code", "labels", "x", "y"}``."""
        return {
            "code": self.code,
            "labels": list(self.labels),
            "x": round(self.x, 6),
            "y": round(self.y, 6),
        }


@dataclass(frozen=True)
class Embedding:
    """A 2D map of the codes of one taxonomy version."""

    version: int
    metric: str
    method: str
    points: tuple[EmbeddedCode, ...]

    def point_of(self, label: str) -> EmbeddedCode:
        """The point of motion ``label``.

        Raises
        ------
        KeyError
            If no point lists ``label``.
        """
        for p in self.points:
            if label in p.labels:
                return p
        raise KeyError(label)

    def coordinates(self) -> np.ndarray:
        """The points as an array (n, 2)."""
        return np.array([[p.x, p.y] for p in self.points], dtype=float)

    def to_json(self) -> list[dict]:
        """One object per code, in table order."""
        return [p.to_json() for p in self.points]


def classical_mds(distances: np.ndarray, dims: int = 2) -> np.ndarray:
    """Classical (Torgerson) MDS of a symmetric distance matrix.

    Returns an array (n, dims); dimensions whose eigenvalue is not
    positive are zero.
    """
    d = np.asarray(distances, dtype=float)
    n = len(d)
    j = np.eye(n) - np.ones((n, n)) / n
    b = -0.5 * j @ (d**2) @ j
    vals, vecs = np.linalg.eigh(b)
    order = np.argsort(vals)[::-1][:dims]
    vals, vecs = vals[order], vecs[:, order]
    out = vecs * np.sqrt(np.clip(vals, 0, None))
    # a deterministic orientation: the largest coordinate of each axis is positive
    for k in range(out.shape[1]):
        i = int(np.argmax(np.abs(out[:, k])))
        if out[i, k] < 0:
            out[:, k] = -out[:, k]
    return out


def embed_motions(
    version: int = 2,
    metric: str = "combined",
    method: str = "tsne",
    *,
    perplexity: float = 15.0,
    seed: int = 0,
    engine: Engine | None = None,
) -> Embedding:
    """Place the codes of a taxonomy version in the plane.

    Parameters
    ----------
    version : {1, 2}
    metric : str
        ``hamming``, ``contact``, ``trajectory`` or ``combined``.
    method : {"tsne", "mds"}
    perplexity : float
        t-SNE's perplexity (15 as in the dissertation); must be below the
        number of codes.
    seed : int
        t-SNE's random state.

    Raises
    ------
    FoonError
        If t-SNE is asked for and scikit-learn is not installed.
    ValueError
        For an unknown method or metric, or a perplexity too large.
    """
    tax = load_taxonomy(version, engine)
    codes = tax.codes()
    d = distance_matrix(codes, metric, engine=engine).astype(float)
    if method == "mds":
        xy = classical_mds(d)
    elif method == "tsne":
        if not 0 < perplexity < len(codes):
            raise ValueError(
                f"perplexity must be between 0 and {len(codes)} (the number of "
                f"codes), not {perplexity}"
            )
        try:
            from sklearn.manifold import TSNE
        except ImportError as exc:
            raise FoonError(
                "t-SNE needs scikit-learn: pip install 'foonlogic[ml]' (or use the MDS method)"
            ) from exc
        xy = TSNE(
            n_components=2,
            metric="precomputed",
            init="random",
            perplexity=perplexity,
            random_state=seed,
        ).fit_transform(d)
    else:
        raise ValueError(f"method must be 'tsne' or 'mds', not {method!r}")
    points = tuple(
        EmbeddedCode(c, tuple(tax.labels_of(c)), float(x), float(y))
        for c, (x, y) in zip(codes, xy, strict=True)
    )
    return Embedding(tax.version, metric, method, points)


def _place_labels(fig, ax, notes, xy) -> None:
    """Put each label where it overlaps no label placed before and no point.

    Greedy, top to bottom: the candidate offsets alternate above and below
    the point, right of it first and then left of it; a label that fits
    nowhere keeps the first candidate.  Only texts are measured (an
    annotation's own extent includes its leader line).
    """
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.text import Text
    from matplotlib.transforms import Bbox

    renderer = FigureCanvasAgg(fig).get_renderer()
    fig.draw_without_rendering()  # settle the axes' limits first
    pts = ax.transData.transform(xy)
    taken = [Bbox.from_extents(x - 4, y - 4, x + 4, y + 4) for x, y in pts]
    frame = ax.get_window_extent(renderer)
    dys = [3] + [s * k for k in range(11, 90, 12) for s in (-1, 1)]
    for i in sorted(range(len(notes)), key=lambda k: -pts[k][1]):
        note = notes[i]
        first: tuple | None = None
        for dx, ha in ((5, "left"), (-5, "right")):
            for dy in dys:
                note.set_horizontalalignment(ha)
                note.xyann = (dx, dy)
                box = Text.get_window_extent(note, renderer)
                if first is None:
                    first = (dx, dy, ha, box)
                free = not any(box.overlaps(t) for j, t in enumerate(taken) if j != i)
                if free and frame.contains(box.x0, box.y0) and frame.contains(box.x1, box.y1):
                    break
            else:
                continue
            break
        else:
            assert first is not None  # set by the first candidate tried
            dx, dy, ha, box = first
            note.set_horizontalalignment(ha)
            note.xyann = (dx, dy)
        taken.append(box)


def plot_embedding(embedding: Embedding, path: str | Path, *, title: str | None = None) -> Path:
    """Draw ``embedding`` as a labelled scatter plot and save it as PNG.

    Points are coloured by interaction type (contact or not) and the
    motions of each code are written beside it.
    """
    from matplotlib.figure import Figure

    from .codes import decode

    xy = embedding.coordinates()
    fig = Figure(figsize=(12, 9), dpi=110)
    ax = fig.add_subplot()
    colours = {"contact": "#1f4e9c", "non_contact": "#c0392b"}
    notes = []
    for p, (x, y) in zip(embedding.points, xy, strict=True):
        kind = decode(p.code)["interaction"]
        ax.scatter([x], [y], s=40, color=colours[kind], zorder=3)
        text = textwrap.fill(", ".join(p.labels), width=34)
        notes.append(
            ax.annotate(
                text,
                (x, y),
                xytext=(5, 3),
                textcoords="offset points",
                fontsize=7.5,
                color="#222222",
                arrowprops={
                    "arrowstyle": "-",
                    "color": "#aaaaaa",
                    "lw": 0.5,
                    "shrinkA": 0,
                    "shrinkB": 3,
                },
            )
        )
    for kind, colour in colours.items():
        ax.scatter([], [], color=colour, label=kind.replace("_", "-"))
    ax.legend(loc="best", fontsize=9)
    method = {"tsne": "t-SNE", "mds": "MDS"}.get(embedding.method, embedding.method)
    ax.set_title(
        title
        or f"Motion codes (version {embedding.version}): {method} on the "
        f"{embedding.metric} distance"
    )
    ax.set_xticks([])
    ax.set_yticks([])
    ax.margins(0.15)
    fig.tight_layout()
    _place_labels(fig, ax, notes, xy)
    path = Path(path)
    with open_output(path, "wb") as f:
        fig.savefig(
            f, format=path.suffix.lower().lstrip(".") or "png"
        )  # the format is the extension
    return path
