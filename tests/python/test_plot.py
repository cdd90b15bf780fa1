import matplotlib
import numpy as np
import pytest
from matplotlib.figure import Figure
from PIL import Image

import swarmc
from swarmc import plot

VIEWS = ("trajectories", "top_view", "side_view", "fuel", "overview")
MOVING = {"position": [40.0, -25.0, 0.0], "velocity": [0.0, 1.0, 0.0], "C": 10.0, "L": 2.0, "radius": 2.0}


@pytest.fixture(scope="module")
def paper():
    return swarmc.simulate(swarmc.Scenario.paper(), outputs=121)


@pytest.fixture(scope="module")
def moving():
    sc = swarmc.Scenario.paper()
    return swarmc.simulate(sc.replace(obstacles=sc.obstacles + [MOVING]), outputs=121)


@pytest.fixture(scope="module")
def optimized():
    return swarmc.optimize(swarmc.Scenario.paper(), "ga", seed=1, progress=False, max_evaluations=48)


def _lines(fig):
    for ax in fig.axes:
        for line in ax.lines:
            data = line.get_data_3d() if hasattr(line, "get_data_3d") else line.get_data()
            yield ax, np.asarray(data, dtype=float)


@pytest.mark.parametrize("name", VIEWS)
@pytest.mark.parametrize("which", ["paper", "moving"])
def test_every_view_returns_a_figure_with_the_fuel_unit(name, which, request):
    result = request.getfixturevalue(which)
    fig = getattr(plot, name)(result)
    assert isinstance(fig, Figure)
    titles = [ax.get_title() for ax in fig.axes] + [fig.get_suptitle()]
    assert any(" J" in t for t in titles), titles
    fig.savefig(__import__("io").BytesIO(), format="png", dpi=40)  # lays out and draws without error


@pytest.mark.parametrize("name", ["trajectories", "top_view", "side_view", "overview"])
def test_the_moving_obstacle_is_drawn_along_its_path(name, moving):
    p0, w = np.array(MOVING["position"]), np.array(MOVING["velocity"])
    path = p0 + np.outer(moving.t, w)
    fig = getattr(plot, name)(moving)
    found = []
    for ax, data in _lines(fig):
        if data.shape[1] != len(moving.t):
            continue
        if data.shape[0] == 3 and np.allclose(data.T, path):
            found.append(ax)
        elif data.shape[0] == 2:
            for i, j in ((0, 1), (0, 2)):
                if np.allclose(data.T, path[:, [i, j]]):
                    found.append(ax)
    assert len(found) == (2 if name == "overview" else 1)
    # And the legend names it (in the figure's legend for the composite figure).
    legends = [ax.get_legend() for ax in fig.axes if ax.get_legend()] + list(fig.legends)
    texts = [t.get_text() for lg in legends for t in lg.get_texts()]
    assert any("obstacle path" in t for t in texts)
    assert any(t.startswith("launch") for t in texts) and any(t.startswith("final") for t in texts)


def test_time_markers_every_five_seconds(paper):
    fig = plot.top_view(paper)
    ax = fig.axes[0]
    marks = ax.collections[0].get_offsets()
    times = np.arange(5.0, 60.0 + 1e-9, 5.0)
    assert len(marks) == len(times) * paper.scenario.count
    # Interpolated between output samples: at t = 5 s exactly on the sample there.
    k = int(np.argmin(abs(paper.t - 5.0)))
    np.testing.assert_allclose(marks[: paper.scenario.count], paper.positions[k][:, :2], atol=1e-12)


def test_delta_v_metric_titles_in_kg_m_per_s():
    sc = swarmc.Scenario.paper().replace(simulation={"fuel_metric": "delta_v"})
    r = swarmc.simulate(sc, outputs=61)
    assert "kg m/s" in plot.trajectories(r).axes[0].get_title()
    assert "kg m/s" in plot.fuel(r).axes[0].get_title()


def test_comparison_shares_equal_axes_and_shows_the_parameters(optimized):
    fig = plot.comparison(optimized)
    before, after = fig.axes[0], fig.axes[1]
    assert before.get_shared_x_axes().joined(before, after)
    assert before.get_shared_y_axes().joined(before, after)
    assert before.get_xlim() == after.get_xlim() and before.get_ylim() == after.get_ylim()
    assert before.get_aspect() == after.get_aspect() == 1.0
    assert " J" in before.get_title() and " J" in after.get_title()
    box = "\n".join(t.get_text() for ax in fig.axes for t in ax.texts)
    for name in optimized.x:
        assert name in box
    assert isinstance(plot.convergence(optimized), Figure)


def test_animate_writes_one_frame_per_output_sample(tmp_path, moving):
    short = swarmc.simulate(moving.scenario, outputs=13)
    path = plot.animate(short, tmp_path / "flight.gif", fps=5)
    assert path.endswith(".gif")
    with Image.open(path) as im:
        assert im.n_frames == 13


def mp4_frames(path) -> int:
    """The frames ffmpeg decodes from the movie (imageio-ffmpeg's own binary)."""
    import imageio_ffmpeg

    return imageio_ffmpeg.count_frames_and_secs(path)[0]


