"""Commands on generalizing knowledge: similar, expand, generalize (chapter 6).

``experiment`` (the random search of section 6.4) is in :mod:`foonlogic.cli.experiment`.
"""

from __future__ import annotations

import csv
import os
import sys

from ..expand import expand, expansion_table, vocabulary_of
from ..generalize import compression_stats, generalize, load_categories
from ..output import open_output
from ..similarity import SOURCES, get_source, most_similar
from ..similarity.overrides import load_overrides
from .argtypes import output_file, plot_file, unit_interval
from .common import (
    CommandError,
    add_foon_option,
    add_foon_paths,
    given_paths,
    open_kb,
    print_json,
)
from .progress import busy, progress_bar

__all__ = ["register", "add_source_options", "source_from_args"]


CACHE_HELP = (
    "keep computed similarity scores in DIR between runs (default: "
    "$FOONLOGIC_SIMILARITY_CACHE, else $XDG_CACHE_HOME/foonlogic/similarity, else "
    "~/.cache/foonlogic/similarity)"
)
NO_CACHE_HELP = (
    "neither read nor write the similarity score cache on disk (score every pair "
    "anew; FOONLOGIC_SIMILARITY_CACHE=off does the same)"
)


def _add_cache_options(p, prefix: str = "") -> None:
    g = p.add_mutually_exclusive_group()
    g.add_argument("--similarity-cache", metavar="DIR", default=None, help=prefix + CACHE_HELP)
    g.add_argument("--no-similarity-cache", action="store_true", help=prefix + NO_CACHE_HELP)


def add_source_options(p) -> None:
    p.add_argument(
        "--source",
        choices=SOURCES,
        default="wordnet",
        help="where similarity scores come from: WordNet Wu-Palmer, GloVe word "
        "vectors, or only the overrides file (default: wordnet)",
    )
    p.add_argument(
        "--overrides",
        metavar="FILE",
        default=None,
        help="a similarity overrides file (label<TAB>label<TAB>score lines) that wins "
        "over the source (default: kb/data/similarity_overrides.tsv)",
    )
    _add_cache_options(p)


def source_from_args(args):
    """The similarity source an ``args`` namespace asks for (with its overrides and disk cache)."""
    ov = load_overrides(args.overrides) if getattr(args, "overrides", None) else None
    cache: bool | str | None
    if getattr(args, "no_similarity_cache", False):
        cache = False
    else:
        cache = getattr(args, "similarity_cache", None)
        if cache is not None and os.path.exists(cache) and not os.path.isdir(cache):
            raise CommandError(f"--similarity-cache {cache}: not a folder")
    return get_source(args.source, overrides=ov, cache=cache)


