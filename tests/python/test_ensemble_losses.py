"""An ensemble's per-sample ``lost`` column (docs/model.md#model-uncertainty and #model-collisions): each
row is len(simulate(that sample).lost), it agrees with the max_lost margin,
is 0 without the "lose" model and NaN for a failed sample, and it travels
through JSON, pickles, the CLI and executors unchanged."""

import concurrent.futures
import json
import pickle
import subprocess

import numpy as np
import pytest

import swarmc


def grazing_obstacles(model="lose"):
    """Three craft whose paths cross two weak obstacles (the nominal loses craft 0
    and 1); the obstacles' dispersion moves them on and off the paths."""
    return swarmc.Scenario(
        swarm={"positions": [[0.0, 4.0, 0.0], [0.0, -2.0, 3.5], [0.0, -2.0, -3.5]], "radius": 0.5},
        obstacles=[{"position": [8.0, 8.5, 0.0], "C": 0.2, "L": 1.0, "radius": 1.0},
                   {"position": [12.0, -5.0, 8.66], "C": 0.2, "L": 1.0, "radius": 1.0}],
        simulation={"t_final": 20.0, "outputs": 2},
        collisions={"model": model},
        constraints={"max_lost": 1},
        uncertainty={"samples": 10, "seed": 3, "obstacle_position": 1.0},
    )


@pytest.fixture(scope="module")
def losing():
    return swarmc.ensemble(grazing_obstacles(), threads=1, progress=False)


def same_bits(a, b):
    return np.asarray(a, dtype=float).tobytes() == np.asarray(b, dtype=float).tobytes()


def test_each_row_is_its_sample_s_own_losses(losing):
    assert losing.lost.dtype == float and losing.lost.shape == (10,)
    for s in range(losing.samples):
        assert losing.lost[s] == len(swarmc.simulate(losing.scenario(s)).lost), s
    # The max_lost margin is max_lost - lost (docs/model.md#model-collisions).
    np.testing.assert_array_equal(losing.lost, 1 - losing.margins["max_lost"])
    assert (losing.lost == 0).any() and (losing.lost >= 1).any()  # the column varies
    two = swarmc.ensemble(grazing_obstacles(), threads=2, progress=False)
    assert same_bits(two.lost, losing.lost)


def test_no_losses_without_the_lose_model_and_nan_for_a_failed_sample():
    none = swarmc.ensemble(grazing_obstacles("none"), threads=2, progress=False)
    np.testing.assert_array_equal(none.lost, np.zeros(10))
    failed = swarmc.ensemble(grazing_obstacles(), samples=3, max_steps=5, progress=False)
    assert failed.failed == 3 and np.isnan(failed.lost).all()


def test_lost_survives_json_pickle_and_older_files(tmp_path, losing):
    path = tmp_path / "e.json"
    losing.save(path)
    for back in (swarmc.EnsembleResult.load(path), pickle.loads(pickle.dumps(losing))):
        assert same_bits(back.lost, losing.lost)
    assert losing.to_dict()["lost"] == losing.lost.tolist()
    older = losing.to_dict()
    del older["lost"]  # written before the column: unknown
    assert np.isnan(swarmc.EnsembleResult(older).lost).all()


def test_the_cli_writes_and_prints_the_losses(tmp_path, losing):
    file, out = tmp_path / "grazing.toml", tmp_path / "e.json"
    grazing_obstacles().save(file)
    run = subprocess.run(["swarmc_cli", "ensemble", str(file), "--json", str(out)], capture_output=True, text=True,
                         timeout=120)
    assert run.returncode == 0, run.stderr
    k = int(np.count_nonzero(losing.lost >= 1))
    assert f"craft lost       mean {losing.lost.mean():.4g} a sample; {k} of 10 samples lost any" in run.stdout
    with open(out) as f:
        assert json.load(f)["lost"] == losing.lost.tolist()


def test_executor_rows_carry_the_losses(losing):
    with concurrent.futures.ThreadPoolExecutor(2) as pool:
        remote = swarmc.ensemble(grazing_obstacles(), executor=pool, chunk_size=3, threads=1, progress=False)
    assert same_bits(remote.lost, losing.lost)
