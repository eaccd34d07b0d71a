"""The motion taxonomy from Python: codes, corrections, distances, aliases, embedding, CLI."""

from __future__ import annotations

import itertools
import json

import numpy as np
import pytest

from foonlogic.cli import main
from foonlogic.engine import get_engine
from foonlogic.errors import UnknownLabelError
from foonlogic.taxonomy import (
    METRICS,
    alias_classes,
    alias_motions,
    all_alias_classes,
    decode,
    distance,
    distance_matrix,
    embed_motions,
    encode,
    load_layout,
    load_taxonomy,
    motion_code,
    motion_codes,
    nearest,
    plot_embedding,
)
from foonlogic.taxonomy.codes import code_version, is_code
from foonlogic.taxonomy.distance import weights
from foonlogic.taxonomy.embedding import classical_mds

PNG = b"\x89PNG\r\n\x1a\n"


def prolog(name, **args):
    """Ask Prolog directly (the reference the Python side must agree with)."""
    return get_engine().call("test_taxonomy", name, args)


@pytest.fixture(scope="module", params=[1, 2])
def table(request):
    return load_taxonomy(request.param)


# -- the tables --------------------------------------------------------------------


def test_table_sizes():
    assert len(load_taxonomy(1).codes()) == 14  # rows of Table 4.1
    assert len(load_taxonomy(2).codes()) == 32  # rows of Table 4.2
    assert load_layout(2).length == 18 and load_layout(1).length == 8


def test_every_code_has_its_versions_length(table):
    for e in table.entries:
        assert len(e.code) == table.layout.length and set(e.code) <= {"0", "1"}
        assert code_version(e.code) == table.version


def test_labels_unique(table):
    labels = table.labels()
    assert len(labels) == len(set(labels))


def test_every_code_decodes_and_reencodes_to_itself(table):
    for code in table.codes():
        attrs = decode(code)
        assert attrs["version"] == table.version
        assert encode(attrs) == code
        assert encode(attrs, table.version) == code


def test_decode_names_the_fields_in_code_order(table):
    # one implementation (kb/analysis/taxonomy.pl): Python shows Prolog's answer in code order
    for code in table.codes():
        assert list(decode(code)) == ["version"] + [f.name for f in table.layout.fields]


def test_python_metrics_are_prologs():
    assert list(METRICS) == prolog("motion_metrics")


def test_field_layout_of_version_2():
    layout = load_layout(2)
    spans = [(f.name, f.start, f.width) for f in layout.fields]
    assert spans == [
        ("interaction", 1, 1),
        ("engagement", 2, 1),
        ("duration", 3, 1),
        ("active_structure", 4, 2),
        ("passive_structure", 6, 2),
        ("active_recurrence", 8, 1),
        ("active_prismatic", 9, 2),
        ("active_revolute", 11, 2),
        ("passive_recurrence", 13, 1),
        ("passive_prismatic", 14, 2),
        ("passive_revolute", 16, 2),
        ("descriptor", 18, 1),
    ]
    assert sum(f.width for f in layout.fields) == 18


# -- the worked example and the corrections ---------------------------------------


def test_worked_example_of_section_4_3_4():
    # contact, soft, continuous; active rigid, passive permanently deformed;
    # 1D prismatic active trajectory, no passive trajectory; hand and knife
    substrings = ["111", "00", "11", "00100", "00000", "1"]
    code = "".join(substrings)
    assert code == "111001100100000001" and len(code) == 18
    assert load_taxonomy(2).code_of("cut") == code
    attrs = decode(code)
    assert (
        attrs["engagement"],
        attrs["duration"],
        attrs["active_structure"],
        attrs["passive_structure"],
        attrs["active_prismatic"],
        attrs["descriptor"],
    ) == ("soft", "continuous", "non_deforming", "permanent", 1, "hand_and_tool")
    recurrent = encode({**attrs, "active_recurrence": "cyclical"})
    assert recurrent == "111001110100000001"  # "the recurrent bit '1' instead of '0'"


