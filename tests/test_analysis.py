"""Network analysis: projection, centrality, frequencies, plots, `foonlogic analyze`."""

from __future__ import annotations

import importlib
import json
from pathlib import Path

import numpy as np
import pytest

from foonlogic.analysis import (
    Projection,
    centrality,
    eigenvector_centrality,
    eigenvector_status,
    katz_alpha,
    katz_centrality,
    motion_frequency,
    object_frequency,
    out_degree,
    projection,
    spectral_radius,
    state_frequency,
    strongly_connected_components,
)
from foonlogic.analysis.plots import (
    category_colour,
    load_category_file,
    plot_centrality,
    plot_frequency,
)
from foonlogic.cli import main
from foonlogic.model import Node, State

SALAD = Path(__file__).parent / "fixtures" / "analysis" / "salad.txt"
PNG = b"\x89PNG\r\n\x1a\n"


@pytest.fixture
def salad(fresh_kb):
    fresh_kb.load(SALAD)
    return fresh_kb


@pytest.fixture(scope="module")
def sample_kb(sample_dir):
    from foonlogic import KnowledgeBase

    kb = KnowledgeBase([sample_dir])
    yield kb
    kb.close()


def toy(edges: str) -> Projection:
    """A graph from 'ab bc ca' (one edge per pair of letters)."""
    pairs = [tuple(e) for e in edges.split()]
    nodes = sorted({x for p in pairs for x in p})
    return Projection.from_edges(nodes, pairs)


def by_label(g: Projection, values) -> dict[str, float]:
    return {n.label: float(v) for n, v in zip(g.nodes, values, strict=True)}


# -- small graphs with hand-computed answers ---------------------------------------


def test_chain_degree_and_katz():
    g = toy("ab bc")
    assert out_degree(g).tolist() == [1, 1, 0]
    # x = 1 + α Σ_{i→j} x_j: c = 1, b = 1 + α, a = 1 + α(1 + α)
    assert katz_centrality(g, alpha=0.5).tolist() == pytest.approx([1.75, 1.5, 1.0])


def test_dag_has_kappa_zero_and_default_alpha():
    g = toy("ab bc ad")
    assert spectral_radius(g) == 0.0
    assert katz_alpha(g) == pytest.approx(0.9)  # 0.9 / max(κ₁, 1)
    assert eigenvector_centrality(g) is None
    assert "not strongly connected" in eigenvector_status(g)


def test_two_cycle():
    g = toy("ab ba")
    assert spectral_radius(g) == pytest.approx(1.0)
    # x = 1 + 0.9 x  →  x = 10 for both
    assert katz_centrality(g).tolist() == pytest.approx([10.0, 10.0])
    assert eigenvector_centrality(g).tolist() == pytest.approx([2**-0.5, 2**-0.5])


def test_alpha_must_stay_below_one_over_kappa():
    g = toy("ab ba")
    with pytest.raises(ValueError, match="below 1/κ₁"):
        katz_centrality(g, alpha=1.0)
    with pytest.raises(ValueError, match="positive"):
        katz_centrality(g, alpha=0.0)
    with pytest.raises(ValueError, match="fraction"):
        katz_alpha(g, 1.5)


def test_katz_counts_influence_degree_does_not():
    # x feeds y, a hub of three; z has two leaves.  Degree: y 3, z 2, x 1.
    # Katz with α = .5: y = 2.5, x = 1 + .5 · 2.5 = 2.25, z = 2.
    g = toy("xy yp yq yr zs zt")
    deg = by_label(g, out_degree(g))
    katz = by_label(g, katz_centrality(g, alpha=0.5))
    assert (deg["y"], deg["z"], deg["x"]) == (3, 2, 1)
    assert katz["y"] == pytest.approx(2.5)
    assert katz["x"] == pytest.approx(2.25)
    assert katz["z"] == pytest.approx(2.0)
    assert katz["x"] > katz["z"] and deg["x"] < deg["z"]


def test_eigenvector_of_strongly_connected_graph():
    # a→b, b→a, b→c, c→a: κ₁ is the real root ρ of λ³ = λ + 1 and the
    # eigenvector (x_i = Σ_{i→j} x_j / ρ) is proportional to (1/ρ, 1, 1/ρ²).
    g = toy("ab ba bc ca")
    rho = max(r.real for r in np.roots([1, 0, -1, -1]) if abs(r.imag) < 1e-12)
    assert spectral_radius(g) == pytest.approx(rho)
    x = by_label(g, eigenvector_centrality(g))
    assert x["a"] / x["b"] == pytest.approx(1 / rho)
    assert x["c"] / x["b"] == pytest.approx(1 / rho**2)
    assert sum(v * v for v in x.values()) == pytest.approx(1.0)


