import math
import subprocess

import numpy as np
import pytest

import swarmc
from bad_inputs import BAD_INPUTS


def test_paper_scenario_matches_model():
    sc = swarmc.Scenario.paper()
    assert sc.count == 20
    assert len(sc.obstacles) == 3
    assert sc.potential == {"a": 1.0, "b": 0.0, "c": 0.0, "C_h": 1.0, "C_e": 1.5, "L_e": 1.5,
                            "r": 10.0, "mu": 0.1, "C_r": 2.0, "L_r": 1.0}
    # Launch: craft i at 4 (cos th_i e1 + sin th_i e2) with e1 = y, e2 = z for normal x.
    th = 2 * np.pi * np.arange(20) / 20
    expected = np.stack([np.zeros(20), 4 * np.cos(th), 4 * np.sin(th)], axis=1)
    np.testing.assert_allclose(sc.positions, expected, atol=1e-14)
    assert sc.constraints == {"min_separation": 1.0, "min_clearance": 0.0, "formation_tolerance": 0.5}
    assert "20 craft" in repr(sc)


def test_round_trips():
    sc = swarmc.Scenario.paper().replace(
        swarm={"positions": [[0, 0, 0], [1, 2, 3.5]]},
        simulation={"outputs": [0.0, 1.0, 2.5], "t_final": 2.5},
        obstacles=[{"position": [9.0, 9.0, 9.0], "velocity": [0.1, 0.0, 0.0]}],
    )
    assert swarmc.Scenario.from_toml(sc.to_toml()) == sc
    assert swarmc.Scenario.from_dict(sc.to_dict()) == sc
    assert sc.count == 2
    np.testing.assert_array_equal(sc.output_times, [0.0, 1.0, 2.5])


def test_keywords_and_defaults():
    sc = swarmc.Scenario(swarm={"count": 5, "radius": 0.25}, potential={"C_h": 2})
    assert sc.count == 5 and sc.obstacles == []
    assert sc.potential["C_h"] == 2.0
    assert sc.constraints["min_separation"] == 0.5  # twice the craft radius


def test_load_and_save(tmp_path):
    path = tmp_path / "s.toml"
    sc = swarmc.Scenario.paper().with_parameters({"C_h": 0.5})
    sc.save(path)
    assert swarmc.Scenario.load(path) == sc
    assert swarmc.Scenario.load(path).parameter("C_h") == 0.5


@pytest.mark.parametrize("text,fragment", BAD_INPUTS)
def test_bad_input_python(text, fragment):
    with pytest.raises((ValueError, TypeError)) as e:
        swarmc.Scenario.from_toml(text, source="bad.toml")
    assert fragment in str(e.value)


@pytest.mark.parametrize("text,fragment", BAD_INPUTS)
def test_bad_input_cli(tmp_path, text, fragment):
    path = tmp_path / "bad.toml"
    path.write_text(text)
    csv = tmp_path / "out.csv"
    p = subprocess.run(["swarmc_cli", "simulate", str(path), "--csv", str(csv)],
                       capture_output=True, text=True, timeout=60)
    assert p.returncode == 2
    assert p.stdout == ""
    lines = p.stderr.strip().splitlines()
    assert len(lines) == 1 and fragment in lines[0]
    assert not csv.exists()


def test_wrong_types_from_python():
    with pytest.raises(TypeError, match="potential.C_h"):
        swarmc.Scenario(potential={"C_h": "1"})
    with pytest.raises(TypeError, match="swarm.count"):
        swarmc.Scenario(swarm={"count": 3.0})
    with pytest.raises(ValueError, match="potential.C_h = nan"):
        swarmc.Scenario(potential={"C_h": math.nan})
    with pytest.raises(TypeError, match="unsupported type"):
        swarmc.Scenario(potential={"C_h": object()})
    with pytest.raises(ValueError, match="params.zeta"):
        swarmc.Scenario.paper().with_parameters({"zeta": 1.0})
    with pytest.raises(TypeError, match="params.C_h"):
        swarmc.Scenario.paper().with_parameters({"C_h": "x"})
    with pytest.raises(ValueError, match="cannot open"):
        swarmc.Scenario.load("/nonexistent/scenario.toml")
