"""Executors: the same bits locally, on thread and process pools and on a real
Dask LocalCluster (2 worker processes, one thread each); a worker killed
mid-run, a chunk that raises, a lost scheduler (a scheduler process killed);
ensembles on executors and through swarmc_cli ensemble --scheduler."""

import concurrent.futures
import json
import multiprocessing
import os
import signal
import subprocess
import sys
import tempfile
import threading
import time

import numpy as np
import pytest

import swarmc
from swarmc import executors

distributed = pytest.importorskip("distributed")

# A small budget on the paper scenario: four generations of 16 (the GA's default population).
RUN = dict(method="ga", seed=3, max_evaluations=64, progress=False)


@pytest.fixture(scope="module")
def process_pool():
    spawn = multiprocessing.get_context("spawn")  # libgomp is not fork-safe
    with concurrent.futures.ProcessPoolExecutor(2, mp_context=spawn) as pool:
        yield pool


@pytest.fixture(scope="module")
def local():
    return swarmc.optimize(swarmc.Scenario.paper(), **RUN)


def same_run(a, b):
    assert a.x == b.x and a.fun == b.fun and a.nfev == b.nfev and a.ngen == b.ngen and a.message == b.message
    strip = [{k: v for k, v in h.items() if k != "seconds"} for h in a.history]
    assert strip == [{k: v for k, v in h.items() if k != "seconds"} for h in b.history]


# --- hooks the workers run (this module is importable there: its directory is on sys.path) ---

def slow_chunks(chunk):
    time.sleep(0.15)


def fail_rows_with_large_c_h(chunk):
    column = list(chunk.names).index("C_h")
    if np.any(chunk.rows[:, column] > 1.0):
        raise RuntimeError("injected fault")


def install(hook):
    executors.fault_hook = hook


def test_same_history_on_every_executor(local, client, process_pool):
    sc = swarmc.Scenario.paper()
    with concurrent.futures.ThreadPoolExecutor(2) as pool:
        same_run(local, swarmc.optimize(sc, **RUN, executor=pool, threads=1, chunk_size=3))
    same_run(local, swarmc.optimize(sc, **RUN, executor=process_pool, chunk_size=5))
    on_dask = swarmc.optimize(sc, **RUN, executor=client)
    same_run(local, on_dask)
    assert on_dask.result.total_fuel == local.fun
    assert local.ngen == 4 and local.nfev > 48  # the comparison covers whole generations


def test_simulate_many_and_sweep_on_dask(client):
    sc = swarmc.Scenario.paper()
    params = [{"C_h": c} for c in (0.3, 0.5, 0.7)] + [{"L_e": 0.0}]  # the last is out of its domain
    here = swarmc.simulate_many(sc, params=params)
    there = swarmc.simulate_many(sc, params=params, executor=client, chunk_size=2)
    for a, b in zip(here[:3], there[:3]):
        assert a.total_fuel == b.total_fuel and np.array_equal(a.positions, b.positions)
        assert a.stats["steps"] == b.stats["steps"] and a.scenario.to_toml() == b.scenario.to_toml()
    assert there[3].failed and there[3].error == here[3].error and there[3].params == {"L_e": 0.0}
    grid = {"C_h": [0.4, 0.6], "swarm.count": [6, 8]}
    a = swarmc.sweep(sc, grid, progress=False).drop(columns="seconds")
    b = swarmc.sweep(sc, grid, progress=False, executor=client, chunk_size=1).drop(columns="seconds")
    assert list(a.columns) == list(b.columns)
    assert a.equals(b)


def test_the_solver_options_travel_with_every_chunk(client):
    """Each kind of chunk runs with the options given, as the local batch does: not the
    defaults (the paper scenario's 601 outputs at rtol 1e-8 by Adams, no step limit)."""
    sc = swarmc.Scenario.paper()
    options = dict(outputs=3, rtol=1e-6, integrator="bdf")
    default = swarmc.simulate(sc, params={"C_h": 0.5})
    here = swarmc.simulate_many(sc, params=[{"C_h": 0.5}], **options)[0]
    there = swarmc.simulate_many(sc, params=[{"C_h": 0.5}], executor=client, **options)[0]
    assert len(there.t) == 3 and there.stats["integrator"] == "bdf"
    assert there.total_fuel == here.total_fuel != default.total_fuel and there.stats["steps"] == here.stats["steps"]
    a = swarmc.sweep(sc, {"C_h": [0.5]}, progress=False, **options).drop(columns="seconds")
    b = swarmc.sweep(sc, {"C_h": [0.5]}, progress=False, executor=client, **options).drop(columns="seconds")
    assert a.equals(b) and b["steps"][0] == here.stats["steps"] != default.stats["steps"]
    loose = dict(params={"C_h": 0.6}, progress=False, rtol=1e-6, integrator="bdf")
    e_here, e_there = swarmc.ensemble(DISPERSED, **loose), swarmc.ensemble(DISPERSED, **loose, executor=client)
    assert ensemble_bits(e_there) == ensemble_bits(e_here)
    assert e_there.fuel[0] != swarmc.ensemble(DISPERSED, params={"C_h": 0.6}, progress=False).fuel[0]
    # An optimiser's chunks carry max_steps: 900 steps fail about half the paper's candidates.
    short = dict(RUN, max_evaluations=32, max_steps=900)
    local = swarmc.optimize(sc, **short)
    same_run(local, swarmc.optimize(sc, **short, executor=client))
    assert 0 < local.nfail < local.nfev and "steps" in local.failure


