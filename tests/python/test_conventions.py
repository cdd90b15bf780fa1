"""The conventions of the Python ecosystem: SciPy's success/nit, tell(*evaluate(X)),
SciPy's fun/jac with exact gradients, pygmo's gradient(), and a repr that names
every table a scenario sets."""

import numpy as np
import pytest
import scipy.optimize

import swarmc
from swarmc import interop

# The paper scenario with C_h and r free: a small problem whose gradients a sensitivity run gives.
FREE = {"C_h": (0.1, 3.0), "r": (5.0, 15.0)}


@pytest.fixture(scope="module")
def paper():
    return swarmc.Scenario.paper()


def test_success_and_nit_read_like_scipy(paper, tmp_path):
    res = swarmc.optimize(paper, "ga", seed=2, max_evaluations=48, progress=False)
    assert res.success is res.feasible is True
    assert res.nit == res.ngen - 1 == len(res.history) - 1
    res.save(tmp_path / "r.json")
    again = swarmc.OptimizeResult.load(tmp_path / "r.json")
    assert (again.success, again.nit) == (res.success, res.nit)
    failed = swarmc.optimize(paper, "ga", seed=2, max_evaluations=32, max_steps=10, progress=False)
    assert failed.success is False and not failed.feasible


def test_tell_takes_what_evaluate_returns(paper):
    opt = swarmc.Optimizer(paper, "ga", seed=2, max_evaluations=48)
    while not opt.done:
        opt.tell(*opt.evaluate(opt.ask()))
    res = swarmc.optimize(paper, "ga", seed=2, max_evaluations=48, progress=False)
    assert opt.best_fitness == res.fun  # bit for bit: the same run
    other = swarmc.Optimizer(paper, "ga", seed=2, max_evaluations=48)
    X = other.ask()
    f, v, errors = other.evaluate(X)
    with pytest.raises(ValueError, match="errors: 1 messages for a batch of"):
        other.tell(f, v, errors[:1])


@pytest.fixture(scope="module")
def objective(paper):
    return interop.scipy_objective(paper, bounds=FREE)


def test_scipy_objective_is_one_sensitivity_run_per_x(paper, objective):
    x = objective.x0 + np.array([0.1, -0.5])
    before = objective.nfev
    f, g = objective.fun(x), objective.jac(x)
    assert objective.nfev == before + 1  # fun and jac at one x: one run
    s = swarmc.sensitivity(paper, params=dict(zip(objective.names, x)), wrt=objective.names)
    assert f == s.total_fuel and list(g) == [s.gradient[n] for n in objective.names]
    assert objective.names == ["C_h", "r"] and objective.bounds == [FREE["C_h"], FREE["r"]]
    # The constraints: each set, differentiable bound's margin (>= 0 holds) and its gradient.
    assert objective.constraint_names == ["min_separation", "min_clearance", "formation_tolerance"]
    for c, key in zip(objective.constraints, objective.constraint_names):
        assert c["type"] == "ineq" and c["fun"](x) == s.result.margins[key]
    # formation_tolerance bounds formation_error from above: its margin falls as the error grows.
    d_error = np.array([s.constraint_gradients["formation_error"][n] for n in objective.names])
    np.testing.assert_array_equal(objective.constraints[2]["jac"](x), -d_error)
    assert objective.nfev == before + 1


def test_scipy_slsqp_with_the_exact_gradients_cuts_the_fuel(objective):
    res = scipy.optimize.minimize(objective.fun, objective.x0, jac=objective.jac, bounds=objective.bounds,
                                  constraints=objective.constraints, method="SLSQP",
                                  options={"maxiter": 8, "ftol": 1e-6})
    start = objective.fun(objective.x0)
    assert res.fun < 0.9 * start  # the paper's C_h and r alone give more than a tenth
    assert all(c["fun"](res.x) >= -1e-6 for c in objective.constraints)  # SLSQP's feasibility, to its tolerance


def test_the_pygmo_problem_has_the_exact_gradient(paper, objective):
    pg = pytest.importorskip("pygmo")
    udp = interop.pygmo_problem(paper, bounds=FREE)
    prob = pg.problem(udp)
    assert prob.has_gradient()
    x = objective.x0 + np.array([0.0, 4.0])  # r = 14 m: every margin positive
    g = np.array(prob.gradient(x))
    assert len(g) == 2 * 2
    np.testing.assert_array_equal(g[:2], objective.jac(x))
    # Feasible there: the violation's gradient is 0.
    assert all(c["fun"](x) >= 0 for c in objective.constraints) and np.all(g[2:] == 0)


def test_the_violation_s_gradient_is_the_violated_margins(paper, objective):
    udp = interop.pygmo_problem(paper, bounds=FREE)
    x = objective.x0 + np.array([1.5, 0.0])  # C_h = 2.5: the swarm grazes an obstacle (min_clearance < 0)
    assert [c["fun"](x) < 0 for c in objective.constraints] == [False, True, False]  # only the clearance
    g = np.array(udp.gradient(x))[2:]
    # Against central differences of the plain simulations' violation, independent of the sensitivity
    # code: steps of 1e-4 of each parameter's width keep the violated set and leave the integration's
    # noise (rtol 1e-8 over a step of ~1e-4) near 1e-4 of the slope: a tolerance of 1e-3 relative.
    for j, (lo, hi) in enumerate(objective.bounds):
        h = 1e-4 * (hi - lo)
        up, down = x.copy(), x.copy()
        up[j] += h
        down[j] -= h
        fd = (udp.fitness(up)[1] - udp.fitness(down)[1]) / (2 * h)
        assert g[j] == pytest.approx(fd, rel=1e-3, abs=1e-6 * abs(g).max())


def test_the_repr_names_every_table_that_is_set(paper):
    assert "uncertainty" not in repr(paper) and "collisions" not in repr(paper)
    sc = paper.replace(uncertainty={"samples": 4, "launch_position": 0.02}, collisions={"model": "lose"},
                       optimizer={"robust": {"samples": 4}})
    text = repr(sc)
    assert "collisions='lose'" in text and "uncertainty={samples: 4" in text and "optimizer.robust={" in text
