"""Benchmark: loading and merging FOON files, and reloading from the cache.

Scenarios (each run in a fresh process, so that times and peak memory are
those of one load from a cold start of the knowledge base):

- ``sample``: the 28 files of ``../shared/foon-sample`` (load + merge);
- ``syn2400``, ``syn10k``, ``syn100k``: synthetic universal FOONs of 2,400
  (the scale of the real FOON-111 corpus), 10,000 and 100,000 units made by
  ``gen_synthetic.py`` (made on first use, in ``benchmarks/data/``,
  git-ignored);
- ``syn100k-cache``: the 100k file through ``KnowledgeBase.load(cache=)``,
  once to write the cache and once to read it back.

Each scenario runs through the Python API on the bridge chosen by
``FOONLOGIC_ENGINE`` (janus by default) and, for ``swipl`` users, through
``load_foon/1`` in a plain ``swipl`` process.  Reported: the load time
(median of ``--repeat`` runs), the time to compute the figures of all
three levels afterwards, and the peak resident memory of the process.
Targets (issue 2): the real corpus scale (~2,400 units) under 1 s, 100k
units under 20 s, a cached reload of 100k units under 3 s.

Usage::

    .venv/bin/python benchmarks/bench_load.py             # everything
    .venv/bin/python benchmarks/bench_load.py --only sample syn10k --repeat 5

Prints a Markdown table (paste it into benchmarks/RESULTS.md).
"""

from __future__ import annotations

import argparse
import json
import os
import platform
import resource
import subprocess
import sys
import tempfile
import time
from datetime import date
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "benchmarks"))

from _common import cpu_model, load_average, mem_total, swipl, swipl_version  # noqa: E402

DATA = ROOT / "benchmarks" / "data"
SAMPLE = Path(os.environ.get("FOONLOGIC_SHARED_DIR", ROOT.parent / "shared")) / "foon-sample"

SCENARIOS = ["sample", "syn2400", "syn10k", "syn100k", "syn100k-cache"]
SIZES = {"syn2400": 2_400, "syn10k": 10_000, "syn100k": 100_000, "syn100k-cache": 100_000}
TARGETS = {"sample": 1.0, "syn2400": 1.0, "syn100k": 20.0, "syn100k-cache": 3.0}


def synthetic(units: int, seed: int = 1) -> Path:
    """The synthetic FOON of ``units`` units, generated if missing."""
    name = f"{units // 1000}k" if units % 1000 == 0 else str(units)
    path = DATA / f"synthetic_{name}.txt"
    if not path.exists():
        subprocess.run(
            [
                sys.executable,
                str(ROOT / "benchmarks" / "gen_synthetic.py"),
                "--units",
                str(units),
                "--seed",
                str(seed),
                "-o",
                str(path),
            ],
            check=True,
        )
    return path


def scenario_paths(name: str) -> list[Path]:
    if name == "sample":
        if not SAMPLE.is_dir():
            raise SystemExit(f"bench_load: {SAMPLE} is missing (the sample corpus)")
        return [SAMPLE]
    return [synthetic(SIZES[name])]


# -- children: one load in a fresh process -----------------------------------


def child_python(paths: list[str], cache: str | None) -> dict:
    from foonlogic import KnowledgeBase

    t0 = time.perf_counter()
    kb = KnowledgeBase()
    t1 = time.perf_counter()
    how = None
    c1 = time.process_time()
    if cache:
        how = kb.load_cached(paths, cache)
    else:
        for p in paths:
            kb.load(p)
    t2 = time.perf_counter()
    cpu = time.process_time() - c1
    stats = [kb.stats(level) for level in (1, 2, 3)]
    t3 = time.perf_counter()
    write = None
    if not cache:
        with tempfile.TemporaryDirectory() as tmp:
            kb.write(Path(tmp) / "universal.txt")
        write = time.perf_counter() - t3
    return {
        "start": t1 - t0,
        "load": t2 - t1,
        "cpu": cpu,
        "stats": t3 - t2,
        "write": write,
        "how": how,
        "units": [s.units for s in stats],
        "objects": [s.object_nodes for s in stats],
        "rss_mb": resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024,
        "engine": kb.engine.name,
    }


# a plain swipl process: load, compute the figures, report times and the
# peak resident set (VmHWM of /proc/self/status) as JSON in a file
_SWIPL_GOAL = (
    "current_prolog_flag(argv, [Out|Paths]), "
    "get_time(T0), statistics(cputime, C0), forall(member(P, Paths), load_foon(P)), "
    "statistics(cputime, C1), get_time(T1), Cpu is C1 - C0, "
    "findall(U-O, ( member(L, [1, 2, 3]), foon_stats(L, S), "
    "               get_dict(units, S, U), get_dict(object_nodes, S, O) ), UOs), "
    "get_time(T2), Load is T1 - T0, Stats is T2 - T1, "
    "pairs_keys_values(UOs, Us, Os), "
    "read_file_to_string('/proc/self/status', St, []), "
    '( sub_string(St, B, _, _, "VmHWM:"), sub_string(St, B, 40, _, H0), '
    '  split_string(H0, " \\t\\n", " \\t\\n", [_, KB|_]), number_string(K, KB) '
    "-> Rss is K / 1024 ; Rss = null ), "
    "setup_call_cleanup(open(Out, write, W), "
    "  json_write_dict(W, _{load: Load, cpu: Cpu, stats: Stats, units: Us, objects: Os, "
    "                     rss_mb: Rss}), "
    "  close(W))"
)


