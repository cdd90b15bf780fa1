"""Runs side by side (swarmc.optimize_many): each the run alone, bit for bit."""

import pytest

import swarmc


def same(a, b):
    assert a.x == b.x and a.fun == b.fun and a.nfev == b.nfev and a.ngen == b.ngen and a.message == b.message
    assert [{k: v for k, v in h.items() if k != "seconds"} for h in a.history] == \
        [{k: v for k, v in h.items() if k != "seconds"} for h in b.history]


@pytest.mark.parametrize("method, options", [("paper-ga", {"max_generations": 6}), ("ga", {"max_evaluations": 64}),
                                             ("hybrid", {"max_evaluations": 60})])
def test_each_run_is_the_run_alone(method, options):
    sc = swarmc.Scenario.paper()
    if method == "hybrid":
        sc = sc.replace(optimizer={"bounds": {"C_h": [0.1, 3.0], "r": [5.0, 15.0]}})
    together = swarmc.optimize_many(sc, method, seeds=[1, 2, 3], threads=2, progress=False, **options)
    for seed, res in zip([1, 2, 3], together):
        same(res, swarmc.optimize(sc, method, seed=seed, threads=1, progress=False, **options))


def test_bad_seeds_are_refused():
    with pytest.raises(ValueError, match="seeds = \\[\\]: expected a non-empty list"):
        swarmc.optimize_many(swarmc.Scenario.paper(), "ga", seeds=[])
    with pytest.raises(ValueError, match="optimizer.seed = -1"):
        swarmc.optimize_many(swarmc.Scenario.paper(), "ga", seeds=[1, -1])