def test_strongly_connected_components():
    g = toy("ab ba bc cd dc de")
    comps = sorted(sorted(g.nodes[i].label for i in c) for c in strongly_connected_components(g))
    assert comps == [["a", "b"], ["c", "d"], ["e"]]


def test_projection_rejects_self_loops_and_bad_indices():
    with pytest.raises(ValueError, match="self-loop"):
        Projection((Node("a"),), ((0, 0),))
    with pytest.raises(ValueError, match="outside"):
        Projection((Node("a"),), ((0, 1),))
    assert Projection.from_edges(["a", "b"], [("a", "a"), ("a", "b"), ("a", "b")]).edges == (
        (0, 1),
    )


# -- the salad fixture (tests/fixtures/analysis/salad.txt) ---------------------------


def test_salad_projection_level_1(salad):
    g = projection(salad, 1)
    labels = [n.label for n in g.nodes]
    assert labels == ["bowl", "knife", "onion", "spoon"]
    edges = {(g.nodes[i].label, g.nodes[j].label) for i, j in g.edges}
    assert edges == {
        ("knife", "onion"),
        ("onion", "knife"),
        ("onion", "bowl"),
        ("spoon", "bowl"),
        ("bowl", "spoon"),
    }


def test_salad_katz_by_hand(salad):
    # bowl ↔ spoon: x = 1 + .5 x → 2; onion = 1 + .5(knife + bowl), knife = 1 + .5 onion
    # → onion = 10/3, knife = 8/3.  Both components are 2-cycles: κ₁ = 1.
    report = centrality(salad, 1, alpha=0.5)
    assert report.kappa1 == pytest.approx(1.0)
    katz = {r.node.label: r.katz for r in report.rows}
    assert katz == pytest.approx({"bowl": 2.0, "spoon": 2.0, "onion": 10 / 3, "knife": 8 / 3})
    assert [r.node.label for r in report.rows][:2] == ["onion", "knife"]
    assert {r.node.label: r.degree for r in report.rows} == {
        "bowl": 1,
        "knife": 1,
        "onion": 2,
        "spoon": 1,
    }
    assert all(r.eigenvector is None for r in report.rows)
    assert report.eigenvector_reason is not None


def test_salad_default_alpha(salad):
    assert centrality(salad, 1).alpha == pytest.approx(0.9)  # κ₁ = 1
    level2 = centrality(salad, 2)
    assert level2.kappa1 == 0.0 and level2.alpha == pytest.approx(0.9)


def test_salad_levels_keep_states_and_ingredients(salad):
    g3 = projection(salad, 3)
    bowls = [n for n in g3.nodes if n.label == "bowl"]
    assert Node("bowl", (State("contains"),), ("onion", "salt")) in bowls
    assert len(projection(salad, 2).nodes) == 9 and len(g3.nodes) == 10


def test_projection_matches_units(salad):
    """The Prolog projection equals one built here from kb.units() and Node.key()."""
    for level in (1, 2, 3):
        g = projection(salad, level)
        want = {
            (a.key(level), b.key(level))
            for u in salad.units(level)
            for a in u.inputs
            for b in u.outputs
            if a.key(level) != b.key(level)
        }
        got = {(g.nodes[i].key(level), g.nodes[j].key(level)) for i, j in g.edges}
        assert got == want


def test_salad_frequencies(salad):
    m3 = motion_frequency(salad, 3)
    assert [(r.motion, r.count) for r in m3.rows] == [
        ("pick-and-place", 2),
        ("slice", 1),
        ("stir", 1),
    ]
    assert m3.total == 4 and m3.rows[0].share == pytest.approx(0.5)
    assert motion_frequency(salad, 1, top=1).rows[0].count == 1
    objs = object_frequency(salad, 1)
    assert [(r.node.label, r.count, r.inputs, r.outputs) for r in objs.rows][:2] == [
        ("bowl", 2, 2, 2),
        ("onion", 2, 2, 1),
    ]
    assert objs.rows[0].share == pytest.approx(2 / 3)
    states = state_frequency(salad, 1)
    assert states.total == 11
    assert [r.state for r in states.rows][:4] == ["clean", "contains", "dirty", "sliced"]
    with pytest.raises(ValueError):
        motion_frequency(salad, 4)
    with pytest.raises(ValueError):
        motion_frequency(salad, 1, top=-1)


