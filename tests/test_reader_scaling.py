"""The reader takes time linear in its input (issue 11, item 5).

Long runs of tabs (trailing, or empty fields inside a line) and many
states per object were quadratic (80,000 trailing tabs: 5.9 s; 20,000
states on one object: 10.3 s).  Each test reads an input of size 10k and
one of size 40k and checks that the time grows by a factor well under
the 16 of a quadratic reader (linear: 4, about 4-6 measured; the bound is 10).  Times are the
process's CPU time (Prolog runs in this process on both bridges), the
best of three, so a busy machine does not make them fail.  The absolute
figures are in benchmarks/ (bench_load.py), not here.
"""

from __future__ import annotations

import time
from pathlib import Path

import pytest

from foonlogic import FoonSyntaxError, KnowledgeBase

LINES = 40  # several long lines, so that the times are well above the clock's grain


def _trailing_tabs(n: int) -> str:
    return "".join(
        f"O\tx{i}" + "\t" * n + "\nM\tm\t" + "\t" * n + "\nO\ty\n//\n" for i in range(LINES)
    )


def _inner_tabs(n: int) -> str:
    return "".join(
        f"O\tx{i}" + "\t" * n + "1\nM\tm\nO\ty\t" + "\t" * n + "0\n//\n" for i in range(LINES)
    )


def _states(n: int) -> str:
    """n states with ids, 1,000 (the limit) to an object."""
    blocks = []
    for k in range(n // 1000):
        states = "".join(f"S{k * 1000 + i}\ts{k * 1000 + i}\n" for i in range(1000))
        blocks.append(f"O{k}\tobject {k}\t0\n{states}M1\tm\t0:01\t0:02\nO1\ty\t0\n//\n")
    return "".join(blocks)


def _cpu_to_load(path: Path) -> float:
    best = float("inf")
    for _ in range(3):
        with KnowledgeBase() as kb:
            started = time.process_time()
            kb.load(path)
            best = min(best, time.process_time() - started)
            assert len(kb) >= 1
    return best


@pytest.mark.parametrize(
    "make", [_trailing_tabs, _inner_tabs, _states], ids=["trailing_tabs", "inner_tabs", "states"]
)
def test_reading_time_grows_linearly(tmp_path, make):
    small, big = tmp_path / "small.txt", tmp_path / "big.txt"
    small.write_text(make(10_000))
    big.write_text(make(40_000))
    t_small, t_big = _cpu_to_load(small), _cpu_to_load(big)
    assert t_big / max(t_small, 1e-3) < 10, (t_small, t_big)


def test_too_many_states_is_a_quick_clear_error(tmp_path):
    path = tmp_path / "many.txt"
    path.write_text("O\tx\n" + "".join(f"S\ts{i}\n" for i in range(20_000)) + "M\tm\nO\ty\n//\n")
    started = time.monotonic()
    with KnowledgeBase() as kb, pytest.raises(FoonSyntaxError) as info:
        kb.load(path)
    assert time.monotonic() - started < 10
    assert info.value.line == 1002 and "more than 1,000 states" in info.value.reason


def test_overlong_line_is_a_clear_error(tmp_path):
    path = tmp_path / "tabs.txt"
    path.write_text("O\tx" + "\t" * 2_000_000 + "\nM\tm\nO\ty\n//\n")
    with KnowledgeBase() as kb, pytest.raises(FoonSyntaxError) as info:
        kb.load(path)
    assert "the line is 2,000,003 characters long" in info.value.reason
    assert len(info.value.text) < 260
