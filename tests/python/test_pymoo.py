"""Multi-objective studies through real pymoo: NSGA-II on a small swarm, the
front non-dominated, the constraints honoured, the objectives those a sweep
measures."""

import concurrent.futures

import numpy as np
import pytest

import swarmc
import swarmc.interop
from swarmc import plot

pytest.importorskip("pymoo")
from pymoo.algorithms.moo.nsga2 import NSGA2  # noqa: E402
from pymoo.optimize import minimize  # noqa: E402

BOUNDS = {"C_h": (0.2, 1.5), "L_e": (0.5, 6.0)}


@pytest.fixture(scope="module")
def small():
    return swarmc.Scenario.paper().replace(swarm={"count": 8})


@pytest.fixture(scope="module")
def run(small):
    prob = swarmc.interop.pymoo_problem(small, ("fuel", "min_separation"))  # the seven free parameters
    return minimize(prob, NSGA2(pop_size=12), ("n_gen", 4), seed=1)


def test_objectives_and_constraints_are_a_sweeps_columns(small):
    prob = swarmc.interop.pymoo_problem(small, ("fuel", "delta_v", "min_clearance"), bounds=BOUNDS)
    X = np.array([[0.5, 1.0], [1.0, 3.0]])
    out = prob.evaluate(X, return_values_of=["F", "G"])
    table = swarmc.sweep(small, [{"C_h": x[0], "L_e": x[1]} for x in X], progress=False)
    np.testing.assert_array_equal(out[0][:, 0], table.total_fuel)
    np.testing.assert_array_equal(out[0][:, 1], table.total_delta_v)
    np.testing.assert_array_equal(out[0][:, 2], -table.min_clearance_margin)
    assert prob.constraints == ["min_separation", "min_clearance", "formation_tolerance"]
    np.testing.assert_array_equal(out[1][:, 0], -table.min_separation_margin)
    # The fuel is what the single-objective evaluator gives for the same candidates.
    fitness, _, _ = swarmc.Optimizer(small, bounds=BOUNDS).evaluate(X)
    np.testing.assert_array_equal(out[0][:, 0], fitness)
    # Through an executor: the same values.
    with concurrent.futures.ThreadPoolExecutor(2) as pool:
        there = swarmc.interop.pymoo_problem(small, ("fuel", "delta_v", "min_clearance"), bounds=BOUNDS,
                                             executor=pool, chunk_size=1, threads=1)
        np.testing.assert_array_equal(there.evaluate(X, return_values_of=["F"]), out[0])


def test_nsga2_front_is_non_dominated_and_feasible(run):
    F, G = np.atleast_2d(run.F), np.atleast_2d(run.G)
    assert len(F) >= 2
    assert np.all(G <= 0)  # every constraint holds on the front
    for i in range(len(F)):
        dominated = np.all(F <= F[i], axis=1) & np.any(F < F[i], axis=1)
        assert not dominated.any()
    # Fuel and separation compete: along the front, more margin costs fuel.
    order = np.argsort(F[:, 0])
    assert np.all(np.diff(-F[order, 1]) >= 0)  # a margin grows (its negation falls) as the fuel grows
    # The front's points re-simulated give their objectives.
    prob = run.problem
    x = dict(zip(prob.names, run.X[0]))
    r = swarmc.simulate(prob.scenario, params=x)
    assert r.total_fuel == F[0, 0] and r.margins["min_separation"] == -F[0, 1]


def test_pareto_plot(run):
    fig = plot.pareto(run)
    ax = fig.axes[0]
    labels = [t.get_text() for t in ax.get_legend().get_texts()]
    assert labels[0].startswith("front (") and labels[0].endswith("points)") or labels[0] == "front (1 point)"
    assert any(t.startswith("knee (nearest the ideal point") for t in labels) and labels[-1].startswith("nominal")
    assert "fuel" in ax.get_xlabel()
    assert ax.get_ylabel() == "minimum separation margin (how far inside constraints.min_separation) [m]"
    assert ax.lines[0].get_linestyle() == "None"  # points, not a curve between them
    xs, ys = ax.lines[0].get_data()
    np.testing.assert_array_equal(np.sort(xs), np.sort(run.F[:, 0]))  # margins drawn as margins
    np.testing.assert_array_equal(np.sort(ys), np.sort(-run.F[:, 1]))


def test_bad_objectives(small):
    with pytest.raises(ValueError, match="objectives = 'speed': expected one of fuel, delta_v, min_separation"):
        swarmc.interop.pymoo_problem(small, ("fuel", "speed"))
    with pytest.raises(ValueError, match="distinct"):
        swarmc.interop.pymoo_problem(small, ("fuel", "fuel"))
