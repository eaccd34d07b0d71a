"""The learning loop of docs/learning.md, measured: error of learned rates against N runs.

A hidden "true" profile (HIDDEN below) drives N seeded simulated runs of
the two task trees of the mashed-potato FOON (Fig. 7.3), each recorded
to a rerun file; ``foonlogic.learn.learn_profile`` reads the first N
recordings back and the largest error over the four motions is plotted
against N (one line per seed, and their mean).  It also checks that the
learned profile plans the tree the hidden one would.

    .venv/bin/python scripts/learning_curve.py --plot docs/figures/learning_error.png
"""

from __future__ import annotations

import argparse
import sys
import tempfile
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from foonlogic import KnowledgeBase  # noqa: E402
from foonlogic.kb import EXAMPLES  # noqa: E402
from foonlogic.learn import learn_profile, max_error, simulate_runs  # noqa: E402
from foonlogic.model import Node, State  # noqa: E402
from foonlogic.objects_io import read_objects  # noqa: E402
from foonlogic.retrieval import retrieve, task_trees  # noqa: E402
from foonlogic.weights import load_profile, unit_rate  # noqa: E402

HIDDEN = {"wash": 0.9, "peel": 0.3, "mash": 0.8, "boil": 0.7}


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--runs", type=int, nargs="+", default=[5, 10, 20, 40, 80, 160, 320])
    ap.add_argument("--seeds", type=int, default=3)
    ap.add_argument("--plot", default=str(ROOT / "docs" / "figures" / "learning_error.png"))
    args = ap.parse_args()
    weighted = EXAMPLES / "weighted"
    kb = KnowledgeBase([weighted / "mashed_potato_fig7_3.txt"])
    kitchen = read_objects(weighted / "mashed_potato_kitchen.json")
    goal = Node("potato", (State("mashed"),))
    with tempfile.TemporaryDirectory() as tmp:
        hidden_file = Path(tmp) / "hidden.tsv"
        hidden_file.write_text("".join(f"{m}\t{r}\n" for m, r in HIDDEN.items()))
        hidden = load_profile(kb, hidden_file)
        trees = list(task_trees(kb, goal, kitchen))
        true = {s.unit: unit_rate(kb, s.unit, hidden)[0] for t in trees for s in t.steps}
        want = retrieve(kb, goal, kitchen, robot=hidden).units
        curves = []
        for seed in range(args.seeds):
            paths = simulate_runs(
                trees, kitchen, true, max(args.runs), Path(tmp) / f"s{seed}", seed=10_000 * seed
            )
            row = []
            for n in args.runs:
                learned = learn_profile(paths[:n])
                out = Path(tmp) / f"learned-{seed}-{n}.tsv"
                learned.write(out)
                name = load_profile(kb, out)
                same = retrieve(kb, goal, kitchen, robot=name).units == want
                row.append(max_error(learned, HIDDEN))
                print(
                    f"seed {seed}  N {n:>4}  attempts "
                    f"{learned.to_json()['attempts']:>5}  max error {row[-1]:.3f}  "
                    f"plans the hidden profile's tree: {same}"
                )
            curves.append(row)
    kb.close()
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    import numpy as np

    fig, ax = plt.subplots(figsize=(5.2, 3.4), dpi=120)
    for i, row in enumerate(curves):
        ax.plot(
            args.runs,
            row,
            color="tab:blue",
            alpha=0.35,
            marker="o",
            ms=3,
            label="one seed" if i == 0 else None,
        )
    mean = np.mean(curves, axis=0)
    ax.plot(args.runs, mean, color="tab:blue", lw=2, label="mean over seeds")
    ref = mean[0] * np.sqrt(args.runs[0] / np.asarray(args.runs, float))
    ax.plot(args.runs, ref, color="grey", ls="--", lw=1, label=r"$\propto 1/\sqrt{N}$")
    ax.set_xscale("log")
    ax.set_yscale("log")
    ax.set_xlabel("recorded runs N")
    ax.set_ylabel("largest |learned - true| rate")
    ax.set_title("learning a hidden profile from recordings (mashed potato)", fontsize=9)
    ax.legend(fontsize=8)
    fig.tight_layout()
    Path(args.plot).parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(args.plot)
    print(f"wrote {args.plot}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
