"""Commands on the knowledge base itself: stats, merge, export, prolog."""

from __future__ import annotations

import json
import os
import shutil
import sys
from pathlib import Path

from ..engine.base import ensure_swipl_on_path, kb_dir
from ..errors import FoonError
from ..kb import KnowledgeBase, LoadReport
from ..output import is_stdout
from .common import (CommandError, add_cache_options, add_strict_option, foon_paths, load_cached,
                     print_json)
from .argtypes import output_file, plot_file
from .progress import file_progress

__all__ = ["register"]


def register(sub) -> None:
    p = sub.add_parser(
        "stats", help="load FOON files and print their size per hierarchy level",
        description="Load FOON files and folders (FOON text or the JSON unit list of FOON "
                    "course tools; a folder means its *.txt and *.json FOON files, sorted), "
                    "merge them into one universal FOON and print, per hierarchy level, the "
                    "object nodes, motion nodes, total nodes and functional units. Units without "
                    "a motion line or without outputs are skipped with a warning on stderr "
                    "(foonlogic: warning: FILE:LINE: ...) unless --strict.")
    p.add_argument("paths", nargs="*", metavar="PATH",
                   help="FOON files or folders (default: the embedded examples)")
    p.add_argument("--json", action="store_true",
                   help="print the figures as JSON, with \"warnings\": [{\"path\", \"line\", "
                        "\"message\"}]")
    p.add_argument("--keep-going", action="store_true",
                   help="load every good file and report every bad one, each on stderr as "
                        "file:line: reason (and in the JSON with --json); exit status 1 if any "
                        "failed")
    p.add_argument("--plot", metavar="OUT.png", default=None, type=plot_file,
                   help="also draw object, motion and total nodes per level as a bar chart "
                        "(.png or .svg; default: no plot)")
    add_cache_options(p)
    p.set_defaults(func=cmd_stats)

    p = sub.add_parser(
        "merge", help="merge FOON files into one universal FOON file",
        description="Merge FOON files and folders into a universal FOON (duplicate units removed, "
                    "provenance kept) and write it in the id dialect, or, for -o OUT.json, as "
                    "the JSON unit list of FOON course tools. A regular output file is "
                    "replaced atomically, keeping its mode and owner: a failed or interrupted "
                    "run leaves no partial file and no temporary file.")
    p.add_argument("paths", nargs="+", metavar="PATH", help="FOON files or folders")
    p.add_argument("-o", "--output", required=True, metavar="OUT.txt", type=output_file,
                   help="the file to write: FOON text, or for a name ending in .json the JSON "
                        "unit list ([{\"input_nodes\", \"motion_node\", \"output_nodes\"}]); "
                        "'-': standard output; a symbolic link's target is replaced, a device "
                        "or FIFO written directly; see docs/outputs.md")
    p.add_argument("--json", metavar="OUT.json", default=None, type=output_file,
                   help="also write the JSON export (schema: docs/formats.md; '-': standard "
                        "output)")
    p.add_argument("--keep-going", action="store_true",
                   help="skip bad files (each is reported) instead of stopping at the first")
    add_cache_options(p)
    p.set_defaults(func=cmd_merge)

    p = sub.add_parser(
        "prolog", help="start swipl with the knowledge base and FOON files loaded",
        description="Start SWI-Prolog with the foonlogic modules loaded and the given FOON files "
                    "in the default store. Arguments after -- go to swipl, so "
                    "`foonlogic prolog kb/examples -- -g \"foon_stats(3,S),print(S)\" -t halt` "
                    "runs non-interactively.")
    p.add_argument("paths", nargs="*", metavar="PATH", help="FOON files or folders to load")
    add_strict_option(p)
    p.epilog = "Everything after -- is passed to swipl unchanged."
    p.set_defaults(func=cmd_prolog)


def _load(paths, keep_going: bool, cache_dir: Path | None = None,
          strict: bool = False) -> tuple[KnowledgeBase, LoadReport]:
    kb = KnowledgeBase()
    if cache_dir is not None:
        report = _load_cached(kb, foon_paths(paths), cache_dir, keep_going, strict)
        if report is not None:
            return kb, report
    files: list[str] = []
    entry_warnings = []
    for path in foon_paths(paths):
        seen = len(kb.warnings())
        files.extend(kb.files(path, strict=strict) if keep_going is False
                     else _files_or_report(kb, path, strict))
        entry_warnings.extend(kb.warnings()[seen:])
    report = kb.load_many([Path(f) for f in files], keep_going=keep_going,
                          progress=file_progress(len(files)), strict=strict)
    report.warnings[:0] = entry_warnings
    return kb, report


def _load_cached(kb: KnowledgeBase, paths: list[Path], cache_dir: Path,
                 keep_going: bool, strict: bool = False) -> LoadReport | None:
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
    kb, report = _load(args.paths, args.keep_going, args.cache_dir, args.strict)
    levels: dict[int | str, dict] = {str(level): kb.stats(level).to_json() for level in (1, 2, 3)}
    errors = [{"path": f.path, "line": f.line, "message": str(getattr(f.error, "reason", f.error))}
              for f in report.failures]
    if args.json:
        print_json({"files": len(report.files), "unchanged": report.unchanged,
                    "levels": levels, "errors": errors,
                    "warnings": [w.to_json() for w in report.warnings],
                    "skipped_units": report.skipped_units})
    else:
        print(_loaded_line(report))
        skipped = _skipped_line(report)
        if skipped:
            print(skipped)
        print(f"{'level':<7}{'object nodes':>14}{'motion nodes':>14}{'total nodes':>13}{'units':>8}")
        for level, s in levels.items():
            print(f"{level:<7}{s['object_nodes']:>14}{s['motion_nodes']:>14}"
                  f"{s['total_nodes']:>13}{s['units']:>8}")
    if args.plot:
        from ..viz.level_plots import plot_level_stats
        names = (Path(report.files[0]).name if len(report.files) == 1
                 else f"{len(report.files)} files")
        try:
            plot_level_stats(levels, args.plot, title=f"FOON size per level ({names})")
        except (OSError, ValueError) as exc:
            raise CommandError(f"cannot write {args.plot}: {getattr(exc, 'strerror', None) or exc}") \
                from None
        print(f"wrote {args.plot}", file=sys.stderr)
    _report_failures(report)
    return 1 if errors else 0


def cmd_merge(args) -> int:
    kb, report = _load(args.paths, args.keep_going, args.cache_dir, args.strict)
    _report_failures(report)
    if report.failures and not args.keep_going:
        return 1
    kb.write(args.output)
    if args.json:
        kb.write_json(args.json)
    s = kb.stats(3)
    where = "standard output" if is_stdout(args.output) else args.output
    print(f"wrote {where}: {s.units} units from {len(report.files)} file(s)")
    skipped = _skipped_line(report)
    if skipped:
        print(skipped)
    return 1 if report.failures else 0


def cmd_prolog(args) -> int:
    ensure_swipl_on_path()
    swipl = shutil.which("swipl")
    assert swipl is not None                # or ensure_swipl_on_path raised
    extra = list(getattr(args, "passthrough", []))
    paths = [str(Path(p).absolute()) for p in args.paths]
    for p in paths:
        if not os.path.exists(p):
            raise CommandError(f"no such file or folder: {p}")
    env = dict(os.environ, FOONLOGIC_LOAD=json.dumps(paths),
               FOONLOGIC_STRICT="true" if args.strict else "false")
    argv = [swipl, *extra, str(kb_dir() / "session.pl")]
    sys.stdout.flush()
    os.execve(swipl, argv, env)
    return 0  # not reached
