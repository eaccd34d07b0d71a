"""Commands on the knowledge base itself: stats, merge, export, prolog."""

from __future__ import annotations

import argparse
import json
import os
import shutil
import sys
from pathlib import Path

from ..engine.base import ensure_swipl_on_path, kb_dir
from ..errors import FoonError
from ..kb import KnowledgeBase, LoadReport
from ..output import is_stdout
from .argtypes import output_file, plot_file
from .common import (
    DEFAULT_KB_HELP,
    CommandError,
    add_foon_paths,
    add_strict_option,
    foon_paths,
    given_paths,
    load_cached,
    load_files,
    print_json,
    warn_deprecated,
)
from .progress import busy

__all__ = ["register"]


def register(sub) -> None:
    p = sub.add_parser(
        "stats",
        help="load FOON files and print their size per hierarchy level",
        description="Load FOON files and folders (FOON text or the JSON unit list of FOON "
        "course tools; a folder means its *.txt and *.json FOON files, sorted), "
        "merge them into one universal FOON and print, per hierarchy level, the "
        "object nodes, motion nodes, total nodes and functional units. Units without "
        "a motion line or without outputs are skipped with a warning on stderr "
        "(foonlogic: warning: FILE:LINE: ...) unless --strict.",
    )
    add_foon_paths(p)
    p.add_argument(
        "--json",
        action="store_true",
        help='print the figures as JSON, with "warnings": [{"path", "line", "message"}]',
    )
    p.add_argument(
        "--keep-going",
        action="store_true",
        help="load every good file and report every bad one, each on stderr as "
        "file:line: reason (and in the JSON with --json); exit status 1 if any "
        "failed",
    )
    p.add_argument(
        "--plot",
        metavar="OUT.png",
        default=None,
        type=plot_file,
        help="also draw object, motion and total nodes per level as a bar chart (the "
        "format is the extension: .png, .svg, .pdf, .jpg, ...; default: no plot)",
    )
    p.set_defaults(func=cmd_stats)

    p = sub.add_parser(
        "merge",
        help="merge FOON files into one universal FOON file",
        description="Merge FOON files and folders into a universal FOON (duplicate units removed, "
        "provenance kept) and write it: -o picks the format by the extension (the "
        "id dialect, or for OUT.json the JSON unit list of FOON course tools, which "
        "reads back as a FOON); --export OUT.json writes the JSON export of "
        "docs/formats.md. A regular output file is replaced atomically, keeping its "
        "mode and owner: a failed or interrupted run leaves no partial file and no "
        "temporary file.",
    )
    add_foon_paths(p, required=True)
    p.add_argument(
        "-o",
        "--output",
        action="append",
        metavar="OUT",
        type=output_file,
        default=[],
        help="a file to write, its format from its extension: a name ending in .json "
        'the JSON unit list ([{"input_nodes", "motion_node", '
        '"output_nodes"}], a FOON that loads again), any other name the FOON '
        "text in the id dialect; '-': the text on standard output; a symbolic "
        "link's target is replaced, a device or FIFO written directly (see "
        "docs/outputs.md); give -o more than once for several",
    )
    p.add_argument(
        "--export",
        action="append",
        metavar="OUT.json",
        type=output_file,
        default=[],
        help="write the JSON export (every node, unit and provenance; schema: "
        "docs/formats.md); '-': standard output (default: none)",
    )
    p.add_argument(
        "--json",
        nargs="?",
        action=_MergeJson,
        default=False,
        metavar="",
        help="print what was written as JSON (docs/schemas/merge.json); the old "
        "--json OUT.json still writes the export, with a warning (use "
        "--export OUT.json)",
    )
    p.add_argument(
        "--keep-going",
        action="store_true",
        help="skip bad files (each is reported) instead of stopping at the first",
    )
    p.set_defaults(func=cmd_merge)

    p = sub.add_parser(
        "prolog",
        help="start swipl with the knowledge base and FOON files loaded",
        description="Start SWI-Prolog with the foonlogic modules loaded and the given FOON files "
        "in the default store. Arguments after -- go to swipl, so "
        '`foonlogic prolog kb/examples -- -g "foon_stats(3,S),print(S)" -t halt` '
        "runs non-interactively.",
    )
    p.add_argument(
        "paths", nargs="*", metavar="PATH", help="FOON files or folders to load; " + DEFAULT_KB_HELP
    )
    p.add_argument(
        "--foon",
        nargs="+",
        metavar="PATH",
        default=None,
        help="more FOON files or folders, the same as PATH arguments",
    )
    add_strict_option(p)
    p.epilog = "Everything after -- is passed to swipl unchanged."
    p.set_defaults(func=cmd_prolog)