def register(sub) -> None:
    p = sub.add_parser(
        "similar",
        help="list the labels most similar to a label",
        description="Score LABEL against every label of the FOON files and of the category file "
        "and print the most similar ones, best first (section 6.1). A label is 1 with "
        "itself, the overrides file wins, a label the source does not know scores 0.",
    )
    p.add_argument("label", metavar="LABEL", help="an object label, e.g. kale or 'cutting board'")
    add_source_options(p)
    p.add_argument(
        "--top",
        type=int,
        default=10,
        metavar="N",
        help="how many labels to print (default 10; 0 for all)",
    )
    p.add_argument(
        "--json",
        action="store_true",
        help='print {"label", "source", "similar": [{"label", "score"}]} as JSON '
        "(default: a table)",
    )
    add_foon_option(p)
    p.set_defaults(func=cmd_similar)

    p = sub.add_parser(
        "expand",
        help="expand a FOON with similar objects (FOON-EXP)",
        description="Make FOON-EXP (section 6.2): every unit is copied with one of its labels "
        "replaced by each label at least THRESHOLD similar to it, as long as the "
        "substitute's states are ones observed for it in the FOON (honey is never "
        "granulated). Writes the expanded FOON and prints its size per level. With "
        "--table, prints node counts per level for several thresholds instead "
        "(like Tables 6.1 and 6.2).",
    )
    add_foon_paths(p)
    p.add_argument(
        "-o",
        "--output",
        metavar="OUT.txt",
        default=None,
        type=output_file,
        help="write the expanded FOON here (id dialect); required without --table (default: none)",
    )
    p.add_argument(
        "--threshold",
        type=unit_interval,
        default=0.9,
        metavar="T",
        help="least similarity of a substitute, 0..1 (default 0.9)",
    )
    add_source_options(p)
    p.add_argument(
        "--vocabulary",
        action="append",
        metavar="LABEL",
        default=[],
        help="one more label that may substitute (e.g. a kitchen's object; give the "
        "option once per label); the FOON's labels and the category file's "
        "always may (default: none more)",
    )
    p.add_argument(
        "--unseen",
        choices=("allow", "reject"),
        default="allow",
        help="may a substitute never seen in the FOON (no observed states) be used? "
        "(default allow)",
    )
    p.add_argument(
        "--combine",
        action="store_true",
        help="substitute every combination of a unit's labels at once (the "
        "dissertation's full expansion; grows very fast)",
    )
    p.add_argument(
        "--table",
        nargs="+",
        type=unit_interval,
        metavar="T",
        default=None,
        help="print node counts per level for each of these thresholds (default: "
        "none; expand at --threshold and write -o)",
    )
    p.add_argument(
        "--csv",
        metavar="OUT.csv",
        default=None,
        type=output_file,
        help="also save the --table rows as CSV (default: no CSV)",
    )
    p.add_argument(
        "--plot",
        metavar="OUT.png",
        default=None,
        type=plot_file,
        help="with --table: also draw total nodes per level against the threshold, "
        "the unexpanded FOON dotted (the format is the extension: .png, .svg, "
        ".pdf, .jpg, ...; default: no plot)",
    )
    p.add_argument("--json", action="store_true", help="print the figures as JSON (default: text)")
    p.set_defaults(func=cmd_expand)

    p = sub.add_parser(
        "generalize",
        help="compress a FOON into object categories (FOON-GEN)",
        description="Make FOON-GEN (section 6.3): every object label, ingredient and related "
        "object is replaced by its category from kb/data/categories.pl (e.g. kale and "
        "lettuce both become 'leafy vegetables'), duplicate units merged. Writes the "
        "generalized FOON and prints its size per level against the regular FOON and "
        "the labels left uncategorised.",
    )
    add_foon_paths(p)
    p.add_argument(
        "-o",
        "--output",
        metavar="OUT.txt",
        required=True,
        type=output_file,
        help="write the generalized FOON here (id dialect)",
    )
    p.add_argument(
        "--categories",
        action="append",
        metavar="FILE",
        default=None,
        help="one more category file (object_category/2, category_parent/2 facts), "
        "read after kb/data/categories.pl; repeat the option for several files "
        "(default: kb/data/categories.pl only)",
    )
    p.add_argument("--json", action="store_true", help="print the figures as JSON (default: text)")
    p.set_defaults(func=cmd_generalize)

    _extend_retrieve(sub)


def _extend_retrieve(sub) -> None:
    """Add --substitute and --generalize to ``foonlogic retrieve`` (registered before us)."""
    p = getattr(sub, "choices", {}).get("retrieve")
    if p is None:
        return
    g = p.add_argument_group(
        "improvising (chapter 6)",
        "When the regular FOON has no tree, let similar kitchen objects stand in for the needed "
        "ones (--substitute), or search the generalized FOON and fill its categories with "
        "kitchen objects (--generalize). The answer says what stood in for what.",
    )
    g.add_argument(
        "--substitute",
        action="store_true",
        help="let a kitchen object at least --threshold similar to a needed object "
        'the kitchen lacks stand in for it ("used lettuce for kale (0.86)"); '
        "the knowledge base does not grow",
    )
    g.add_argument(
        "--threshold",
        type=unit_interval,
        default=0.9,
        metavar="T",
        help="--substitute: the least similarity of a stand-in (default 0.9)",
    )
    g.add_argument(
        "--same-category",
        action="store_true",
        help="--substitute: an object of the same category may stand in too",
    )
    g.add_argument(
        "--source",
        choices=SOURCES,
        default="wordnet",
        help="--substitute: the similarity source (default wordnet)",
    )
    g.add_argument(
        "--overrides",
        metavar="FILE",
        default=None,
        help="--substitute: a similarity overrides file that wins over the source "
        "(default: kb/data/similarity_overrides.tsv)",
    )
    _add_cache_options(g, "--substitute: ")
    g.add_argument(
        "--generalize",
        action="store_true",
        help="search the generalized FOON (object categories) and fill every category "
        "with a kitchen object; a tree the kitchen cannot fill is rejected",
    )
    plain = p.get_defaults("func") if hasattr(p, "get_defaults") else p.get_default("func")
    p.set_defaults(func=lambda args: cmd_retrieve_improvised(args, plain))


