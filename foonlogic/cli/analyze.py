"""``foonlogic analyze``: network analysis of a universal FOON (chapter 3).

``analyze centrality`` ranks objects of the one-mode projection by
degree, Katz and eigenvector centrality; ``analyze motions``, ``objects``
and ``states`` count how often each occurs.  ``--json`` prints a list,
highest first; ``--plot OUT.png`` draws the top ones.
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

from ..errors import FoonError
from ..kb import KnowledgeBase
from .argtypes import plot_file
from .common import CommandError, add_foon_option, open_kb, print_json
from .progress import progress_bar

__all__ = ["register"]


def register(sub) -> None:
    p = sub.add_parser(
        "analyze",
        help="network analysis: object centrality, motion/object/state frequency",
        description="Analyse a universal FOON as a network (chapter 3 of the dissertation): "
        "the centrality of objects in the one-mode projection (inputs of a unit "
        "point at its outputs) and how often motions, objects and states occur. "
        "Counts are over the units distinct at the chosen hierarchy level.",
    )
    reports = p.add_subparsers(dest="report", metavar="REPORT")
    reports.required = True

    c = reports.add_parser(
        "centrality",
        help="rank objects by degree, Katz and eigenvector centrality",
        description="Rank the objects of the one-mode projection at a level by out-degree, "
        "Katz centrality x = (I - alpha A^T)^-1 1 (beta = 1) and eigenvector "
        "centrality. alpha defaults to 0.9/max(kappa1, 1), kappa1 the largest "
        "eigenvalue of A; eigenvector centrality is null where it is not defined "
        "(a projection that is not strongly connected, as FOON's never is).",
    )
    _common(c)
    c.add_argument(
        "--alpha",
        type=float,
        default=None,
        metavar="A",
        help="Katz factor alpha (must be positive and below 1/kappa1); default 0.9/max(kappa1, 1)",
    )
    c.add_argument(
        "--by",
        choices=["katz", "degree", "eigenvector"],
        default="katz",
        help="rank by this measure (default: katz)",
    )
    c.add_argument(
        "--categories",
        metavar="FILE",
        default=None,
        help="colour the plot's bars by category: a file of label<TAB>category lines",
    )
    c.set_defaults(func=cmd_centrality)

    for name, what, helptext in (
        (
            "motions",
            "motion labels by their number of motion nodes (Fig. 3.4)",
            "Count the motion nodes of each motion label (share: of all motion nodes); the "
            "text output also gives the motion's version 2 code where the taxonomy has one.",
        ),
        (
            "objects",
            "objects by the number of units that use them",
            "Count the units that use each object (identified at the level), as input and "
            "as output (share: of all units).",
        ),
        (
            "states",
            "state labels by the number of objects carrying them",
            "Count the object occurrences (an object of a unit, input or output) carrying "
            "each state label; 'in [bowl]' counts as 'in' (share: of all occurrences).",
        ),
    ):
        s = reports.add_parser(name, help=what, description=helptext)
        _common(s)
        s.set_defaults(func=cmd_frequency, what=name)


def _common(p: argparse.ArgumentParser) -> None:
    add_foon_option(p)
    p.add_argument(
        "--level",
        type=int,
        choices=[1, 2, 3],
        default=None,
        help="hierarchy level: 1 labels only, 2 with states, 3 with ingredients "
        "(default: 3, as for every command; this release still counts at 1 "
        "when --level is not given, with a warning)",
    )
    p.add_argument(
        "--top", type=int, default=10, metavar="N", help="show the first N (default 10; 0 for all)"
    )
    p.add_argument(
        "--json", action="store_true", help='print a JSON object, its "rows" highest first'
    )
    p.add_argument(
        "--plot",
        metavar="OUT.png",
        default=None,
        type=plot_file,
        help="also draw the top N as a bar chart (the format is the extension: "
        ".png, .svg, .pdf, .jpg, ...; '-': a PNG on standard output)",
    )


def _load(args) -> KnowledgeBase:
    if args.level is None:
        args.level = 1
        print(
            "foonlogic: warning: analyze without --level counts at level 1 in this release "
            "only; the default becomes 3, as for every command: give --level 1 to keep these "
            "figures",
            file=sys.stderr,
        )
    kb = open_kb(args.foon, args.cache_dir, args.strict)
    if len(kb) == 0:
        raise CommandError("no functional units loaded: nothing to analyse")
    return kb


def _top(args) -> int | None:
    if args.top < 0:
        raise CommandError(f"--top must be 0 or more, not {args.top}")
    return None if args.top == 0 else args.top


def _plot_path(args) -> Path | None:
    return Path(args.plot) if args.plot else None


def cmd_centrality(args) -> int:
    from ..analysis.centrality import centrality_of
    from ..analysis.plots import load_category_file, plot_centrality
    from ..analysis.projection import projection

    top, plot = _top(args), _plot_path(args)
    categories = None
    if args.categories:
        try:
            categories = load_category_file(args.categories)
        except OSError as exc:
            raise CommandError(f"cannot read --categories file: {exc}") from None
        except ValueError as exc:
            raise CommandError(str(exc)) from None
    kb = _load(args)
    bar = progress_bar(2, "centrality", "step")
    g = projection(kb, args.level)
    bar.update(1)
    try:
        report = centrality_of(g, alpha=args.alpha, by=args.by)
    except ValueError as exc:
        raise CommandError(str(exc)) from None
    finally:
        bar.close()
    if plot is not None:
        plot_centrality(report, plot, top=top or len(report.rows), categories=categories)
    if args.json:
        print_json(
            {
                "level": args.level,
                "by": report.by,
                "objects": len(report.rows),
                "edges": report.edges,
                "kappa1": report.kappa1,
                "alpha": report.alpha,
                "eigenvector_reason": report.eigenvector_reason,
                "rows": report.to_json(top),
            }
        )
        return 0
    eig = (
        "defined"
        if report.eigenvector_reason is None
        else f"undefined: {report.eigenvector_reason}"
    )
    print(
        f"level {args.level}: {len(report.rows)} objects, {report.edges} edges; "
        f"kappa1 = {report.kappa1:.4g}, Katz alpha = {report.alpha:.4g}"
    )
    print(f"eigenvector centrality {eig}")
    rows = report.top(top)
    width = max([len(str(r.node)) for r in rows] + [6])
    print(f"{'rank':>4}  {'object':<{width}}  {'degree':>6}  {'katz':>9}  {'eigenvector':>11}")
    for i, r in enumerate(rows, start=1):
        e = "-" if r.eigenvector is None else f"{r.eigenvector:.4f}"
        print(f"{i:>4}  {str(r.node):<{width}}  {r.degree:>6}  {r.katz:>9.3f}  {e:>11}")
    if plot is not None:
        print(f"wrote {plot}")
    return 0


def cmd_frequency(args) -> int:
    from ..analysis import frequency
    from ..analysis.plots import plot_frequency

    top, plot = _top(args), _plot_path(args)
    kb = _load(args)
    fn = {
        "motions": frequency.motion_frequency,
        "objects": frequency.object_frequency,
        "states": frequency.state_frequency,
    }[args.what]
    freq = fn(kb, args.level, top)
    if plot is not None:
        plot_frequency(freq, plot, top=top or len(freq.rows))
    if args.json:
        print_json(
            {
                "report": args.what,
                "level": freq.level,
                "total": freq.total,
                "distinct": freq.distinct,
                "rows": freq.to_json(),
            }
        )
        return 0
    if args.what == "motions":
        _print_motions(freq)
    elif args.what == "objects":
        rows = freq.rows
        width = max([len(str(r.node)) for r in rows] + [6])
        print(f"level {freq.level}: {freq.distinct} objects in {freq.total} units")
        print(
            f"{'rank':>4}  {'object':<{width}}  {'units':>6}  "
            f"{'input':>6}  {'output':>6}  {'share':>7}"
        )
        for i, r in enumerate(rows, start=1):
            print(
                f"{i:>4}  {str(r.node):<{width}}  {r.count:>6}  {r.inputs:>6}  {r.outputs:>6}  "
                f"{100 * r.share:>6.1f}%"
            )
    else:
        rows = freq.rows
        width = max([len(r.state) for r in rows] + [5])
        print(
            f"level {freq.level}: {freq.distinct} state labels over {freq.total} object occurrences"
        )
        print(f"{'rank':>4}  {'state':<{width}}  {'count':>6}  {'share':>7}")
        for i, r in enumerate(rows, start=1):
            print(f"{i:>4}  {r.state:<{width}}  {r.count:>6}  {100 * r.share:>6.1f}%")
    if plot is not None:
        print(f"wrote {plot}")
    return 0


def _print_motions(freq) -> None:
    from ..taxonomy.aliases import motion_codes

    rows = freq.rows
    print(
        f"level {freq.level}: {freq.distinct} motion labels, {freq.total} motion nodes; "
        f"these {len(rows)} cover {100 * freq.covered:.1f}%"
    )
    width = max([len(r.motion) for r in rows] + [6])
    print(f"{'rank':>4}  {'motion':<{width}}  {'count':>6}  {'share':>7}  motion code (v2)")
    for i, r in enumerate(rows, start=1):
        try:
            found = motion_codes(r.motion, 2)
        except FoonError:
            found = []
        if found:
            code = found[0].code + ("" if found[0].taxon == r.motion else f" ({found[0].taxon})")
        else:
            code = "-"
        print(f"{i:>4}  {r.motion:<{width}}  {r.count:>6}  {100 * r.share:>6.1f}%  {code}")
