"""What the reader accepts, the writer writes back exactly (issue 11, item 7).

A property test: FOON text drawn at random from the grammar of both
dialects -- odd labels (quotes, Unicode, spaces, ``*``), ids, flags,
recipe categories, goal marks, states with related objects and
ingredients (also inside the state field), every time form
(``a<TAB>b``, ``<a,b>``, ``<Assumed>``, ``<a-b,c-d>``), weighted lines
with plain-decimal rates (tiny ones too), ``# Source:`` URLs with tabs,
degenerate units -- is read, written, read again and written again: the
units (motion, objects, times, intervals, weights, flags, sources and
their lines) are the same after each read (a missing active flag is
written as 0, passive, which is what it means) and the two written texts
are equal.  Files whose names hold a newline, a tab or a leading quote keep
their provenance through the written comments.
"""

from __future__ import annotations

import tempfile
from pathlib import Path

from hypothesis import HealthCheck, given, seed, settings
from hypothesis import strategies as st

from foonlogic import FoonSyntaxError, KnowledgeBase

BIDI = set("\u061c\u200e\u200f\u202a\u202b\u202c\u202d\u202e\u2066\u2067\u2068\u2069")

label = (
    st.text(
        st.characters(blacklist_categories=("Cc", "Cs"), blacklist_characters="\t\n\r{}[],\u0085"),
        min_size=1,
        max_size=10,
    )
    .map(lambda s: "".join(c for c in s if c not in BIDI).strip(" "))
    .filter(bool)
)
time_token = st.text("0123456789:ABCdeAssumed", min_size=1, max_size=6)
number = st.integers(0, 10**18 - 1).map(str)  # recipe categories
ident = st.one_of(st.integers(0, 50), st.integers(10**18 - 3, 10**18 - 1)).map(str)


@st.composite
def state_line(draw, ids: bool) -> str:
    name = draw(label)
    head = f"S{draw(ident)}" if ids else "S"
    extra = draw(st.sampled_from(["", "rel", "ingr", "inline_rel", "inline_ingr", "empty", "both"]))
    if extra == "rel":
        return f"{head}\t{name}\t[{draw(label)}]"
    if extra == "ingr":
        return f"{head}\t{name}\t{{{','.join(draw(st.lists(label, min_size=1, max_size=3)))}}}"
    if extra == "inline_rel":
        return f"{head}\t{name} [{draw(label)}]"
    if extra == "inline_ingr":
        return f"{head}\t{name} {{{draw(label)}}}"
    if extra == "both":
        return f"{head}\t{name}\t{{{draw(label)}}}\t[{draw(label)}]"
    if extra == "empty":
        return f"{head}\t{name}\t"
    return f"{head}\t{name}"


@st.composite
def object_block(draw, ids: bool) -> str:
    fields = [f"O{draw(ident)}" if ids else "O", draw(label)]
    if ids:
        fields.append(draw(st.sampled_from(["0", "1"])))
        if draw(st.booleans()):
            fields.append(draw(number))
        if draw(st.booleans()):
            fields.append("!")
    states = draw(st.lists(state_line(ids), max_size=3))
    return "\n".join(["\t".join(fields)] + states)


@st.composite
def motion_line(draw, ids: bool) -> str:
    head = f"M{draw(ident)}" if ids else "M"
    name = draw(label) + draw(st.sampled_from(["", "*"]))
    form = draw(st.sampled_from(["none", "plain", "angle", "assumed", "one", "intervals"]))
    t = lambda: draw(time_token)  # noqa: E731
    time = {
        "none": "",
        "plain": f"\t{t()}\t{t()}",
        "angle": f"\t<{t()},{t()}>",
        "assumed": "\t<Assumed>",
        "one": f"\t<{t()}-{t()}>",
        "intervals": "\t<" + ",".join(f"{t()}-{t()}" for _ in range(draw(st.integers(2, 4)))) + ">",
    }[form]
    weight = ""
    if form != "none" and draw(st.booleans()):
        rate = draw(
            st.sampled_from(
                ["1", "0", "0.5", "0.85", "1.0", ".25", "0.00001", "0.000123", "0.1234567890123"]
            )
        )
        weight = f"\t{draw(label)}\t{rate}"
    return f"{head}\t{name}{time}{weight}"


@st.composite
def foon_text(draw) -> str:
    lines = []
    for _ in range(draw(st.integers(0, 2))):
        tail = draw(st.text("ab\t c", max_size=5))
        lines.append(f"# Source:\thttps://v.example/{tail}x")
    for _ in range(draw(st.integers(1, 4))):
        ids = draw(st.booleans())
        kind = draw(st.sampled_from(["unit"] * 6 + ["no_outputs", "no_motion"]))
        ins = [draw(object_block(ids)) for _ in range(draw(st.integers(1, 3)))]
        outs = [draw(object_block(ids)) for _ in range(draw(st.integers(1, 3)))]
        if kind == "no_outputs":
            lines += ins + [draw(motion_line(ids)), "//"]
        elif kind == "no_motion":
            lines += ins + outs + ["//"]
        else:
            lines += ins + [draw(motion_line(ids))] + outs + ["//"]
    return "\n".join(lines) + "\n"


def _essence(kb: KnowledgeBase) -> list:
    """Every unit as the JSON export gives it (time intervals and sources included).

    The one normalisation: the id dialect always has an active flag, so
    an object line without one (the label-only dialect) is written with
    the flag 0, passive, which is what no flag means.
    """
    units = kb.call("units", level=3)
    for unit in units:
        for obj in unit["inputs"] + unit["outputs"]:
            if obj["active"] is None:
                obj["active"] = 0
    return units


def _write(kb: KnowledgeBase, path: Path) -> str:
    kb.write(path)
    return path.read_text(encoding="utf-8")


@seed(11)
@settings(
    max_examples=120,
    deadline=None,
    database=None,
    suppress_health_check=[HealthCheck.too_slow, HealthCheck.data_too_large],
)
@given(foon_text())
def test_read_write_read_is_the_identity(text):
    with tempfile.TemporaryDirectory() as tmp:
        source = Path(tmp) / "drawn.txt"
        source.write_text(text, encoding="utf-8")
        with KnowledgeBase() as first:
            try:
                first.load(source)
            except FoonSyntaxError:
                return  # not accepted: nothing to write back
            text1 = _write(first, Path(tmp) / "one.txt")
            with KnowledgeBase([Path(tmp) / "one.txt"]) as second:
                assert _essence(second) == _essence(first)
                assert second.warnings() == []
                assert sorted(second.sources()[0]["urls"]) == sorted(first.sources()[0]["urls"])
                text2 = _write(second, Path(tmp) / "two.txt")
                assert text2 == text1


def test_odd_file_names_keep_their_provenance(tmp_path):
    unit = "O\tx\nM\tm\nO\ty\n//\n"
    names = ["new\nline.txt", "tab\tname.txt", '"quoted.txt', "trailing .txt", "bidi\u202e.txt"]
    paths = []
    for i, name in enumerate(names):
        p = tmp_path / name
        p.write_text(f"# Source:\thttps://v.example/{i}\tpart\n" + unit.replace("m", f"m{i}"))
        paths.append(p)
    with KnowledgeBase(paths) as kb:
        out = tmp_path / "merged.txt"
        text = _write(kb, out)
        assert all("\n" not in line for line in text.split("\n"))
        with KnowledgeBase([out]) as back:
            assert _essence(back) == _essence(kb)
            assert [u.sources for u in back.units()] == [(str(p),) for p in paths]
            assert _write(back, tmp_path / "again.txt") == text
