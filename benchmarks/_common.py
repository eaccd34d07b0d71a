"""Helpers shared by the benchmark scripts: which ``swipl`` to run, the
pieces of the machine line that heads every result in RESULTS.md, and the
options of the random-search experiment (section 6.4), which both
bench_retrieval.py and bench_random_search.py run.
"""

from __future__ import annotations

import argparse
import os
import shutil
import subprocess
from pathlib import Path

__all__ = [
    "ROOT",
    "swipl",
    "swipl_version",
    "cpu_model",
    "mem_total",
    "load_average",
    "add_random_search_args",
]

ROOT = Path(__file__).resolve().parents[1]


def swipl() -> str:
    """The project's SWI-Prolog (``.swipl/bin/swipl``) if set up, else the one on PATH."""
    local = ROOT / ".swipl" / "bin" / "swipl"
    return str(local) if local.exists() else (shutil.which("swipl") or "swipl")


def swipl_version() -> str:
    """``swipl --version``, e.g. ``SWI-Prolog version 9.2.9 for x86_64-linux``."""
    return subprocess.run([swipl(), "--version"], capture_output=True, text=True).stdout.strip()


def cpu_model() -> str:
    """The CPU's model name from /proc/cpuinfo (``unknown CPU`` elsewhere)."""
    try:
        for line in Path("/proc/cpuinfo").read_text().splitlines():
            if line.startswith("model name"):
                return line.split(":", 1)[1].strip()
    except OSError:
        pass
    return "unknown CPU"


def mem_total() -> str:
    """Total RAM from /proc/meminfo, as ``7.8 GiB`` (``?`` elsewhere)."""
    try:
        for line in Path("/proc/meminfo").read_text().splitlines():
            if line.startswith("MemTotal"):
                return f"{int(line.split()[1]) / 1024 / 1024:.1f} GiB"
    except OSError:
        pass
    return "?"


def load_average() -> tuple[float, float, float]:
    """The 1, 5 and 15 minute load averages (NaN where the OS has none)."""
    if hasattr(os, "getloadavg"):
        return os.getloadavg()
    nan = float("nan")
    return nan, nan, nan


def add_random_search_args(
    ap: argparse.ArgumentParser,
    corpus_help: str,
    seed_help: str = "random seed (default: %(default)s)",
) -> None:
    """Add --corpus, --trials, --goals, --kitchen-fraction and --seed to ``ap``."""
    ap.add_argument(
        "--corpus",
        default=str(ROOT.parent / "shared" / "foon-sample"),
        help=f"{corpus_help} (default: %(default)s)",
    )
    ap.add_argument(
        "--trials", type=int, default=10, help="random-search trials (default: %(default)s)"
    )
    ap.add_argument(
        "--goals", type=int, default=50, help="random goals per trial (default: %(default)s)"
    )
    ap.add_argument(
        "--kitchen-fraction",
        type=float,
        default=0.5,
        help="share of the starting objects in each trial's kitchen (default: %(default)s)",
    )
    ap.add_argument("--seed", type=int, default=0, help=seed_help)
