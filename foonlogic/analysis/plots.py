"""PNG plots of the network analysis (Figs. 3.2-3.4 of the dissertation).

- :func:`plot_centrality`: the top objects by degree and by Katz
  centrality side by side (Figs. 3.2 and 3.3), bars coloured by object
  category when categories are given;
- :func:`plot_frequency`: the top motions (Fig. 3.4), objects or states.

Categories are a mapping from label to category, a callable doing the
same, or a file read by :func:`load_category_file` (one
``label<TAB>category`` per line, ``#`` comments).  As in the
dissertation, containers are dark blue, utensils and tools red,
ingredients gold and appliances green (matched by the category's name);
other categories get further colours, uncategorised objects grey.

The plots use matplotlib's object API (no pyplot, no display needed).
"""

from __future__ import annotations

from collections.abc import Callable, Mapping, Sequence
from pathlib import Path

from ..output import open_output
from .centrality import CentralityReport, ObjectCentrality
from .frequency import Frequency, MotionCount, ObjectCount, StateCount

__all__ = [
    "Categories",
    "load_category_file",
    "category_colour",
    "plot_centrality",
    "plot_frequency",
]

Categories = Mapping[str, str] | Callable[[str], "str | None"] | None

_NAMED = (
    (("container", "bowl", "pan", "pot", "dish", "cookware"), "#1f3a93"),
    (("utensil", "tool", "cutlery"), "#c0392b"),
    (
        (
            "ingredient",
            "food",
            "produce",
            "spice",
            "seasoning",
            "vegetable",
            "fruit",
            "herb",
            "condiment",
            "cheese",
            "dairy",
            "meat",
            "grain",
            "sauce",
        ),
        "#d4a017",
    ),
    (("appliance",), "#2e8b57"),
)
_OTHER = ("#8e44ad", "#16a085", "#d35400", "#2c3e50", "#7f8c8d", "#e84393", "#6ab04c")
_NONE = "#b0b0b0"


def load_category_file(path: str | Path) -> dict[str, str]:
    """Read ``label<TAB>category`` lines (blank lines and ``#`` comments skipped).

    Raises
    ------
    ValueError
        For a line without a tab, naming the file and line.
    OSError
        If the file cannot be read.
    """
    out: dict[str, str] = {}
    for n, line in enumerate(Path(path).read_text(encoding="utf-8").splitlines(), start=1):
        if not line.strip() or line.lstrip().startswith("#"):
            continue
        if "\t" not in line:
            raise ValueError(f"{path}:{n}: expected 'label<TAB>category', got {line!r}")
        label, category = line.split("\t", 1)
        out[label.strip()] = category.strip()
    return out


def _lookup(categories: Categories) -> Callable[[str], str | None]:
    if categories is None:
        return lambda _label: None
    if callable(categories):
        return categories
    return categories.get


def category_colour(category: str | None, others: dict[str, str] | None = None) -> str:
    """The colour of ``category``: the dissertation's four classes by name, else a palette.

    ``others`` remembers the palette colours already handed out.
    """
    if not category:
        return _NONE
    low = category.lower()
    for words, colour in _NAMED:
        if any(w in low for w in words):
            return colour
    if others is None:
        others = {}
    if category not in others:
        others[category] = _OTHER[len(others) % len(_OTHER)]
    return others[category]


def _short(text: str, n: int = 42) -> str:
    return text if len(text) <= n else text[: n - 1] + "…"


def _bars(
    ax,
    labels: Sequence[str],
    values: Sequence[float],
    colours: Sequence[str],
    title: str,
    xlabel: str,
    fmt: str,
) -> None:
    y = list(range(len(labels)))[::-1]
    ax.barh(y, values, color=colours, edgecolor="none")
    ax.set_yticks(y)
    ax.set_yticklabels([_short(t) for t in labels], fontsize=8.5)
    ax.set_title(title, fontsize=11)
    ax.set_xlabel(xlabel)
    top = max(values) if len(values) else 1
    for yi, v in zip(y, values, strict=True):
        ax.text(v + top * 0.01, yi, format(v, fmt), va="center", fontsize=7.5)
    ax.set_xlim(0, top * 1.15 if top > 0 else 1)
    ax.spines[["top", "right"]].set_visible(False)


