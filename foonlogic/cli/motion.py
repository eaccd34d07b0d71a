"""``foonlogic motion``: the motion taxonomy and Table 3.2's aliases (chapters 3-4).

Codes for motion labels, decoding and encoding codes, the nearest
motions to a code or label, a 2D map of all motions, alias classes, and
trajectory bits estimated from a recorded demonstration.
"""

from __future__ import annotations

import sys
from pathlib import Path

from .argtypes import plot_file
from .common import CommandError, print_json
from .progress import busy

__all__ = ["register"]

_METRIC_HELP = (
    "distance: hamming, or weighted (alpha = 5, beta = 2) with the emphasis on "
    "contact, on trajectory, or combined as section 4.4.3.1 states it"
)


def register(sub) -> None:
    p = sub.add_parser(
        "motion",
        help="motion taxonomy: motion codes, distances, aliases, codes from data",
        description="The motion taxonomy of chapter 4 of the dissertation: binary motion "
        "codes (version 1: 8 bits, Table 4.1; version 2: 18 bits, Table 4.2), "
        "their attributes, distances between them, and the motion aliases of "
        "Table 3.2. `foonlogic motion corrections` lists where the printed tables "
        "were corrected.",
    )
    cmds = p.add_subparsers(dest="motion_command", metavar="ACTION")
    cmds.required = True

    c = cmds.add_parser(
        "code",
        help="the motion code of FOON motion labels",
        description="Print the motion code of each label: the taxonomy's own "
        "label, a synonym ('dice' is 'cut'), or every qualified "
        "form of the verb ('flip' -> 'flip (hand)', ...). Exit "
        "status 1 if some label has no code.",
    )
    c.add_argument("labels", nargs="+", metavar="LABEL", help="motion labels")
    _version(c)
    c.add_argument(
        "--json",
        action="store_true",
        help='print {"codes": [{"motion", "taxon", "code", "version"}], "missing"}',
    )
    c.set_defaults(func=cmd_code)

    d = cmds.add_parser(
        "decode",
        help="the named attributes of a motion code",
        description="Decode a code (8 or 18 bits; ? for an unknown bit) into "
        "its attributes, and name the motions that share it.",
    )
    d.add_argument("code", metavar="CODE", help="a motion code such as 111001100100000001")
    d.add_argument("--json", action="store_true", help="print the attributes as a JSON object")
    d.set_defaults(func=cmd_decode)

    e = cmds.add_parser(
        "encode",
        help="the motion code of named attributes",
        description="Encode attributes given as NAME=VALUE (the names and "
        "values `motion decode` prints) into a code.",
    )
    e.add_argument(
        "attributes",
        nargs="+",
        metavar="NAME=VALUE",
        help="e.g. interaction=contact engagement=soft ... descriptor=hand_and_tool",
    )
    _version(e)
    e.add_argument(
        "--partial", action="store_true", help="allow missing attributes: their bits become ?"
    )
    e.set_defaults(func=cmd_encode)

    n = cmds.add_parser(
        "nearest",
        help="the motions nearest a code or a label",
        description="Rank the motions of the table by distance to a code "
        "(? bits are skipped) or to a motion label.",
    )
    n.add_argument("query", metavar="CODE|LABEL", help="a motion code or motion label")
    n.add_argument(
        "--metric",
        choices=["hamming", "contact", "trajectory", "combined"],
        default="hamming",
        help=_METRIC_HELP + " (default: hamming)",
    )
    n.add_argument(
        "--top",
        type=int,
        default=10,
        metavar="N",
        help="show the N nearest (default 10; 0 for all)",
    )
    _version(n, default=None, extra="; default: the code's version, 2 for a label")
    n.add_argument(
        "--json",
        action="store_true",
        help='print {"query", "nearest": [{"label", "code", "distance"}]}, nearest first',
    )
    n.set_defaults(func=cmd_nearest)

    m = cmds.add_parser(
        "embed",
        help="a 2D map of all motion codes (t-SNE or MDS)",
        description="Place every code of a table in the plane from the "
        "pairwise distances (Fig. 4.7): t-SNE with perplexity 15 "
        "(needs scikit-learn, the 'ml' extra) or classical MDS.",
    )
    m.add_argument(
        "--metric",
        choices=["hamming", "contact", "trajectory", "combined"],
        default="combined",
        help=_METRIC_HELP + " (default: combined)",
    )
    m.add_argument(
        "--method", choices=["tsne", "mds"], default="tsne", help="t-SNE (default) or classical MDS"
    )
    m.add_argument(
        "--perplexity",
        type=float,
        default=15.0,
        help="t-SNE perplexity (default 15, as in the dissertation)",
    )
    m.add_argument("--seed", type=int, default=0, help="t-SNE random seed (default 0)")
    _version(m)
    m.add_argument(
        "--plot",
        metavar="OUT.png",
        default=None,
        type=plot_file,
        help="draw the map (the format is the extension: .png, .svg, .pdf, .jpg, ...; "
        "'-': a PNG on standard output)",
    )
    m.add_argument(
        "--json", action="store_true", help='print {"points": [{"code", "labels", "x", "y"}], ...}'
    )
    m.set_defaults(func=cmd_embed)

    a = cmds.add_parser(
        "aliases",
        help="motion alias classes of Table 3.2",
        description="Without a label, list every alias class of Table 3.2 "
        "with its motions; with labels, the classes covering "
        "each (a bare label matches qualified ones: 'turn on' is "
        "in rotate and press).",
    )
    a.add_argument("labels", nargs="*", metavar="LABEL", help="motion labels")
    a.add_argument("--json", action="store_true", help="print JSON")
    a.set_defaults(func=cmd_aliases)

    s = cmds.add_parser(
        "estimate",
        help="trajectory bits of a code from a recorded demonstration",
        description="Estimate the trajectory bits (recurrence, prismatic DOF, "
        "revolute DOF) of a version 2 code from the tool's "
        "positions (N x 3) and/or orientations (N x 4 quaternions) "
        "as section 4.4.1 does, and rank the known motions by the "
        "bits that are known. Files: .npy, or text/CSV with one "
        "frame per row.",
    )
    s.add_argument("--positions", metavar="FILE", default=None, help="N x 3 positions (metres)")
    s.add_argument(
        "--orientations",
        metavar="FILE",
        default=None,
        help="N x 4 quaternions (w x y z unless --quaternion-order xyzw)",
    )
    s.add_argument(
        "--quaternion-order",
        choices=["wxyz", "xyzw"],
        default="wxyz",
        help="component order of the quaternions (default wxyz)",
    )
    s.add_argument(
        "--variance",
        type=float,
        default=0.9,
        help="share of variance (and of rotation) to explain (default 0.9)",
    )
    s.add_argument(
        "--min-extent",
        type=float,
        default=0.01,
        help="RMS movement below which the tool does not translate (default 0.01 m)",
    )
    s.add_argument(
        "--min-rotation",
        type=float,
        default=15.0,
        help="degrees the tool must turn to have a revolute DOF (default 15)",
    )
    s.add_argument(
        "--role",
        choices=["active", "passive"],
        default="active",
        help="whose trajectory bits these are (default: active)",
    )
    s.add_argument(
        "--metric",
        choices=["hamming", "contact", "trajectory", "combined"],
        default="hamming",
        help=_METRIC_HELP + " (default: hamming)",
    )
    s.add_argument(
        "--top",
        type=int,
        default=10,
        metavar="N",
        help="show the N nearest motions (default 10; 0 for all)",
    )
    s.add_argument("--json", action="store_true", help="print the estimate as JSON")
    s.set_defaults(func=cmd_estimate)

    r = cmds.add_parser(
        "corrections",
        help="where the printed code tables were corrected",
        description="List every code the dissertation's seed text prints "
        "that is not a valid code of its table, the code used "
        "instead, and why (see docs/taxonomy.md).",
    )
    r.add_argument("--json", action="store_true", help="print JSON")
    r.set_defaults(func=cmd_corrections)


