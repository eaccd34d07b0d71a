"""Benchmark: reading goal and kitchen files grows linearly with their size.

Issue 11 (items 5 and 6) found a 10 MB goal label taking over 120 s in
``retrieve`` (~27 s per MB) and echoed whole in the error.  The reader
(``foonlogic/objects_io.py``) now refuses a label over 1,000 characters
before anything compares it.  Measured here, in this process, with
:func:`foonlogic.objects_io.parse_objects_file` (the whole read, schema
check included; no knowledge base is involved):

- ``label``: one goal whose label is 1, 2.5, 5 and 10 MB (an error each
  time; the error's length is shown too);
- ``kitchen``: kitchens of 10,000 / 40,000 / 100,000 canonical objects
  (two states, one ingredient each);
- ``states``: one object with 1,000 states (the limit) and one with
  10,000 / 40,000 (an error);
- ``nested``: ``[`` repeated 10,000 / 100,000 / 1,000,000 times (an error).

For each, the median of ``--repeat`` runs and the time per MB: constant
per MB means linear.

Usage::

    .venv/bin/python benchmarks/bench_objects_io.py [--repeat 5]

Prints a Markdown table (paste it into benchmarks/RESULTS.md).
"""

from __future__ import annotations

import argparse
import json
import platform
import statistics
import sys
import time
from datetime import date
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from benchmarks._common import cpu_model, load_average, mem_total  # noqa: E402
from foonlogic.errors import FoonError  # noqa: E402
from foonlogic.objects_io import parse_objects_file  # noqa: E402


def _kitchen(n: int) -> str:
    return json.dumps(
        [
            {
                "label": f"object {i}",
                "states": ["clean", {"label": "in", "relative": "bowl"}],
                "ingredients": ["salt"],
            }
            for i in range(n)
        ]
    )


def cases() -> list[tuple[str, str]]:
    out = []
    for mb in (1, 2.5, 5, 10):
        out.append((f"label {mb} MB", json.dumps({"label": "x" * int(mb * 1_000_000)})))
    for n in (10_000, 40_000, 100_000):
        out.append((f"kitchen {n:,} objects", _kitchen(n)))
    for n in (1_000, 10_000, 40_000):
        out.append(
            (
                f"states {n:,} on one object",
                json.dumps({"label": "tea", "states": [f"s{i}" for i in range(n)]}),
            )
        )
    for n in (10_000, 100_000, 1_000_000):
        out.append((f"nested {n:,} [", "[" * n))
    return out


def measure(text: str, repeat: int) -> tuple[float, str]:
    times, outcome = [], ""
    for _ in range(repeat):
        start = time.perf_counter()
        try:
            items = parse_objects_file(text, "bench.json").items
            outcome = f"{len(items):,} objects"
        except FoonError as exc:
            outcome = f"error ({len(str(exc))} characters)"
        times.append(time.perf_counter() - start)
    return statistics.median(times), outcome


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--repeat", type=int, default=5, help="runs per case (median)")
    args = parser.parse_args()
    load = ", ".join(f"{x:.1f}" for x in load_average())
    print(
        f"{date.today()}, {cpu_model()}, {mem_total()}, Python {platform.python_version()}, "
        f"load average {load}, --repeat {args.repeat}\n"
    )
    print("| case | size | time | per MB | outcome |")
    print("|---|---|---|---|---|")
    for name, text in cases():
        seconds, outcome = measure(text, args.repeat)
        mb = len(text.encode()) / 1e6
        print(
            f"| {name} | {mb:.2f} MB | {seconds * 1000:.1f} ms | "
            f"{seconds * 1000 / mb:.1f} ms | {outcome} |",
            flush=True,
        )


if __name__ == "__main__":
    main()
