"""The example queries in queries/ give the answers written under them."""

from __future__ import annotations

import shutil
import subprocess
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
QUERY_FILES = sorted(p for p in (ROOT / "queries").glob("*.pl") if p.name != "check.pl")


def _swipl() -> str:
    local = ROOT / ".swipl" / "bin" / "swipl"
    found = str(local) if local.exists() else shutil.which("swipl")
    assert found, "no swipl: run scripts/setup.sh"
    return found


def test_there_are_example_queries():
    assert QUERY_FILES, "queries/ holds no example query file"


@pytest.mark.parametrize("path", QUERY_FILES, ids=lambda p: p.name)
def test_query_file_answers(path):
    goal = (
        "query_check:check_query_file(F, Failures), "
        "forall(member(X, Failures), (print(X), nl)), "
        "(Failures == [] -> halt(0) ; halt(1))"
    )
    run = subprocess.run(
        [
            _swipl(),
            "-q",
            "-g",
            "current_prolog_flag(argv, [F|_]), " + goal,
            "-t",
            "halt(2)",
            str(ROOT / "queries" / "check.pl"),
            "--",
            str(path),
        ],
        capture_output=True,
        text=True,
        timeout=300,
    )
    assert run.returncode == 0, f"answers differ in {path.name}:\n{run.stdout}\n{run.stderr}"
