"""Argument types shared by the commands.

Each raises :class:`argparse.ArgumentTypeError`, which argparse turns into
a usage message and exit status 2 (never a traceback).

Examples
--------
>>> unit_interval("0.25"), whole_number("3"), human_steps("auto"), human_steps("2")
(0.25, 3, 'auto', 2)
>>> unit_interval("1.5")
Traceback (most recent call last):
...
argparse.ArgumentTypeError: must be a number from 0 to 1, not 1.5
"""

from __future__ import annotations

import argparse
from pathlib import Path

__all__ = [
    "whole_number",
    "unit_interval",
    "positive_number",
    "fraction",
    "human_steps",
    "output_file",
    "bind_address",
    "port_number",
    "plot_file",
    "PLOT_FORMATS",
]

from ..viz.level_plots import PLOT_FORMATS


def _number(text: str, kind=float):
    try:
        return kind(text)
    except ValueError:
        what = "a whole number" if kind is int else "a number"
        raise argparse.ArgumentTypeError(f"not {what}: {text!r}") from None


def whole_number(text: str) -> int:
    """A whole number, 0 or more."""
    value = _number(text, int)
    if value < 0:
        raise argparse.ArgumentTypeError(f"must be 0 or more, not {value}")
    return value


def unit_interval(text: str) -> float:
    """A number from 0 to 1 (a success rate, a threshold, a probability)."""
    value = _number(text)
    if not 0.0 <= value <= 1.0:
        raise argparse.ArgumentTypeError(f"must be a number from 0 to 1, not {text}")
    return value


def fraction(text: str) -> float:
    """A number more than 0 and at most 1."""
    value = unit_interval(text)
    if value == 0:
        raise argparse.ArgumentTypeError("must be more than 0")
    return value


def positive_number(text: str) -> float:
    """A number more than 0 (seconds, sizes)."""
    value = _number(text)
    if not value > 0:
        raise argparse.ArgumentTypeError(f"must be more than 0, not {text}")
    return value


def human_steps(text: str) -> int | str:
    """A number of human steps M (0 or more), or ``auto``."""
    if text == "auto":
        return "auto"
    try:
        return whole_number(text)
    except argparse.ArgumentTypeError:
        raise argparse.ArgumentTypeError(
            f"M is a number of steps (0 or more) or 'auto', not {text!r}"
        ) from None


def output_file(text: str) -> Path:
    """A file to write: ``-`` (standard output), a file in an existing folder, a device or FIFO.

    Checked when the command line is read, so that a typo in the output
    path fails before any long work, not after it: a folder, a dangling
    symbolic link or a missing folder is refused (the rules are those of
    :mod:`foonlogic.output`).
    """
    from ..output import OutputError, output_target

    try:
        output_target(text)
    except OutputError as exc:
        if exc.reason == "it is a folder":
            message = f"{text} is a folder, not a file to write"
        elif exc.reason.startswith("no such folder "):
            message = f"no such folder for {text}: {exc.reason[len('no such folder ') :]}"
        else:
            message = str(exc)
        raise argparse.ArgumentTypeError(message) from None
    return Path(text)


def bind_address(text: str) -> str:
    """An IP address to listen on (``localhost`` is ``127.0.0.1``); see :mod:`foonlogic.serving`."""
    from ..serving import ServeError
    from ..serving import bind_address as check

    try:
        return check(text)
    except ServeError as exc:
        raise argparse.ArgumentTypeError(str(exc)) from None


def port_number(text: str) -> int:
    """A TCP port to listen on, from 0 (a free one, chosen when the server starts) to 65535."""
    port = _number(text, int)
    if not 0 <= port <= 65535:
        raise argparse.ArgumentTypeError(f"a port is a number from 0 to 65535, not {text!r}")
    return port


def plot_file(text: str) -> Path:
    """A picture to write with ``--plot``: its format is its extension (:data:`PLOT_FORMATS`).

    ``-`` (standard output) writes a PNG, the one format a name without an
    extension can mean.

    >>> plot_file("chart.svg").suffix
    '.svg'
    >>> plot_file("chart.gif")
    Traceback (most recent call last):
    ...
    argparse.ArgumentTypeError: the format of a plot is its extension: give chart.gif a name
    ending in .png, .svg, .pdf, .jpg, .jpeg, .tif, .tiff, .webp, .eps or .ps
    """
    from ..output import is_stdout

    path = output_file(text)
    if is_stdout(text):
        return path
    if path.suffix.lower().lstrip(".") not in PLOT_FORMATS:
        names = ", ".join("." + f for f in PLOT_FORMATS[:-1]) + " or ." + PLOT_FORMATS[-1]
        raise argparse.ArgumentTypeError(
            f"the format of a plot is its extension: give {text} a name ending in {names}"
        )
    return path
