"""Fuzz test: a valid FOON file -- the real FOON-111 files of
``../shared/foon-sample``, the fixtures, the examples, FOON text and the
JSON unit list -- mutated at random (lines deleted, duplicated or swapped,
junk bytes inserted, brackets changed, the file cut short, long runs of
tabs or digits, bare CR line ends, bidirectional controls), either loads
(perhaps with warnings) or raises FoonSyntaxError, never anything else and
never in more than 10 s, and a file that fails leaves the knowledge base
exactly as it was.  300 seeded mutations per run (and per bridge: the
suite runs once with each)."""

from __future__ import annotations

import tempfile
import time
from pathlib import Path

from hypothesis import HealthCheck, given, seed, settings
from hypothesis import strategies as st

from foonlogic import FoonSyntaxError, KnowledgeBase
from foonlogic.kb import EXAMPLES

FIXTURES = Path(__file__).resolve().parent / "fixtures" / "core"
QUIRKS = Path(__file__).resolve().parent / "fixtures" / "quirks"
SAMPLE = Path(__file__).resolve().parents[2] / "shared" / "foon-sample"
BASE = FIXTURES / "orange_juice.txt"
SOURCES = (
    sorted(FIXTURES.glob("*.txt"))
    + sorted(EXAMPLES.glob("*.txt"))
    + sorted(QUIRKS.glob("*.txt"))
    + sorted(QUIRKS.glob("*.json"))
    + sorted(SAMPLE.glob("*.txt"))
)
BRACKETS = b"{}[]<>"


def _lines(data: bytes) -> list[bytes]:
    return data.split(b"\n")


@st.composite
def mutation(draw, data: bytes) -> bytes:
    lines = _lines(data)
    kind = draw(
        st.sampled_from(
            [
                "delete",
                "duplicate",
                "swap",
                "junk",
                "bracket",
                "truncate",
                "tab",
                "several",
                "long",
                "cr",
                "special",
            ]
        )
    )
    n = len(lines)
    i = draw(st.integers(0, n - 1))
    if kind == "delete":
        lines = lines[:i] + lines[i + 1 :]
    elif kind == "duplicate":
        lines = lines[: i + 1] + lines[i:]
    elif kind == "swap":
        j = draw(st.integers(0, n - 1))
        lines[i], lines[j] = lines[j], lines[i]
    elif kind == "junk":
        junk = draw(
            st.binary(min_size=1, max_size=6)
            | st.sampled_from(
                [
                    b"\x00",
                    b"\xff\xfe",
                    b"\r",
                    b"\t\t",
                    b"//",
                    b"#",
                    b"\xc3",
                    b"\xe2\x82",
                    b"O",
                    b"S\t",
                    b"M\tx",
                ]
            )
        )
        pos = draw(st.integers(0, len(data)))
        return data[:pos] + junk + data[pos:]
    elif kind == "bracket":
        spots = [k for k, b in enumerate(data) if b in BRACKETS or b == 9]
        if spots:
            k = draw(st.sampled_from(spots))
            new = draw(st.sampled_from(list(BRACKETS) + [9, 32, 44]))
            return data[:k] + bytes([new]) + data[k + 1 :]
    elif kind == "truncate":
        return data[: draw(st.integers(0, len(data)))]
    elif kind == "tab":
        lines[i] = lines[i].replace(b"\t", b" ", 1)
    elif kind == "long":
        run = draw(st.sampled_from([b"\t", b"9", b"a", b"S\tx\n", b"[", b","]))
        pos = draw(st.integers(0, len(data)))
        return data[:pos] + run * draw(st.integers(1000, 30000)) + data[pos:]
    elif kind == "cr":
        return data.replace(b"\n", draw(st.sampled_from([b"\r", b"\r\n", b"\n\r"])))
    elif kind == "special":
        junk = draw(
            st.sampled_from(
                [
                    "\u202e",
                    "\u2066",
                    "\u200f",
                    "\ufeff",
                    "\u00a0",
                    "\u0085",
                    "<<a,b>>",
                    "<a-b,c>",
                    "\t<Assumed>",
                    " [x]",
                    "{a,b}",
                    "\t0b1",
                    "\t1r2",
                    "\t\u0661",
                    "*",
                    "!",
                    '"',
                    "\\u0000",
                ]
            )
        )
        pos = draw(st.integers(0, len(data)))
        return data[:pos] + junk.encode() + data[pos:]
    elif kind == "several":
        for _ in range(draw(st.integers(2, 4))):
            data = draw(mutation(b"\n".join(lines)))
            lines = _lines(data)
    return b"\n".join(lines)


@st.composite
def mutated_file(draw) -> tuple[str, bytes]:
    source = draw(st.sampled_from(SOURCES))
    return source.suffix, draw(mutation(source.read_bytes()))


def _state(kb: KnowledgeBase):
    return (
        [kb.stats(level) for level in (1, 2, 3)],
        len(kb),
        kb.sources(),
        [u.id for u in kb.units(3)],
    )


def test_sources_include_real_files():
    assert len(SOURCES) >= 40 or not SAMPLE.is_dir()
    assert any(p.suffix == ".json" for p in SOURCES)


@seed(20261217)
@settings(
    max_examples=300,
    deadline=None,
    database=None,
    suppress_health_check=[HealthCheck.too_slow, HealthCheck.data_too_large],
)
@given(mutated_file())
def test_mutated_file_loads_or_raises_foon_syntax_error(case):
    suffix, data = case
    with tempfile.TemporaryDirectory() as tmp, KnowledgeBase([BASE]) as kb:
        path = Path(tmp) / f"mutated{suffix}"
        path.write_bytes(data)
        before = _state(kb)
        started = time.monotonic()
        try:
            kb.load(path)
        except FoonSyntaxError as err:
            assert time.monotonic() - started < 10
            assert len(err.text) < 300 and len(err.reason) < 400
            assert Path(err.path) == path
            assert err.line >= 1 and err.reason
            assert _state(kb) == before, "a failed load changed the knowledge base"
            # the KB still works: another file loads after the failure
            kb.load(FIXTURES / "levels_b.txt")
            assert len(kb) == before[1] + 3
        else:
            assert time.monotonic() - started < 10
            assert len(kb) >= before[1]
            for w in kb.warnings():
                assert Path(w.path) == path and w.message