def plot_centrality(
    report: CentralityReport,
    path: str | Path,
    *,
    top: int = 20,
    categories: Categories = None,
    title: str | None = None,
) -> Path:
    """Save the top ``top`` objects by degree and by Katz centrality as a PNG.

    Parameters
    ----------
    report : CentralityReport
    path : path-like
        The PNG to write.
    top : int
        How many objects per panel (20, as in Figs. 3.2 and 3.3).
    categories : mapping, callable or None
        Label -> category, for the bar colours.
    """
    from matplotlib.figure import Figure
    from matplotlib.patches import Patch

    lookup = _lookup(categories)
    others: dict[str, str] = {}
    fig = Figure(figsize=(13, max(4.5, 0.32 * top + 1.8)), dpi=110)
    axes = fig.subplots(1, 2)
    used: dict[str, str] = {}
    panels = (
        ("degree", "Degree centrality (out-degree)", "out-degree", "d"),
        ("katz", f"Katz centrality (α = {report.alpha:.3g})", "Katz centrality", ".2f"),
    )
    for ax, (key, heading, xlabel, fmt) in zip(axes, panels, strict=True):
        rows: Sequence[ObjectCentrality] = report.ranked(key)[:top]
        cats = [lookup(r.node.label) for r in rows]
        colours = [category_colour(c, others) for c in cats]
        for c, col in zip(cats, colours, strict=True):
            used[c or "uncategorised"] = col
        values = [r.degree if key == "degree" else r.katz for r in rows]
        _bars(ax, [str(r.node) for r in rows], values, colours, heading, xlabel, fmt)
    level = f"level {report.level} " if report.level else ""
    fig.suptitle(title or f"Most central objects of the {level}one-mode projection", fontsize=13)
    if categories is not None and used:
        ncol = min(6, len(used))
        nrows = -(-len(used) // ncol)
        fig.legend(
            handles=[Patch(color=c, label=k) for k, c in sorted(used.items())],
            loc="lower center",
            ncol=ncol,
            fontsize=8.5,
            frameon=False,
        )
        fig.tight_layout(rect=(0, 0.01 + 0.021 * nrows * 13 / fig.get_figheight(), 1, 0.97))
    else:
        fig.tight_layout(rect=(0, 0, 1, 0.97))
    path = Path(path)
    with open_output(path, "wb") as f:
        fig.savefig(
            f, format=path.suffix.lower().lstrip(".") or "png"
        )  # the format is the extension
    return path


def plot_frequency(
    freq: Frequency, path: str | Path, *, top: int = 20, title: str | None = None
) -> Path:
    """Save the ``top`` most frequent motions, objects or states of ``freq`` as a PNG.

    Bars show counts and are labelled with their share of the total.
    """
    from matplotlib.figure import Figure

    rows = freq.rows[:top]
    if rows and isinstance(rows[0], MotionCount):
        labels, what = [r.motion for r in rows], "motions"
        xlabel = "motion nodes"
    elif rows and isinstance(rows[0], ObjectCount):
        labels, what = [str(r.node) for r in rows], "objects"
        xlabel = "units using the object"
    elif rows and isinstance(rows[0], StateCount):
        labels, what = [r.state for r in rows], "states"
        xlabel = "object occurrences with the state"
    else:
        labels, what, xlabel = [], "items", "count"
    fig = Figure(figsize=(9, max(4, 0.32 * len(rows) + 1.6)), dpi=110)
    ax = fig.add_subplot()
    y = list(range(len(rows)))[::-1]
    counts = [r.count for r in rows]
    ax.barh(y, counts, color="#1f3a93")
    ax.set_yticks(y)
    ax.set_yticklabels([_short(t) for t in labels], fontsize=9)
    peak = max(counts) if counts else 1
    for yi, r in zip(y, rows, strict=True):
        ax.text(
            r.count + peak * 0.01, yi, f"{r.count} ({100 * r.share:.1f}%)", va="center", fontsize=8
        )
    ax.set_xlim(0, peak * 1.25)
    ax.set_xlabel(xlabel)
    ax.spines[["top", "right"]].set_visible(False)
    cover = f"; {100 * freq.covered:.0f}% of all motion nodes" if what == "motions" else ""
    ax.set_title(
        title or f"{len(rows)} most frequent {what} at level {freq.level}{cover}", fontsize=11
    )
    fig.tight_layout()
    path = Path(path)
    with open_output(path, "wb") as f:
        fig.savefig(
            f, format=path.suffix.lower().lstrip(".") or "png"
        )  # the format is the extension
    return path
