"""The input limits through Python and the CLI: odd files, magnitudes, the
memory budget. Each is refused with one line naming the path or the key."""

import os
import subprocess

import pytest
import swarmc


def _cli(*args):
    return subprocess.run(["swarmc_cli", *args], capture_output=True, text=True, timeout=60)


def _odd_files(tmp_path):
    fifo = tmp_path / "fifo"
    os.mkfifo(fifo)
    return [("/dev/zero", "a character device"), (str(tmp_path), "a directory"), (str(fifo), "a FIFO")]


def test_odd_files_are_refused_in_python(tmp_path):
    for path, kind in _odd_files(tmp_path):
        with pytest.raises(ValueError, match=f"^{path}: not a scenario file: {kind}$"):
            swarmc.Scenario.load(path)


def test_odd_files_are_refused_by_the_cli(tmp_path):
    for path, kind in _odd_files(tmp_path):
        p = _cli("simulate", path)
        assert p.returncode == 2 and p.stdout == ""
        assert p.stderr.strip().splitlines() == [f"swarmc_cli: error: {path}: not a scenario file: {kind}"]


def test_oversized_and_nul_paths(tmp_path):
    big = tmp_path / "big.toml"
    with open(big, "wb") as f:
        f.truncate(256 * 2**20 + 1)  # sparse
    with pytest.raises(ValueError, match="the scenario file is 268435457 bytes"):
        swarmc.Scenario.load(big)
    assert _cli("simulate", str(big)).returncode == 2
    with pytest.raises(ValueError, match=r"paper\\0\.toml: the path contains a NUL character"):
        swarmc.Scenario.load("paper\0.toml")


@pytest.mark.parametrize("text,fragment", [
    ("[swarm]\npositions = [[1e200, 0.0, 0.0], [0.0, 0.0, 0.0]]\n", "swarm.positions[0] = [1e+200, 0.0, 0.0]"),
    ("[potential]\na = 1e160\n", "potential.a = 1e+160: must be at most 1e+06 in magnitude"),
    ("[simulation]\nt_final = 1e-300\n", "simulation.t_final = 1e-300: must be at least 1e-06"),
])
def test_magnitudes_are_refused_by_the_cli(tmp_path, text, fragment):
    path = tmp_path / "s.toml"
    path.write_text(text)
    p = _cli("simulate", str(path))
    assert p.returncode == 2 and fragment in p.stderr and len(p.stderr.strip().splitlines()) == 1


def test_magnitudes_are_refused_as_params():
    with pytest.raises(ValueError, match="params.a = 1e\\+160: a must be at most 1e\\+06 in magnitude"):
        swarmc.simulate(swarmc.Scenario.paper(), params={"a": 1e160})


def test_a_tiny_launch_normal_works():
    sc = swarmc.Scenario.from_toml("[swarm.launch]\nnormal = [1e-170, 0.0, 0.0]\n")
    assert (sc.positions == swarmc.Scenario.paper().positions).all()


def test_memory_budget_names_the_key(tmp_path):
    crowd = swarmc.Scenario.from_toml("[swarm]\ncount = 200000\n")
    with pytest.raises(ValueError, match="^swarm.count = 200000: needs about .* above the budget of 8.0 GiB per run$"):
        swarmc.simulate(crowd)
    with pytest.raises(ValueError, match="^outputs = 16000000 samples x 20 craft: needs about"):
        swarmc.simulate(swarmc.Scenario.paper(), outputs=16_000_000)
    path = tmp_path / "crowd.toml"
    path.write_text("[swarm]\ncount = 200000\n")
    p = _cli("simulate", str(path))
    assert p.returncode == 2 and p.stdout == ""
    assert p.stderr.startswith("swarmc_cli: error: swarm.count = 200000: needs about")
