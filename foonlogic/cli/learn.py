"""``foonlogic learn``: a robot profile learned from recorded runs (section 7.5.1).

Reads the attempts and outcomes that ``execute``/``run`` recorded (rerun
``.rrd`` files, through the rerun SDK) and writes a profile of posterior
success rates that ``--robot`` takes like any other profile.  The model
is in :mod:`foonlogic.learn` and ``docs/learning.md``.
"""

from __future__ import annotations

import sys

from ..kb import KnowledgeBase
from ..learn import BY, DEFAULT_PRIOR_WEIGHT, LearnError, learn_profile, recording_files
from ..output import is_stdout
from ..weights import load_profile, profiles
from .argtypes import output_file, positive_number
from .common import CommandError, print_json
from .progress import progress_bar

__all__ = ["register"]


def register(sub) -> None:
    p = sub.add_parser(
        "learn",
        help="learn a robot profile (success rates) from run recordings",
        description="Count, in run recordings (.rrd) written by 'foonlogic execute' or "
        "'foonlogic run', the performer's attempts at each motion and their "
        "outcomes, and write a profile of learned success rates: the mean of the "
        "Beta posterior, with the prior profile's rates as pseudo-counts (Beta(1, 1) "
        "without one). The profile is a normal profile for --robot. A recording "
        "that cannot be read is reported on stderr and skipped (--strict: an "
        "error).",
        epilog="Exit status: 0 when the profile was written; 1 on errors (no recording, an "
        "unreadable one with --strict, an unwritable output). Example: foonlogic learn "
        "logs/ --prior nao -o nao-learned.tsv --json",
    )
    p.add_argument(
        "recordings",
        nargs="+",
        metavar="RECORDING",
        help="recording files, or folders (a folder means its *.rrd files)",
    )
    p.add_argument(
        "-o",
        "--output",
        required=True,
        type=output_file,
        metavar="PROFILE.tsv",
        help="the profile to write (atomically; '-' for stdout)",
    )
    p.add_argument(
        "--prior",
        metavar="PROFILE",
        default=None,
        help="a profile file or bundled profile (nao) whose rates are the prior; "
        "its motions no attempt touched keep their rates, its default (*) is "
        "kept (default: none, the uniform prior Beta(1, 1))",
    )
    p.add_argument(
        "--prior-weight",
        type=positive_number,
        default=DEFAULT_PRIOR_WEIGHT,
        metavar="N",
        help=f"how many trials each prior rate is worth (default: {DEFAULT_PRIOR_WEIGHT:g})",
    )
    p.add_argument(
        "--by",
        choices=BY,
        default="motion",
        help="motion: one rate per motion (default); motion+object: also "
        "motion<TAB>object<TAB>rate overrides for the object labels that tell "
        "a motion's units apart",
    )
    p.add_argument(
        "--performer",
        default="robot",
        metavar="NAME",
        help="whose attempts to count (default: robot; 'human' learns the human's profile)",
    )
    p.add_argument(
        "--strict",
        action="store_true",
        help="stop with an error at a recording that cannot be read",
    )
    p.add_argument(
        "--json",
        action="store_true",
        help="print the rates with their counts and 90%% credible intervals as JSON on stdout",
    )
    p.add_argument("--quiet", action="store_true", help="no progress bar")
    p.set_defaults(func=cmd_learn)


def cmd_learn(args) -> int:
    if args.json and is_stdout(args.output):
        raise CommandError("--json prints to stdout: write the profile to a file (-o FILE)")
    files = recording_files(args.recordings)
    if not files:
        raise LearnError("no recording to learn from: the folders hold no *.rrd file")
    prior = None
    if args.prior:
        kb = KnowledgeBase()
        try:
            name = load_profile(kb, args.prior)
            prior = next(p for p in profiles(kb) if p.name == name)
        finally:
            kb.close()
    bar = None if args.quiet or len(files) < 5 else progress_bar(len(files), "reading", "rec")
    try:
        learned = learn_profile(
            files,
            prior=prior,
            prior_weight=args.prior_weight,
            by=args.by,
            performer=args.performer,
            strict=args.strict,
            progress=None if bar is None else (lambda: bar.update(1)),
        )
    finally:
        if bar is not None:
            bar.close()
    if not learned.recordings:
        raise LearnError(f"none of the {len(files)} recording(s) could be read")
    if not any(e.attempts for e in learned.estimates):
        print(
            f"foonlogic: warning: the recordings hold no attempt by {args.performer!r}",
            file=sys.stderr,
        )
    if is_stdout(args.output):
        sys.stdout.write(learned.to_tsv())
    else:
        try:
            learned.write(args.output)
        except OSError as exc:
            raise CommandError(f"cannot write {args.output}: {exc.strerror or exc}") from None
    if args.json:
        print_json(learned.to_json())
    elif not is_stdout(args.output):
        n = sum(1 for e in learned.estimates if e.object is None)
        print(
            f"learned {n} motion rate(s) from {len(learned.recordings)} recording(s) "
            f"({learned.to_json()['attempts']} attempts by {args.performer}); "
            f"wrote {args.output}"
        )
    return 0
