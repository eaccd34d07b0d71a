"""Plots of a FOON's size per hierarchy level: ``stats --plot`` and ``expand --table … --plot``.

Both draw with matplotlib (the Agg backend: no display needed) in the
format the file's extension names (:data:`PLOT_FORMATS`, the rule of every
``--plot``; ``-`` is a PNG on standard output), written through
:func:`foonlogic.output.open_output`.
"""

from __future__ import annotations

import io
import os
from collections.abc import Iterable, Mapping
from pathlib import Path

from ..output import is_stdout, open_output

__all__ = ["plot_level_stats", "plot_expansion_table", "PLOT_FORMATS", "plot_format"]

PLOT_FORMATS = ("png", "svg", "pdf", "jpg", "jpeg", "tif", "tiff", "webp", "eps", "ps")
"""The picture formats every ``--plot`` writes, named by the file's extension."""

_SERIES = (
    ("object_nodes", "object nodes", "#9be15d"),
    ("motion_nodes", "motion nodes (one per unit)", "#d62728"),
    ("total_nodes", "total nodes", "#4c72b0"),
)


def plot_format(path: os.PathLike | str) -> str:
    """The format of a plot from the file's extension (``-``, standard output: ``"png"``).

    Raises
    ------
    ValueError
        For another suffix (a ``.jpg`` is not silently given PNG bytes).
    """
    if is_stdout(path):
        return "png"
    fmt = Path(str(path)).suffix.lstrip(".").lower()
    if fmt not in PLOT_FORMATS:
        names = ", ".join("." + f for f in PLOT_FORMATS[:-1]) + " or ." + PLOT_FORMATS[-1]
        raise ValueError(
            f"the format of a plot is its extension: give {path} a name ending in {names}"
        )
    return fmt


def _save(fig, path: os.PathLike | str) -> Path:
    import matplotlib.pyplot as plt

    fmt = plot_format(path)
    buf = io.BytesIO()
    try:
        fig.savefig(buf, format=fmt, metadata={"Date": None} if fmt == "svg" else None)
    finally:
        plt.close(fig)
    with open_output(path, "wb") as f:
        f.write(buf.getvalue())
    return Path(path)


def _pyplot():
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    return plt


def plot_level_stats(
    levels: Mapping[int | str, Mapping[str, int]], path: os.PathLike | str, title: str = ""
) -> Path:
    """Object, motion and total nodes per level as grouped bars (Table 3.1 as a picture).

    ``levels`` maps each level to ``Stats.to_json()``; each bar is labelled
    with its count.
    """
    plt = _pyplot()
    keys = sorted(levels, key=int)
    fig, ax = plt.subplots(figsize=(6.4, 3.8), dpi=120)
    width = 0.8 / len(_SERIES)
    for i, (field, name, colour) in enumerate(_SERIES):
        xs = [int(k) + (i - 1) * width for k in keys]
        ys = [levels[k][field] for k in keys]
        bars = ax.bar(xs, ys, width, label=name, color=colour, edgecolor="#333", linewidth=0.4)
        for bar, y in zip(bars, ys, strict=True):
            ax.annotate(
                f"{y}",
                (bar.get_x() + bar.get_width() / 2, bar.get_height()),
                ha="center",
                va="bottom",
                fontsize=7,
                xytext=(0, 2),
                textcoords="offset points",
            )
    ax.set_xticks([int(k) for k in keys])
    ax.set_xticklabels([f"level {k}" for k in keys])
    ax.set_ylabel("count")
    ax.set_title(title or "FOON size per hierarchy level", fontsize=9)
    ax.legend(fontsize=8, frameon=False)
    ax.margins(y=0.12)
    fig.tight_layout()
    return _save(fig, path)


def plot_expansion_table(
    rows: Iterable, path: os.PathLike | str, regular=None, title: str = ""
) -> Path:
    """Total nodes per level against the threshold of FOON-EXP (Tables 6.1/6.2 as a picture).

    ``rows`` are :class:`foonlogic.expand.ExpansionRow` values; ``regular``,
    if given, maps each level to the unexpanded FOON's ``Stats`` and is
    drawn as a dotted line per level.
    """
    plt = _pyplot()
    rows = list(rows)
    colours = {1: "#4c72b0", 2: "#dd8452", 3: "#55a868"}
    fig, ax = plt.subplots(figsize=(6.4, 3.8), dpi=120)
    for level in (1, 2, 3):
        pts = sorted((r.threshold, r.total_nodes) for r in rows if r.level == level)
        if not pts:
            continue
        ax.plot(
            [t for t, _ in pts],
            [n for _, n in pts],
            marker="o",
            color=colours[level],
            label=f"level {level}",
        )
        for t, n in pts:
            ax.annotate(f"{n}", (t, n), fontsize=7, xytext=(3, 3), textcoords="offset points")
        if regular is not None and level in regular:
            ax.axhline(
                regular[level].total_nodes,
                color=colours[level],
                linestyle=":",
                linewidth=1,
                label=f"level {level}, not expanded",
            )
    ax.set_xlabel("similarity threshold")
    ax.set_ylabel("total nodes")
    ax.invert_xaxis()  # lower thresholds expand more: read left to right
    ax.set_title(title or "FOON-EXP: total nodes per level by threshold", fontsize=9)
    ax.legend(fontsize=7, frameon=False)
    fig.tight_layout()
    return _save(fig, path)
