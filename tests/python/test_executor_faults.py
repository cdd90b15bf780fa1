"""The executor itself failing under optimize, on a real Dask
LocalCluster of worker processes: a cluster closed mid-generation, a chunk
whose result is malformed, a chunk that never returns (timeout=, and Ctrl-C
without one). The hooks below run on the workers (this module is importable
there: its directory is on their sys.path)."""

import os
import signal
import threading
import time

import numpy as np
import pytest

import swarmc
from swarmc import executors

distributed = pytest.importorskip("distributed")

SC = swarmc.Scenario.paper()
RUN = dict(method="ga", seed=3, max_evaluations=64, progress=False)  # four generations of 16


@pytest.fixture
def blocker(tmp_path, client):
    """A flag file: while it exists, every chunk a worker starts waits (at most 30 s)
    after touching ``started``; removed (and the hook with it) after the test."""
    flag, started = tmp_path / "block", tmp_path / "started"
    client.run(install, wait_while, str(flag), str(started))
    yield flag, started
    flag.unlink(missing_ok=True)
    client.run(install, None)


# --- hooks the workers run ------------------------------------------------------

def install(hook, *args):
    executors.fault_hook = None if hook is None else (lambda chunk: hook(chunk, *args))


def slow_chunk(chunk):
    time.sleep(0.3)


def wait_while(chunk, flag, started):
    deadline = time.monotonic() + 30
    while os.path.exists(flag) and time.monotonic() < deadline:
        open(started, "w").close()
        time.sleep(0.02)


def malformed_when_c_h_is_large(chunk, outcome):
    if np.any(chunk.rows[:, list(chunk.names).index("C_h")] > 1.0):
        return outcome(len(chunk))
    return None


# ---------------------------------------------------------------------------------

def best_so_far(result, generations):
    assert result.ngen == generations and result.nfev == 16 * generations
    assert result.fun == min(h["best"] for h in result.history)


def test_a_cluster_closed_mid_generation_raises_scheduler_lost_with_the_best_so_far():
    cluster = distributed.LocalCluster(n_workers=1, threads_per_worker=1, processes=True, dashboard_address=":0")
    c = distributed.Client(cluster)  # its own: this test closes it
    try:
        address = c.scheduler.address

        def close_during_generation_2(record):
            if record["generation"] == 1:
                c.run(install, slow_chunk)  # generation 2's chunks take 0.3 s: the close lands while they are out
                threading.Timer(0.1, cluster.close).start()

        with pytest.raises(executors.SchedulerLost) as lost:
            swarmc.optimize(SC, **RUN, executor=c, callback=close_during_generation_2)
        err = lost.value
        assert type(err) is executors.SchedulerLost and err.address == address
        assert str(err).startswith(f"the Dask scheduler at {address} was lost: the client is ")
        best_so_far(err.result, 2)
        assert err.result.message.endswith("; stopped after generation 1, generation 2 cut short")
    finally:
        c.close()
        cluster.close()


@pytest.mark.parametrize("outcome", [
    lambda n: {"fitness": np.zeros(n)},                                     # keys missing (was KeyError 'violation')
    lambda n: {"fitness": np.zeros(n + 1), "violation": np.zeros(n + 1),    # one row too many
               "failed": np.zeros(n + 1, bool), "errors": [""] * (n + 1)},
    lambda n: ["not", "a", "dict"],
    lambda n: {"fitness": ["x"] * n, "violation": [0.0] * n, "failed": [False] * n, "errors": [""] * n},
], ids=["missing-keys", "wrong-length", "not-a-dict", "not-numbers"])
def test_a_malformed_chunk_result_fails_its_candidates_only(client, outcome):
    client.run(install, malformed_when_c_h_is_large, outcome)
    try:
        res = swarmc.optimize(SC, **RUN, executor=client, chunk_size=4)
    finally:
        client.run(install, None)
    assert res.ngen == 4 and res.nfail > 0 and res.x["C_h"] <= 1.0  # the run went on; bad rows never win
    assert res.failure.startswith("chunk failed on the executor: a malformed result: ")
    assert sum(h["failed"] for h in res.history) == res.nfail


