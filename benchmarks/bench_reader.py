"""Benchmark: the FOON reader on hostile and on large inputs (issue 11, item 5).

The cases of the reliability test, each read by ``read_foon/3`` in a
fresh ``swipl`` process (CPU time from ``statistics(cputime)``, wall time
around the call):

- one line with 20k, 40k and 80k trailing tabs (was 0.44 s, 1.6 s, 5.9 s);
- 10 MB of tabs on one line (was over 90 s; now the line-length limit);
- 5k and 20k states on one object (was 0.69 s and 10.3 s; now the
  states-per-object limit, reached after 1,000);
- 20k and 80k states with ids spread over objects of 1,000;
- the merged sample corpus written as the JSON unit list, read back.

Usage::

    .venv/bin/python benchmarks/bench_reader.py

Prints a Markdown table (paste it into benchmarks/RESULTS.md).
"""

from __future__ import annotations

import os
import platform
import subprocess
import sys
import tempfile
from datetime import date
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "benchmarks"))

from _common import cpu_model, load_average, mem_total, swipl, swipl_version  # noqa: E402

SAMPLE = Path(os.environ.get("FOONLOGIC_SHARED_DIR", ROOT.parent / "shared")) / "foon-sample"


def _read(path: Path) -> tuple[float, float, str]:
    """CPU and wall seconds of read_foon/3 on path, and what it gave."""
    goal = (
        "statistics(cputime, C0), get_time(W0), "
        "catch(( read_foon(F, foon(Us, _), [warnings(_)]), length(Us, N), "
        "        format(atom(R), '~D units', [N]) ), "
        "      error(syntax_error(foon(E)), _), "
        "      ( foon_reason_message(E, M), "
        "        format(atom(R), 'error: ~w', [M]) )), "
        "statistics(cputime, C1), get_time(W1), C is C1 - C0, W is W1 - W0, "
        "format('~6f ~6f ~w~n', [C, W, R])"
    )
    run = subprocess.run(
        [
            swipl(),
            "-q",
            "-g",
            f"use_module('{ROOT / 'kb' / 'foon'}')",
            "-g",
            f"F = '{path}', {goal}",
            "-t",
            "halt",
        ],
        capture_output=True,
        text=True,
        timeout=600,
    )
    if run.returncode != 0:
        raise SystemExit(run.stderr)
    cpu, wall, result = run.stdout.strip().split(" ", 2)
    return float(cpu), float(wall), result


def _cases(tmp: Path):
    for n in (20_000, 40_000, 80_000):
        p = tmp / f"tabs{n}.txt"
        p.write_text("O\tx" + "\t" * n + "\nM\tm\nO\ty\n//\n")
        yield f"{n:,} trailing tabs on one line", p
    p = tmp / "tabs10mb.txt"
    p.write_text("O\tx" + "\t" * 10_000_000 + "\nM\tm\nO\ty\n//\n")
    yield "10 MB of tabs on one line", p
    for n in (5_000, 20_000):
        p = tmp / f"states{n}.txt"
        p.write_text(
            "O1\tx\t0\n"
            + "".join(f"S{i}\ts{i}\n" for i in range(n))
            + "M1\tm\t0:01\t0:02\nO1\ty\t0\n//\n"
        )
        yield f"{n:,} states on one object", p
    for n in (20_000, 80_000):
        p = tmp / f"spread{n}.txt"
        p.write_text(
            "".join(
                f"O{k}\tobject {k}\t0\n"
                + "".join(f"S{k * 1000 + i}\ts{k * 1000 + i}\n" for i in range(1000))
                + "M1\tm\t0:01\t0:02\nO1\ty\t0\n//\n"
                for k in range(n // 1000)
            )
        )
        yield f"{n:,} states, 1,000 to an object", p
    if SAMPLE.is_dir():
        from foonlogic import KnowledgeBase

        p = tmp / "sample.json"
        with KnowledgeBase([SAMPLE]) as kb:
            kb.write(p)
        yield f"sample corpus as a JSON unit list ({p.stat().st_size // 1024} KB)", p


def main() -> None:
    print(
        f"### {date.today()}: {cpu_model()}, {os.cpu_count()} cores, {mem_total()}, "
        f"load {' '.join(f'{x:.1f}' for x in load_average())}, {swipl_version()}, "
        f"Python {platform.python_version()}"
    )
    print()
    print("| input | size | CPU | wall | result |")
    print("|---|---|---|---|---|")
    with tempfile.TemporaryDirectory() as tmp:
        for name, path in _cases(Path(tmp)):
            cpu, wall, result = _read(path)
            print(f"| {name} | {path.stat().st_size:,} B | {cpu:.3f} s | {wall:.3f} s | {result} |")
            sys.stdout.flush()


if __name__ == "__main__":
    main()
