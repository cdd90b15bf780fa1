"""The README's figure: the paper scenario before and after swarmc's GA.

Run from anywhere with swarmc installed; it writes paper-before-after.png beside
this file (committed, so that the README shows it without a build):

    python3 docs/figures/make_figures.py
"""

import os

import matplotlib

matplotlib.use("Agg")

import swarmc  # noqa: E402
from swarmc import plot  # noqa: E402

HERE = os.path.dirname(os.path.abspath(__file__))


def main() -> None:
    sc = swarmc.Scenario.paper()
    opt = swarmc.optimize(sc, "ga", seed=1, progress=False)   # the main job's run: 2,000 simulations
    fig = plot.comparison(opt)
    path = os.path.join(HERE, "paper-before-after.png")
    fig.savefig(path, dpi=90, bbox_inches="tight")
    print(f"{path}: fuel {opt.initial_fuel:.2f} J -> {opt.fun:.2f} J ({100 * opt.cut:.1f} % cut)")


if __name__ == "__main__":
    main()
