"""A craft that starts inside an obstacle (its sphere and the obstacle's
overlap at t = 0) is refused when the scenario is validated, naming the craft,
the obstacle and the clearance, in Python and on the command line: no flight
starts inside a body, and under collisions model "lose" the craft would be
lost at t = 0 with a clearance of 0, so that max_lost = 1 made the scenario
feasible. A craft that only touches it is flown, and lost at t = 0."""

import re
import subprocess

import pytest

import swarmc

# Craft 0 at (0, 4, 0) of radius 0.5; the obstacle of radius 1.5 at 1.2 m: clearance 1.2 - 1.5 - 0.5 = -0.8 m.
INSIDE = {"position": [0.0, 5.2, 0.0], "C": 1.0, "L": 1.0, "radius": 1.5}
WHY = "obstacles[3].position = [0.0, 5.2, 0.0]: craft 0 starts inside the obstacle (clearance -0.8 m at t = 0)"


def paper_with(obstacle, **tables):
    return swarmc.Scenario.paper().replace(obstacles=swarmc.Scenario.paper().obstacles + [obstacle], **tables)


@pytest.mark.parametrize("model", ["none", "lose"])
def test_python_refuses_a_craft_inside_an_obstacle(model):
    with pytest.raises(ValueError, match="^" + re.escape(WHY)):
        paper_with(INSIDE, collisions={"model": model}, constraints={"max_lost": 1})


def test_the_cli_refuses_it_in_one_line_with_exit_2(tmp_path):
    text = swarmc.Scenario.paper().to_toml() + "\n[[obstacles]]\nposition = [0.0, 5.2, 0.0]\nC = 1.0\nL = 1.0\n" \
        "radius = 1.5\n\n[collisions]\nmodel = \"lose\"\n"
    path = tmp_path / "inside.toml"
    path.write_text(text)
    for command in (["simulate", str(path)], ["optimize", str(path), "--max-evaluations", "32"]):
        p = subprocess.run(["swarmc_cli", *command], capture_output=True, text=True, timeout=60)
        assert p.returncode == 2 and p.stdout == ""
        assert p.stderr.splitlines() == [f"swarmc_cli: error: {WHY}"]


def test_a_craft_that_touches_an_obstacle_is_flown_and_lost_at_t_0():
    # An obstacle of radius 0.25 at 0.75 m from craft 0: a clearance of 0 exactly, the true value.
    sc = paper_with({**INSIDE, "position": [0.0, 4.75, 0.0], "radius": 0.25}, collisions={"model": "lose"},
                    constraints={"max_lost": 1}, simulation={"t_final": 1.0})
    r = swarmc.simulate(sc)
    assert [(loss.craft, loss.time) for loss in r.lost] == [(0, 0.0)]
    assert r.min_clearance == 0.0