def _version(p, default=2, extra="") -> None:
    p.add_argument(
        "--version",
        type=int,
        choices=[1, 2],
        default=default,
        dest="code_version",
        help=f"code version: 1 (Table 4.1) or 2 (Table 4.2){extra or '; default 2'}",
    )


def _value(text: str):
    low = text.strip()
    if low.lstrip("-").isdigit():
        return int(low)
    if low in ("true", "false"):
        return low == "true"
    return low


def cmd_code(args) -> int:
    from ..taxonomy.aliases import motion_codes

    out, missing = [], []
    for label in args.labels:
        found = motion_codes(label, args.code_version)
        if not found:
            missing.append(label)
        out.extend(found)
    if args.json:
        print_json(
            {"version": args.code_version, "codes": [t.to_json() for t in out], "missing": missing}
        )
    else:
        for t in out:
            via = "" if t.taxon == t.motion else f"  (as {t.taxon!r})"
            print(f"{t.motion}\tv{t.version}\t{t.code}{via}")
    for label in missing:
        print(
            f"foonlogic: {label!r} has no version {args.code_version} motion code "
            f"(the taxonomy does not cover it)",
            file=sys.stderr,
        )
    return 1 if missing else 0


def cmd_decode(args) -> int:
    from ..taxonomy.codes import decode, load_taxonomy

    try:
        attrs = decode(args.code)
    except ValueError as exc:
        printed = [
            c
            for v in (1, 2)
            for c in load_taxonomy(v).corrections
            if c.printed.replace(" ", "") == args.code.replace(" ", "")
        ]
        hint = (
            f" (the dissertation prints this for {', '.join(printed[0].labels)}; the "
            f"taxonomy uses {printed[0].corrected}: see `foonlogic motion corrections`)"
            if printed
            else ""
        )
        raise CommandError(f"{exc}{hint}") from None
    if args.json:
        print_json(attrs)
        return 0
    labels = load_taxonomy(attrs["version"]).labels_of(args.code)
    print(
        f"version {attrs['version']} code {args.code}"
        + (f": {', '.join(labels)}" if labels else " (no motion of the table has it)")
    )
    for k, v in attrs.items():
        if k != "version":
            print(f"  {k:<20} {'?' if v is None else v}")
    return 0