def test_a_killed_worker_leaves_the_result_unchanged(local, client):
    client.run(install, slow_chunks)  # every chunk takes 0.15 s: the kill lands mid-generation
    try:
        pid = next(iter(client.run(os.getpid).values()))
        killer = threading.Timer(0.5, os.kill, (pid, signal.SIGKILL))
        killer.start()
        res = swarmc.optimize(swarmc.Scenario.paper(), **RUN, executor=client, chunk_size=4)
        killer.join()
    finally:
        client.run(install, None)
    same_run(local, res)
    with pytest.raises(ProcessLookupError):
        os.kill(pid, 0)


def test_a_chunk_that_raises_fails_its_candidates_only(client):
    sc = swarmc.Scenario.paper()
    install(fail_rows_with_large_c_h)
    try:
        with concurrent.futures.ThreadPoolExecutor(2) as pool:
            res = swarmc.optimize(sc, **RUN, executor=pool, chunk_size=1)
    finally:
        install(None)
    assert res.ngen == 4 and res.nfail > 0
    assert res.failure == "chunk failed on the executor: RuntimeError: injected fault"
    assert res.x["C_h"] <= 1.0  # the failed candidates are infeasible: never the incumbent
    assert sum(h["failed"] for h in res.history) == res.nfail
    # On Dask: the same failure, from the worker processes.
    client.run(install, fail_rows_with_large_c_h)
    try:
        on_dask = swarmc.optimize(sc, **RUN, executor=client, chunk_size=1)
    finally:
        client.run(install, None)
    same_run(res, on_dask)
    assert on_dask.nfail == res.nfail