def _load(
    paths, keep_going: bool, cache_dir: Path | None = None, strict: bool = False
) -> tuple[KnowledgeBase, LoadReport]:
    kb = KnowledgeBase()
    if cache_dir is not None:
        report = _load_cached(kb, foon_paths(paths), cache_dir, keep_going, strict)
        if report is not None:
            return kb, report
    files: list[str] = []
    entry_warnings = []
    for path in foon_paths(paths):
        seen = len(kb.warnings())
        files.extend(
            kb.files(path, strict=strict)
            if keep_going is False
            else _files_or_report(kb, path, strict)
        )
        entry_warnings.extend(kb.warnings()[seen:])
    report = load_files(kb, [Path(f) for f in files], keep_going=keep_going, strict=strict)
    report.warnings[:0] = entry_warnings
    return kb, report


def _load_cached(
    kb: KnowledgeBase, paths: list[Path], cache_dir: Path, keep_going: bool, strict: bool = False
) -> LoadReport | None:
    """Load ``paths`` through the cache; ``None`` (and an empty KB) if a file is bad.

    A bad file leaves no cache to write.  With ``keep_going`` the caller
    then reads the files one by one, reporting each bad one; without it
    the error is raised as usual.
    """
    try:
        load_cached(kb, paths, cache_dir, strict)
    except FoonError:
        kb.clear()
        if not keep_going:
            raise
        return None
    report = LoadReport()
    for entry in kb.sources():
        report.files.append(entry["path"])
    report.new_units = len(kb)
    report.warnings = kb.warnings()
    return report


def _files_or_report(kb: KnowledgeBase, path, strict: bool = False) -> list:
    from ..errors import FoonPathError

    try:
        return kb.files(path, strict=strict)
    except FoonPathError:
        return [str(path)]  # load_many reports it


def _report_failures(report: LoadReport) -> None:
    """Print every failed file on stderr: ``foonlogic: error: file:line: reason``."""
    for f in report.failures:
        where = f"{f.path}:{f.line}" if f.line else f.path
        print(f"foonlogic: error: {where}: {getattr(f.error, 'reason', f.error)}", file=sys.stderr)


def _loaded_line(report: LoadReport) -> str:
    text = f"{len(report.files)} file(s) loaded"
    if report.unchanged:
        text += f" ({len(report.unchanged)} given twice: unchanged, loaded once)"
    return text


def _skipped_line(report: LoadReport) -> str | None:
    n = report.skipped_units
    if not n:
        return None
    return f"{n} unit{'s' if n != 1 else ''} skipped (warnings above)"


def cmd_stats(args) -> int:
    kb, report = _load(given_paths(args), args.keep_going, args.cache_dir, args.strict)
    with busy("counting nodes and units per level"):
        levels: dict[int | str, dict] = {str(lv): kb.stats(lv).to_json() for lv in (1, 2, 3)}
    errors = _errors(report)
    if args.json:
        print_json(
            {
                "files": len(report.files),
                "unchanged": report.unchanged,
                "levels": levels,
                "errors": errors,
                "warnings": [w.to_json() for w in report.warnings],
                "skipped_units": report.skipped_units,
            }
        )
    else:
        print(_loaded_line(report))
        skipped = _skipped_line(report)
        if skipped:
            print(skipped)
        print(
            f"{'level':<7}{'object nodes':>14}{'motion nodes':>14}{'total nodes':>13}{'units':>8}"
        )
        for level, s in levels.items():
            print(
                f"{level:<7}{s['object_nodes']:>14}{s['motion_nodes']:>14}"
                f"{s['total_nodes']:>13}{s['units']:>8}"
            )
    if args.plot:
        from ..viz.level_plots import plot_level_stats

        names = (
            Path(report.files[0]).name if len(report.files) == 1 else f"{len(report.files)} files"
        )
        try:
            plot_level_stats(levels, args.plot, title=f"FOON size per level ({names})")
        except (OSError, ValueError) as exc:
            raise CommandError(
                f"cannot write {args.plot}: {getattr(exc, 'strerror', None) or exc}"
            ) from None
        print(f"wrote {args.plot}", file=sys.stderr)
    _report_failures(report)
    return 1 if errors else 0


