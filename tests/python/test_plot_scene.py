"""Figures show what was simulated (swarmc.plot_scene): an obstacle field's
particles at their radius where the figure ends, culled to the plotted region;
a distinct colour a craft, numbered as in the results."""

import numpy as np
import pytest
from matplotlib.collections import PatchCollection
from matplotlib.colors import to_rgba

import swarmc
from swarmc import plot

import shared_scenarios

def field(count=50, box_min="[4.0, -12.0, -12.0]", box_max="[24.0, 12.0, 12.0]", velocity="[0.0, 0.0, 0.0]"):
    """50 particles across the swarm's path (shared_scenarios.py), 41 output samples."""
    return shared_scenarios.field(count, velocity, outputs=41, box_min=box_min, box_max=box_max)


@pytest.fixture(scope="module")
def flight():
    return swarmc.simulate(field())


def drawn_particles(ax):
    """The particles' circles of a 2-D view: (centres (k, 2), radii (k,))."""
    (collection,) = [c for c in ax.collections if isinstance(c, PatchCollection)]
    paths = collection.get_paths()
    # A Circle's path is the unit circle's Bezier curves scaled and moved: its vertices span the
    # circle's bounding box exactly (the extreme points are vertices, every control point inside).
    lo = np.array([p.vertices.min(0) for p in paths])
    hi = np.array([p.vertices.max(0) for p in paths])
    centres, radii = (lo + hi) / 2, (hi - lo)[:, 0] / 2
    return centres, radii


def particles_of(result):
    """The field's particles where the flight ends, independently of the figures: expand() and p0 + w t_end."""
    drawn = result.scenario.expand().obstacles
    p0 = np.array([o["position"] for o in drawn])
    w = np.array([o["velocity"] for o in drawn])
    return p0 + w * result.t[-1], np.array([o["radius"] for o in drawn])


def in_view(centres, radii, result, axes):
    """Particles reaching into the craft's extent on `axes`, padded by 5 % of the larger span (the figures' rule)."""
    pts = result.positions[..., axes].reshape(-1, len(axes))
    lo, hi = pts.min(0), pts.max(0)
    pad = (hi - lo).max() * 0.05
    keep = np.ones(len(radii), bool)
    for k, axis in enumerate(axes):
        keep &= (centres[:, axis] + radii >= lo[k] - pad) & (centres[:, axis] - radii <= hi[k] + pad)
    return keep


@pytest.mark.parametrize("view, axes", [("top_view", (0, 1)), ("side_view", (0, 2))])
def test_a_plane_draws_each_particle_in_view_at_its_radius(flight, view, axes):
    fig = getattr(plot, view)(flight)
    centres, radii = drawn_particles(fig.axes[0])
    expected_c, expected_r = particles_of(flight)
    keep = in_view(expected_c, expected_r, flight, axes)
    assert 0 < keep.sum() < 50  # the box reaches beyond the swarm: some are culled
    assert len(radii) == keep.sum()
    # In draw order, each at its centre and radius (the circle's polygon, to 1e-9 m).
    np.testing.assert_allclose(centres, expected_c[keep][:, list(axes)], atol=1e-9)
    np.testing.assert_allclose(radii, expected_r[keep], rtol=1e-9)
    labels = [t.get_text() for t in fig.axes[0].get_legend().get_texts()]
    assert f"particles (50 of 1 field, {keep.sum()} in view)" in labels


def test_a_field_inside_the_view_is_drawn_whole_and_a_moving_one_where_it_ends():
    moving = swarmc.simulate(field(12, "[6.0, -6.0, -3.0]", "[14.0, 6.0, 3.0]", "[0.2, 0.0, 0.0]"))
    centres, radii = drawn_particles(plot.top_view(moving).axes[0])
    expected_c, expected_r = particles_of(moving)
    assert len(radii) == 12
    np.testing.assert_allclose(centres, expected_c[:, :2], atol=1e-9)  # moved by w t_end = 4 m in x
    start = np.array([o["position"][0] for o in moving.scenario.expand().obstacles])
    assert expected_c[:, 0] - start == pytest.approx(np.full(12, 4.0))
    labels = [t.get_text() for t in plot.top_view(moving).axes[0].get_legend().get_texts()]
    assert "particles (12 of 1 field) at t = 20 s" in labels