def test_a_lost_scheduler_ends_the_run_with_the_best_so_far():  # about 2 s: in the default suite
    with tempfile.TemporaryDirectory() as tmp:
        path = os.path.join(tmp, "scheduler.json")
        scheduler = subprocess.Popen([sys.executable, "-m", "distributed.cli.dask_scheduler", "--port", "0",
                                      "--no-dashboard", "--scheduler-file", path],
                                     stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
        worker = subprocess.Popen([sys.executable, "-m", "distributed.cli.dask_worker", "--nthreads", "1",
                                   "--no-dashboard", "--scheduler-file", path],
                                  stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
        try:
            c = distributed.Client(scheduler_file=path, timeout=5)
            c.wait_for_workers(1, timeout=20)
            address = c.scheduler.address

            def kill_after_first(record):
                if record["generation"] == 1:
                    scheduler.kill()
                    scheduler.wait()
                    deadline = time.monotonic() + 10
                    while c.status == "running" and time.monotonic() < deadline:
                        time.sleep(0.05)  # the client notices the closed connection

            with pytest.raises(executors.SchedulerLost) as lost:
                swarmc.optimize(swarmc.Scenario.paper(), **RUN, executor=c, callback=kill_after_first)
            err = lost.value
            assert address in str(err) and err.address == address
            assert err.result.ngen == 2 and err.result.nfev == 32
            assert err.result.message.startswith(f"the Dask scheduler at {address} was lost")
            assert err.result.fun == min(h["best"] for h in err.result.history)
            c.close(timeout=2)
        finally:
            for p in (worker, scheduler):
                p.kill()
                p.wait()


def test_bad_executor_and_chunk_size():
    sc = swarmc.Scenario.paper()
    with pytest.raises(TypeError, match="executor = 3: expected a concurrent.futures.Executor"):
        swarmc.optimize(sc, **RUN, executor=3)
    with pytest.raises(ValueError, match="chunk_size = 0: expected a positive integer"):
        with concurrent.futures.ThreadPoolExecutor(1) as pool:
            swarmc.simulate_many(sc, params=[{}], executor=pool, chunk_size=0)
    chunk = executors.Chunk("evaluate", sc.to_toml(), ("C_h",), np.zeros((1, 1)), np.zeros((1, 1), dtype=int))
    with pytest.raises(ValueError, match="an \"ensemble\" chunk has a sample index a row"):
        executors.run_chunk(chunk)
    assert "rows=1" in repr(chunk)
    with pytest.raises(ValueError, match="the scenario has no \\[uncertainty\\] table"):
        with concurrent.futures.ThreadPoolExecutor(1) as pool:
            swarmc.ensemble(sc, executor=pool, progress=False)


def test_cli_hands_a_scheduler_run_to_python(client, local, tmp_path):
    """swarmc_cli optimize --scheduler runs on the cluster with the CLI's flags: the local run's optimum."""
    out = tmp_path / "opt.json"
    paper = os.path.join(os.path.dirname(swarmc.__file__), "scenarios", "paper.toml")
    run = subprocess.run(["swarmc_cli", "optimize", paper, "--method", "ga", "--seed", "3", "--max-evaluations", "64",
                          "--scheduler", client.scheduler.address, "--json", str(out)],
                         capture_output=True, text=True, timeout=120)
    assert run.returncode == 0, run.stderr
    assert run.stdout.count("\ngen ") == local.ngen  # the local command's lines (test_cli_handover.py)
    got = swarmc.OptimizeResult.load(out)
    assert got.x == local.x and got.fun == local.fun and got.nfev == local.nfev
    bad = subprocess.run(["swarmc_cli", "optimize", paper, "--population", "x", "--scheduler", "tcp://nowhere:1"],
                         capture_output=True, text=True, timeout=60)
    assert bad.returncode == 2 and bad.stderr.startswith("swarmc_cli: error: ") and bad.stderr.count("\n") == 1


# --- ensembles ------------------------------------------------------------------

DISPERSED = swarmc.Scenario.paper().replace(uncertainty={
    "samples": 6, "seed": 4, "launch_position": 0.02, "obstacle_position": 0.5, "obstacle_velocity": 0.02})


def ensemble_bits(e):
    """Everything an ensemble reports but its wall time, as text: equal text is equal bits."""
    d = e.to_dict() if isinstance(e, swarmc.EnsembleResult) else dict(e)
    d.pop("seconds")
    return json.dumps(d, sort_keys=True)


@pytest.fixture(scope="module")
def local_ensemble():
    return swarmc.ensemble(DISPERSED, params={"C_h": 0.6}, progress=False)


def fail_chunks_with_sample_0(chunk):
    if chunk.samples is not None and 0 in chunk.samples:
        raise RuntimeError("injected fault")


def test_an_ensemble_is_the_same_bits_on_every_executor(local_ensemble, client, process_pool):
    here = ensemble_bits(local_ensemble)
    run = dict(params={"C_h": 0.6}, progress=False)
    with concurrent.futures.ThreadPoolExecutor(2) as pool:
        for size in (1, 4, 6):
            assert ensemble_bits(swarmc.ensemble(DISPERSED, **run, executor=pool, chunk_size=size, threads=1)) == here
    assert ensemble_bits(swarmc.ensemble(DISPERSED, **run, executor=process_pool, chunk_size=4)) == here
    on_dask = swarmc.ensemble(DISPERSED, **run, executor=client, chunk_size=5)
    assert ensemble_bits(on_dask) == here and on_dask.samples == 6 and len(set(on_dask.fuel.tolist())) == 6


def test_an_ensemble_chunk_that_raises_fails_its_samples_only(local_ensemble):
    install(fail_chunks_with_sample_0)
    try:
        with concurrent.futures.ThreadPoolExecutor(2) as pool:
            e = swarmc.ensemble(DISPERSED, params={"C_h": 0.6}, progress=False, executor=pool, chunk_size=2)
    finally:
        install(None)
    assert e.failed == 2 and e.errors[:2] == ["chunk failed on the executor: RuntimeError: injected fault"] * 2
    assert e.fuel[2:].tobytes() == local_ensemble.fuel[2:].tobytes() and np.isnan(e.fuel[:2]).all()
    assert e.lost[2:].tobytes() == local_ensemble.lost[2:].tobytes() and np.isnan(e.lost[:2]).all()
    assert e.mean == float(np.mean(local_ensemble.fuel[2:]))  # the statistics are over the rows that ran


def test_cli_ensemble_on_a_scheduler_prints_and_writes_the_local_command_s(client, tmp_path):
    src, here, there = tmp_path / "dispersed.toml", tmp_path / "here.json", tmp_path / "there.json"
    DISPERSED.save(src)
    common = ["swarmc_cli", "ensemble", str(src), "--samples", "4", "--set", "potential.C_h=0.6"]
    local = subprocess.run(common + ["--json", str(here)], capture_output=True, text=True, timeout=120)
    remote = subprocess.run(common + ["--json", str(there), "--scheduler", client.scheduler.address],
                            capture_output=True, text=True, timeout=120)
    assert local.returncode == 0 and remote.returncode == 0, remote.stderr
    wall = lambda text: [line for line in text.splitlines() if not line.startswith("samples ")]  # noqa: E731
    assert wall(remote.stdout) == wall(local.stdout) and remote.stdout.startswith("samples          4 (seed 4)")
    with open(here) as a, open(there) as b:
        assert ensemble_bits(json.load(a)) == ensemble_bits(json.load(b))
    bad = subprocess.run(["swarmc_cli", "ensemble", str(src), "--samples", "0", "--scheduler", "tcp://nowhere:1"],
                         capture_output=True, text=True, timeout=60)
    assert bad.returncode == 2 and bad.stderr.startswith("swarmc_cli: error: uncertainty.samples = 0")
    assert bad.stderr.count("\n") == 1
