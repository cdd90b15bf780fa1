import pickle

import numpy as np
import pygmo as pg
import pytest

import swarmc
import swarmc.interop


def short():
    return swarmc.Scenario.paper().replace(simulation={"t_final": 20.0, "rtol": 1e-6, "atol": 1e-8, "outputs": 2},
                                           constraints={"formation_tolerance": 5.0})


def test_pygmo_problem_matches_swarmc():
    udp = swarmc.interop.pygmo_problem(short())
    prob = pg.problem(udp)
    assert prob.get_nx() == 7 and prob.get_nic() == 1 and prob.get_nobj() == 1
    lo, hi = prob.get_bounds()
    assert list(lo) == [-1, -1, -1, 0.1, 0, 0.1, 5] and list(hi) == [1, 1, 1, 3, 3, 3, 15]
    x = np.array([1.0, 0.0, 0.0, 1.0, 1.5, 1.5, 10.0])  # the paper's initial set
    f = prob.fitness(x)
    r = swarmc.simulate(short())
    assert f[0] == r.total_fuel and f[1] == r.violation
    # Batch fitness through the OpenMP evaluator: the same numbers.
    X = np.stack([x, x * 0.9 + 0.05])
    batch = pg.bfe(pg.member_bfe())(prob, X.ravel())
    assert batch[:2].tolist() == f.tolist()
    assert batch[2] == swarmc.simulate(short(), params=dict(zip(udp.names, X[1]))).total_fuel
    # Picklable (archipelagos of processes).
    again = pickle.loads(pickle.dumps(udp))
    assert again.fitness(x) == udp.fitness(x)


def test_pygmo_evolves_on_swarmc_fitness():
    """gaco handles the inequality constraint and evaluates its generations
    in batches through swarmc's evaluator."""
    prob = pg.problem(swarmc.interop.pygmo_problem(short()))
    pop = pg.population(prob, size=8, seed=3, b=pg.bfe(pg.member_bfe()))
    f0 = pop.champion_f[0]
    uda = pg.gaco(gen=3, ker=8, seed=3)
    uda.set_bfe(pg.bfe(pg.member_bfe()))
    pop = pg.algorithm(uda).evolve(pop)
    assert pop.champion_f[0] <= f0
    assert pop.problem.get_fevals() > 8
    # The champion's fuel is swarmc's for its x.
    x = dict(zip(["a", "b", "c", "C_h", "C_e", "L_e", "r"], pop.champion_x))
    assert pop.champion_f[0] == swarmc.simulate(short(), params=x).total_fuel
    # Unconstrained algorithms run on the death-penalty wrapper.
    wrapped = pg.problem(pg.unconstrain(swarmc.interop.pygmo_problem(short()), method="death penalty"))
    pop = pg.algorithm(pg.sga(gen=2, seed=1)).evolve(pg.population(wrapped, size=6, seed=1))
    assert np.isfinite(pop.champion_f[0])


def test_pygmo_problem_bad_input():
    with pytest.raises(ValueError, match="optimizer.bounds.q"):
        swarmc.interop.pygmo_problem(short(), bounds={"q": [0, 1]})
    with pytest.raises(ValueError, match="threads = 0"):
        swarmc.interop.pygmo_problem(short(), threads=0)
