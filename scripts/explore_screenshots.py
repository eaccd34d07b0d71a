"""Take the screenshots of ``foonlogic explore`` shown in docs/explore.md.

    .venv/bin/python scripts/explore_screenshots.py [--sample ../shared/foon-sample] [-o docs/img]

Starts the explorer on the bundled examples and the FOON-111 sample
corpus (as ``foonlogic explore --port 0``), records one tea run into a
temporary logs folder, and photographs the main views in Debian's
Chromium (driven by Playwright, which downloads nothing).
"""

from __future__ import annotations

import argparse
import subprocess
import sys
import tempfile
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "tests"))
from explore_support import chromium, running_explorer  # noqa: E402

EX = ROOT / "kb" / "examples"


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument(
        "--sample",
        type=Path,
        default=ROOT.parent / "shared" / "foon-sample",
        help="the FOON-111 sample folder (default: ../shared/foon-sample)",
    )
    ap.add_argument(
        "-o",
        "--out",
        type=Path,
        default=ROOT / "docs" / "img",
        help="where the PNG files go (default: docs/img)",
    )
    args = ap.parse_args()
    args.out.mkdir(parents=True, exist_ok=True)
    logs = Path(tempfile.mkdtemp(prefix="explore-logs-"))
    subprocess.run(
        [
            sys.executable,
            "-m",
            "foonlogic",
            "run",
            "--seed",
            "3",
            "--log",
            str(logs / "tea-2026-12-17T22-00-00Z.rrd"),
        ],
        check=True,
        cwd=ROOT,
        stdout=subprocess.DEVNULL,
    )
    with (
        running_explorer(
            "--foon", str(EX), str(EX / "weighted"), str(args.sample), "--logs", str(logs)
        ) as server,
        chromium() as ctx,
    ):
        page = ctx.new_page()
        page.goto(server.url)
        page.wait_for_selector("body[data-ready='1']")
        page.fill("#search", "whipped cream")
        page.click("#results li[data-text='whipped cream [in [mixing bowl]]']")
        page.wait_for_selector("#unit .unit-box")
        page.wait_for_timeout(400)
        page.screenshot(path=str(args.out / "explore-browse.png"))
        page.set_viewport_size({"width": 1400, "height": 1700})
        page.click("#tab-tree")
        page.fill("#goal-search", "tea")
        page.click("#goal-results li[data-text='tea [sweetened, in [tea cup]]']")
        page.select_option("#kitchen", "tea_kitchen")
        page.select_option("#robot", "nao")
        page.click("#retrieve")
        page.wait_for_selector("#step-count")
        page.wait_for_timeout(400)
        page.screenshot(path=str(args.out / "explore-tree.png"))
        page.set_viewport_size({"width": 1400, "height": 900})
        page.select_option("#kitchen", "mashed_potato_kitchen")
        page.fill("#human-steps", "0")
        page.click("#retrieve")
        page.wait_for_selector("#missing.shown")
        page.screenshot(path=str(args.out / "explore-missing.png"))
        page.click("#tab-runs")
        page.click("#runs-list li >> nth=0")
        page.wait_for_selector("#run table")
        page.screenshot(path=str(args.out / "explore-recording.png"))
    for p in sorted(args.out.glob("explore-*.png")):
        print(f"wrote {p.relative_to(ROOT) if p.is_relative_to(ROOT) else p}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