def test_json_shapes(salad):
    row = centrality(salad, 1).to_json()[0]
    assert list(row) == ["label", "states", "ingredients", "degree", "katz", "eigenvector"]
    assert list(motion_frequency(salad, 1).to_json()[0]) == ["motion", "count", "share"]


# -- the sample corpus: the dissertation's findings, computed ------------------------


def test_sample_containers_and_utensils_most_central_level_1(sample_kb):
    """Section 3.2.2: the bowl is the most central object, followed by spoon and pan."""
    report = centrality(sample_kb, 1)
    for key, n in (("degree", 3), ("katz", 5)):
        top = [r.node.label for r in report.ranked(key)[:n]]
        assert top[0] == "bowl", (key, top)
        assert "spoon" in top, (key, top)
        assert any("pan" in label for label in top), (key, top)
    assert report.eigenvector_reason is not None  # FOON is not strongly connected


def test_sample_level_3_clean_spoon_empty_bowl_clean_knife(sample_kb):
    """Section 3.2.2: at level 3 the top nodes are a clean spoon, an empty bowl, a clean knife."""
    top = {str(r.node) for r in centrality(sample_kb, 3, by="degree").top(3)}
    assert top == {"spoon [clean]", "bowl [empty]", "knife [clean]"}


def test_sample_pour_and_pick_and_place_most_frequent(sample_kb):
    """Section 3.3: pouring and picking-and-placing are the most frequent motions."""
    for level in (1, 2, 3):
        freq = motion_frequency(sample_kb, level, top=20)
        assert {r.motion for r in freq.rows[:2]} == {"pour", "pick-and-place"}
        assert freq.rows[2].count < freq.rows[1].count / 2  # far ahead of the third
        assert freq.covered > 0.5  # the top 20 are most of FOON


def test_sample_katz_alpha_below_bound(sample_kb):
    for level in (1, 2, 3):
        r = centrality(sample_kb, level)
        assert r.kappa1 >= 1 and r.alpha * r.kappa1 == pytest.approx(0.9)


# -- plots ---------------------------------------------------------------------------


def test_plot_centrality_png(salad, tmp_path):
    cats = tmp_path / "cats.tsv"
    cats.write_text("# label<TAB>category\nbowl\tcontainer\nknife\tutensil\nonion\tingredient\n")
    categories = load_category_file(cats)
    assert categories == {"bowl": "container", "knife": "utensil", "onion": "ingredient"}
    out = plot_centrality(centrality(salad, 1), tmp_path / "c.png", categories=categories)
    assert out.read_bytes()[:8] == PNG
    out2 = plot_centrality(
        centrality(salad, 1),
        tmp_path / "c2.png",
        categories=lambda label: "appliance" if label == "spoon" else None,
    )
    assert out2.read_bytes()[:8] == PNG


def test_plot_frequency_png(salad, tmp_path):
    for fn in (motion_frequency, object_frequency, state_frequency):
        out = plot_frequency(fn(salad, 1), tmp_path / f"{fn.__name__}.png")
        assert out.read_bytes()[:8] == PNG


def test_category_colours(tmp_path):
    assert category_colour("open containers") == category_colour("container")
    assert category_colour("utensil") != category_colour("container")
    assert category_colour(None) == category_colour("")
    others: dict = {}
    assert category_colour("toys", others) == category_colour("toys", others)
    bad = tmp_path / "bad.tsv"
    bad.write_text("bowl container\n")
    with pytest.raises(ValueError, match="bad.tsv:1"):
        load_category_file(bad)


# -- the command line ----------------------------------------------------------------


def run(capsys, *argv) -> tuple[int, str, str]:
    rc = main(list(argv))
    out, err = capsys.readouterr()
    return rc, out, err


def test_cli_centrality_json(capsys):
    rc, out, _ = run(
        capsys,
        "analyze",
        "centrality",
        "--foon",
        str(SALAD),
        "--alpha",
        "0.5",
        "--json",
        "--level",
        "1",
    )
    rows = json.loads(out)["rows"]
    assert rc == 0
    assert [r["label"] for r in rows] == ["onion", "knife", "bowl", "spoon"]
    assert rows[0]["katz"] == pytest.approx(10 / 3, abs=1e-6)
    assert all(
        set(r) == {"label", "states", "ingredients", "degree", "katz", "eigenvector"} for r in rows
    )
    assert all(r["eigenvector"] is None for r in rows)
    katz = [r["katz"] for r in rows]
    assert katz == sorted(katz, reverse=True)


