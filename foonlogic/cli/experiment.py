"""``foonlogic experiment``: the experiments of the dissertation (random-search, section 6.4)."""

from __future__ import annotations

from ..experiment import METHODS, plot_successes, random_search
from .argtypes import fraction, output_file, plot_file, unit_interval
from .common import (
    CommandError,
    add_deprecated_alias,
    add_foon_paths,
    given_paths,
    open_kb,
    print_json,
)
from .generalize import add_source_options, source_from_args
from .progress import progress_bar

__all__ = ["register"]


def register(sub) -> None:
    p = sub.add_parser(
        "experiment",
        help="run the experiments of the dissertation (random-search)",
        description="Experiments of chapter 6 of the dissertation.",
    )
    esub = p.add_subparsers(
        dest="experiment", metavar="EXPERIMENT", help="the experiment to run (random-search)"
    )
    esub.required = True
    e = esub.add_parser(
        "random-search",
        help="REG vs EXP vs GEN (and query-time substitution) on random goals",
        description="The random-search experiment of section 6.4: in each trial a kitchen is a "
        "random subset of the starting objects (objects no unit makes) and GOALS "
        "random objects that some unit makes are the goals; each method searches a "
        "task tree for each goal: REG the regular FOON, EXP the expanded FOON, GEN "
        "the generalized FOON (a success needs every category filled by a kitchen "
        "object), SUB the regular FOON with substitution at query time. Prints the "
        "average time per method (Table 6.4) and the successes per trial (Table 6.5).",
    )
    add_foon_paths(e)
    e.add_argument(
        "--trials", type=int, default=10, metavar="N", help="number of trials (default 10)"
    )
    e.add_argument(
        "--goals", type=int, default=50, metavar="K", help="goals per trial (default 50)"
    )
    e.add_argument(
        "--kitchen-fraction",
        type=fraction,
        default=0.5,
        metavar="F",
        help="share of the starting objects each kitchen holds, 0 < F <= 1 (default 0.5)",
    )
    e.add_argument("--seed", type=int, default=0, help="random seed (default 0)")
    e.add_argument(
        "--compare",
        nargs="+",
        choices=METHODS,
        default=list(METHODS),
        dest="methods",
        metavar="KB",
        help="the knowledge bases to compare: REG, EXP, GEN, SUB (default: all four)",
    )
    add_deprecated_alias(e, "--methods", "methods", "--compare", nargs="+", choices=METHODS)
    e.add_argument(
        "--threshold",
        type=unit_interval,
        default=0.9,
        metavar="T",
        help="similarity threshold of EXP and SUB (default 0.9)",
    )
    add_source_options(e)
    e.add_argument(
        "--method",
        choices=("greedy", "optimal"),
        default="greedy",
        dest="retrieval",
        help="retrieval method, as in `retrieve`: greedy (Algorithm 2, as in the "
        "dissertation's experiment) or optimal (default: greedy)",
    )
    add_deprecated_alias(e, "--retrieval", "retrieval", "--method", choices=("greedy", "optimal"))
    e.add_argument(
        "--timeout",
        type=float,
        default=10.0,
        metavar="SECONDS",
        help="time per retrieval; a search past it counts as no tree (default 10)",
    )
    e.add_argument(
        "--csv",
        metavar="OUT.csv",
        default=None,
        type=output_file,
        help="save every retrieval as a CSV row (default: no CSV)",
    )
    e.add_argument(
        "--plot",
        metavar="OUT.png",
        default=None,
        type=plot_file,
        help="save a bar chart of the successes per trial (the format is the "
        "extension: .png, .svg, .pdf, .jpg, ...; default: no plot)",
    )
    e.add_argument("--json", action="store_true", help="print the results as JSON (default: text)")
    e.set_defaults(func=cmd_random_search)


def cmd_random_search(args) -> int:
    if args.trials < 1 or args.goals < 1:
        raise CommandError("--trials and --goals must be at least 1")
    if args.timeout <= 0:
        raise CommandError("--timeout must be more than 0")
    src = source_from_args(args)
    kb = open_kb(given_paths(args), args.cache_dir, args.strict)
    try:
        total = args.trials * args.goals * len(args.methods)
        bar = progress_bar(total, "searching", "goal")
        try:
            result = random_search(
                kb,
                trials=args.trials,
                goals=args.goals,
                kitchen_fraction=args.kitchen_fraction,
                seed=args.seed,
                methods=args.methods,
                threshold=args.threshold,
                source=src,
                retrieval=args.retrieval,
                timeout=args.timeout,
                progress=bar.update,
            )
        finally:
            bar.close()
    finally:
        kb.close()
    if args.csv:
        result.write_csv(args.csv)
    if args.plot:
        plot_successes(result, args.plot)
    if args.json:
        print_json(result.to_json())
        return 0
    c = result.config
    print(
        f"random search: {c['trials']} trial(s) x {c['goals']} goal(s), kitchens of "
        f"{c['kitchen_size']} of {result.sizes['pool']} starting objects, seed {c['seed']}, "
        f"{c['retrieval']} retrieval, similarity {c['source']} >= {c['threshold']:g}"
    )
    sizes = ", ".join(f"{m} {result.sizes[m]}" for m in ("REG", "EXP", "GEN") if m in result.sizes)
    print(f"units: {sizes}")
    print()
    print(result.time_table())
    print()
    print(result.success_table())
    return 0