def cmd_encode(args) -> int:
    from ..taxonomy.codes import encode

    attrs = {}
    for item in args.attributes:
        if "=" not in item:
            raise CommandError(f"attributes are NAME=VALUE, not {item!r}")
        k, v = item.split("=", 1)
        attrs[k.strip()] = _value(v)
    try:
        print(encode(attrs, args.code_version, partial=args.partial))
    except ValueError as exc:
        raise CommandError(str(exc)) from None
    return 0


def _resolve_query(query: str, version: int | None) -> tuple[str, int | None]:
    """A taxonomy label or code for a query that may be a FOON label."""
    from ..taxonomy.aliases import motion_codes
    from ..taxonomy.codes import is_code, load_taxonomy

    if is_code(query.replace(" ", "")):
        return query.replace(" ", ""), version
    v = version or 2
    if query in load_taxonomy(v):
        return query, v
    found = motion_codes(query, v)
    if found:
        return found[0].taxon, v
    return query, v


def cmd_nearest(args) -> int:
    from ..taxonomy.distance import nearest

    if args.top < 0:
        raise CommandError(f"--top must be 0 or more, not {args.top}")
    query, version = _resolve_query(args.query, args.code_version)
    try:
        # a FOON label that stands for a taxonomy motion keeps that motion in the ranking
        found = nearest(
            query,
            args.metric,
            version=version,
            top=args.top or None,
            include_self=query != args.query,
        )
    except ValueError as exc:
        raise CommandError(str(exc)) from None
    if args.json:
        print_json(
            {
                "query": args.query,
                "as": query,
                "metric": args.metric,
                "version": version,
                "nearest": [n.to_json() for n in found],
            }
        )
        return 0
    shown = args.query if query == args.query else f"{args.query} (as {query!r})"
    print(f"nearest to {shown} by the {args.metric} distance:")
    width = max([len(n.label) for n in found] + [6])
    for n in found:
        print(f"  {n.distance:>3}  {n.label:<{width}}  {n.code}")
    return 0