def cmd_retrieve_improvised(args, plain) -> int:
    """``foonlogic retrieve`` with --substitute or --generalize (else the plain command)."""
    if not (args.substitute or args.generalize):
        return plain(args)
    if args.substitute and args.generalize:
        raise CommandError("choose one of --substitute and --generalize")
    if args.method == "all":
        raise CommandError(
            "--substitute and --generalize give one tree: use --method optimal or greedy"
        )
    if args.human_steps not in (0, "0"):
        raise CommandError("--substitute and --generalize do not take --human-steps")
    from ..inputs import read_goal_arg, read_kitchen_arg, resolve_goals
    from ..model import Node
    from ..substitution import (
        GeneralizedTree,
        SubstitutedTree,
        retrieve_generalized,
        retrieve_substituted,
    )
    from ..weights import load_profile
    from .common import EXIT_NO_TREE, check_kitchen

    goal_file = read_goal_arg(args.goal)
    kitchen_file = read_kitchen_arg(args.kitchen)
    kitchen = list(kitchen_file.items)
    if not all(isinstance(x, Node) for x in list(goal_file.items) + kitchen):
        raise CommandError(
            "--substitute and --generalize need goals and kitchens in the canonical "
            "form (label, states, ingredients), not the course form"
        )
    src = source_from_args(args) if args.substitute else None
    kb = open_kb(args.foon, args.cache_dir, args.strict)
    gen = None
    try:
        goals = resolve_goals(kb, goal_file, level=args.level)
        unmatched = check_kitchen(args, kb, kitchen_file)
        robot = load_profile(kb, args.robot) if args.robot else None
        if args.generalize:
            from ..generalize import generalize as make_gen

            gen = make_gen(kb)
        answers: list[SubstitutedTree | GeneralizedTree] = []
        for goal in goals:
            if src is not None:  # --substitute
                answers.append(
                    retrieve_substituted(
                        kb,
                        goal,
                        kitchen,
                        threshold=args.threshold,
                        source=src,
                        category=args.same_category,
                        method=args.method,
                        level=args.level,
                        robot=robot,
                        timeout=args.timeout,
                    )
                )
            else:
                answers.append(
                    retrieve_generalized(
                        kb,
                        goal,
                        kitchen,
                        gen=gen,
                        method=args.method,
                        level=args.level,
                        robot=robot,
                        timeout=args.timeout,
                    )
                )
    finally:
        if gen is not None:
            gen.close()
        kb.close()
    if args.json:
        from .common import goals_json

        print_json(goals_json([a.to_json() for a in answers], goal_file.is_list, unmatched))
    else:
        for i, a in enumerate(answers):
            if i:
                print()
            _print_improvised(a)
    return 0 if all(a.found for a in answers) else EXIT_NO_TREE


def _print_improvised(answer) -> None:
    from ..retrieval import plan_text

    t = answer.tree
    if not t.found:
        how = (
            "even with substitution"
            if hasattr(answer, "substitutions")
            else "in the generalized FOON that the kitchen can fill"
        )
        print(f"no task tree for {t.goal} {how}")
        return
    print(plan_text(t))  # the steps as plain retrieval prints them
    for sub in getattr(answer, "substitutions", ()):
        print(f"  {sub}")
    if getattr(answer, "fills", ()):
        print("  filled from the kitchen and the goal:")
        seen = set()
        for f in answer.fills:
            key = (f.slot.label, f.label, f.how)
            if key not in seen:
                seen.add(key)
                print(f"    {f.label} for {f.slot.label} ({f.how})")


def cmd_similar(args) -> int:
    if args.top < 0:
        raise CommandError(f"--top must be 0 or more, not {args.top}")
    src = source_from_args(args)
    kb = open_kb(args.foon, args.cache_dir, args.strict)
    try:
        candidates = vocabulary_of(kb, src.overrides.labels() if src.overrides else ())
    finally:
        kb.close()
    with progress_bar(None, f"scoring ({src.name})", "pair") as bar:
        best = most_similar(
            args.label, candidates, src, args.top or len(candidates), progress=bar.update
        )
    if args.json:
        print_json(
            {
                "label": args.label,
                "source": src.name,
                "similar": [{"label": label, "score": score} for label, score in best],
            }
        )
        return 0
    if not any(s > 0 for _, s in best) and not src.knows(args.label):
        print(
            f"{args.label!r} is unknown to {src.name} and has no overrides: every score is 0",
            file=sys.stderr,
        )
    width = max([len(label) for label, _ in best] + [5])
    print(f"{'label':<{width}}  score   ({src.name})")
    for label, score in best:
        print(f"{label:<{width}}  {score:.3f}")
    return 0


def _stats_rows(kb):
    return [kb.stats(level) for level in (1, 2, 3)]


