import json
import math
import subprocess
import threading
import time

import numpy as np
import pytest

import swarmc
from numpy_baseline import NumpySwarm, simulate_numpy


@pytest.fixture(scope="module")
def paper_result():
    return swarmc.simulate(swarmc.Scenario.paper(), rtol=1e-8, atol=1e-10)


def busy_scenario():
    """Every term on: tilted axis, moving frame, a moving obstacle, mass != 1."""
    return swarmc.Scenario(
        swarm={"count": 6, "mass": 1.3, "launch": {"center": [0.5, 0, 0], "radius": 3.0, "normal": [1, 0.2, 0]}},
        potential={"a": 0.8, "b": 0.3, "c": -0.2, "C_h": 1.2, "C_e": 1.1, "L_e": 1.4, "r": 6.0},
        motion={"center": [0.0, 0.5, 0.0], "velocity": [0.9, 0.1, 0.0]},
        obstacles=[{"position": [8.0, 2.0, 1.0], "velocity": [-0.2, 0.0, 0.1]},
                   {"position": [14.0, -3.0, -2.0]}],
        simulation={"t_final": 25.0, "outputs": 251},
    )


def test_result_arrays(paper_result):
    r = paper_result
    assert r.t.shape == (601,)
    assert r.positions.shape == (601, 20, 3) and r.velocities.shape == (601, 20, 3)
    assert r.fuel.shape == (601, 20) and r.delta_v.shape == (601, 20)
    # Cumulative: samples are CVODES's interpolant of the quadrature, which may
    # dip between steps by the local error (rtol 1e-8 x a few J).
    assert np.all(np.diff(r.fuel, axis=0) >= -1e-7)
    assert r.total_fuel == pytest.approx(r.fuel[-1].sum(), rel=1e-12)
    assert r.total_work == r.total_fuel
    assert r.feasible and r.violation == 0.0
    assert r.min_separation <= np.min(
        [np.linalg.norm(r.positions[:, i] - r.positions[:, j], axis=1).min()
         for i in range(20) for j in range(i + 1, 20)]) + 1e-12
    assert set(r.stats) >= {"steps", "rhs_evals", "jac_evals", "error_test_failures", "convergence_failures"}
    assert "total_fuel=" in repr(r)


def test_work_identity(paper_result):
    """W_i = m * total variation of |v_i|^2 / 2, from dense samples."""
    sc = swarmc.Scenario.paper()
    r = swarmc.simulate(sc, rtol=1e-10, atol=1e-12, outputs=24001)
    e = 0.5 * np.sum(r.velocities ** 2, axis=2)
    tv = np.abs(np.diff(e, axis=0)).sum(axis=0)
    np.testing.assert_allclose(r.fuel_per_craft, tv, rtol=1e-6)


def test_agrees_with_independent_numpy_implementation():
    sc = busy_scenario()
    r = swarmc.simulate(sc, rtol=1e-11, atol=1e-13)
    work, sol = simulate_numpy(sc, rtol=1e-11, atol=1e-13, method="DOP853", t_eval=r.t)
    n = sc.count
    assert r.total_work == pytest.approx(work, rel=1e-7)
    np.testing.assert_allclose(r.positions.reshape(len(r.t), -1), sol.y[: 3 * n].T, atol=1e-6)
    np.testing.assert_allclose(r.delta_v[-1], sol.y[4 * n:, -1], rtol=1e-7)


def test_adams_iterations_converge_below_the_error_estimate():
    """Adams's fixed-point iterations stop at 0.02 of the local tolerance.
    With CVODES's default (0.1, made for Newton) the iteration error passed for
    truncation error: 596 steps at rtol 1e-6 instead of 391, for a fuel no
    closer to the converged value (3.3e-6 against 4.7e-6 now)."""
    sc = swarmc.Scenario.paper()
    converged = swarmc.simulate(sc, rtol=1e-12, atol=1e-14, outputs=2).total_fuel
    r = swarmc.simulate(sc, rtol=1e-6, atol=1e-8, integrator="adams")
    assert r.stats["steps"] < 480  # halfway between the two; the count varies by a few with rounding
    assert abs(r.total_fuel - converged) / converged < 2e-5  # 20 rtol: at rtol 1e-6 the fuel's error is a few rtol