def cmd_embed(args) -> int:
    from ..taxonomy.embedding import embed_motions, plot_embedding

    try:
        with busy(f"embedding the motion codes ({args.method})"):
            emb = embed_motions(
                args.code_version,
                args.metric,
                args.method,
                perplexity=args.perplexity,
                seed=args.seed,
            )
    except ValueError as exc:
        raise CommandError(str(exc)) from None
    if args.plot:
        plot_embedding(emb, args.plot)
    if args.json:
        print_json(
            {
                "version": emb.version,
                "metric": emb.metric,
                "method": emb.method,
                "points": emb.to_json(),
            }
        )
        return 0
    for p in emb.points:
        print(f"{p.x:>9.3f} {p.y:>9.3f}  {p.code}  {', '.join(p.labels)}")
    if args.plot:
        print(f"wrote {args.plot}")
    return 0


def cmd_aliases(args) -> int:
    from ..taxonomy.aliases import alias_classes, all_alias_classes

    if not args.labels:
        rows = all_alias_classes()
        if args.json:
            print_json({"classes": rows})
        else:
            for r in rows:
                print(f"{r['alias']}: {', '.join(r['motions'])}")
        return 0
    rows = [{"label": label, "aliases": alias_classes(label)} for label in args.labels]
    if args.json:
        print_json({"labels": rows})
    else:
        for r in rows:
            print(
                f"{r['label']}: {', '.join(r['aliases']) if r['aliases'] else '(no alias class)'}"
            )
    return 0


def _read_array(path: str, what: str):
    import numpy as np

    p = Path(path)
    if not p.exists():
        raise CommandError(f"no such {what} file: {path}")
    try:
        if p.suffix.lower() == ".npy":
            return np.load(p)
        text = p.read_text(encoding="utf-8")
        delimiter = "," if "," in text else None
        return np.loadtxt(p, delimiter=delimiter, comments="#", ndmin=2)
    except (OSError, ValueError) as exc:
        raise CommandError(f"cannot read {what} from {path}: {exc}") from None


def cmd_estimate(args) -> int:
    from ..taxonomy.demonstration import estimate_trajectory

    if args.positions is None and args.orientations is None:
        raise CommandError("give --positions, --orientations or both")
    pos = _read_array(args.positions, "positions") if args.positions else None
    ori = _read_array(args.orientations, "orientations") if args.orientations else None
    try:
        est = estimate_trajectory(
            pos,
            ori,
            role=args.role,
            variance=args.variance,
            min_extent=args.min_extent,
            min_rotation=args.min_rotation,
            quaternion_order=args.quaternion_order,
        )
        near = est.nearest(args.metric, top=args.top or None)
    except ValueError as exc:
        raise CommandError(str(exc)) from None
    if args.json:
        d = est.to_json()
        d["nearest"] = [n.to_json() for n in near]
        print_json(d)
        return 0
    a = est.attributes()
    r = args.role
    print(f"{r} trajectory bits {est.bits()}  (partial code {est.code()})")
    print(
        f"  recurrence  {a[r + '_recurrence']}"
        + (f" (period {est.recurrence.period} frames)" if est.recurrence.period else "")
    )
    if est.prismatic is not None:
        ev = ", ".join(f"{100 * x:.1f}%" for x in est.prismatic.explained_variance)
        print(f"  prismatic   {est.prismatic.dof} DOF  (variance per PC: {ev})")
    if est.revolute is not None:
        axes = ", ".join(est.revolute.axes) or "none"
        print(
            f"  revolute    {est.revolute.dof} DOF  (about tool axes: {axes}; "
            f"max rotation {est.revolute.max_rotation:.1f} deg)"
        )
    print(f"nearest known motions ({args.metric}, known bits only):")
    for n in near:
        print(f"  {n.distance:>3}  {n.label}")
    return 0


def cmd_corrections(args) -> int:
    from ..taxonomy.codes import load_taxonomy

    rows = [c for v in (1, 2) for c in load_taxonomy(v).corrections]
    if args.json:
        print_json({"corrections": [c.to_json() for c in rows]})
        return 0
    for c in rows:
        print(f"v{c.version} {', '.join(c.labels)}: printed {c.printed!r}, used {c.corrected!r}")
        print(f"    {c.reason}")
    return 0
