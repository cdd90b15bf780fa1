"""swarmc: spacecraft swarms steered by bifurcating potential fields.

Simulate a swarm with SUNDIALS CVODES (exact fuel integrals as quadratures)
and read the fuel, the closest approaches and the final formation::

    import swarmc
    sc = swarmc.Scenario.paper()
    res = swarmc.simulate(sc, params={"C_h": 0.5})
    res.total_fuel, res.min_separation, res.feasible

and optimise the guidance parameters for fuel::

    opt = swarmc.optimize(sc, "ga", seed=1)
    opt.x, opt.fun, opt.cut, opt.feasible

and run many at once, in parallel::

    results = swarmc.simulate_many(sc, params=[{"C_h": 0.4}, {"C_h": 0.6}])
    table = swarmc.sweep(sc, {"C_h": [0.3, 0.5, 0.7], "swarm.count": [10, 20]})  # a pandas.DataFrame

and sample a scenario's dispersions (its [uncertainty] table)::

    e = swarmc.ensemble(sc.replace(uncertainty={"launch_position": 0.02, "obstacle_position": 0.5}))
    e.mean, e.quantile(0.9), e.cvar(0.9), e.p_violation, e.p_violation_interval
"""

from .scenario import Scenario, parameter_names
from .simulation import FailedSimulation, Loss, SimulationResult, simulate
from .optimize import METHODS, OptimizeResult, Optimizer, optimize, optimize_many
from .optimize import CheckpointError
from .batch import simulate_many, sweep
from . import executors
from .executors import ChunkTimeout, SchedulerLost
from .ensemble import EnsembleResult, ensemble
from .sensitivity import SensitivityResult, sensitivity

from . import _core

__version__ = _core.version
__all__ = ["Scenario", "SimulationResult", "FailedSimulation", "Loss", "simulate", "simulate_many", "sweep",
           "parameter_names", "optimize", "optimize_many", "executors", "SchedulerLost", "ChunkTimeout", "OptimizeResult", "Optimizer",
           "METHODS", "ensemble", "EnsembleResult", "sensitivity", "SensitivityResult", "CheckpointError",
           "__version__"]
