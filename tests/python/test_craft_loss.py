"""Collisions model "lose" (docs/model.md#model-collisions): loss times against an
independent event-driven reference (numpy field + scipy solve_ivp events),
the work identity and fuel convergence with losses, thread independence,
the optimisers, and what the results and the CLI show."""

import json
import subprocess

import numpy as np
import pytest
from scipy.integrate import solve_ivp

import swarmc

import shared_scenarios
from numpy_baseline import NumpySwarm


obstacle_case = shared_scenarios.obstacle_case


def head_on():
    """Two craft drawn head-on into each other (sphere formation, no travel, weak repulsion)."""
    return swarmc.Scenario(
        swarm={"positions": [[3.0, 0.0, 0.0], [-3.0, 0.0, 0.0]], "radius": 0.5},
        potential={"a": 0.0, "b": 0.0, "c": 0.0, "r": 0.1, "C_r": 0.01},
        motion={"velocity": [0.0, 0.0, 0.0]},
        simulation={"t_final": 20.0, "outputs": 21},
        collisions={"model": "lose"},
    )


def reference_losses(sc, rtol=1e-12, atol=1e-12):
    """Event-driven reference: solve_ivp (DOP853) over the craft still flying,
    one terminal event per craft pair and craft-obstacle pair; at an event the
    craft in contact leave and the integration restarts over the others.
    Returns [(craft, time, cause, other)] and each craft's work at t_final."""
    d = sc.to_dict()
    rho = d["swarm"]["radius"]
    obstacles = d.get("obstacles", [])
    t, t_final = 0.0, d["simulation"]["t_final"]
    x = np.asarray(sc.positions, float)
    alive = list(range(len(x)))
    work = np.zeros(len(x))
    losses = []
    model = NumpySwarm(d)

    def gaps(tt, xs):
        out = []
        for a in range(len(xs)):
            for b in range(a + 1, len(xs)):
                out.append(("craft", a, b, np.linalg.norm(xs[a] - xs[b]) - 2 * rho))
            for m, o in enumerate(obstacles):
                p = np.asarray(o["position"]) + np.asarray(o["velocity"]) * tt
                out.append(("obstacle", a, m, np.linalg.norm(xs[a] - p) - o["radius"] - rho))
        return out

    while alive and t < t_final:
        n = len(alive)
        kinds = gaps(t, x)

        def event(k):
            def g(tt, z, *_):
                return gaps(tt, z[:3 * n].reshape(n, 3))[k][3]
            g.terminal, g.direction = True, -1
            return g

        z0 = np.concatenate([x.ravel(), work[alive], np.zeros(n)])
        sol = solve_ivp(model.rhs, (t, t_final), z0, method="DOP853", rtol=rtol, atol=atol, args=(n,),
                        events=[event(k) for k in range(len(kinds))])
        z = sol.y[:, -1]
        t = sol.t[-1]
        x = z[:3 * n].reshape(n, 3)
        work[alive] = z[3 * n:4 * n]
        hit = [k for k, te in enumerate(sol.t_events) if len(te)]
        if not hit:
            break
        gone = {}
        for k in hit:
            cause, a, b, _ = kinds[k]
            gone.setdefault(a, (cause, alive[b] if cause == "craft" else b))
            if cause == "craft":
                gone.setdefault(b, (cause, alive[a]))
        for a in sorted(gone):
            losses.append((alive[a], t, *gone[a]))
        keep = [a for a in range(n) if a not in gone]
        x = x[keep]
        alive = [alive[a] for a in keep]
    return losses, work


# Loss times against the reference, both integrated at rtol 1e-12 (losses at 3 to 10 s): measured
# agreement 2.9e-13 to 6.8e-13 s (the obstacle case, with and without the index), 2.7e-14 s head-on.
# The bounds are about 3x and 7x that; the engine at rtol 1e-8 is 5e-9 s off, which 1e-6 let pass.
LOSS_TIME_TOL = 2e-12
HEAD_ON_TIME_TOL = 2e-13