def run_swipl(paths: list[Path]) -> dict:
    with tempfile.TemporaryDirectory() as tmp:
        out = Path(tmp) / "result.json"
        subprocess.run(
            [
                swipl(),
                "-q",
                "-g",
                "use_module(library(http/json))",
                "-g",
                _SWIPL_GOAL,
                "-t",
                "halt",
                str(ROOT / "kb" / "foon.pl"),
                "--",
                str(out),
                *map(str, paths),
            ],
            check=True,
            stdin=subprocess.DEVNULL,
        )
        return json.loads(out.read_text())


def run_python(paths: list[Path], cache: Path | None = None) -> dict:
    args = [
        sys.executable,
        __file__,
        "--child",
        json.dumps({"paths": [str(p) for p in paths], "cache": str(cache) if cache else None}),
    ]
    run = subprocess.run(args, check=True, capture_output=True, text=True, stdin=subprocess.DEVNULL)
    return json.loads(run.stdout.strip().splitlines()[-1])


# -- the benchmark -------------------------------------------------------------


def machine() -> str:
    load = "/".join(f"{x:.1f}" for x in load_average())
    return (
        f"{os.cpu_count()} cores (`nproc`), {cpu_model()}, {mem_total()} RAM, {platform.system()} "
        f"{platform.release()}, Python {platform.python_version()}, {swipl_version()}; "
        f"load average at the start {load}"
    )


def fmt(x: float | None, digits: int = 2) -> str:
    return "–" if x is None else f"{x:.{digits}f}"


def fmt_load(run: dict | None) -> str:
    """Wall time, with the CPU time in parentheses."""
    if run is None:
        return "–"
    return (
        f"{run['load']:.2f} ({run['cpu']:.2f})"
        if run.get("cpu") is not None
        else f"{run['load']:.2f}"
    )


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(
        description="Benchmark loading, merging and cached reloading of FOON files."
    )
    parser.add_argument(
        "--only",
        nargs="+",
        choices=SCENARIOS,
        default=SCENARIOS,
        help="scenarios to run (default: all)",
    )
    parser.add_argument(
        "--repeat",
        type=int,
        default=3,
        help="runs per scenario; the median is reported (default 3; the 100k "
        "scenarios run once unless --repeat-large is given)",
    )
    parser.add_argument(
        "--repeat-large", type=int, default=1, help="runs of the 100k scenarios (default 1)"
    )
    parser.add_argument("--no-swipl", action="store_true", help="skip the plain swipl runs")
    parser.add_argument("--child", help=argparse.SUPPRESS)
    args = parser.parse_args(argv)
    if args.child:
        spec = json.loads(args.child)
        print(json.dumps(child_python(spec["paths"], spec["cache"])))
        return 0

    header = machine()
    rows = []
    for name in args.only:
        paths = scenario_paths(name)
        n = args.repeat_large if name.startswith("syn100k") else args.repeat
        if name == "syn100k-cache":
            with tempfile.TemporaryDirectory() as tmp:
                cache = Path(tmp) / "syn100k.cache"
                write = run_python(paths, cache)
                assert write["how"] == "sources", write
                size = cache.stat().st_size / 1024 / 1024
                reads = [run_python(paths, cache) for _ in range(n)]
                assert all(r["how"] == "cache" for r in reads), reads
            rows.append(("syn100k: write cache (load + save)", write, None, None))
            read = sorted(reads, key=lambda r: r["load"])[len(reads) // 2]
            rows.append(
                (f"syn100k: reload from cache ({size:.0f} MB file)", read, None, TARGETS[name])
            )
            continue
        runs = [run_python(paths) for _ in range(n)]
        run = sorted(runs, key=lambda r: r["load"])[len(runs) // 2]
        sw = None
        if not args.no_swipl:
            sws = [run_swipl(paths) for _ in range(n)]
            sw = sorted(sws, key=lambda r: r["load"])[len(sws) // 2]
        rows.append((name, run, sw, TARGETS.get(name)))

    engine = rows[0][1]["engine"] if rows else "?"
    print(f"### Load and merge ({date.today().isoformat()})\n")
    print(
        f"Machine: {header}.  Bridge: {engine}.  `benchmarks/bench_load.py "
        f"--repeat {args.repeat}`; times are medians in seconds, wall clock with the CPU "
        "time of the load in parentheses.\n"
    )
    print(
        "| scenario | units (L1/L2/L3) | object nodes (L1/L2/L3) | load, Python | "
        "figures, Python | write, Python | peak RSS, Python | load, swipl | peak RSS, swipl "
        "| target (load) |"
    )
    print("|---|---|---|---|---|---|---|---|---|---|")
    for name, run, sw, target in rows:
        units = "/".join(map(str, run["units"]))
        objects = "/".join(map(str, run["objects"]))
        ok = (
            ""
            if target is None
            else (f"< {target:g} s " + ("met" if run["load"] < target else "**missed**"))
        )
        print(
            f"| {name} | {units} | {objects} | {fmt_load(run)} | {fmt(run['stats'])} | "
            f"{fmt(run.get('write'))} | "
            f"{fmt(run['rss_mb'], 0)} MB | {fmt_load(sw)} | "
            f"{fmt(sw['rss_mb'], 0) + ' MB' if sw and sw['rss_mb'] else '–'} | {ok} |"
        )
    return 0


if __name__ == "__main__":
    sys.exit(main())