def test_numpy_baseline_acceleration_by_complex_step():
    """The baseline's hand-derived acceleration against a complex-step derivative."""
    sc = busy_scenario()
    m = NumpySwarm(sc.to_dict())
    rng = np.random.default_rng(3)
    x, t = rng.normal(size=(6, 3)) * 5, 2.3
    v, a = m.velocity_and_acceleration(t, x)

    def field(xc, tc):  # the field on complex inputs, written from docs/model.md directly
        p, k = m.p, m.k
        y = xc - (m.c0 + m.u_c * tc)
        norm = lambda w: np.sqrt(np.sum(w * w, axis=-1))
        ry = norm(y)
        out = m.u_c + (2 * p["mu"] * p["C_e"] / p["L_e"] * (ry - p["r"]) * np.exp(-(ry - p["r"]) ** 2 / p["L_e"]) / ry)[:, None] * y
        sig = y @ k
        out = out - p["C_h"] * (sig / np.sqrt(sig ** 2 + 1))[:, None] * k
        yn = y - np.outer(y @ m.k_hat, m.k_hat)
        rn = norm(yn)
        out = out - p["C_h"] * ((rn - p["r"]) / np.sqrt((rn - p["r"]) ** 2 + 1) / rn)[:, None] * yn
        for i in range(len(xc)):
            for j in range(len(xc)):
                if i != j:
                    w = xc[i] - xc[j]
                    out[i] = out[i] + p["C_r"] / p["L_r"] * np.exp(-norm(w) / p["L_r"]) * w / norm(w)
            for o in range(len(m.oC)):
                w = xc[i] - (m.op[o] + m.ow[o] * tc)
                out[i] = out[i] + m.oC[o] / m.oL[o] * np.exp(-norm(w) / m.oL[o]) * w / norm(w)
        return out

    h = 1e-30
    a_cs = np.imag(field(x + 1j * h * v, t + 1j * h)) / h
    np.testing.assert_allclose(a, a_cs, rtol=1e-10, atol=1e-12)


def test_params_override_equals_changed_scenario():
    sc = swarmc.Scenario.paper().replace(simulation={"t_final": 10.0})
    a = swarmc.simulate(sc, params={"C_h": 0.5, "r": 8})
    b = swarmc.simulate(sc.replace(potential={"C_h": 0.5, "r": 8.0}))
    assert a.total_fuel == b.total_fuel
    assert a.total_fuel != swarmc.simulate(sc).total_fuel


def test_delta_v_metric_and_launch_from_rest():
    sc = swarmc.Scenario.paper().replace(simulation={"t_final": 5.0})
    r = swarmc.simulate(sc.replace(simulation={"fuel_metric": "delta_v"}, swarm={"mass": 2.0}))
    assert r.total_fuel == pytest.approx(2.0 * r.total_delta_v, rel=1e-14)
    base = swarmc.simulate(sc)
    rest = swarmc.simulate(sc.replace(simulation={"launch_from_rest": True}))
    speed2 = np.sum(base.velocities[0] ** 2, axis=1)
    np.testing.assert_allclose(rest.fuel_per_craft - base.fuel_per_craft, 0.5 * speed2, rtol=1e-10)


def test_simulate_rejects_bad_arguments():
    sc = swarmc.Scenario.paper()
    with pytest.raises(ValueError, match="rtol = -1.0"):
        swarmc.simulate(sc, rtol=-1.0)
    with pytest.raises(TypeError, match="atol"):
        swarmc.simulate(sc, atol="tight")
    with pytest.raises(ValueError, match="outputs"):
        swarmc.simulate(sc, outputs=[0.0, 100.0])
    with pytest.raises(ValueError, match="outputs"):
        swarmc.simulate(sc, outputs=[3.0, 1.0])
    with pytest.raises(ValueError, match="outputs = 1000000000"):
        swarmc.simulate(sc, outputs=10**9)
    with pytest.raises(ValueError, match='integrator = "rk4": expected "auto", "bdf" or "adams"'):
        swarmc.simulate(sc, integrator="rk4")
    with pytest.raises(ValueError, match="params.zeta"):
        swarmc.simulate(sc, params={"zeta": 1})
    with pytest.raises(ValueError, match="L_e = 0"):
        swarmc.simulate(sc, params={"L_e": 0})
    with pytest.raises(TypeError, match="scenario"):
        swarmc.simulate({"swarm": {}})
    with pytest.raises(RuntimeError, match="too much work"):
        swarmc.simulate(sc, max_steps=5)


def test_outputs_count_matches_scenario_outputs():
    sc = swarmc.Scenario.paper().replace(simulation={"t_final": 7.0, "outputs": 37})
    a, b = swarmc.simulate(sc), swarmc.simulate(sc, outputs=37)
    np.testing.assert_array_equal(a.t, b.t)
    np.testing.assert_array_equal(a.positions, b.positions)


def test_no_obstacles_one_craft_gives_inf():
    sc = swarmc.Scenario(swarm={"positions": [[0.0, 3.0, 0.0]]}, simulation={"t_final": 5.0})
    r = swarmc.simulate(sc)
    assert math.isinf(r.min_separation) and math.isinf(r.min_clearance)
    assert r.min_separation_pair is None
    s = r.summary()
    assert s["min_separation"] is None and s["min_clearance"] is None


