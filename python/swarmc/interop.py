"""swarmc's fitness for other optimisation libraries.

    import pygmo as pg
    prob = pg.problem(swarmc.interop.pygmo_problem(swarmc.Scenario.paper()))
    pop = pg.population(prob, size=20, seed=1, b=pg.bfe(pg.member_bfe()))
    pop = pg.algorithm(pg.sga(gen=50)).evolve(pop)

The problem is the scenario's (docs/model.md#model-optimisation): the decision vector is
the free parameters of ``[optimizer.bounds]`` in their canonical order, the
objective the total fuel, and one inequality constraint ``violation <= 0``.
A failed simulation has infinite fuel and violation.

SciPy's local methods with the exact gradients (one sensitivity run gives
the fuel, its gradient and the constraints' for one x)::

    obj = swarmc.interop.scipy_objective(sc)
    res = scipy.optimize.minimize(obj.fun, obj.x0, jac=obj.jac, bounds=obj.bounds,
                                  constraints=obj.constraints, method="SLSQP")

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
from .sensitivity import sensitivity
from .simulation import OBSERVABLES

__all__ = ["pygmo_problem", "SwarmFuelProblem", "pymoo_problem", "scipy_objective", "ScipyObjective", "OBJECTIVES"]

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

    def gradient(self, x):
        """The exact gradient of [fuel, violation] (pygmo's dense layout: d fuel / dx, then
        d violation / dx), by one sensitivity run (docs/model.md#model-sensitivities). The violation's is the
        sum over the violated constraints of their excess's gradient (0 where all hold)."""
        at = _SensitivityPoint(self.scenario, self.names, x, self.max_steps)
        dv = np.zeros(len(self.names))
        for key, margin, d_margin in at.constraints():
            if margin < 0:
                dv -= d_margin
        return np.concatenate([at.fuel_gradient, dv]).tolist()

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
        return "objective: total fuel (the scenario's metric); constraint: docs/model.md#model-optimisation violation <= 0"

    # pickling: the C++ problem is rebuilt from the scenario's TOML
    def __getstate__(self):
        return {"toml": self.scenario.to_toml(), "threads": self.threads, "max_steps": self.max_steps}

    def __setstate__(self, state):
        self.scenario = Scenario.from_toml(state["toml"])
        self.threads = state["threads"]
        self.max_steps = state["max_steps"]
        self._build()


class _SensitivityPoint:
    """One sensitivity run at x (the free parameters in ``names`` order): the fuel, its gradient,
    and each set, differentiable constraint's margin (>= 0 holds) with its gradient."""

    def __init__(self, scenario: Scenario, names, x, max_steps):
        x = np.asarray(x, dtype=float).ravel()
        if x.shape != (len(names),):
            raise ValueError(f"x has {x.size} values: expected {len(names)} ({', '.join(names)})")
        self.x = x.copy()
        self.names = list(names)
        self.run = sensitivity(scenario, params=dict(zip(names, x)), wrt=self.names, max_steps=max_steps)
        self.fuel = self.run.total_fuel
        self.fuel_gradient = np.array([self.run.gradient[n] for n in self.names])

    def constraints(self):
        """(constraints key, margin, d margin / dx) for each bound set on a differentiable observable."""
        margins = self.run.result.margins
        for o in OBSERVABLES:
            key = o["bound_key"]
            if key is None or not o["differentiable"] or margins.get(key) is None:
                continue
            d = self.run.constraint_gradients.get(o["name"])
            if d is None:
                continue
            # A lower bound's margin is observed - bound, an upper bound's bound - observed.
            sign = -1.0 if o["larger_is_worse"] else 1.0
            yield key, float(margins[key]), sign * np.array([d[n] for n in self.names])


class ScipyObjective:
    """The scenario's fuel for ``scipy.optimize.minimize``: ``fun(x)`` and ``jac(x)`` (exact)
    from one sensitivity run for both, cached for the last x; ``x0`` (the scenario's own
    parameters), ``bounds`` and ``names`` of the free parameters (``[optimizer.bounds]``);
    ``constraints``, SciPy's inequality dicts (``fun >= 0``), one per set, differentiable
    constraint (``constraint_names``), its margin and the margin's gradient. ``nfev``:
    sensitivity runs so far.
    A simulation that fails raises :class:`swarmc.SimulationError`."""

    def __init__(self, scenario: Scenario, bounds: Mapping[str, Sequence[float]] | None = None,
                 max_steps: int | None = None):
        self.scenario = _configured(scenario, None, None, bounds, {})
        problem = _core.Problem(self.scenario._core, max_steps)
        self.names = list(problem.names)
        self.x0 = np.array(problem.initial, dtype=float)
        self.bounds = list(zip(problem.lower, problem.upper))
        self.max_steps = max_steps
        self.nfev = 0
        self._last = None
        self.constraint_names = [key for key, _, _ in self._at(self.x0).constraints()]
        self.constraints = [{"type": "ineq", "fun": self._margin(k), "jac": self._margin_gradient(k)}
                            for k in self.constraint_names]

    def _at(self, x) -> _SensitivityPoint:
        x = np.asarray(x, dtype=float).ravel()
        if self._last is None or not np.array_equal(self._last.x, x):
            self._last = _SensitivityPoint(self.scenario, self.names, x, self.max_steps)
            self.nfev += 1
        return self._last

    def fun(self, x) -> float:
        """The total fuel at x (the sensitivity run's, by the scenario's metric)."""
        return self._at(x).fuel

    def jac(self, x) -> np.ndarray:
        """d fuel / dx at x, exact."""
        return self._at(x).fuel_gradient.copy()

    def _margin(self, key):
        return lambda x: next(m for k, m, _ in self._at(x).constraints() if k == key)

    def _margin_gradient(self, key):
        return lambda x: next(d for k, _, d in self._at(x).constraints() if k == key)

    def __repr__(self) -> str:
        return f"ScipyObjective(free={self.names}, constraints={self.constraint_names}, nfev={self.nfev})"


def scipy_objective(scenario: Scenario, bounds: Mapping[str, Sequence[float]] | None = None,
                    max_steps: int | None = None) -> ScipyObjective:
    """The scenario's fuel as ``fun``/``jac`` (and ``constraints``) for ``scipy.optimize.minimize``
    over its free parameters (default: the scenario's ``[optimizer.bounds]``)."""
    return ScipyObjective(scenario, bounds=bounds, max_steps=max_steps)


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
