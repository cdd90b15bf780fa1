"""swarmc's fitness for other optimisation libraries.

    import pygmo as pg
    prob = pg.problem(swarmc.interop.pygmo_problem(swarmc.Scenario.paper()))
    pop = pg.population(prob, size=20, seed=1, b=pg.bfe(pg.member_bfe()))
    pop = pg.algorithm(pg.sga(gen=50)).evolve(pop)

The problem is the scenario's (MODEL.md section 5): the decision vector is
the free parameters of ``[optimizer.bounds]`` in their canonical order, the
objective the total fuel, and one inequality constraint ``violation <= 0``.
A failed simulation has infinite fuel and violation.

Several objectives at once through pymoo::

    from pymoo.algorithms.moo.nsga2 import NSGA2
    from pymoo.optimize import minimize
    prob = swarmc.interop.pymoo_problem(sc, objectives=("fuel", "min_separation"))
    res = minimize(prob, NSGA2(pop_size=24), ("n_gen", 10), seed=1)
    swarmc.plot.pareto(res)
"""

from __future__ import annotations

from typing import Mapping, Sequence

import numpy as np

from . import _core
from .batch import _run
from .optimize import _configured
from .scenario import Scenario

__all__ = ["pygmo_problem", "SwarmFuelProblem", "pymoo_problem", "OBJECTIVES"]

# The objectives pymoo_problem offers beside each constraint's margin (a
# sweep row's column each; minimised as they are).
OBJECTIVES = {"fuel": "total_fuel", "delta_v": "total_delta_v"}


class SwarmFuelProblem:
    """A pygmo user-defined problem (fitness, bounds, one inequality
    constraint, batch fitness through swarmc's OpenMP evaluator). Picklable,
    so archipelagos of processes can use it."""

    def __init__(self, scenario: Scenario, bounds: Mapping[str, Sequence[float]] | None = None,
                 threads: int | None = None, max_steps: int | None = None):
        self.scenario = _configured(scenario, None, None, bounds, {})
        _core.check_threads(threads)
        self.threads = threads
        self.max_steps = max_steps
        self._build()

    def _build(self):
        self._problem = _core.Problem(self.scenario._core, self.max_steps)
        self.names = list(self._problem.names)

    # pygmo's interface
    def fitness(self, x):
        """[fuel, violation] of one decision vector (a failed simulation: [inf, inf])."""
        f, v, _ = self._problem.evaluate_batch(np.asarray(x, dtype=float).reshape(1, -1), 1)
        return [f[0], v[0]]

    def batch_fitness(self, dvs):
        """The fitness of many decision vectors (flattened, as pygmo passes them), simulated in parallel."""
        X = np.asarray(dvs, dtype=float).reshape(-1, len(self.names))
        f, v, _ = self._problem.evaluate_batch(X, self.threads)
        return np.column_stack([f, v]).ravel()

    def has_batch_fitness(self):
        """True: batch_fitness is swarmc's OpenMP evaluator."""
        return True

    def get_bounds(self):
        """(lower, upper) of the free parameters, in ``names`` order."""
        return (list(self._problem.lower), list(self._problem.upper))

    def get_nobj(self):
        """One objective: the total fuel."""
        return 1

    def get_nic(self):
        """One inequality constraint: violation <= 0."""
        return 1

    def get_name(self):
        """The problem's name as pygmo shows it."""
        return f"swarmc fuel: {self.scenario.count} craft, free {', '.join(self.names)}"

    def get_extra_info(self):
        """What the objective and the constraint are."""
        return "objective: total fuel (the scenario's metric); constraint: MODEL.md section 5 violation <= 0"

    # pickling: the C++ problem is rebuilt from the scenario's TOML
    def __getstate__(self):
        return {"toml": self.scenario.to_toml(), "threads": self.threads, "max_steps": self.max_steps}

    def __setstate__(self, state):
        self.scenario = Scenario.from_toml(state["toml"])
        self.threads = state["threads"]
        self.max_steps = state["max_steps"]
        self._build()