class _MergeJson(argparse.Action):
    """``merge --json`` is a switch; the old ``--json OUT.json`` still writes the export (warned).

    A value that does not end in ``.json`` and exists is a FOON path the
    switch was followed by (``merge --json kb/examples -o u.txt``).
    """

    def __call__(self, parser, namespace, values, option_string=None):
        if values is None:
            namespace.json = True
        elif values.lower().endswith(".json") or not os.path.exists(values):
            warn_deprecated("merge --json OUT.json", "--export OUT.json (--json alone prints JSON)")
            try:
                path = output_file(values)
            except argparse.ArgumentTypeError as exc:
                raise argparse.ArgumentError(self, str(exc)) from None
            namespace.export = [*(getattr(namespace, "export", None) or []), path]
        else:
            namespace.json = True
            namespace.json_path_before = values


def _merge_outputs(args) -> list[tuple[Path, str]]:
    """The files ``merge`` writes, each with its format.

    ``foon`` (the id dialect) or ``units`` (the JSON unit list, a name
    ending in ``.json``) for each ``-o``, by its extension; ``export`` (the
    JSON export of docs/formats.md) for each ``--export``.
    """
    if getattr(args, "json_path_before", None):
        args.paths = [args.json_path_before, *args.paths]
    if not given_paths(args):
        raise CommandError("merge needs at least one FOON file or folder")
    written = [
        (Path(o), "units" if str(o).lower().endswith(".json") else "foon") for o in args.output
    ] + [(Path(o), "export") for o in args.export]
    if not written:
        raise CommandError("merge needs -o OUT (or --export OUT.json): where to write")
    stdout = [p for p, _ in written if is_stdout(p)]
    if len(stdout) > 1:
        raise CommandError("two outputs name standard output; give one")
    if stdout and args.json is True:
        raise CommandError("- and --json both write to standard output; give one")
    seen = [str(p.resolve()) for p, _ in written if not is_stdout(p)]
    if len(set(seen)) != len(seen):
        raise CommandError("-o/--export name the same file twice")
    return written


def cmd_merge(args) -> int:
    outputs = _merge_outputs(args)
    kb, report = _load(given_paths(args), args.keep_going, args.cache_dir, args.strict)
    _report_failures(report)
    if report.failures and not args.keep_going:
        return 1
    for path, kind in outputs:
        with busy(f"writing {path}"):
            (kb.write_json if kind == "export" else kb.write)(path)
    s = kb.stats(3)
    if args.json:
        print_json(
            {
                "outputs": [{"path": str(p), "format": kind} for p, kind in outputs],
                "units": s.units,
                "files": len(report.files),
                "errors": _errors(report),
                "warnings": [w.to_json() for w in report.warnings],
                "skipped_units": report.skipped_units,
            }
        )
    else:
        for path, kind in outputs:
            where = "standard output" if is_stdout(path) else path
            what = {"export": "the JSON export of ", "units": "the JSON unit list of "}.get(
                kind, ""
            )
            print(f"wrote {where}: {what}{s.units} units from {len(report.files)} file(s)")
        skipped = _skipped_line(report)
        if skipped:
            print(skipped)
    return 1 if report.failures else 0


def _errors(report: LoadReport) -> list[dict]:
    return [
        {"path": f.path, "line": f.line, "message": str(getattr(f.error, "reason", f.error))}
        for f in report.failures
    ]


def cmd_prolog(args) -> int:
    ensure_swipl_on_path()
    swipl = shutil.which("swipl")
    assert swipl is not None  # or ensure_swipl_on_path raised
    extra = list(getattr(args, "passthrough", []))
    paths = [str(Path(p).absolute()) for p in foon_paths(given_paths(args))]
    for p in paths:
        if not os.path.exists(p):
            raise CommandError(f"no such file or folder: {p}")
    env = dict(
        os.environ,
        FOONLOGIC_LOAD=json.dumps(paths),
        FOONLOGIC_STRICT="true" if args.strict else "false",
    )
    argv = [swipl, *extra, str(kb_dir() / "session.pl")]
    sys.stdout.flush()
    os.execve(swipl, argv, env)
    return 0  # not reached