def test_the_3d_view_draws_the_particles_in_view(flight):
    fig = plot.trajectories(flight)
    expected_c, expected_r = particles_of(flight)
    keep = in_view(expected_c, expected_r, flight, (0, 1, 2))
    # A sphere a particle (a Poly3DCollection each), up to MAX_PARTICLE_SPHERES.
    spheres = [c for c in fig.axes[0].collections if type(c).__name__ == "Poly3DCollection"]
    assert len(spheres) == keep.sum() > 0
    labels = [t.get_text() for t in fig.axes[0].get_legend().get_texts()]
    assert f"particles (50 of 1 field, {keep.sum()} in view)" in labels


def test_a_scenario_without_fields_draws_no_particles():
    result = swarmc.simulate(swarmc.Scenario.paper(), outputs=31)
    ax = plot.top_view(result).axes[0]
    assert not [c for c in ax.collections if isinstance(c, PatchCollection)]
    assert not any("particles" in t.get_text() for t in ax.get_legend().get_texts())


@pytest.mark.parametrize("count", [5, 20])
def test_every_craft_has_a_colour_of_its_own_numbered_from_zero(count):
    sc = swarmc.Scenario.paper().replace(swarm={"count": count})
    result = swarmc.simulate(sc, outputs=31)
    fig = plot.top_view(result)
    lines = [ln for ln in fig.axes[0].get_lines() if len(ln.get_xdata()) == len(result.t)]
    assert len(lines) == count
    colors = {to_rgba(ln.get_color()) for ln in lines}
    assert len(colors) == count
    labels = [t.get_text() for t in fig.axes[0].get_legend().get_texts()]
    assert f"trajectory (a colour a craft, 0 to {count - 1})" in labels
    bars = [ax for ax in fig.axes if ax.get_ylabel() == "craft (numbered from 0)"]
    assert len(bars) == (count > 10)  # the default cycle's ten colours, then a colormap with its bar


# --- ensembles and robust comparisons -----------------------------------------------------------

# A few of 40 samples violate (1-2 per constraint): P(violation) of a few per cent.
DISPERSED = dict(samples=40, seed=5, launch_position=0.06, obstacle_position=0.5)


@pytest.fixture(scope="module")
def ensembles():
    sc = swarmc.Scenario.paper().replace(uncertainty=DISPERSED)
    return {label: swarmc.ensemble(sc, params=params, threads=2, progress=False)
            for label, params in (("initial set", None), ("C_h = 0.5", {"C_h": 0.5}))}


def bar_heights(ax):
    return np.array([p.get_height() for p in ax.patches])


def test_robust_comparison_takes_ensembles_their_dicts_and_validations_alike(ensembles):
    e = ensembles["initial set"]
    validation = {"fuel": e.fuel, "mean": e.mean, "alpha": 0.9, "quantile": e.quantile(0.9), "samples": e.samples,
                  "violations": e.violations, "violating": round(e.p_violation * e.samples)}
    figures = [plot.robust_comparison({"a": e}), plot.robust_comparison({"a": e.to_dict()}),
               plot.robust_comparison({"a": validation})]
    heights = [bar_heights(f.axes[1]) for f in figures]
    for h in heights[1:]:
        np.testing.assert_array_equal(h, heights[0])
    # The bars are the Wilson centres of each constraint's count, then of any violation.
    counts = list(e.violations.values()) + [round(e.p_violation * e.samples)]
    expected = [swarmc._core.wilson_interval(int(k), e.samples)[0] for k in counts]
    np.testing.assert_allclose(heights[0], expected, rtol=1e-12)
    with pytest.raises(TypeError, match="'a' = list: expected an EnsembleResult"):
        plot.robust_comparison({"a": [1, 2]})