def test_loss_times_match_an_event_driven_reference():
    sc = obstacle_case()
    r = swarmc.simulate(sc, rtol=1e-12, atol=1e-13)
    ref, ref_work = reference_losses(sc)
    assert len(ref) == 2 and len(r.lost) == len(ref)
    for loss, (craft, time, cause, other) in zip(r.lost, ref):
        assert (loss.craft, loss.cause, loss.other) == (craft, cause, other)
        assert loss.time == pytest.approx(time, rel=0, abs=LOSS_TIME_TOL)
    # The fuel of every craft, the lost one's frozen at its loss.
    assert r.fuel_per_craft == pytest.approx(ref_work, rel=1e-8)
    assert r.survivors == 3 - len(ref)
    assert not r.feasible and r.violation >= len(ref)


def test_losses_through_the_obstacle_index_match_the_reference():
    """The contacts' root function and dip check through the index: the case's
    two obstacles plus a field of 400 particles far off (their terms below
    1e-30), so the index has many obstacles to leave out and the losses are
    still the reference's."""
    sc = obstacle_case()
    far = sc.replace(obstacle_fields=[{"count": 400, "box_min": [100.0, 60.0, 60.0], "box_max": [140.0, 100.0, 100.0],
                                       "radius_min": 0.05, "radius_max": 1.0, "q": 3.0, "C": 2.0, "L": 1.0,
                                       "seed": 3}])
    r = swarmc.simulate(far, rtol=1e-12, atol=1e-13, obstacle_search="cells")
    assert r.stats["obstacle_search"] == "cells"
    ref, ref_work = reference_losses(sc)
    assert len(r.lost) == len(ref) == 2
    for loss, (craft, time, cause, other) in zip(r.lost, ref):
        assert (loss.craft, loss.cause, loss.other) == (craft, cause, other)
        assert loss.time == pytest.approx(time, rel=0, abs=LOSS_TIME_TOL)
    assert r.fuel_per_craft == pytest.approx(ref_work, rel=1e-8)


def test_head_on_craft_are_lost_together_against_the_reference():
    sc = head_on()
    r = swarmc.simulate(sc, rtol=1e-12, atol=1e-13)
    ref, _ = reference_losses(sc)
    assert [(l.craft, l.cause, l.other) for l in r.lost] == [(0, "craft", 1), (1, "craft", 0)]
    assert r.lost[0].time == r.lost[1].time == pytest.approx(ref[0][1], rel=0, abs=HEAD_ON_TIME_TOL)
    assert r.survivors == 0 and r.formation_error == 0.0
    np.testing.assert_allclose(np.abs(r.lost[0].position), [0.5, 0.0, 0.0], atol=1e-9)


def test_work_identity_per_craft_with_losses():
    """W_i = m * total variation of |v_i|^2 / 2, the lost craft's up to its loss."""
    sc = obstacle_case()
    first = swarmc.simulate(sc, rtol=1e-10, atol=1e-12)
    assert first.lost
    lost_at = first.loss_times()
    grid = np.linspace(0.0, sc.t_final, 8001)
    # A sample just before each loss: a lost craft's velocity is 0 from its loss on.
    times = np.unique(np.concatenate([grid, lost_at[np.isfinite(lost_at)] - 1e-9]))
    r = swarmc.simulate(sc, rtol=1e-10, atol=1e-12, outputs=times)
    assert [l.time for l in r.lost] == [l.time for l in first.lost]
    speed2 = np.sum(r.velocities ** 2, axis=2) / 2
    for i in range(r.positions.shape[1]):
        flying = r.t < lost_at[i]
        tv = np.sum(np.abs(np.diff(speed2[flying, i])))
        # Sampled every 2.5 ms, the variation misses O(dt^2) at each turn of |v|: 5e-8 here.
        assert r.work[-1, i] == pytest.approx(sc.mass * tv, rel=1e-6)
        assert np.all(r.velocities[~flying, i] == 0.0)
        assert np.all(r.work[~flying, i] == r.fuel_per_craft[i])


def test_fuel_and_loss_times_converge_as_rtol_tightens():
    sc = obstacle_case()
    runs = [swarmc.simulate(sc, rtol=rtol, atol=rtol * 1e-2) for rtol in (1e-6, 1e-8, 1e-10, 1e-12)]
    best = runs[-1]
    fuel_err = [abs(r.total_fuel - best.total_fuel) for r in runs[:-1]]
    time_err = [abs(r.lost[0].time - best.lost[0].time) for r in runs[:-1]]
    assert all(len(r.lost) == len(best.lost) for r in runs)
    assert fuel_err[0] > fuel_err[1] > fuel_err[2] and time_err[0] > time_err[1] > time_err[2]
    assert fuel_err[2] < 1e-9 * best.total_fuel and time_err[2] < 1e-8