def test_cli_centrality_by_degree_top(capsys):
    rc, out, _ = run(
        capsys,
        "analyze",
        "centrality",
        "--foon",
        str(SALAD),
        "--by",
        "degree",
        "--top",
        "1",
        "--json",
        "--level",
        "1",
    )
    assert rc == 0 and [r["label"] for r in json.loads(out)["rows"]] == ["onion"]


def test_cli_motions_json_and_plot(capsys, tmp_path):
    png = tmp_path / "m.png"
    rc, out, _ = run(
        capsys,
        "analyze",
        "motions",
        "--foon",
        str(SALAD),
        "--level",
        "3",
        "--json",
        "--plot",
        str(png),
    )
    assert rc == 0
    assert json.loads(out)["rows"] == [
        {"motion": "pick-and-place", "count": 2, "share": 0.5},
        {"motion": "slice", "count": 1, "share": 0.25},
        {"motion": "stir", "count": 1, "share": 0.25},
    ]
    assert png.read_bytes()[:8] == PNG


def test_cli_text_reports(capsys):
    rc, out, _ = run(capsys, "analyze", "motions", "--foon", str(SALAD))
    assert rc == 0 and "111001100100000001" in out  # slice's code
    rc, out, _ = run(capsys, "analyze", "objects", "--foon", str(SALAD), "--level", "2")
    assert rc == 0 and "bowl [contains]" in out
    rc, out, _ = run(capsys, "analyze", "states", "--foon", str(SALAD))
    assert rc == 0 and "clean" in out
    rc, out, _ = run(capsys, "analyze", "centrality", "--foon", str(SALAD))
    assert rc == 0 and "eigenvector centrality undefined" in out


@pytest.mark.parametrize(
    "argv, message",
    [
        (["--alpha", "2"], "not below 1/κ₁"),
        (["--plot", "out.gif"], "the format of a plot is its extension"),
        (["--top", "-3"], "--top"),
        (["--categories", "/no/such/file.tsv"], "cannot read"),
    ],
)
def test_cli_user_errors(capsys, argv, message):
    if argv[0] == "--plot":  # a usage error, before any work
        with pytest.raises(SystemExit) as info:
            run(capsys, "analyze", "centrality", "--foon", str(SALAD), *argv)
        assert info.value.code == 2 and message in capsys.readouterr().err
        return
    rc, out, err = run(capsys, "analyze", "centrality", "--foon", str(SALAD), "--level", "1", *argv)
    assert rc == 1 and out == ""
    assert err.startswith("foonlogic: error:") and message in err
    assert err.count("\n") == 1 and "Traceback" not in err


def test_cli_missing_foon(capsys):
    rc, _, err = run(capsys, "analyze", "motions", "--foon", "/no/such/foon")
    assert rc == 1 and "no such file or folder" in err


# -- large graphs: the iterative path agrees with the dense one -----------------------


@pytest.mark.parametrize(
    "edges", ["ab ba", "ab ba bc ca", "ab bc cd", "xy yp yq yr zs zt", "ab bc ca cd de ec ef"]
)
def test_iterative_path_matches_dense(monkeypatch, edges):
    c = importlib.import_module("foonlogic.analysis.centrality")
    g = toy(edges)
    dense = (c.spectral_radius(g), c.katz_centrality(g), c.eigenvector_centrality(g))
    monkeypatch.setattr(c, "DENSE_LIMIT", 1)
    it = (c.spectral_radius(g), c.katz_centrality(g), c.eigenvector_centrality(g))
    assert it[0] == pytest.approx(dense[0], rel=1e-8)
    assert it[1] == pytest.approx(dense[1], rel=1e-9)
    assert (it[2] is None) == (dense[2] is None)
    if dense[2] is not None:
        assert it[2] == pytest.approx(dense[2], abs=1e-8)


def test_iterative_path_on_the_sample(monkeypatch, sample_kb):
    c = importlib.import_module("foonlogic.analysis.centrality")
    g = projection(sample_kb, 1)
    dense = c.centrality_of(g)
    monkeypatch.setattr(c, "DENSE_LIMIT", 50)
    it = c.centrality_of(g)
    assert it.kappa1 == pytest.approx(dense.kappa1, rel=1e-8)
    assert [r.katz for r in it.rows] == pytest.approx([r.katz for r in dense.rows], rel=1e-8)