def test_gil_released_while_integrating():
    # Five of these take ~0.15 s: time for the main thread to tick many times meanwhile.
    sc = swarmc.Scenario.paper().replace(simulation={"rtol": 1e-11, "atol": 1e-13, "t_final": 240.0, "outputs": 241})
    ticks = 0
    done = threading.Event()

    def work():
        for _ in range(5):
            swarmc.simulate(sc)
        done.set()

    th = threading.Thread(target=work)
    start = time.perf_counter()
    th.start()
    while not done.is_set():
        ticks += 1
        time.sleep(0.001)
    th.join()
    elapsed = time.perf_counter() - start
    # With the GIL held the main thread could not tick during the integration.
    assert elapsed > 0.02
    assert ticks >= 0.3 * elapsed / 0.0015


def test_cli_summary_and_csv(tmp_path):
    path = tmp_path / "s.toml"
    sc = swarmc.Scenario.paper().replace(simulation={"t_final": 10.0, "outputs": 11})
    sc.save(path)
    csv = tmp_path / "out.csv"
    p = subprocess.run(["swarmc_cli", "simulate", str(path), "--summary-json", "--csv", str(csv)],
                       capture_output=True, text=True, timeout=60, check=True)
    s = json.loads(p.stdout)
    r = swarmc.simulate(sc)
    assert s["total_fuel"] == r.total_fuel  # the same engine, bit for bit
    assert s["min_clearance"] == r.min_clearance
    assert np.array(s["final_positions"]).shape == (20, 3)
    assert len(s["fuel_per_craft"]) == 20 and len(s["delta_v_per_craft"]) == 20
    assert s["feasible"] is r.feasible
    rows = np.loadtxt(csv, delimiter=",", skiprows=1)
    assert rows.shape == (11 * 20, 10)
    np.testing.assert_allclose(rows[-20:, 2:5], r.final_positions, rtol=1e-12)
    np.testing.assert_allclose(rows[-20:, 8], r.fuel_per_craft, rtol=1e-12)


def test_cli_usage_errors(tmp_path):
    p = subprocess.run(["swarmc_cli", "simulate"], capture_output=True, text=True, timeout=30)
    assert p.returncode == 2 and len(p.stderr.strip().splitlines()) == 1
    p = subprocess.run(["swarmc_cli", "simulate", str(tmp_path / "missing.toml")],
                       capture_output=True, text=True, timeout=30)
    assert p.returncode == 2 and "cannot open" in p.stderr
    path = tmp_path / "s.toml"
    swarmc.Scenario.paper().save(path)
    p = subprocess.run(["swarmc_cli", "simulate", str(path), "--rtol", "-1"],
                       capture_output=True, text=True, timeout=30)
    assert p.returncode == 2 and "rtol" in p.stderr


def test_plots(paper_result, tmp_path):
    from matplotlib.figure import Figure
    from swarmc import plot

    for name in ["trajectories", "top_view", "side_view", "fuel", "overview"]:
        fig = getattr(plot, name)(paper_result)
        assert isinstance(fig, Figure)
        fig.savefig(tmp_path / f"{name}.png")
        assert (tmp_path / f"{name}.png").stat().st_size > 1000
    fig = plot.fuel(paper_result, craft=3)
    line = fig.axes[0].lines[0]
    np.testing.assert_array_equal(line.get_ydata(), paper_result.fuel[:, 3])
    with pytest.raises(ValueError, match="craft = 99"):
        plot.fuel(paper_result, craft=99)


def test_a_per_craft_delta_v_budget_is_a_constraint(tmp_path):
    sc = swarmc.Scenario.paper().replace(simulation={"t_final": 20.0, "outputs": 3},
                                         constraints={"formation_tolerance": 50.0})
    free = swarmc.simulate(sc)
    # The observable is the hungriest craft's delta-v, the largest entry of the per-craft series at t_final.
    assert free.max_craft_delta_v == free.delta_v_per_craft.max() == free.delta_v[-1].max()
    assert free.feasible and "max_craft_delta_v" not in sc.to_toml()  # no budget unless one is set
    budget = free.max_craft_delta_v - 0.125
    tight = swarmc.simulate(sc.replace(constraints={"max_craft_delta_v": budget}))
    assert not tight.feasible and tight.violation == pytest.approx(0.125, abs=1e-12)
    assert tight.total_fuel == free.total_fuel  # a constraint changes the verdict, not the flight
    loose = sc.replace(constraints={"max_craft_delta_v": free.max_craft_delta_v + 1.0})
    assert swarmc.simulate(loose).feasible
    path = tmp_path / "budget.toml"
    loose.save(path)
    p = subprocess.run(["swarmc_cli", "simulate", str(path), "--summary-json"], capture_output=True, text=True,
                       timeout=60)
    assert json.loads(p.stdout)["max_craft_delta_v"] == free.max_craft_delta_v
    with pytest.raises(ValueError, match="constraints.max_craft_delta_v = -1.0: must not be negative"):
        sc.replace(constraints={"max_craft_delta_v": -1.0})
