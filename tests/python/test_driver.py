"""The one optimisation driver (docs/architecture.md, "One driver"): a local
run, an executor run and an evaluator written in Python all go through the
engine's run(), which writes the checkpoint whatever evaluates."""

import concurrent.futures
import re

import numpy as np
import pytest

import swarmc
from swarmc import _core

# 900 steps fail about half the paper's candidates (tests/python/test_executors.py).
SHORT = dict(seed=3, max_evaluations=32, max_steps=900)


@pytest.fixture(scope="module")
def paper():
    return swarmc.Scenario.paper()


def checkpointed_failure(path, scenario):
    opt = swarmc.Optimizer(scenario, "ga", **SHORT)
    saved = _core.Checkpoint(str(path), opt._core, opt._problem)
    assert saved.resume(opt._core)
    return saved.first_failure, opt


def test_an_executor_run_checkpoints_its_first_failure(paper, tmp_path):
    with concurrent.futures.ThreadPoolExecutor(2) as pool:
        res = swarmc.optimize(paper, "ga", **SHORT, progress=False, executor=pool, checkpoint=tmp_path / "run.ckpt")
    assert 0 < res.nfail < res.nfev and "steps" in res.failure
    failure, opt = checkpointed_failure(tmp_path / "run.ckpt", paper)
    assert failure == res.failure  # the executor's loop used to write "" here
    assert opt.done and opt.best_fitness == res.fun
    # A resumed finished run reports the checkpoint's failure as its own, as a local one does.
    again = swarmc.optimize(paper, "ga", **SHORT, progress=False, checkpoint=tmp_path / "run.ckpt")
    assert again.failure == res.failure and again.fun == res.fun


class Counting(_core.Evaluator):
    """The engine's evaluation, counted: an evaluator written in Python."""

    def __init__(self, problem, result=None):
        super().__init__(problem, 1)
        self.sizes = []
        self.result = result

    def evaluate(self, candidates):
        self.sizes.append(len(candidates))
        return self.result(candidates) if self.result else super().evaluate(candidates)


def test_an_evaluator_in_python_is_driven_as_the_engine_s_own(paper):
    opt = swarmc.Optimizer(paper, "ga", **SHORT)
    evaluator = Counting(opt._problem)
    failure = _core.run(opt._core, evaluator, None, None)
    local = swarmc.optimize(paper, "ga", **SHORT, progress=False)
    assert opt.done and opt.best_fitness == local.fun and failure == local.failure
    assert len(evaluator.sizes) == local.ngen and sum(evaluator.sizes) == local.nfev


@pytest.mark.parametrize("result, error, named", [
    (lambda X: None, TypeError, "expected a tuple (fitness, violation, errors)"),
    (lambda X: (np.zeros(len(X)), np.zeros(len(X) + 1), [""] * len(X)), ValueError, "violation = "),
    (lambda X: (["a"] * len(X), np.zeros(len(X)), [""] * len(X)), TypeError, "fitness = ['a'"),
    (lambda X: (np.zeros(len(X)), np.zeros(len(X)), "no"), ValueError, "messages (None or"),
    (lambda X: (np.zeros(len(X)), np.zeros(len(X)), [1] * len(X)), TypeError, "errors[0] = 1: expected a str"),
])
def test_a_malformed_evaluation_is_an_error_naming_it(paper, result, error, named):
    opt = swarmc.Optimizer(paper, "ga", **SHORT)
    with pytest.raises(error, match=re.escape(named)):
        _core.run(opt._core, Counting(opt._problem, result), None, None)


def test_messages_and_values_agree_on_what_failed(paper):
    def answers(X):
        n = len(X)
        fitness, violation = np.arange(n, dtype=float) + 10.0, np.zeros(n)
        fitness[1] = np.nan  # non-finite, no message
        errors = [None] * n  # None: no error
        errors[2] = "the worker lost it"  # a message with finite values: failed all the same
        return fitness, violation, errors

    opt = swarmc.Optimizer(paper, "ga", seed=3, max_evaluations=16)
    failure = _core.run(opt._core, Counting(opt._problem, answers), None, None)
    assert opt.failures == 2 and failure == "Evaluator.evaluate() gave candidate 1 fitness nan, violation 0.0"
    assert opt.best_fitness == 10.0


def test_an_evaluator_of_another_problem_is_refused_before_any_work(paper):
    opt = swarmc.Optimizer(paper, "ga", **SHORT)  # seven free parameters
    other = swarmc.Optimizer(paper, "ga", bounds={"a": (-1.0, 1.0)}, **SHORT)
    for evaluator in (_core.Evaluator(other._problem, 1), Counting(other._problem)):
        with pytest.raises(ValueError, match="evaluator: its problem's free parameters or bounds are not the optimiser's"):
            _core.run(opt._core, evaluator, None, None)
    assert opt.generations == 0 and not opt.done


def test_an_evaluator_s_own_exception_propagates_as_itself(paper):
    def broken(X):
        raise RuntimeError("the evaluator broke")

    opt = swarmc.Optimizer(paper, "ga", **SHORT)
    with pytest.raises(RuntimeError, match="the evaluator broke"):
        _core.run(opt._core, Counting(opt._problem, broken), None, None)
    opt.stop("stopped after the evaluator broke")  # the batch out stays asked: the caller ends the run
    assert opt.done and opt.generations == 0