def test_animate_with_a_given_frame_count(tmp_path, paper):
    # MP4 without a system ffmpeg: the encoder of the imageio-ffmpeg wheel.
    path = plot.animate(paper, tmp_path / "flight.mp4", frames=7, progress=False)
    assert path == str(tmp_path / "flight.mp4") and mp4_frames(path) == 7
    assert sorted(p.name for p in tmp_path.iterdir()) == ["flight.mp4"]  # no partial file left


def test_animate_subsamples_long_flights_by_default(tmp_path, paper, monkeypatch):
    from swarmc import plot_animation

    assert len(paper.t) > 12
    monkeypatch.setattr(plot_animation, "MAX_DEFAULT_FRAMES", 12)  # the default cap, small for the test's sake
    assert mp4_frames(plot.animate(paper, tmp_path / "flight.mp4", progress=False)) == 12


def test_animate_shows_a_progress_bar_on_request(tmp_path, paper, capsys):
    plot.animate(paper, tmp_path / "flight.gif", frames=3, progress=True)
    assert "3/3" in capsys.readouterr().err


@pytest.mark.parametrize("kwargs, message", [
    (dict(path="flight.avi"), "expected a .mp4 or .gif file"),
    (dict(fps=0), "fps = 0"),
    (dict(dpi=1.5), "dpi = 1.5"),
    (dict(path="no/such/dir/flight.mp4"), "no such directory"),
])
def test_animate_bad_arguments_name_themselves(tmp_path, paper, kwargs, message):
    path = kwargs.pop("path", "flight.mp4")
    with pytest.raises(ValueError, match=message):
        plot.animate(paper, tmp_path / path, frames=2, **kwargs)
    assert list(tmp_path.iterdir()) == []


def test_a_movie_that_fails_midway_leaves_no_file(tmp_path, paper, monkeypatch):
    from matplotlib.animation import FFMpegWriter

    grab, seen = FFMpegWriter.grab_frame, []

    def failing(self, **kw):  # the encoder fails at the third frame, its partial file written by then
        seen.extend(p.name for p in tmp_path.iterdir())
        if len(seen) >= 3:
            raise OSError("the disk filled up")
        return grab(self, **kw)

    monkeypatch.setattr(FFMpegWriter, "grab_frame", failing)
    with pytest.raises(OSError, match="the disk filled up"):
        plot.animate(paper, tmp_path / "flight.mp4", frames=5, progress=False)
    assert any(".partial" in name for name in seen)  # it existed, beside the target
    assert list(tmp_path.iterdir()) == []  # and is gone, with no flight.mp4


def test_animate_bad_frames(tmp_path, paper):
    with pytest.raises(ValueError, match="frames = 0"):
        plot.animate(paper, tmp_path / "x.gif", frames=0)


def test_time_markers_are_interpolated_between_output_samples():
    r = swarmc.simulate(swarmc.Scenario.paper(), outputs=8)  # a sample every 60/7 s: the markers fall between
    times = np.arange(5.0, 60.0 + 1e-9, 5.0)
    assert np.min(np.abs(times[:-1, None] - r.t[None, :])) > 0.5  # only t = 60 s is on a sample
    # An independent linear interpolation of every craft's coordinates, (T, N, 3) as the markers are laid out.
    expected = np.stack([np.stack([np.interp(times, r.t, r.positions[:, c, k]) for k in range(3)], axis=-1)
                         for c in range(r.scenario.count)], axis=1)
    top = plot.top_view(r).axes[0].collections[0].get_offsets()
    np.testing.assert_allclose(top, expected[..., :2].reshape(-1, 2), rtol=0, atol=1e-9)
    side = plot.side_view(r).axes[0].collections[0].get_offsets()
    np.testing.assert_allclose(side, expected[..., [0, 2]].reshape(-1, 2), rtol=0, atol=1e-9)


@pytest.mark.parametrize("name", ["top_view", "side_view", "overview"])
@pytest.mark.parametrize("which", ["paper", "moving"])
def test_obstacles_are_drawn_at_their_radius_where_they_end(name, which, request):
    """Each obstacle a filled circle of its radius at its last position (a moving one also a
    dotted one where it started), in each plane the figure shows."""
    result = request.getfixturevalue(which)
    fig = getattr(plot, name)(result)
    planes = {"top_view": [(0, 1)], "side_view": [(0, 2)], "overview": [(0, 1), (0, 2)]}[name]
    t_end = result.t[-1]
    for ax, (i, j) in zip(fig.axes, planes):
        filled = sorted((tuple(np.round(c.center, 9)), c.radius) for c in ax.patches if c.get_fill())
        at_end = [np.asarray(o["position"]) + t_end * np.asarray(o["velocity"]) for o in result.scenario.obstacles]
        assert filled == sorted((tuple(np.round(p[[i, j]], 9)), o["radius"])
                                for o, p in zip(result.scenario.obstacles, at_end))
        starts = sorted((tuple(np.round(c.center, 9)), c.radius) for c in ax.patches if not c.get_fill())
        assert starts == ([(tuple(np.round(np.array(MOVING["position"])[[i, j]], 9)), MOVING["radius"])]
                          if which == "moving" else [])
