"""Benchmark: ``foonlogic learn`` over 1,000 recordings (target: under 10 s).

Makes (once, kept in benchmarks/data/learn-runs/) 1,000 recordings of
simulated runs of the sweetened tea of Figs. 7.1/7.2 (8 steps, NAO's
rates as the hidden truth, the robot retried until it succeeds), then
times ``foonlogic learn DIR -o OUT.tsv`` as a user runs it (a fresh
process) and ``foonlogic.learn.learn_profile`` in this process.

    .venv/bin/python benchmarks/bench_learn.py [--recordings 1000] [--repeat 3]
"""

from __future__ import annotations

import argparse
import os
import platform
import resource
import subprocess
import sys
import tempfile
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from benchmarks._common import ROOT, cpu_model, load_average  # noqa: E402


def make_recordings(folder: Path, n: int) -> list[Path]:
    from foonlogic import KnowledgeBase
    from foonlogic.kb import EXAMPLES
    from foonlogic.learn import simulate_runs
    from foonlogic.objects_io import read_goals, read_objects
    from foonlogic.retrieval import retrieve
    from foonlogic.weights import load_profile, unit_rate

    have = sorted(folder.glob("*.rrd"))
    if len(have) >= n:
        return have[:n]
    weighted = EXAMPLES / "weighted"
    kb = KnowledgeBase([weighted])
    robot = load_profile(kb, "nao")
    goal = read_goals(weighted / "tea_goal.json")[0][0]
    kitchen = read_objects(weighted / "tea_kitchen.json")
    tree = retrieve(kb, goal, kitchen, robot=robot)
    true = {s.unit: max(unit_rate(kb, s.unit, robot)[0], 0.2) for s in tree.steps}
    kb.close()
    folder.mkdir(parents=True, exist_ok=True)
    t0 = time.perf_counter()
    paths = simulate_runs([tree], kitchen, true, n, folder, seed=1, retries=50)
    print(f"made {n} recordings in {time.perf_counter() - t0:.0f} s", file=sys.stderr)
    return paths


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--recordings", type=int, default=1000)
    ap.add_argument("--repeat", type=int, default=3)
    ap.add_argument("--data", default=str(ROOT / "benchmarks" / "data" / "learn-runs"))
    args = ap.parse_args()
    folder = Path(args.data)
    paths = make_recordings(folder, args.recordings)
    if len(sorted(folder.glob("*.rrd"))) != len(paths):
        raise SystemExit(f"{folder} holds other recordings: give --data an empty folder")
    from foonlogic.learn import learn_profile

    cli, cli_cpu, api, api_cpu = [], [], [], []

    def child_cpu() -> float:
        r = resource.getrusage(resource.RUSAGE_CHILDREN)
        return r.ru_utime + r.ru_stime

    with tempfile.TemporaryDirectory() as tmp:
        for _ in range(args.repeat):
            t0, c0 = time.perf_counter(), child_cpu()
            subprocess.run(
                [
                    sys.executable,
                    "-m",
                    "foonlogic",
                    "learn",
                    str(folder),
                    "-o",
                    os.path.join(tmp, "learned.tsv"),
                    "--quiet",
                ],
                check=True,
                stdout=subprocess.DEVNULL,
            )
            cli.append(time.perf_counter() - t0)
            cli_cpu.append(child_cpu() - c0)
            t0, c0 = time.perf_counter(), time.process_time()
            learned = learn_profile(paths)
            api.append(time.perf_counter() - t0)
            api_cpu.append(time.process_time() - c0)
    attempts = learned.to_json()["attempts"]
    print(
        f"{time.strftime('%Y-%m-%d')}, {platform.machine()} {cpu_model()}, {os.cpu_count()} "
        f"cores, Python {platform.python_version()}, load average "
        f"{' '.join(f'{x:.1f}' for x in load_average())}"
    )
    print(
        "| recordings | attempts | foonlogic learn (process): wall (CPU) | learn_profile(): "
        "wall (CPU) | target |"
    )
    print("|---|---|---|---|---|")
    best_cli = min(cli)
    print(
        f"| {len(paths)} | {attempts} | {best_cli:.2f} s ({min(cli_cpu):.2f} s) "
        f"| {min(api):.2f} s ({min(api_cpu):.2f} s) | < 10 s "
        f"{'met' if best_cli < 10 else 'MISSED'} (wall) |"
    )
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