def test_printed_worked_example_is_not_a_code():
    with pytest.raises(ValueError, match="not 17"):
        decode("11100110010000001")


def test_corrections_are_documented_and_valid():
    v2 = {tuple(c.labels): c for c in load_taxonomy(2).corrections}
    grate = v2[("grate",)]
    assert len(grate.printed) == 17 and len(grate.corrected) == 18
    assert load_taxonomy(2).code_of("grate") == grate.corrected
    assert " " in v2[("pour",)].printed  # split by the PDF, no bit lost
    for version in (1, 2):
        tax = load_taxonomy(version)
        for c in tax.corrections:
            assert c.reason
            for label in c.labels:
                assert tax.code_of(label) == c.corrected != c.printed
            decode(c.corrected)


def test_v1_non_contact_rows_follow_the_text():
    # rotating and pouring are revolute, shaking and sprinkling prismatic (section 4.2.1.4)
    tax = load_taxonomy(1)
    assert decode(tax.code_of("pour"))["revolute"] is True
    assert decode(tax.code_of("rotate"))["prismatic"] is False
    assert decode(tax.code_of("sprinkle"))["prismatic"] is True
    assert decode(tax.code_of("mix"))["prismatic"] is True  # the text's own example


@pytest.mark.parametrize(
    "code, message",
    [
        ("111010000100000001", "mean nothing"),  # structure 01
        ("010000000000000000", "non-contact"),  # contact bits without contact
        ("10001010", "mean nothing"),  # v1 contact without engagement
        ("1110011001000000x1", "only 0, 1"),
        ("0101", "bits, not 4"),
    ],
)
def test_decode_refuses(code, message):
    with pytest.raises(ValueError, match=message):
        decode(code)


def test_encode_refuses_and_partial():
    attrs = decode("111001100100000001")
    with pytest.raises(ValueError, match="missing"):
        encode({k: v for k, v in attrs.items() if k != "descriptor"})
    with pytest.raises(ValueError, match="cannot be 4"):
        encode({**attrs, "active_prismatic": 4})
    with pytest.raises(ValueError, match="none"):
        encode({**attrs, "interaction": "non_contact"})
    with pytest.raises(ValueError, match="version"):
        encode(attrs, 1)
    assert encode({"interaction": "non_contact"}, 2, partial=True) == "000" + "?" * 15
    with pytest.raises(ValueError, match="unknown attribute 'foo'"):  # not silently ignored
        encode({"foo": "bar"}, 2, partial=True)
    assert decode("???????11000??????")["active_prismatic"] == 2
    assert decode("???????11000??????")["interaction"] is None
    assert is_code("???????11000??????") and not is_code("stir")


# -- distances ---------------------------------------------------------------------


@pytest.mark.parametrize("metric", METRICS)
def test_distances_symmetric_zero_on_identity_and_metric(table, metric):
    codes = table.codes()
    d = distance_matrix(codes, metric)
    assert (d == d.T).all()
    assert (np.diag(d) == 0).all()
    assert (d[~np.eye(len(codes), dtype=bool)] > 0).all()
    # the triangle inequality for every triple
    assert (d[:, None, :] <= d[:, :, None] + d[None, :, :]).all()


def test_distance_matrix_holds_the_pairwise_distances():
    codes = load_taxonomy(2).codes()
    for metric in METRICS:
        d = distance_matrix(codes, metric)
        for i, j in itertools.islice(itertools.combinations(range(len(codes)), 2), 0, None, 17):
            assert d[i, j] == distance(codes[i], codes[j], metric)
    # partial codes: unknown positions take no part
    assert distance("?" * 17 + "1", "0" * 18) == 1
    assert distance_matrix(["1" + "?" * 17, "0" * 18], "contact")[0, 1] == 5


