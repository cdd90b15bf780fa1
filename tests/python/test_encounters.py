"""Encounters the integration must not step over, geometry that must not hang,
attraction between craft, and Ctrl-C during a simulation."""
import signal
import subprocess
import sys
import textwrap
import time

import pytest

import swarmc

PAPER = swarmc.Scenario.paper()


def falling_obstacle(speed, t_cross, y):
    """The paper scenario plus an obstacle falling along -z at `speed`, through
    z = 0 at time t_cross beside the swarm (x = t_cross, y off the axis)."""
    obstacles = PAPER.obstacles + [{"position": [t_cross, y, speed * t_cross], "velocity": [0.0, 0.0, -speed]}]
    return PAPER.replace(obstacles=obstacles)


@pytest.fixture(scope="module")
def paper_fuel():
    return swarmc.simulate(PAPER).total_fuel


@pytest.mark.parametrize("speed", [10.0, 100.0, 1000.0])
@pytest.mark.parametrize("t_cross", [10.0, 50.0])
def test_moving_obstacle_at_default_tolerances_matches_the_tight_reference(speed, t_cross, paper_fuel):
    # y = 11.5: the obstacle grazes the ring, so it both costs fuel and sets the clearance.
    scenario = falling_obstacle(speed, t_cross, 11.5)
    run = swarmc.simulate(scenario)
    reference = swarmc.simulate(scenario, rtol=1e-12)
    assert reference.total_fuel > 1.2 * paper_fuel  # the encounter matters
    # Measured over the six cases at the default rtol 1e-8: fuel within 2.9e-7 relative,
    # clearance within 6.4e-8 m and its time within 7.3e-9 s of rtol 1e-12's. The bounds are a
    # few times that, so that an encounter stepped over or tracked loosely fails them.
    assert run.total_fuel == pytest.approx(reference.total_fuel, rel=1e-6)
    # The clearance tracking sees the same encounter: the new obstacle, index 3.
    assert run.min_clearance_craft_obstacle[1] == 3 == reference.min_clearance_craft_obstacle[1]
    assert run.min_clearance == pytest.approx(reference.min_clearance, abs=3e-7)
    assert run.min_clearance_time == pytest.approx(reference.min_clearance_time, abs=3e-8)
    assert run.min_clearance_time == pytest.approx(t_cross, abs=0.5)  # where the obstacle crosses z = 0


@pytest.mark.parametrize("position, velocity", [
    ([30.0, 13.0, 9000.0], [0.0, 0.0, -300.0]),   # the reported reproducer
    ([50.0, 13.0, 15000.0], [0.0, 0.0, -300.0]),  # the same, late: was stepped over at default tolerances
    ([50.0, 13.0, 50000.0], [0.0, 0.0, -1000.0]),  # was stepped over even at rtol 1e-12
])
def test_a_fast_obstacle_is_not_stepped_over(position, velocity, paper_fuel):
    scenario = PAPER.replace(obstacles=PAPER.obstacles + [{"position": position, "velocity": velocity}])
    run = swarmc.simulate(scenario)
    reference = swarmc.simulate(scenario, rtol=1e-12)
    assert run.total_fuel > 1.05 * paper_fuel
    # Measured: within 2.3e-7 of rtol 1e-12's fuel at the default rtol 1e-8, and BDF at 1e-10
    # within 4.6e-9; a few times that (a stepped-over encounter costs over 5 %).
    assert run.total_fuel == pytest.approx(reference.total_fuel, rel=1e-6)
    assert swarmc.simulate(scenario, integrator="bdf", rtol=1e-10).total_fuel == pytest.approx(
        reference.total_fuel, rel=2e-8)


def test_a_moving_obstacle_that_never_comes_near_adds_no_step():
    # Far above and rising faster than any craft: no step is bounded, and its
    # term underflows to 0, so the run is the paper's bit for bit.
    scenario = PAPER.replace(obstacles=PAPER.obstacles + [{"position": [0.0, 0.0, 1e5], "velocity": [0.0, 0.0, 100.0]}])
    run, paper = swarmc.simulate(scenario), swarmc.simulate(PAPER)
    assert run.total_fuel == paper.total_fuel
    assert run.stats["steps"] == paper.stats["steps"]


def test_craft_far_apart_give_the_closest_pair():
    short = {"t_final": 1e-3, "outputs": 2}
    two = swarmc.Scenario(swarm={"positions": [[1e9, 0, 0], [0, 0, 0]]}, simulation=short)
    assert swarmc.simulate(two).min_separation == pytest.approx(1e9, rel=1e-9)
    # Enough craft for the cell list: a row 2 m apart and one far away.
    row = swarmc.Scenario(swarm={"positions": [[1e9, 0, 0]] + [[2.0 * i, 0, 0] for i in range(59)]}, simulation=short)
    assert swarmc.simulate(row).min_separation == pytest.approx(2.0, abs=0.01)


def test_craft_too_far_apart_for_squared_distances_return():
    # Used to hang in the closest-pair search at launch; now refused or failed, promptly.
    code = textwrap.dedent("""
        import swarmc
        try:  # refused by the coordinate bound (swarm.positions), or failing in CVODES: either way at once
            s = swarmc.Scenario(swarm={"positions": [[1e200, 0, 0], [0, 0, 0]]}, simulation={"t_final": 1.0})
            swarmc.simulate(s)
        except (ValueError, RuntimeError) as e:
            print("refused:", e)
        """)
    done = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=60)
    assert done.returncode == 0, done.stderr
    assert "refused:" in done.stdout


ATTRACTION = dict(swarm={"count": 100, "launch": {"radius": 20.0}}, potential={"r": 26.0, "C_r": -0.05},
                  simulation={"t_final": 10.0})


def test_attraction_between_craft_is_kept_by_the_cell_list():
    scenario = swarmc.Scenario(**ATTRACTION)
    cells = swarmc.simulate(scenario, pair_search="cells")
    all_pairs = swarmc.simulate(scenario, pair_search="all-pairs")
    assert cells.stats["pair_cutoff"] > 0 and cells.stats["pairs"] > 0
    # The dropped pairs move no craft by more than the pair tolerance (1e-13 m/s).
    assert cells.total_fuel == pytest.approx(all_pairs.total_fuel, rel=1e-9)
    assert cells.min_separation == pytest.approx(all_pairs.min_separation, rel=1e-9)


def test_no_interaction_between_craft_needs_no_pairs():
    scenario = swarmc.Scenario(**ATTRACTION).replace(potential={"C_r": 0.0})
    cells = swarmc.simulate(scenario, pair_search="cells")
    assert cells.stats["pair_cutoff"] == 0.0 and cells.stats["pairs"] == 0
    assert cells.total_fuel == pytest.approx(swarmc.simulate(scenario, pair_search="all-pairs").total_fuel, rel=1e-12)


def test_ctrl_c_interrupts_a_long_simulation():
    # C_h = 1e6 is stiff for Adams: about ten seconds of steps before "too much work".
    code = textwrap.dedent("""
        import swarmc
        print("ready", flush=True)
        swarmc.simulate(swarmc.Scenario.paper(), params={"C_h": 1e6})
        print("finished", flush=True)
        """)
    child = subprocess.Popen([sys.executable, "-c", code], stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    try:
        assert child.stdout.readline().strip() == "ready"
        time.sleep(1.0)
        sent = time.monotonic()
        child.send_signal(signal.SIGINT)
        out, err = child.communicate(timeout=30)
    finally:
        child.kill()
    assert time.monotonic() - sent < 2.0
    assert "KeyboardInterrupt" in err.splitlines()[-1]
    assert "finished" not in out
