"""kb/ as a SWI-Prolog pack: ``use_module(library(foonlogic))`` after pack_install/pack_attach."""

from __future__ import annotations

import shutil
import subprocess
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
SWIPL = shutil.which("swipl")

pytestmark = pytest.mark.skipif(SWIPL is None, reason="no swipl on PATH")

# Loads the examples through the library and prints the level-3 unit count.
QUERY = (
    "use_module(library(foonlogic)), load_foon('{examples}'), "
    "foon_stats(3, S), get_dict(units, S, N), format('units=~d~n', [N])"
)


def _swipl(goal: str, cwd: Path) -> subprocess.CompletedProcess:
    return subprocess.run(
        [SWIPL, "-q", "-g", goal, "-t", "halt"],
        cwd=cwd,
        capture_output=True,
        text=True,
        timeout=300,
        stdin=subprocess.DEVNULL,
    )


def _expected_units() -> str:
    run = _swipl(
        f"consult('{ROOT / 'kb' / 'foon.pl'}'), "
        + QUERY.split(", ", 1)[1].format(examples=ROOT / "kb" / "examples"),
        ROOT,
    )
    assert run.returncode == 0, run.stderr
    return run.stdout.strip()


def _checkout_copy(tmp_path: Path) -> Path:
    """What pack_install needs of a checkout, copied (its build step writes files there)."""
    copy = tmp_path / "foonlogic"
    copy.mkdir()
    for name in ("pack.pl", "Makefile"):
        shutil.copy2(ROOT / name, copy / name)
    for folder in ("kb", "prolog"):
        shutil.copytree(ROOT / folder, copy / folder)
    return copy


def test_pack_install_from_a_checkout_gives_library_foonlogic(tmp_path):
    checkout = _checkout_copy(tmp_path)
    packs = tmp_path / "packs"
    packs.mkdir()
    install = (
        f"pack_install('file://{checkout}', [link(true), pack_directory('{packs}'), "
        "interactive(false), server(false), register(false), test(false)])"
    )
    run = _swipl(
        f"{install}, attach_packs('{packs}', []), "
        + QUERY.format(examples=ROOT / "kb" / "examples"),
        tmp_path,
    )
    assert run.returncode == 0, run.stderr
    assert run.stdout.strip().splitlines()[-1] == _expected_units()
    assert (packs / "foonlogic").resolve() == checkout.resolve()  # linked, not copied


def test_pack_attach_in_place(tmp_path):
    run = _swipl(
        f"pack_attach('{ROOT}', []), " + QUERY.format(examples=ROOT / "kb" / "examples"), tmp_path
    )
    assert run.returncode == 0, run.stderr
    assert run.stdout.strip() == _expected_units()