def test_weights_of_section_4_4_3_1():
    # α = 5 for interaction (bit 1) and trajectory type (9-12, 14-17); β = 2 for
    # contact sub-attributes (2-7), recurrence (8, 13) and the descriptor (18)
    assert weights(2, "combined").tolist() == [5, 2, 2, 2, 2, 2, 2, 2, 5, 5, 5, 5, 2, 5, 5, 5, 5, 2]
    assert weights(2, "hamming").tolist() == [1] * 18
    assert weights(1, "combined").tolist() == [5, 2, 2, 2, 5, 5, 2, 2]


def test_pour_nearest_sprinkle_when_contact_weighted():
    """Section 4.4.3.2: with contact weighted, pour is placed closest to sprinkle."""
    assert nearest("pour", "contact")[0].label == "sprinkle"
    assert nearest("pour", "combined")[0].label == "sprinkle"


def test_trajectory_weighting_brings_pour_to_revolute_motions():
    """Fig. 4.7b: weighting trajectory, pour comes nearer twist than sprinkle."""
    d = {n.label: n.distance for n in nearest("pour", "trajectory")}
    assert d["twist"] < d["sprinkle"]
    c = {n.label: n.distance for n in nearest("pour", "contact")}
    assert c["sprinkle"] < c["twist"]


def test_nearest_details():
    ranked = nearest("cut", "hamming")
    assert "cut" not in [n.label for n in ranked]
    assert [n.distance for n in ranked] == sorted(n.distance for n in ranked)
    assert {n.label for n in ranked if n.distance == 0} == {
        "chop",
        "mash",
        "peel",
        "scrape",
        "shave",
        "slice",
    }
    assert nearest("cut", include_self=True, top=1)[0].distance == 0
    assert len(nearest("???????11000??????", top=3)) == 3
    prolog_ranked = prolog("motion_nearest", version=2, query="stir", metric="combined")
    assert [(n.label, n.distance) for n in nearest("stir", "combined")] == [
        (r["label"], r["distance"]) for r in prolog_ranked
    ]


def test_nearest_unknown_label_suggests():
    with pytest.raises(UnknownLabelError) as info:
        nearest("stirr")
    assert "stir" in info.value.nearest


def test_distance_refuses_mixed_versions():
    with pytest.raises(ValueError, match="version"):
        distance("00000100", "000000000001000001")
    with pytest.raises(ValueError, match="metric"):
        distance("00000100", "00000100", "euclid")


# -- FOON labels, aliases ---------------------------------------------------------


def test_motion_codes_for_foon_labels():
    assert motion_code("pour") == load_taxonomy(2).code_of("pour")
    assert [t.taxon for t in motion_codes("dice")] == ["cut"]
    assert [t.taxon for t in motion_codes("flip")] == [
        "flip (hand)",
        "flip (turner)",
        "flip (spatula)",
    ]
    assert motion_codes("cook and stir") == [] and motion_code("cook") is None
    assert motion_code("pour", 1) == "00000100"


def test_sample_motions_mostly_have_codes(sample_dir):
    """Most motion nodes of the real FOON can be compared by their mechanics."""
    from foonlogic import KnowledgeBase
    from foonlogic.analysis import motion_frequency

    with KnowledgeBase([sample_dir]) as kb:
        freq = motion_frequency(kb, 3)
    coded = sum(r.count for r in freq.rows if motion_codes(r.motion))
    assert coded / freq.total > 0.5
    assert all(motion_codes(r.motion) for r in freq.rows[:2])  # pour, pick-and-place


def test_aliases():
    assert alias_classes("sprinkle") == ["place", "shake"]
    assert alias_classes("turn on") == ["rotate", "press"]
    assert alias_classes("wash") == []
    assert alias_motions("cut") == ["chop", "cut", "dice", "slice", "cut off ends"]
    rows = all_alias_classes()
    assert len(rows) == 11 and rows[0]["alias"] == "pick"
    for row in rows:  # back and forth
        for m in row["motions"]:
            assert row["alias"] in alias_classes(m)
    with pytest.raises(UnknownLabelError) as info:
        alias_motions("mixx")
    assert "mix" in info.value.nearest


# -- embedding ---------------------------------------------------------------------


