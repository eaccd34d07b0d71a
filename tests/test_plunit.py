"""Every plunit file of tests/ passes when run through the engine.

``make test`` also runs each ``tests/*.plt`` in a ``swipl`` process of its
own; here they run inside the Python process, through the bridge under
test (``FOONLOGIC_ENGINE``), via the ``run_tests`` endpoint of py_api.
"""

from __future__ import annotations

from pathlib import Path

import pytest

from foonlogic.errors import FoonPathError, PrologError

TESTS = Path(__file__).resolve().parent
PLT_FILES = sorted(TESTS.glob("*.plt"))


def test_there_are_plunit_files():
    names = {p.stem for p in PLT_FILES}
    assert {"reader", "merge", "levels", "writer", "cache"} <= names


@pytest.mark.parametrize("path", PLT_FILES, ids=lambda p: p.name)
def test_plunit(kb, path):
    summary = kb.call("run_tests", file=str(path))
    assert summary["total"] > 0, f"{path.name} defines no test"
    assert summary["failed"] == 0 and summary["timeout"] == 0, (
        f"{summary['failed']} failed, {summary['timeout']} timed out in {path.name} "
        "(plunit's report is on stderr above)"
    )
    assert summary["passed"] > 0


def test_failing_test_is_reported(kb, fixtures_dir):
    # plunit's run_tests/1 fails when a test fails; the endpoint must say so
    summary = kb.call("run_tests", file=str(fixtures_dir / "failing.plt"))
    assert summary == {"total": 3, "passed": 1, "failed": 2, "timeout": 0, "blocked": 0}


def test_missing_plunit_file(kb, tmp_path):
    with pytest.raises(FoonPathError):
        kb.call("run_tests", file=str(tmp_path / "none.plt"))


def test_file_without_tests(kb, tmp_path):
    empty = tmp_path / "empty.plt"
    empty.write_text("% no tests here\n")
    with pytest.raises(PrologError, match="plunit_unit"):
        kb.call("run_tests", file=str(empty))


def test_plunit_runs_in_a_store_of_its_own(kb):
    # retrieval.plt clears the current store in its fixtures; the FOON of
    # the knowledge base that runs it must stay as it was.
    before = kb.stats(3)
    summary = kb.call("run_tests", file=str(TESTS / "retrieval.plt"))
    assert summary["failed"] == 0
    assert kb.stats(3) == before and before.units > 0
