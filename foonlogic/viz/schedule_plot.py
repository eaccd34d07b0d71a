"""A schedule as a Gantt chart (``foonlogic schedule --plot``): a lane per performer.

:func:`plot_schedule` is re-exported by :mod:`foonlogic.schedule`, where the
schedules are made.
"""

from __future__ import annotations

import os
from pathlib import Path
from typing import TYPE_CHECKING

if TYPE_CHECKING:
    from ..schedule import Schedule

__all__ = ["plot_schedule"]


def plot_schedule(s: Schedule, path: os.PathLike | str, *, title: str = "") -> None:
    """Draw ``s`` as a Gantt chart (the format of ``path``'s extension, as every ``--plot``;
    ``-``: a PNG on standard output): one lane per performer, a bar per step.

    Each bar is labelled with the step's number and motion; the dashed
    line is the critical-path lower bound.  Written atomically.

    Raises
    ------
    OSError
        If the file cannot be written.
    """
    import matplotlib

    from ..schedule import seconds

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    lanes = list(s.performers)
    colours = plt.get_cmap("tab10")
    height = max(2.2, 0.7 * len(lanes) + 1.4)
    fig, ax = plt.subplots(figsize=(max(6.0, min(16.0, 0.35 * len(s.slots) + 5)), height), dpi=120)
    for row, p in enumerate(lanes):
        for slot in s.lane(p):
            width = max(slot.end - slot.start, 1e-9)
            ax.broken_barh(
                [(slot.start, width)],
                (row - 0.38, 0.76),
                facecolors=colours(row % 10),
                edgecolors="white",
                linewidth=1,
            )
            if len(s.slots) <= 60:
                ax.text(
                    slot.start + width / 2,
                    row,
                    f"{slot.step} {slot.motion}",
                    ha="center",
                    va="center",
                    fontsize=7,
                    color="white",
                    clip_on=True,
                )
    if s.critical_path > 0:
        ax.axvline(
            s.critical_path,
            color="black",
            ls="--",
            lw=1,
            label=f"critical path {seconds(s.critical_path)} s",
        )
        ax.legend(loc="upper right", fontsize=7)
    ax.set_yticks(range(len(lanes)))
    ax.set_yticklabels(lanes)
    ax.set_ylim(-0.6, len(lanes) - 0.4)
    ax.invert_yaxis()
    ax.set_xlim(0, max(s.makespan, 1e-9) * 1.02)
    ax.set_xlabel("time (s)")
    ax.set_title(
        (title + ": " if title else "")
        + f"makespan {seconds(s.makespan)} s ({s.method}"
        + (", optimal" if s.optimal else "")
        + ")",
        fontsize=9,
    )
    fig.tight_layout()
    try:
        from ..output import open_output

        fmt = Path(str(path)).suffix.lower().lstrip(".") or "png"
        with open_output(path, "wb") as f:
            fig.savefig(f, format=fmt)
    finally:
        plt.close(fig)
