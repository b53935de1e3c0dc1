"""The paper's objective-selection experiment (its Tables 5-7) on one instance.

The GA optimises each objective alone, each pair and all six; for each run: the number
of solutions, generations, the mean of every objective over the solutions, and the
paper's Rating (`mpp.indicators.ratings`) over all the rows.
Usage: python scripts/objective_selection.py [--instance 1] [--seed 0] > docs/objective_selection.md
"""

from __future__ import annotations

import argparse
import itertools
import sys
from pathlib import Path

import numpy as np

from mpp.evaluate import evaluate
from mpp.ga import GAParams, nsga2
from mpp.indicators import ratings
from mpp.io import load_instance
from mpp.model import OBJECTIVES

ROOT = Path(__file__).resolve().parent.parent


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--instance", default="1")
    parser.add_argument("--seed", type=int, default=0)
    args = parser.parse_args()
    instance = load_instance(ROOT / "instances" / f"{args.instance}.json")
    sets = [(o,) for o in OBJECTIVES] + list(itertools.combinations(OBJECTIVES, 2))
    sets.append(OBJECTIVES)
    rows = []
    for objectives in sets:
        result = nsga2(instance, objectives, seed=args.seed, params=GAParams.fast())
        values = np.array([[evaluate(instance, p).objectives[n] for n in OBJECTIVES]
                           for p in result.front.plans])
        rows.append((objectives, len(result.front), result.generations, values.mean(axis=0)))
        print(f"{'+'.join(objectives)}: {len(result.front)} solutions", file=sys.stderr,
              flush=True)
    rating = ratings([r[3] for r in rows])
    print(f"Instance {args.instance}, GAParams.fast(), seed {args.seed}; values are means "
          "over each run's solutions; Rating as in the paper (lower is better).\n")
    print("| objectives | solutions | generations | " + " | ".join(OBJECTIVES)
          + " | rating |")
    print("|---" * (len(OBJECTIVES) + 4) + "|")
    order = sorted(range(len(rows)), key=lambda i: (len(rows[i][0]) != 1,
                                                    len(rows[i][0]) == 6, rating[i]))
    for i in order:
        objectives, n, gens, means = rows[i]
        label = "all six" if len(objectives) == 6 else " + ".join(objectives)
        print(f"| {label} | {n} | {gens} | " + " | ".join(f"{v:.2f}" for v in means)
              + f" | {rating[i]:.3f} |")


if __name__ == "__main__":
    main()