def cmd_expand(args) -> int:
    if args.table is None and not args.output:
        raise CommandError("expand needs -o OUT.txt (or --table T ... for a table)")
    if args.plot and args.table is None:
        raise CommandError("--plot draws the --table: give --table T ...")
    src = source_from_args(args)
    kb = open_kb(given_paths(args), args.cache_dir, args.strict)
    try:
        options = dict(vocabulary=tuple(args.vocabulary), unseen=args.unseen, combine=args.combine)
        _score_pairs(kb, src, args.vocabulary)
        if args.table is not None:
            bar = progress_bar(len(kb) * len(args.table), "expanding", "unit")
            try:
                rows = expansion_table(kb, args.table, src, progress=bar.update, **options)
            finally:
                bar.close()
            if args.csv:
                with open_output(args.csv, "w", newline="") as f:
                    w = csv.DictWriter(f, fieldnames=list(rows[0].to_json()))
                    w.writeheader()
                    for r in rows:
                        w.writerow(r.to_json())
            if args.plot:
                from ..viz.level_plots import plot_expansion_table

                try:
                    plot_expansion_table(
                        rows,
                        args.plot,
                        regular={s.level: s for s in _stats_rows(kb)},
                        title=f"FOON-EXP ({src.name}) of {len(kb)} units: total nodes per level",
                    )
                except (OSError, ValueError) as exc:
                    raise CommandError(
                        f"cannot write {args.plot}: {getattr(exc, 'strerror', None) or exc}"
                    ) from None
                print(f"wrote {args.plot}", file=sys.stderr)
            if args.json:
                print_json(
                    {"source": src.name, "units": len(kb), "rows": [r.to_json() for r in rows]}
                )
                return 0
            print(f"FOON-EXP ({src.name}) of {len(kb)} units")
            print(
                f"{'threshold':<11}{'level':<9}{'object nodes':>13}{'motion nodes':>14}"
                f"{'total nodes':>13}{'seconds':>9}"
            )
            for r in rows:
                t = f"{r.threshold:g}" if r.level == 1 else ""
                print(
                    f"{t:<11}{'Level ' + str(r.level):<9}{r.object_nodes:>13}{r.motion_nodes:>14}"
                    f"{r.total_nodes:>13}{r.seconds:>9.1f}"
                )
            if args.output:
                print("note: -o is ignored with --table", file=sys.stderr)
            return 0
        bar = progress_bar(len(kb), "expanding", "unit")
        try:
            result = expand(kb, args.threshold, src, progress=bar.update, **options)
        finally:
            bar.close()
        try:
            result.kb.write(args.output)
            reg, exp = _stats_rows(kb), _stats_rows(result.kb)
            if args.json:
                print_json(
                    {
                        "threshold": result.threshold,
                        "source": result.source,
                        "new_units": result.new_units,
                        "seconds": result.seconds,
                        "levels": {
                            str(r.level): {"regular": r.to_json(), "expanded": e.to_json()}
                            for r, e in zip(reg, exp, strict=True)
                        },
                    }
                )
                return 0
            print(
                f"wrote {args.output}: {len(result.kb)} units ({result.new_units} new) "
                f"at threshold {result.threshold:g} ({result.source}), {result.seconds:.1f} s"
            )
            _print_compare("expanded", reg, exp)
        finally:
            result.kb.close()
    finally:
        kb.close()
    return 0


def _score_pairs(kb, src, vocabulary) -> None:
    """Score (or read from the cache) the label pairs an expansion needs, with a bar per pair.

    ``expand`` then finds them scored (they are cached in this Prolog).
    """
    from ..similarity import cache_pairs

    with progress_bar(None, f"scoring ({src.name})", "pair") as bar:
        cache_pairs(
            kb,
            src,
            kb.call("store_labels"),
            vocabulary_of(kb, sorted(set(vocabulary))),
            progress=bar.update,
        )


def _print_compare(name: str, reg, other) -> None:
    print(f"{'level':<9}{'object nodes':>22}{'motion nodes':>22}{'total nodes':>22}")
    print(f"{'':<9}{'regular':>11}{name:>11}{'regular':>11}{name:>11}{'regular':>11}{name:>11}")
    for r, o in zip(reg, other, strict=True):
        print(
            f"{'Level ' + str(r.level):<9}{r.object_nodes:>11}{o.object_nodes:>11}"
            f"{r.motion_nodes:>11}{o.motion_nodes:>11}{r.total_nodes:>11}{o.total_nodes:>11}"
        )


def cmd_generalize(args) -> int:
    kb = open_kb(given_paths(args), args.cache_dir, args.strict)
    try:
        for f in args.categories or ():
            load_categories(kb, f)
        with busy("generalizing"):
            gen = generalize(kb)
        try:
            gen.write(args.output)
            stats = compression_stats(kb, gen)
            if args.json:
                print_json(stats.to_json())
                return 0
            print(
                f"wrote {args.output}: {len(gen)} units from {len(kb)} "
                f"({stats.general_labels} labels from {stats.regular_labels}, "
                f"{stats.categories_used} of them categories)"
            )
            _print_compare("general", stats.regular, stats.general)
            if stats.uncategorised:
                print(
                    f"{len(stats.uncategorised)} label(s) without a category: "
                    + ", ".join(stats.uncategorised)
                )
            else:
                print("every label has a category")
        finally:
            gen.close()
    finally:
        kb.close()
    return 0