def test_a_malformed_ensemble_or_sweep_chunk_fails_its_rows(client):
    dispersed = SC.replace(uncertainty={"samples": 4, "seed": 2, "launch_position": 0.02})
    client.run(install, malformed_when_c_h_is_large, lambda n: {"rows": [None] * n})
    try:
        e = swarmc.ensemble(dispersed, params={"C_h": 1.5}, executor=client, chunk_size=3, progress=False)
        table = swarmc.sweep(SC, {"C_h": [0.5, 1.5]}, executor=client, chunk_size=1, progress=False)
    finally:
        client.run(install, None)
    assert e.failed == 4 and np.isnan(e.fuel).all()
    assert e.errors[0] == "chunk failed on the executor: a malformed result: rows holds entries of another type " \
                          "than expected"
    assert np.isfinite(table["total_fuel"][0]) and np.isnan(table["total_fuel"][1])
    assert table["error"][1].startswith("chunk failed on the executor: a malformed result: rows holds")


def test_a_chunk_past_its_timeout_raises_chunk_timeout_with_the_best_so_far(client, blocker):
    flag, _ = blocker

    def stall_generation_2(record):
        if record["generation"] == 1:
            flag.touch()

    start = time.monotonic()
    with pytest.raises(executors.ChunkTimeout) as lost:
        # 5 s: far above a chunk's time on a loaded 2-core machine (0.5 s was not), far below the stall's 30 s.
        swarmc.optimize(SC, **RUN, executor=client, callback=stall_generation_2, timeout=5.0)
    assert time.monotonic() - start < 25  # not the hook's 30 s
    err = lost.value
    assert isinstance(err, executors.SchedulerLost) and err.address == client.scheduler.address
    assert "took longer than timeout = 5 s" in str(err)
    best_so_far(err.result, 2)
    assert err.result.message.endswith("stopped after generation 1, generation 2 cut short")


def interrupt_once_started(started, deadline=20.0):
    """SIGINT to this process once a worker is stuck in a chunk (never after the deadline)."""
    def watch():
        end = time.monotonic() + deadline
        while not started.exists():
            if time.monotonic() > end:
                return
            time.sleep(0.02)
        os.kill(os.getpid(), signal.SIGINT)

    thread = threading.Thread(target=watch, daemon=True)
    thread.start()
    return thread


@pytest.mark.parametrize("stall_at", [2, 0])
def test_ctrl_c_during_a_stuck_chunk_keeps_the_best_so_far_and_names_the_generation(client, blocker, stall_at):
    flag, started = blocker
    if stall_at == 0:
        flag.touch()

    def stall(record):
        if record["generation"] == stall_at - 1:
            flag.touch()

    watcher = interrupt_once_started(started)
    res = swarmc.optimize(SC, **RUN, executor=client, callback=stall)  # no timeout: only Ctrl-C ends the wait
    watcher.join()
    if stall_at == 0:
        assert res.message == "interrupted (Ctrl-C) in generation 0, before any generation was complete"
        assert res.ngen == 0 and res.nfev == 0
    else:
        assert res.message == "interrupted (Ctrl-C) after generation 1, generation 2 cut short"
        best_so_far(res, 2)


@pytest.mark.parametrize("timeout, message", [
    (0, "timeout = 0: expected a positive number of seconds"), (-1.0, "timeout = -1.0"),
    (float("nan"), "timeout = nan"), (True, "timeout = True"), ("5", "timeout = '5'"),
])
def test_bad_timeout_is_refused_before_any_work(client, timeout, message):
    with pytest.raises(ValueError, match=message):
        swarmc.optimize(SC, **RUN, executor=client, timeout=timeout)
    with pytest.raises(ValueError, match="timeout = 5: only with an executor"):
        swarmc.simulate_many(SC, params=[{}], timeout=5)