def pygmo_problem(scenario: Scenario, bounds: Mapping[str, Sequence[float]] | None = None,
                  threads: int | None = None, max_steps: int | None = None) -> SwarmFuelProblem:
    """The scenario's fuel problem as a pygmo user-defined problem: wrap it in
    ``pygmo.problem(...)``. bounds: the free parameters (default: the
    scenario's ``[optimizer.bounds]``); threads: for batch fitness."""
    return SwarmFuelProblem(scenario, bounds=bounds, threads=threads, max_steps=max_steps)


def pymoo_problem(scenario: Scenario, objectives: Sequence[str] = ("fuel", "min_separation"), *,
                  bounds: Mapping[str, Sequence[float]] | None = None, threads: int | None = None,
                  executor=None, chunk_size: int | None = None, max_steps: int | None = None):
    """The scenario as a pymoo problem with several objectives (a ``pymoo.core.problem.Problem``).

    objectives: among ``"fuel"`` (total fuel by the scenario's metric),
    ``"delta_v"`` (total delta-v) and each constraint set in the scenario by
    its ``[constraints]`` key (``"min_separation"``, ``"min_clearance"``,
    ``"formation_tolerance"``, ``"max_craft_delta_v"``): its margin, negated
    (pymoo minimises; a larger margin is safer). Every constraint set is also
    one of pymoo's inequality constraints G = -margin <= 0. A failed
    simulation has infinite objectives and constraints. The decision vector
    is the free parameters (``bounds``, default the scenario's
    ``[optimizer.bounds]``; columns ``problem.names``). Each population is one
    batch through swarmc's OpenMP evaluator (``threads``), or through
    ``executor`` in chunks of ``chunk_size`` (see :func:`swarmc.sweep`).
    ``problem.objectives`` holds the names, ``problem.initial`` the
    scenario's own parameters and ``problem.evaluate_rows(X)`` the sweep rows
    behind F and G.
    """
    from pymoo.core.problem import Problem as PymooProblem

    configured = _configured(scenario, None, None, bounds, {})
    space = _core.Problem(configured._core, max_steps)
    names = list(space.names)
    constraints = [k for k, v in configured.constraints.items() if v is not None]
    objectives = tuple(objectives)
    for name in objectives:
        if name not in OBJECTIVES and name not in constraints:
            known = list(OBJECTIVES) + constraints
            raise ValueError(f"objectives = {name!r}: expected one of {', '.join(known)} "
                             "(a margin objective needs its constraint set in the scenario)")
    if len(set(objectives)) != len(objectives) or not objectives:
        raise ValueError(f"objectives = {objectives!r}: expected distinct names, at least one")

    class SwarmParetoProblem(PymooProblem):
        """swarmc's objectives and constraints for pymoo (see :func:`pymoo_problem`)."""

        def __init__(self):
            super().__init__(n_var=len(names), n_obj=len(objectives), n_ieq_constr=len(constraints),
                             xl=np.array(space.lower), xu=np.array(space.upper))
            self.scenario, self.names, self.objectives, self.constraints = configured, names, objectives, constraints
            self.initial = np.array(space.initial)  # the scenario's own parameters

        def evaluate_rows(self, X):
            """The sweep rows (:data:`swarmc.SWEEP_OUTPUTS` and the margins) of the candidates X."""
            X = np.atleast_2d(np.asarray(X, dtype=float))
            params = [dict(zip(names, map(float, x))) for x in X]
            options = {} if max_steps is None else {"max_steps": max_steps}
            return _run([configured] * len(params), params, threads, False, options, executor, chunk_size,
                        kind="summarise")

        def _evaluate(self, X, out, *args, **kwargs):
            rows = self.evaluate_rows(X)
            out["F"] = np.array([[_objective(row, name) for name in objectives] for row in rows])
            if constraints:
                out["G"] = np.array([[_penalty(-row[f"{c}_margin"], row) for c in constraints] for row in rows])

        def __repr__(self):
            return (f"swarmc pymoo problem: {configured.count} craft, free {names}, minimise {list(objectives)} "
                    f"(margins negated), G <= 0 for {constraints}")

    return SwarmParetoProblem()


def _objective(row, name):
    value = row[OBJECTIVES[name]] if name in OBJECTIVES else -row[f"{name}_margin"]
    return _penalty(value, row)


def _penalty(value, row):
    """A failed simulation's value: infinite (pymoo ranks it last)."""
    return np.inf if row["error"] is not None or np.isnan(value) else float(value)
