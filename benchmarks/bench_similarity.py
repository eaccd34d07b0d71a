"""Benchmark: scoring the sample corpus's vocabulary, without and with the disk cache.

The pairs ``foonlogic expand`` scores on the merged sample corpus
(../shared/foon-sample): every store label against every label of the
vocabulary (store labels and the category file's).  Each scenario runs in
a fresh process, as a user's command does:

- ``nltk``: NLTK's own ``Synset.wup_similarity`` over the same senses (the
  scorer before this benchmark's changes; about 45 s, skipped unless
  ``--nltk``);
- ``cold``: foonlogic's scorer with the disk cache off: the time to open
  WordNet, to score every pair and to send the scores to Prolog;
- ``first``: the same with an empty cache folder (scores computed, then
  written);
- ``cached``: a second process on that folder (scores read back; WordNet
  never opened);
- ``expand-cold`` / ``expand-cached``: ``foonlogic expand CORPUS -o OUT
  --threshold 0.9`` end to end (wall time of the command), with
  ``--no-similarity-cache`` and with the warm cache folder.

Run:  .venv/bin/python benchmarks/bench_similarity.py [--nltk] [--repeat 3]
Prints a Markdown table for benchmarks/RESULTS.md (best of ``--repeat``).
"""

from __future__ import annotations

import argparse
import json
import os
import platform
import shutil
import subprocess
import sys
import tempfile
import time
from datetime import date
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))
SAMPLE = Path(os.environ.get("FOONLOGIC_SHARED_DIR", ROOT.parent / "shared")) / "foon-sample"


def child(mode: str, corpus: str, folder: str | None) -> dict:
    """One scenario in this (fresh) process; its timings."""
    from foonlogic.expand import vocabulary_of
    from foonlogic.kb import KnowledgeBase
    from foonlogic.similarity.cache import ScoreCache
    from foonlogic.similarity.wordnet import WordNetSource

    kb = KnowledgeBase([corpus])
    labels, vocab = kb.call("store_labels"), vocabulary_of(kb)
    pairs = sorted({(a, b) if a <= b else (b, a) for a in labels for b in vocab if a != b})
    out = {"pairs": len(pairs)}
    src = WordNetSource()
    if mode == "nltk":
        t = time.perf_counter()
        for a, b in pairs:
            sa, sb = src.synsets(a), src.synsets(b)
            for x in sa:
                for y in sb:
                    x.wup_similarity(y)
        out["score_s"] = time.perf_counter() - t
        return out
    if folder is not None:
        src.disk_cache = ScoreCache(folder, src.cache_name, src.fingerprint())
    t = time.perf_counter()
    if mode == "cold":
        _ = src._wn  # open WordNet on its own, to time it
        out["open_s"] = time.perf_counter() - t
    t0 = time.perf_counter()
    scores = src.scores(pairs)
    out["score_s"] = time.perf_counter() - t0
    triples = [[a, b, round(s, 6)] for (a, b), s in scores.items() if s]
    t0 = time.perf_counter()
    for lo in range(0, len(triples), 2000):
        kb.call("similarity_add", source="bench", triples=triples[lo : lo + 2000])
    out["push_s"] = time.perf_counter() - t0
    out["total_s"] = time.perf_counter() - t
    out["computed"] = src.computed
    out["wordnet_opened"] = src._wn_reader is not None
    kb.close()
    return out


def run_child(mode: str, corpus: str, folder: str | None) -> dict:
    cmd = [sys.executable, __file__, "--child", mode, "--corpus", corpus]
    if folder:
        cmd += ["--folder", folder]
    res = subprocess.run(cmd, capture_output=True, text=True, check=True)
    return json.loads(res.stdout.strip().splitlines()[-1])


def run_expand(corpus: str, out: str, *options: str) -> float:
    exe = Path(sys.executable).with_name("foonlogic")
    t = time.perf_counter()
    subprocess.run(
        [str(exe), "expand", corpus, "-o", out, "--threshold", "0.9", *options],
        check=True,
        capture_output=True,
    )
    return time.perf_counter() - t


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument(
        "--corpus",
        default=str(SAMPLE),
        help="directory of FOON files merged into the KB (default: %(default)s)",
    )
    ap.add_argument(
        "--repeat",
        type=int,
        default=3,
        help="runs of each scenario, best reported (default: %(default)s)",
    )
    ap.add_argument(
        "--nltk",
        action="store_true",
        help="also time NLTK's own wup_similarity on the same pairs (about 45 s)",
    )
    ap.add_argument("--child", default=None, help=argparse.SUPPRESS)
    ap.add_argument("--folder", default=None, help=argparse.SUPPRESS)
    args = ap.parse_args()
    if args.child:
        print(json.dumps(child(args.child, args.corpus, args.folder)))
        return 0

    engine = os.environ.get("FOONLOGIC_ENGINE", "janus")
    print(
        f"machine: {platform.processor() or platform.machine()}, {os.cpu_count()} cores, "
        f"Python {platform.python_version()}, engine {engine}, "
        f"load average {os.getloadavg()[0]:.1f}; {date.today().isoformat()}"
    )
    rows = []
    tmp = tempfile.mkdtemp(prefix="bench-similarity-")
    try:
        if args.nltk:
            r = run_child("nltk", args.corpus, None)
            rows.append(("NLTK wup_similarity (before)", r))
        best: dict[str, dict] = {}
        for i in range(max(1, args.repeat)):
            folder = os.path.join(tmp, f"cache{i}")
            for mode, f in (("cold", None), ("first", folder), ("cached", folder)):
                r = run_child(mode, args.corpus, f)
                if mode not in best or r["total_s"] < best[mode]["total_s"]:
                    best[mode] = r
        rows += [
            ("no disk cache", best["cold"]),
            ("first run (writes the cache)", best["first"]),
            ("cached run", best["cached"]),
        ]
        print(f"\n{rows[-1][1]['pairs']} label pairs\n")
        print(
            "| run | open WordNet (s) | score (s) | to Prolog (s) | total (s) | pairs computed | "
            "WordNet opened |"
        )
        print("|---|---|---|---|---|---|---|")
        for name, r in rows:

            def f(key, r=r):
                return f"{r[key]:.2f}" if key in r else "-"

            print(
                f"| {name} | {f('open_s')} | {f('score_s')} | {f('push_s')} | {f('total_s')} | "
                f"{r.get('computed', r['pairs'])} | {r.get('wordnet_opened', True)} |"
            )
        out = os.path.join(tmp, "exp.txt")
        folder = os.path.join(tmp, "expand-cache")
        cold = min(
            run_expand(args.corpus, out, "--no-similarity-cache")
            for _ in range(max(1, args.repeat))
        )
        run_expand(args.corpus, out, "--similarity-cache", folder)  # fills the cache
        warm = min(
            run_expand(args.corpus, out, "--similarity-cache", folder)
            for _ in range(max(1, args.repeat))
        )
        print("\n| `foonlogic expand CORPUS -o OUT --threshold 0.9` | wall time (s) |")
        print("|---|---|")
        print(f"| `--no-similarity-cache` | {cold:.1f} |")
        print(f"| cached | {warm:.1f} |")
    finally:
        shutil.rmtree(tmp, ignore_errors=True)
    return 0


if __name__ == "__main__":
    sys.exit(main())