def test_classical_mds_recovers_a_square():
    pts = np.array([[0, 0], [1, 0], [1, 1], [0, 1]], dtype=float)
    d = np.linalg.norm(pts[:, None] - pts[None], axis=2)
    xy = classical_mds(d)
    assert np.linalg.norm(xy[:, None] - xy[None], axis=2) == pytest.approx(d)


def test_embed_mds_one_point_per_code():
    emb = embed_motions(2, "contact", "mds")
    assert len(emb.points) == 32
    assert emb.point_of("cut") == emb.point_of("slice")
    xy = {p.code: np.array([p.x, p.y]) for p in emb.points}
    pour, sprinkle, cut = (xy[load_taxonomy(2).code_of(m)] for m in ("pour", "sprinkle", "cut"))
    assert np.linalg.norm(pour - sprinkle) < np.linalg.norm(pour - cut)
    assert embed_motions(2, "contact", "mds").to_json() == emb.to_json()  # deterministic


def test_embed_tsne_perplexity_15(tmp_path):
    pytest.importorskip("sklearn", reason="t-SNE needs the 'ml' extra (scikit-learn)")
    emb = embed_motions(2, "combined", "tsne", perplexity=15, seed=3)
    assert len(emb.points) == 32 and np.isfinite(emb.coordinates()).all()
    assert embed_motions(2, "combined", "tsne", perplexity=15, seed=3).to_json() == emb.to_json()
    with pytest.raises(ValueError, match="perplexity"):
        embed_motions(1, "combined", "tsne", perplexity=15)  # 14 codes only
    out = plot_embedding(emb, tmp_path / "e.png")
    assert out.read_bytes()[:8] == PNG


# -- the command line --------------------------------------------------------------


def run(capsys, *argv):
    rc = main(list(argv))
    out, err = capsys.readouterr()
    return rc, out, err


def test_cli_code_and_decode(capsys):
    rc, out, _ = run(capsys, "motion", "code", "dice", "--json")
    assert rc == 0 and json.loads(out)["codes"] == [
        {"motion": "dice", "taxon": "cut", "code": "111001100100000001", "version": 2}
    ]
    rc, out, err = run(capsys, "motion", "code", "pour", "cook")
    assert rc == 1 and "000000000001000001" in out and "'cook'" in err
    rc, out, _ = run(capsys, "motion", "decode", "111001100100000001", "--json")
    assert rc == 0 and json.loads(out)["passive_structure"] == "permanent"
    rc, out, err = run(capsys, "motion", "decode", "11100110010000001")
    assert rc == 1 and out == "" and err.count("\n") == 1 and "17" in err


def test_cli_encode_nearest_aliases(capsys):
    attrs = decode("000000010100000001")
    argv = [f"{k}={v}" for k, v in attrs.items() if k != "version"]
    rc, out, _ = run(capsys, "motion", "encode", *argv)
    assert rc == 0 and out.strip() == "000000010100000001"
    rc, out, _ = run(
        capsys, "motion", "nearest", "pour", "--metric", "contact", "--json", "--top", "1"
    )
    assert rc == 0 and json.loads(out)["nearest"][0]["label"] == "sprinkle"
    rc, _, err = run(capsys, "motion", "nearest", "stirr")
    assert rc == 1 and "did you mean: stir" in err
    rc, out, _ = run(capsys, "motion", "aliases", "turn on", "--json")
    assert rc == 0 and json.loads(out)["labels"] == [
        {"label": "turn on", "aliases": ["rotate", "press"]}
    ]
    rc, out, _ = run(capsys, "motion", "corrections", "--json")
    assert rc == 0 and {tuple(c["labels"]) for c in json.loads(out)["corrections"]} >= {("grate",)}


def test_cli_embed(capsys, tmp_path):
    png = tmp_path / "map.png"
    rc, out, _ = run(capsys, "motion", "embed", "--method", "mds", "--json", "--plot", str(png))
    rows = json.loads(out)["points"]
    assert rc == 0 and len(rows) == 32 and set(rows[0]) == {"code", "labels", "x", "y"}
    assert png.read_bytes()[:8] == PNG
