"""The success table over the number of human steps as a bar chart (Fig. 7.5).

What ``foonlogic plan --plot`` draws: one bar per number of human steps
``M`` (from :func:`foonlogic.retrieval.success_table`, or a team's table
over the human's budget), the chosen ``M`` in red.
"""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path

from ..errors import FoonPathError
from ..model import TaskTree
from ..output import open_output

__all__ = ["plot_success_table"]


def plot_success_table(
    table: Sequence[TaskTree], chosen: int | None, path: str | Path, title: str = ""
) -> Path:
    """Draw a success table as a bar chart (Fig. 7.5) and save it (the format is the extension).

    One bar per number of human steps ``M``, its height the best success
    probability in percent, labelled with its value; the chosen ``M`` is
    red.

    Raises
    ------
    FoonPathError
        If the file cannot be written.
    """
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    ms = [t.human_steps for t in table]
    ps = [100 * t.success_probability for t in table]
    colours = ["tab:red" if m == chosen else "tab:blue" for m in ms]
    fig, ax = plt.subplots(figsize=(max(4.0, 0.7 * len(ms) + 2), 3.6), dpi=120)
    bars = ax.bar(ms, ps, color=colours)
    for bar, p in zip(bars, ps, strict=True):
        ax.annotate(
            f"{p:.4g}%",
            (bar.get_x() + bar.get_width() / 2, bar.get_height()),
            ha="center",
            va="bottom",
            fontsize=8,
            xytext=(0, 2),
            textcoords="offset points",
        )
    ax.set_xlabel("human steps M")
    ax.set_ylabel("success probability (%)")
    ax.set_xticks(ms)
    ax.set_ylim(0, 110)
    ax.set_title(f"best task tree per M: {title}" if title else "best task tree per M", fontsize=9)
    fig.tight_layout()
    out = Path(path)
    try:
        with open_output(out, "wb") as f:
            fig.savefig(f, format=out.suffix.lower().lstrip(".") or "png")  # the extension
    except OSError as exc:
        raise FoonPathError(str(out), f"cannot write {out}: {exc.strerror or exc}") from None
    finally:
        plt.close(fig)
    return out
