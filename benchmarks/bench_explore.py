"""Speed of ``foonlogic explore``: page load in Chromium and API requests, on the sample corpus.

    .venv/bin/python benchmarks/bench_explore.py [--sample ../shared/foon-sample] [--pages 10]
        [--requests 200] [--seed 1]

Starts the explorer as a user does (``foonlogic explore --port 0``) on the
merged sample corpus (the bundled examples, their weighted FOONs and the
28 FOON-111 files), then measures, from a second process on loopback:

- page load: a fresh page in Debian's Chromium (Playwright) from
  ``goto`` until the page is ready (script run, ``/api/summary`` answered,
  kitchens and profiles filled in), and the browser's own
  ``loadEventEnd``; target under 1 s;
- ``GET /api/neighbourhood`` for objects drawn at random (seeded) at
  levels 1 and 3, ``GET /api/objects`` searches, and ``POST /api/retrieve``
  for the tea of Figs. 7.1/7.2 (optimal, NAO, M auto, with the success
  table); target: median under 100 ms.

Prints Markdown rows for benchmarks/RESULTS.md.  Every loop is bounded by
its count; nothing but 127.0.0.1 is contacted.
"""

from __future__ import annotations

import argparse
import json
import platform
import random
import statistics
import sys
import time
from pathlib import Path
from urllib.parse import quote

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "tests"))
sys.path.insert(0, str(ROOT / "benchmarks"))
from _common import cpu_model, load_average, mem_total  # noqa: E402
from explore_support import chromium, running_explorer  # noqa: E402

EX = ROOT / "kb" / "examples"
TEA = {
    "goal": json.loads((EX / "weighted" / "tea_goal.json").read_text()),
    "kitchen_name": "tea_kitchen",
    "robot": "nao",
    "human_steps": "auto",
}


def _times(fn, n: int) -> list[float]:
    out = []
    for _ in range(n):
        t = time.perf_counter()
        fn()
        out.append(1000 * (time.perf_counter() - t))
    return out


def _row(name: str, ms: list[float], target: float | None) -> str:
    med = statistics.median(ms)
    p90 = sorted(ms)[int(0.9 * (len(ms) - 1))]
    verdict = (
        ""
        if target is None
        else (f"< {target:g} ms met" if med < target else f"< {target:g} ms **missed**")
    )
    return f"| {name} | {len(ms)} | {med:.1f} | {p90:.1f} | {max(ms):.1f} | {verdict} |"


def _ok(answer) -> bytes:
    status, _, body = answer
    if status != 200:
        raise SystemExit(f"request failed: {status} {body[:200]!r}")
    return body


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--sample", type=Path, default=ROOT.parent / "shared" / "foon-sample")
    ap.add_argument("--pages", type=int, default=10, help="page loads (default: 10)")
    ap.add_argument(
        "--requests", type=int, default=200, help="requests per API measurement (default: 200)"
    )
    ap.add_argument("--seed", type=int, default=1)
    args = ap.parse_args()
    rng = random.Random(args.seed)
    rows = []
    t0 = time.perf_counter()
    with running_explorer("--foon", str(EX), str(EX / "weighted"), str(args.sample)) as server:
        ready = time.perf_counter() - t0
        summary = json.loads(_ok(server.get("/api/summary")))
        units = summary["stats"]["3"]["units"]
        with chromium() as ctx:
            loads, events = [], []
            for i in range(args.pages + 1):  # the first load warms the caches: dropped
                page = ctx.new_page()
                t = time.perf_counter()
                page.goto(server.url)
                page.wait_for_selector("body[data-ready='1']")
                ms = 1000 * (time.perf_counter() - t)
                ev = page.evaluate("performance.getEntriesByType('navigation')[0].loadEventEnd")
                page.close()
                if i:
                    loads.append(ms)
                    events.append(ev)
        rows.append(_row("page load, goto → ready (Chromium)", loads, 1000))
        rows.append(_row("page load, browser's loadEventEnd", events, 1000))
        for level in (3, 1):
            objs = json.loads(_ok(server.get(f"/api/objects?q=&level={level}&limit=1000")))
            picks = [rng.choice(objs["objects"]) for _ in range(args.requests)]
            queries = iter(picks)

            def hood(queries=queries, level=level):
                o = next(queries)
                obj = {k: o[k] for k in ("label", "states", "ingredients")}
                _ok(server.get(f"/api/neighbourhood?object={quote(json.dumps(obj))}&level={level}"))

            rows.append(
                _row(
                    f"GET /api/neighbourhood, level {level} ({objs['total']} objects, random)",
                    _times(hood, args.requests),
                    100,
                )
            )
        words = [
            o["label"].split()[0]
            for o in json.loads(_ok(server.get("/api/objects?q=&level=1&limit=1000")))["objects"]
        ]
        terms = iter([rng.choice(words) for _ in range(args.requests)])
        rows.append(
            _row(
                "GET /api/objects?q=WORD (search, level 3)",
                _times(
                    lambda: _ok(server.get(f"/api/objects?q={quote(next(terms))}&level=3")),
                    args.requests,
                ),
                100,
            )
        )
        n = max(10, args.requests // 4)
        rows.append(
            _row(
                "POST /api/retrieve, tea (optimal, nao, M auto, with table)",
                _times(lambda: _ok(server.post("/api/retrieve", TEA)), n),
                100,
            )
        )
        no_table = {**TEA, "human_steps": 0, "table": False}
        rows.append(
            _row(
                "POST /api/retrieve, tea (optimal, nao, M 0, no table)",
                _times(lambda: _ok(server.post("/api/retrieve", no_table)), n),
                100,
            )
        )
    load = load_average()
    print(
        f"{time.strftime('%Y-%m-%d')}, {cpu_model()}, {mem_total()}, Python "
        f"{platform.python_version()}, load average {load[0]:.1f}; "
        f"{len(summary['sources'])} files, {units} units; server ready after {ready:.1f} s"
    )
    print()
    print("| measurement | n | median (ms) | p90 (ms) | max (ms) | target |")
    print("|---|---|---|---|---|---|")
    for r in rows:
        print(r)
    return 0


if __name__ == "__main__":
    sys.exit(main())
