"""Exact fuel and constraint gradients by CVODES forward sensitivities (docs/model.md#model-sensitivities)."""

from __future__ import annotations

from typing import Mapping, Sequence

from . import _core
from .scenario import Scenario
from .simulation import SimulationResult, fuel_unit

__all__ = ["sensitivity", "SensitivityResult"]


class SensitivityResult:
    """The derivatives of one run by its parameters.

    ``total_fuel``: the run's fuel (by the scenario's metric). ``gradient``:
    ``{name: d total_fuel / d p}`` for each parameter of ``wrt``.
    ``constraint_gradients``: ``{"min_separation", "min_clearance",
    "formation_error", "max_craft_delta_v"}`` -> ``{name: derivative}``, each
    the derivative of the observable's active pair, craft-obstacle or craft,
    held at its time (the envelope theorem), or None where the observable has
    nothing to measure (one craft; no obstacles). ``max_craft_delta_v``'s is
    computed (the delta-v quadratures' sensitivities, which need the field's
    second derivatives) only under the ``delta_v`` fuel metric or a
    ``max_craft_delta_v`` budget, None otherwise. ``result``: the
    :class:`SimulationResult` of the run (its steps carry the sensitivities'
    error control, so its fuel differs from :func:`swarmc.simulate`'s within
    the tolerances). ``seconds``: the run's wall time.
    """

    def __init__(self, values: Mapping, result: SimulationResult):
        self.wrt = list(values["wrt"])
        self.total_fuel = float(values["total_fuel"])
        self.gradient = dict(values["gradient"] or {})
        self.constraint_gradients = {k: (None if v is None else dict(v))
                                     for k, v in values["constraint_gradients"].items()}
        self.seconds = float(values["seconds"])
        self.result = result

    def __repr__(self) -> str:
        grad = ", ".join(f"{k}={v:.6g}" for k, v in self.gradient.items())
        unit = fuel_unit(self.result.fuel_metric)
        return (f"SensitivityResult(total_fuel={self.total_fuel:.10g} {unit}, gradient={{{grad}}}, "
                f"seconds={self.seconds:.3g})")


def sensitivity(
    scenario: Scenario,
    *,
    params: Mapping[str, float] | None = None,
    wrt: Sequence[str] | None = None,
    rtol: float | None = None,
    atol: float | None = None,
    outputs: int | Sequence[float] | None = None,
    integrator: str = "auto",
    linear_solver: str = "auto",
    max_steps: int | None = None,
    pair_search: str = "auto",
    pair_tolerance: float | None = None,
    obstacle_search: str = "auto",
    obstacle_tolerance: float | None = None,
) -> SensitivityResult:
    """The total fuel and its exact gradient, with the constraints' gradients.

    wrt: the parameters to differentiate by (any of
    :func:`swarmc.parameter_names`; default: the scenario's free parameters,
    its ``[optimizer.bounds]``). params and the solver options are those of
    :func:`swarmc.simulate`. CVODES integrates the forward sensitivities of
    the state along with the run, with error control; the work's gradient
    follows from them at the zeros of each craft's a . v (the total-variation
    identity), the delta-v's from quadrature sensitivities; finite
    differences are never used.

    integrator: "auto" (the default) is Adams, or BDF where the delta-v
    sensitivities ride along (the ``delta_v`` metric or a
    ``max_craft_delta_v`` budget), for which "adams" is refused; "bdf" is
    always available. Both give the same gradient within the tolerances.

    Raises ValueError naming an unknown or repeated name in wrt, and what
    :func:`swarmc.simulate` raises.
    """
    if not isinstance(scenario, Scenario):
        raise TypeError(f"scenario = {scenario!r}: expected a swarmc.Scenario")
    values, core, with_params = _core.sensitivity(scenario._core, params, wrt, rtol, atol, outputs, integrator,
                                                  linear_solver, max_steps, pair_search, pair_tolerance,
                                                  obstacle_search, obstacle_tolerance)
    result = SimulationResult(core, Scenario._wrap(with_params), rtol=rtol, atol=atol, max_steps=max_steps)
    return SensitivityResult(values, result)
