"""The independent numpy model (bench/numpy_baseline.py) knows every potential
parameter of the engine's list (swarmc.parameter_names()): changing any one
changes both fields, and they stay equal. A baseline that ignores one is
caught (the check is shown on such a baseline too)."""

import numpy as np

import swarmc
from numpy_baseline import NumpySwarm


def every_term_on():
    """A tilted axis, a moving frame and an obstacle, the craft near the formation shell."""
    return swarmc.Scenario(
        swarm={"count": 6, "launch": {"center": [0.5, 0, 0], "radius": 3.0, "normal": [1, 0.2, 0]}},
        potential={"a": 0.8, "b": 0.3, "c": -0.2, "C_h": 1.2, "C_e": 1.1, "L_e": 1.4, "r": 6.0},
        motion={"center": [0.0, 0.5, 0.0], "velocity": [0.9, 0.1, 0.0]},
        obstacles=[{"position": [8.0, 2.0, 1.0], "velocity": [-0.2, 0.0, 0.1]}],
        simulation={"t_final": 1.0, "outputs": 2},
    )


def numpy_velocity(scenario, model=NumpySwarm):
    v, _ = model(scenario.to_dict()).velocity_and_acceleration(0.0, np.asarray(scenario.positions, float))
    return v


def parameters_not_followed(model=NumpySwarm):
    """The parameters whose change the baseline does not follow as the engine does."""
    base = every_term_on()
    engine_before, numpy_before = swarmc.simulate(base).velocities[0], numpy_velocity(base, model)
    missed = []
    for name in swarmc.parameter_names():
        changed = base.with_parameters({name: 1.1 * base.parameter(name) + 0.05})
        engine, numpy = swarmc.simulate(changed).velocities[0], numpy_velocity(changed, model)
        moved = np.abs(engine - engine_before).max()
        if not (moved > 1e-6 and np.allclose(numpy, engine, rtol=1e-12, atol=1e-14)
                and np.allclose(numpy_before, engine_before, rtol=1e-12, atol=1e-14)):
            missed.append(name)
    return missed


def test_numpy_baseline_knows_every_parameter():
    assert parameters_not_followed() == []


def test_a_baseline_that_ignores_a_parameter_is_caught():
    class IgnoresRepulsionLength(NumpySwarm):
        def __init__(self, d):
            d["potential"]["L_r"] = 1.0  # the default, whatever the scenario says
            super().__init__(d)

    assert parameters_not_followed(IgnoresRepulsionLength) == ["L_r"]