def test_p_violation_has_its_own_scale(ensembles):
    fig = plot.robust_comparison(ensembles)
    e = list(ensembles.values())
    uppers = [swarmc._core.wilson_interval(int(k), x.samples)[2]
              for x in e for k in list(x.violations.values()) + [round(x.p_violation * x.samples)]]
    lo, hi = fig.axes[1].get_ylim()
    assert 0 < max(uppers) < 0.5  # small probabilities: on [0, 1] their bars would be invisible
    assert lo == 0 and max(uppers) <= hi == pytest.approx(1.15 * max(uppers))
    lo, hi = plot.ensemble(e[0]).axes[1].get_xlim()
    assert max(uppers[:len(uppers) // 2]) <= hi <= 1.0


# --- the formation target -------------------------------------------------------------------------

def target_lines(ax):
    return [ln for ln in ax.get_lines() if ln.get_linestyle() == "-." and len(ln.get_xdata()) > 100]


@pytest.mark.parametrize("potential", [{"a": 1.0, "b": 0.0, "c": 0.0}, {"a": 1.0, "b": 2.0, "c": -1.0},
                                       {"a": 0.0, "b": 0.0, "c": 0.0}])
def test_the_formation_target_is_drawn_where_the_flight_ends(potential):
    sc = swarmc.Scenario.paper().replace(potential=potential, simulation={"t_final": 10.0})
    result = swarmc.simulate(sc, outputs=11)
    centre = np.array(sc.motion["center"]) + np.array(sc.motion["velocity"]) * 10.0
    k = np.array([potential[x] for x in "abc"])
    fig = plot.trajectories(result)
    (line,) = target_lines(fig.axes[0]) if k.any() else target_lines(fig.axes[0])[:1]
    xyz = np.array(line.get_data_3d()).T
    # On the target set: distance r from the leader, and for a ring in the plane normal to k.
    np.testing.assert_allclose(np.linalg.norm(xyz - centre, axis=1), sc.potential["r"], rtol=1e-12)
    if k.any():
        np.testing.assert_allclose((xyz - centre) @ (k / np.linalg.norm(k)), 0.0, atol=1e-12)
    assert len(target_lines(fig.axes[0])) == (1 if k.any() else 3)  # a sphere: its three great circles
    top = plot.top_view(result).axes[0]
    assert target_lines(top) and any(t.get_text().startswith("formation target") for t in top.get_legend().get_texts())


def test_the_convergence_plot_holds_a_high_generation_mean_at_its_top():
    res = swarmc.optimize(swarmc.Scenario.paper(), "paper-ga", seed=3, progress=False, max_evaluations=60)
    ax = plot.convergence(res).axes[0]
    top = 1.6 * res.initial.total_fuel
    means = res.history_array("mean")
    faint = [ln for ln in ax.get_lines() if ln.get_alpha() == 0.3][0].get_ydata()
    np.testing.assert_array_equal(faint, np.minimum(means, top))
    assert ax.get_ylim()[1] >= top and faint.max() <= ax.get_ylim()[1]
    labels = [t.get_text() for t in ax.get_legend().get_texts()]
    assert any(t.startswith("generation mean") for t in labels)
    assert (means > top).any() == any("held at" in t for t in labels)


def test_ensemble_trajectories_draw_each_sample_s_obstacles_and_the_target(ensembles):
    e = ensembles["initial set"]
    fig = plot.ensemble_trajectories(e, k=3, threads=2)
    ax = fig.axes[0]
    spheres = [c for c in ax.collections if type(c).__name__ == "Poly3DCollection"]
    assert len(spheres) == 3 * len(e.nominal.obstacles)  # a sphere an obstacle of each sample
    assert target_lines(ax)


# --- files for a report -----------------------------------------------------------------------------

def test_save_writes_a_300_dpi_png_and_a_pdf_beside_it(tmp_path, flight):
    from PIL import Image

    fig = plot.top_view(flight)
    written = plot.save(fig, tmp_path / "top.png")
    assert written == [str(tmp_path / "top.png"), str(tmp_path / "top.pdf")]
    with Image.open(written[0]) as im:
        assert im.info["dpi"] == pytest.approx((300, 300), abs=0.01)
        # Cropped to what is drawn: at most the figure's size at 300 dpi.
        assert im.size[0] <= fig.get_figwidth() * 300 + 1
    assert (tmp_path / "top.pdf").read_bytes().startswith(b"%PDF")
    assert sorted(p.name for p in tmp_path.iterdir()) == ["top.pdf", "top.png"]
    for bad, message in ((tmp_path / "top.jpg", "expected a .png"), (tmp_path / "no" / "top.png", "no such directory")):
        with pytest.raises(ValueError, match=message):
            plot.save(fig, bad)
    with pytest.raises(TypeError, match="expected a matplotlib Figure"):
        plot.save("not a figure", tmp_path / "x.png")