def test_losses_identical_at_one_and_two_threads():
    cases = [obstacle_case(), head_on(), obstacle_case()]
    params = [{"C_h": 1.0}, {"C_h": 1.0}, {"C_h": 0.7}]
    one = swarmc.simulate_many(cases, params=params, threads=1)
    two = swarmc.simulate_many(cases, params=params, threads=2)
    for a, b in zip(one, two):
        assert a.total_fuel.hex() == b.total_fuel.hex()
        assert [(l.craft, l.time.hex(), l.cause, l.other) for l in a.lost] == \
               [(l.craft, l.time.hex(), l.cause, l.other) for l in b.lost]


def test_a_candidate_that_loses_craft_is_infeasible_never_a_crash():
    sc = obstacle_case().replace(optimizer={"bounds": {"C_h": [0.5, 1.5], "r": [5.0, 15.0]}})
    o = swarmc.optimize(sc, "ga", seed=1, progress=False, max_evaluations=48, threads=2)
    assert o.nfail == 0 and 0 < o.nfev <= 48
    lossy = swarmc.simulate(sc)
    assert lossy.lost and lossy.violation >= len(lossy.lost) and not lossy.feasible
    assert lossy.margins["max_lost"] == -len(lossy.lost)
    if o.feasible:
        assert not o.result.lost


def test_results_show_the_losses(tmp_path):
    sc = obstacle_case()
    r = swarmc.simulate(sc)
    loss = r.lost[0]
    assert isinstance(loss, swarmc.Loss) and loss.cause == "obstacle" and loss.other == 0
    assert "Loss(craft=0" in repr(loss) and "lost=" in repr(r)
    s = r.summary()
    assert s["collision_model"] == "lose" and s["survivors"] == r.survivors
    assert s["lost"][0] == loss.to_dict()
    # Saved and pickled results keep them.
    r.save(tmp_path / "r.npz")
    back = swarmc.SimulationResult.load(tmp_path / "r.npz")
    assert back.lost[0].to_dict() == loss.to_dict() and back.survivors == r.survivors
    import pickle
    assert pickle.loads(pickle.dumps(r)).lost[0].to_dict() == loss.to_dict()
    # The CSV: a column `lost`, 1 from the loss on; the same from a loaded result.
    r.write_csv(tmp_path / "a.csv")
    back.write_csv(tmp_path / "b.csv")
    text = (tmp_path / "a.csv").read_text()
    assert text.splitlines()[0] == "t,craft,x,y,z,vx,vy,vz,fuel,delta_v,lost"
    assert text == (tmp_path / "b.csv").read_text()
    rows = np.loadtxt(tmp_path / "a.csv", delimiter=",", skiprows=1)
    mine = rows[rows[:, 1] == loss.craft]
    np.testing.assert_array_equal(mine[:, 10], (mine[:, 0] >= loss.time).astype(float))
    # Model "none": no column, no losses.
    plain = swarmc.simulate(sc.replace(collisions={"model": "none"}))
    assert plain.lost == [] and plain.survivors == 3 and plain.collision_model == "none"


def test_cli_prints_and_writes_the_losses(tmp_path):
    path = tmp_path / "s.toml"
    obstacle_case().save(path)
    p = subprocess.run(["swarmc_cli", "simulate", str(path)], capture_output=True, text=True)
    assert p.returncode == 0, p.stderr
    assert "lost: craft 0 at t = " in p.stdout and "(obstacle 0)" in p.stdout
    p = subprocess.run(["swarmc_cli", "simulate", str(path), "--summary-json"], capture_output=True, text=True)
    s = json.loads(p.stdout)
    assert s["lost"][0]["craft"] == 0 and s["lost"][0]["cause"] == "obstacle" and s["survivors"] == 1


def test_plots_mark_each_loss():
    from swarmc import plot
    r = swarmc.simulate(obstacle_case())
    for view in (plot.trajectories, plot.top_view, plot.side_view):
        fig = view(r)
        labels = [t.get_text() for ax in fig.axes for leg in [ax.get_legend()] if leg for t in leg.get_texts()]
        labels += [t.get_text() for leg in fig.legends for t in leg.get_texts()]
        assert any("lost" in label for label in labels), view.__name__
