"""benchmarks/gen_synthetic.py makes loadable, deterministic FOONs of exactly
N distinct units whose units form chains (outputs feed later inputs)."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

from foonlogic import KnowledgeBase

ROOT = Path(__file__).resolve().parents[1]
GEN = ROOT / "benchmarks" / "gen_synthetic.py"


def _gen(out: Path, units: int, seed: int, *extra: str) -> None:
    subprocess.run(
        [
            sys.executable,
            str(GEN),
            "--units",
            str(units),
            "--seed",
            str(seed),
            "-o",
            str(out),
            *extra,
        ],
        check=True,
        capture_output=True,
        timeout=120,
    )


def test_exactly_n_units_and_chains(tmp_path, fixtures_dir):
    out = tmp_path / "syn.txt"
    _gen(out, 400, 7, "--vocabulary", str(fixtures_dir))
    with KnowledgeBase([out]) as kb:
        assert len(kb) == 400 == kb.stats(3).units
        units = kb.units(3)
        made = {n for u in units for n in u.outputs}
        used = {n for u in units for n in u.inputs}
        assert len(made & used) > 100  # intermediate objects link units
        labels = {n.label for n in kb.objects(1)}
    with KnowledgeBase([fixtures_dir]) as source:
        assert labels <= {n.label for n in source.objects(1)}  # labels come from the vocabulary


def test_deterministic_per_seed(tmp_path, fixtures_dir):
    a, b, c = tmp_path / "a.txt", tmp_path / "b.txt", tmp_path / "c.txt"
    for path, seed in ((a, 3), (b, 3), (c, 4)):
        _gen(path, 150, seed, "--vocabulary", str(fixtures_dir))
    assert a.read_bytes() == b.read_bytes()
    assert a.read_bytes() != c.read_bytes()


def test_bad_unit_count(tmp_path):
    run = subprocess.run(
        [sys.executable, str(GEN), "--units", "0", "-o", str(tmp_path / "x.txt")],
        capture_output=True,
        text=True,
        timeout=60,
    )
    assert run.returncode == 2 and "--units must be at least 1" in run.stderr
    assert not (tmp_path / "x.txt").exists()
