"""swarmc's fitness for other optimisation libraries.

    import pygmo as pg
    prob = pg.problem(swarmc.interop.pygmo_problem(swarmc.Scenario.paper()))
    pop = pg.population(prob, size=20, seed=1, b=pg.bfe(pg.member_bfe()))
    pop = pg.algorithm(pg.sga(gen=50)).evolve(pop)

The problem is the scenario's (MODEL.md section 5): the decision vector is
the free parameters of ``[optimizer.bounds]`` in their canonical order, the
objective the total fuel, and one inequality constraint ``violation <= 0``.
A failed simulation has infinite fuel and violation.
"""

from __future__ import annotations

from typing import Mapping, Sequence

import numpy as np

from . import _core
from .optimize import _configured, _threads
from .scenario import Scenario

__all__ = ["pygmo_problem", "SwarmFuelProblem"]


class SwarmFuelProblem:
    """A pygmo user-defined problem (fitness, bounds, one inequality
    constraint, batch fitness through swarmc's OpenMP evaluator). Picklable,
    so archipelagos of processes can use it."""

    def __init__(self, scenario: Scenario, bounds: Mapping[str, Sequence[float]] | None = None,
                 threads: int | None = None, max_steps: int | None = None):
        self.scenario = _configured(scenario, None, None, bounds, {})
        self.threads = _threads(threads)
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
