"""The interactive viewer (swarmc.viewer): swarmc.view's figure content, and its
written page in a real headless Chromium (Debian's `chromium`, driven by playwright; software
WebGL through SwiftShader): it loads without console errors, its WebGL canvas has drawn,
moving the slider changes the rendered frame, hovering shows a craft's data. Each browser
check is also run on a broken page, where it must fail."""

import io
import os
import re
import shutil
import time

import numpy as np
import pytest

import swarmc
from swarmc.viewer import MAX_FRAMES, MAX_TRACE_POINTS

import shared_scenarios


def field(count=50, velocity="[0.0, 0.0, 0.0]"):
    return shared_scenarios.field(count, velocity, outputs=41)


def losing():
    return shared_scenarios.obstacle_case()


def trace(fig, prefix):
    found = [d for d in fig.data if d.name.startswith(prefix) and d.meta != "legend entry"]
    assert len(found) == 1, [d.name for d in fig.data]
    return found[0]


def arr(v):
    return np.asarray(v, dtype=float)


@pytest.fixture(scope="module")
def paper():
    return swarmc.simulate(swarmc.Scenario.paper())


# --- the figure ------------------------------------------------------------------------------


def test_paper_figure_traces_frames_and_slider(paper):
    fig = swarmc.view(paper)
    names = [d.name for d in fig.data]
    assert names == ["trajectories (20 craft)", "craft at the slider's time", "formation target (ring, r = 10 m)",
                     "obstacles (3)", "trajectories (20 craft)"]
    assert [d.type for d in fig.data] == ["scatter3d", "scatter3d", "scatter3d", "mesh3d", "scatter3d"]
    assert [d.showlegend for d in fig.data] == [False, True, True, True, True]
    assert fig.data[-1].meta == "legend entry" and len(fig.data[-1].x) == 1  # the trajectories' legend line
    # 601 samples: MAX_FRAMES frames, one slider step each, first and last sample included
    assert len(fig.frames) == MAX_FRAMES == len(fig.layout.sliders[0].steps)
    assert [s.args[0][0] for s in fig.layout.sliders[0].steps] == [f.name for f in fig.frames]
    assert fig.layout.sliders[0].steps[0].label == "0" and fig.layout.sliders[0].steps[-1].label == "60"
    assert [b.label for b in fig.layout.updatemenus[0].buttons] == ["Play", "Pause"]
    # each frame moves the craft (trace 1) to the output sample's positions, and the ring with c(t)
    assert all(list(f.traces) == [1, 2] for f in fig.frames)
    k = 300  # frame 50 of 0..100 over samples 0..600, named by its sample
    assert fig.frames[50].name == "300"
    np.testing.assert_allclose(arr(fig.frames[50].data[0].x), paper.positions[k, :, 0], rtol=1e-6, atol=1e-5)
    np.testing.assert_allclose(arr(fig.frames[50].data[0].customdata)[:, 2], paper.fuel[k], rtol=1e-6)
    assert "numbered from 0" in fig.layout.title.text and "34.29 J" in fig.layout.title.text


def test_hover_holds_craft_index_time_and_fuel(paper):
    fig = swarmc.view(paper)
    traj = trace(fig, "trajectories")
    assert "craft %{customdata[0]}" in traj.hovertemplate and "fuel so far %{customdata[2]" in traj.hovertemplate
    assert "t = %{customdata[1]" in traj.hovertemplate and " J" in traj.hovertemplate
    data, x = arr(traj.customdata), arr(traj.x)
    # craft 7's samples: its index, the output times and its cumulative fuel
    rows = data[:, 0] == 7
    np.testing.assert_allclose(data[rows, 1], paper.t, atol=1e-4)
    np.testing.assert_allclose(data[rows, 2], paper.fuel[:, 7], rtol=1e-6)
    np.testing.assert_allclose(x[rows], paper.positions[:, 7, 0], rtol=1e-6, atol=1e-5)
    assert np.isnan(x).sum() == 19  # a gap between consecutive craft
    craft = trace(fig, "craft at")
    assert "craft %{customdata[0]}" in craft.hovertemplate and "fuel so far" in craft.hovertemplate


def test_a_50_particle_field_gives_50_markers_and_moving_ones_move():
    still = swarmc.simulate(field(50))
    fig = swarmc.view(still)
    p = trace(fig, "particles")
    assert p.name == "particles (50 of 1 field)" and len(p.x) == 50 and p.mode == "markers"
    from swarmc.plot_scene import particles

    drawn = particles(still)
    np.testing.assert_allclose(np.column_stack([arr(p.x), arr(p.y), arr(p.z)]), drawn.centres, atol=1e-5)
    np.testing.assert_allclose(arr(p.customdata)[:, 1], drawn.radii, rtol=1e-6)
    index = [d.name for d in fig.data].index(p.name)
    assert all(index not in f.traces for f in fig.frames)  # static: not in the frames

    moving = swarmc.simulate(field(50, "[-0.5, 0.0, 0.0]"))
    fig = swarmc.view(moving)
    p = trace(fig, "particles")
    assert p.name == "particles (50 of 1 field, moving)" and len(p.x) == 50
    index = [d.name for d in fig.data].index(p.name)
    frames = [f for f in fig.frames]
    assert all(index in f.traces for f in frames)
    at = [arr(f.data[list(f.traces).index(index)].x) for f in frames]
    times = moving.t  # 41 samples: a frame each
    assert len(frames) == 41
    np.testing.assert_allclose(at[-1], particles(moving).centres[:, 0], atol=1e-4)
    np.testing.assert_allclose(at[-1] - at[0], -0.5 * (times[-1] - times[0]), atol=1e-4)


def test_moving_obstacles_move_along_their_paths_and_many_become_markers():
    sc = swarmc.Scenario.paper().replace(
        obstacles=[{"position": [20.0, 0.0, 12.0], "velocity": [0.0, 0.0, -0.4], "C": 10.0, "L": 2.0,
                    "radius": 1.5}],
        simulation={"t_final": 20.0, "outputs": 21})
    r = swarmc.simulate(sc)
    fig = swarmc.view(r)
    ob = trace(fig, "obstacles (1, moving)")
    assert ob.type == "mesh3d"
    path = trace(fig, "obstacle paths, t = 0 to 20 s")
    np.testing.assert_allclose(arr(path.z)[:2], [12.0, 4.0])
    index = [d.name for d in fig.data].index(ob.name)
    first, last = (f.data[list(f.traces).index(index)] for f in (fig.frames[0], fig.frames[-1]))
    np.testing.assert_allclose(arr(last.z) - arr(first.z), -0.4 * 20.0, atol=1e-4)  # the sphere moved down
    np.testing.assert_allclose(arr(last.x), arr(first.x), atol=1e-5)
    many = swarmc.simulate(field(70).expand())  # 70 explicit obstacles: markers, not spheres
    ob = trace(swarmc.view(many), "obstacles (70)")
    assert ob.type == "scatter3d" and ob.mode == "markers" and len(ob.x) == 70


def test_losses_are_marked_and_lost_craft_leave():
    r = swarmc.simulate(losing())
    assert len(r.lost) == 2
    fig = swarmc.view(r)
    lost = trace(fig, "lost (2)")
    np.testing.assert_allclose(np.column_stack([lost.x, lost.y, lost.z]), [l.position for l in r.lost])
    np.testing.assert_allclose(arr(lost.customdata)[:, :2], [[l.craft, l.time] for l in r.lost])
    assert "lost at t = %{customdata[1]" in lost.hovertemplate
    last = arr(fig.frames[-1].data[0].x)
    assert np.isnan(last[[l.craft for l in r.lost]]).all() and not np.isnan(last[2])
    assert "2 lost" in fig.layout.title.text


def test_formation_target_ring_moves_with_the_frame_and_sphere():
    r = swarmc.simulate(swarmc.Scenario.paper(), outputs=61)
    fig = swarmc.view(r)
    target = trace(fig, "formation target (ring")
    index = [d.name for d in fig.data].index(target.name)
    for f in (fig.frames[0], fig.frames[-1]):
        t = r.t[int(f.name)]
        d = f.data[list(f.traces).index(index)]
        y = np.column_stack([d.x, d.y, d.z]).astype(float) - [t, 0, 0]  # c(t) = u_c t, u_c = (1, 0, 0)
        np.testing.assert_allclose(y[:, 0], 0, atol=1e-5)  # in the plane normal to k = (1, 0, 0)
        np.testing.assert_allclose(np.linalg.norm(y, axis=1), 10, rtol=1e-6)
    sphere = swarmc.simulate(swarmc.Scenario(swarm={"count": 4}, potential={"a": 0, "b": 0, "c": 0, "r": 6},
                                             motion={"velocity": [0.0, 0.0, 0.0]},
                                             simulation={"t_final": 5.0, "outputs": 6}))
    target = trace(swarmc.view(sphere), "formation target (sphere, r = 6 m)")
    pts = np.column_stack([target.x, target.y, target.z]).astype(float)
    pts = pts[~np.isnan(pts[:, 0])]
    np.testing.assert_allclose(np.linalg.norm(pts, axis=1), 6, rtol=1e-6)


def test_large_swarms_are_decimated():
    sc = swarmc.Scenario.scaled(100).replace(simulation={"t_final": 20.0, "outputs": 2001})
    r = swarmc.simulate(sc)
    fig = swarmc.view(r)
    traj = trace(fig, "trajectories (100 craft, 999 of 2001 samples)")
    assert len(traj.x) <= MAX_TRACE_POINTS
    rows = arr(traj.customdata)[:, 0] == 99
    assert arr(traj.customdata)[rows, 1][-1] == pytest.approx(20.0)  # the last sample kept
    assert len(fig.frames) <= MAX_FRAMES


def test_optimize_result_before_and_after_side_by_side():
    sc = swarmc.Scenario(swarm={"count": 5}, simulation={"t_final": 10.0, "outputs": 21})
    opt = swarmc.optimize(sc, "ga", seed=1, max_evaluations=24, progress=False)
    fig = swarmc.view(opt)
    before = [d for d in fig.data if d.name.startswith("before: ")]
    after = [d for d in fig.data if d.name.startswith("after: ")]
    assert len(before) == len(after) == 4  # trajectories, craft, target, the trajectories' legend entry
    assert {d.scene for d in before} == {"scene"} and {d.scene for d in after} == {"scene2"}
    # each side's craft and moving ring: traces 1, 2 (before) and 5, 6 (after)
    assert len(fig.frames) == 21 and all(list(f.traces) == [1, 2, 5, 6] for f in fig.frames)
    np.testing.assert_allclose(arr(fig.frames[-1].data[2].x), opt.result.positions[-1, :, 0], rtol=1e-6,
                               atol=1e-5)
    assert "less fuel" in fig.layout.title.text


def test_ensemble_overlays_sampled_flights():
    sc = swarmc.Scenario(swarm={"count": 4}, simulation={"t_final": 10.0, "outputs": 11},
                         obstacles=[{"position": [5.0, 0.0, 3.0], "C": 2.0, "L": 1.0, "radius": 0.5}],
                         uncertainty={"samples": 8, "launch_position": 0.05, "obstacle_position": 0.2})
    e = swarmc.ensemble(sc, progress=False)
    fig = swarmc.view(e, samples=3)
    samples = [d for d in fig.data if d.name.startswith("sampled flights (3 of 8)")]
    assert len(samples) == 3 and [d.showlegend for d in samples] == [True, False, False]
    assert trace(fig, "trajectories").name == "trajectories (4 craft)"


def test_bad_input_names_the_argument(paper, tmp_path):
    with pytest.raises(TypeError, match="result = 42"):
        swarmc.view(42)
    with pytest.raises(TypeError, match="result = "):
        swarmc.write_view({"t": [0]}, tmp_path / "x.html")
    failed = swarmc.simulate_many(swarmc.Scenario.paper(), params=[{}], max_steps=3)[0]
    assert failed.failed
    with pytest.raises(ValueError, match="result = FailedSimulation.*no flight to show"):
        swarmc.view(failed)
    with pytest.raises(TypeError, match="path = 3"):
        swarmc.write_view(paper, 3)
    with pytest.raises(ValueError, match="path = .*does not exist"):
        swarmc.write_view(paper, tmp_path / "no" / "such" / "x.html")
    with pytest.raises(ValueError, match="path = .*file name"):
        swarmc.write_view(paper, tmp_path)
    assert os.listdir(tmp_path) == []  # nothing written, not even half
    kept = tmp_path / "kept.html"
    kept.write_text("the earlier page")
    with pytest.raises(TypeError, match="result = "):
        swarmc.write_view(None, kept)
    assert kept.read_text() == "the earlier page" and os.listdir(tmp_path) == ["kept.html"]


def test_write_view_is_whole_or_absent(paper, tmp_path):
    path = tmp_path / "flight.html"
    assert swarmc.write_view(paper, path) == str(path)
    assert os.listdir(tmp_path) == ["flight.html"]  # no temporary file left
    text = path.read_text()
    assert text.startswith("<!doctype html>") and text.rstrip().endswith("</html>")
    assert "https://cdn" not in text.split("<script", 2)[1][:200]  # plotly.js inline, not fetched
    # a read-only folder: refused before anything is written
    if os.geteuid() != 0:
        ro = tmp_path / "ro"
        ro.mkdir()
        ro.chmod(0o555)
        with pytest.raises(ValueError, match="not writable"):
            swarmc.write_view(paper, ro / "x.html")
        assert os.listdir(ro) == []


# --- in the browser ----------------------------------------------------------------------------

CHROMIUM = shutil.which("chromium") or shutil.which("chromium-browser")
SWIFTSHADER = ["--use-gl=angle", "--use-angle=swiftshader", "--enable-unsafe-swiftshader", "--ignore-gpu-blocklist"]
VIEWPORT = {"width": 1200, "height": 800}
DRAWN = ("() => { const g = document.querySelector('.js-plotly-plot');"
         " return !!(g && g._fullLayout && document.querySelector('.gl-container canvas')); }")


@pytest.fixture(scope="module")
def browser():
    if CHROMIUM is None:
        pytest.skip("no chromium on PATH (scripts/setup.sh installs Debian's chromium)")
    # with a chromium there, playwright (the test extra) must be too: no skip
    from playwright.sync_api import sync_playwright

    with sync_playwright() as p:
        b = p.chromium.launch(executable_path=CHROMIUM, args=SWIFTSHADER)
        yield b
        b.close()


class Page:
    """A written page open in the browser, with its console's errors and the load time."""

    def __init__(self, browser, path, timeout=30_000):
        self.page = browser.new_page(viewport=VIEWPORT)
        self.errors = []
        # errors, and plotly.js's own warnings ("WARN: ..." through console.trace/warn)
        self.page.on("console", lambda m: (m.type == "error" or m.text.startswith("WARN:"))
                     and self.errors.append(m.text))
        self.page.on("pageerror", lambda e: self.errors.append(str(e)))
        start = time.perf_counter()
        self.page.goto(f"file://{os.path.abspath(path)}", wait_until="load")
        try:
            self.page.wait_for_function(DRAWN, timeout=timeout)
            self.drawn = True
        except Exception:  # playwright's TimeoutError: the check below reports it
            self.drawn = False
        self.load_seconds = time.perf_counter() - start
        self.page.wait_for_timeout(300)

    def shot(self) -> np.ndarray:
        from PIL import Image

        return np.asarray(Image.open(io.BytesIO(self.page.screenshot())).convert("RGB"), dtype=np.int16)

    def scene_box(self):
        """The 3-D scene's canvas region (x0, y0, x1, y1) in the screenshot, or None."""
        box = self.page.evaluate("(() => { const c = document.querySelector('.gl-container canvas');"
                                 " if (!c) return null; const r = c.getBoundingClientRect();"
                                 " return [r.left, r.top, r.right, r.bottom]; })()")
        return None if box is None else [int(round(v)) for v in box]

    def close(self):
        self.page.close()


def assert_no_console_errors(p: Page):
    assert p.drawn, "the plot never drew (no plotly graph with a WebGL canvas)"
    assert p.errors == [], p.errors


def drawn_pixels(p: Page, image=None) -> int:
    """Pixels of the scene's canvas that are neither the scene's background nor white."""
    box = p.scene_box()
    if box is None:
        return 0
    image = p.shot() if image is None else image
    x0, y0, x1, y1 = box
    region = image[max(y0, 0):y1, max(x0, 0):x1].reshape(-1, 3)
    background = np.array([229, 236, 246])  # plotly's scene background (#E5ECF6)
    far = (np.abs(region - background).sum(1) > 60) & (np.abs(region - 255).sum(1) > 60)
    return int(far.sum())


def assert_canvas_drawn(p: Page):
    assert drawn_pixels(p) > 2000, "the WebGL canvas shows nothing but the background"


def move_slider(p: Page, fraction: float) -> float:
    """Click the slider's rail at `fraction` of its length, as a user would; returns the
    seconds until the frame was redrawn."""
    rail = p.page.query_selector(".slider-rail-rect")
    assert rail is not None, "no slider on the page"
    b = rail.bounding_box()
    p.page.evaluate("() => { window.__animated = false; const gd = document.querySelector('.js-plotly-plot');"
                    " if (!gd.__watched) { gd.on('plotly_animated', () => { window.__animated = true; });"
                    " gd.__watched = true; } }")
    start = time.perf_counter()
    p.page.mouse.click(b["x"] + fraction * b["width"], b["y"] + b["height"] / 2)
    try:  # plotly's event once the frame is drawn, then two animation frames for the screen
        p.page.wait_for_function("() => window.__animated", timeout=5_000)
    except Exception:  # playwright's TimeoutError: no frame drawn; the screenshots tell
        pass
    p.page.evaluate("() => new Promise(r => requestAnimationFrame(() => requestAnimationFrame(r)))")
    return time.perf_counter() - start


def assert_slider_changes_frame(p: Page) -> float:
    before = p.shot()
    seconds = move_slider(p, 0.75)
    after = p.shot()
    active = p.page.evaluate("document.querySelector('.js-plotly-plot')._fullLayout.sliders[0].active")
    assert active > 0, "the slider did not move"
    x0, y0, x1, y1 = p.scene_box()
    changed = (np.abs(before[y0:y1, x0:x1] - after[y0:y1, x0:x1]).sum(2) > 30).sum()
    assert changed > 50, f"moving the slider changed {changed} pixels of the scene"
    return seconds


def hover_text(p: Page, attempts=20) -> str:
    """Move the mouse over drawn pixels of the scene (trajectories) until a hover label shows;
    its text, or '' when none did."""
    box = p.scene_box()
    if box is None:
        return ""
    image = p.shot()
    x0, y0, x1, y1 = box
    region = image[y0:y1, x0:x1]
    background = np.array([229, 236, 246])
    far = (np.abs(region - background).sum(2) > 150) & (np.abs(region - 255).sum(2) > 150)
    ys, xs = np.nonzero(far)
    if len(xs) == 0:
        return ""
    for i in np.random.default_rng(1).permutation(len(xs))[:attempts]:
        p.page.mouse.move(x0 + int(xs[i]), y0 + int(ys[i]))
        try:
            # 3-D scenes draw their hover label in an svg of their own, not the .hoverlayer
            p.page.wait_for_selector(".hovertext", timeout=500)
        except Exception:
            continue
        # its lines as the label shows them (svg tspans)
        text = p.page.evaluate("Array.from(document.querySelectorAll('.hovertext tspan.line, .hovertext text.name'))"
                               ".map(t => t.textContent).join('\\n')")
        if text.strip():
            return text
    return ""


def assert_hover_shows_craft(p: Page, unit="J"):
    text = hover_text(p)
    assert re.search(r"craft \d+", text), f"no craft's data on hover: {text!r}"
    assert "t = " in text and re.search(r"fuel so far [\d.e+-]+ " + unit, text), text
    return text


@pytest.fixture(scope="module")
def paper_page(browser, paper, tmp_path_factory):
    path = tmp_path_factory.mktemp("view") / "paper.html"
    swarmc.write_view(paper, path)
    page = Page(browser, path)
    yield page, path
    page.close()


def test_browser_page_loads_without_console_errors_and_draws(paper_page):
    page, path = paper_page
    assert_no_console_errors(page)
    assert_canvas_drawn(page)
    size = os.path.getsize(path)
    assert size < 20e6
    print(f"\npaper page: {size / 1e6:.1f} MB, loaded and drawn in {page.load_seconds:.1f} s")


def test_browser_slider_changes_the_rendered_frame(paper_page):
    page, _ = paper_page
    seconds = assert_slider_changes_frame(page)
    print(f"\nslider step redrawn in {seconds:.2f} s")
    assert page.errors == []


def test_browser_hover_shows_a_craft(paper_page):
    text = assert_hover_shows_craft(paper_page[0])
    print(f"\nhover: {text!r}")


def test_browser_losses_and_moving_particles_load_clean(browser, tmp_path):
    """The other traces' kinds in the browser: loss markers, lost craft leaving (NaN), a moving
    field's particles in the frames, the explicit obstacles' mesh."""
    sc = losing().replace(obstacle_fields=field(50, "[-0.5, 0.0, 0.0]").obstacle_fields)
    r = swarmc.simulate(sc)
    assert r.lost
    path = swarmc.write_view(r, tmp_path / "losses.html")
    p = Page(browser, path)
    assert_no_console_errors(p)
    assert_canvas_drawn(p)
    move_slider(p, 0.9)
    assert p.errors == []
    p.close()


def test_browser_before_and_after_page_loads_clean(browser, tmp_path):
    """An optimisation's page: two WebGL scenes, one slider moving both."""
    sc = swarmc.Scenario(swarm={"count": 5}, simulation={"t_final": 10.0, "outputs": 21})
    opt = swarmc.optimize(sc, "ga", seed=1, max_evaluations=24, progress=False)
    p = Page(browser, swarmc.write_view(opt, tmp_path / "opt.html"))
    assert_no_console_errors(p)
    scenes = p.page.evaluate("document.querySelector('.js-plotly-plot')._fullLayout._subplots.gl3d")
    assert scenes == ["scene", "scene2"]
    assert_canvas_drawn(p)
    assert_slider_changes_frame(p)
    assert p.errors == []
    p.close()


def test_browser_checks_fail_on_broken_pages(browser, paper, tmp_path):
    """Each browser check, on a page broken in the way it looks for, must fail."""
    good = tmp_path / "good.html"
    swarmc.write_view(swarmc.simulate(swarmc.Scenario.paper(), outputs=31), good)
    text = good.read_text()
    # 1. without plotly.js: console errors, nothing drawn, no slider, no hover
    head, rest = text.split("<script>/**", 1)
    without = tmp_path / "without-plotly.html"
    without.write_text(head + rest.split("</script>", 1)[1])
    assert "Plotly.newPlot" in without.read_text() and len(without.read_text()) < 1e6
    p = Page(browser, without, timeout=3000)
    with pytest.raises(AssertionError):
        assert_no_console_errors(p)
    assert p.errors and "Plotly" in " ".join(p.errors)
    with pytest.raises(AssertionError):
        assert_canvas_drawn(p)
    with pytest.raises(AssertionError):
        assert_slider_changes_frame(p)
    p.close()
    # 2. frames gone (the slider's steps point at nothing): the frame does not change
    fig = swarmc.view(swarmc.simulate(swarmc.Scenario.paper(), outputs=31))
    fig.frames = []
    frameless = tmp_path / "frameless.html"
    fig.write_html(frameless, include_plotlyjs=True, auto_play=False)
    p = Page(browser, frameless)
    assert_canvas_drawn(p)
    with pytest.raises(AssertionError, match="changed"):
        assert_slider_changes_frame(p)
    # 3. hover switched off: no craft's data
    fig.update_layout(hovermode=False, scene_hovermode=False)
    hoverless = tmp_path / "hoverless.html"
    fig.write_html(hoverless, include_plotlyjs=True, auto_play=False)
    p.close()
    p = Page(browser, hoverless)
    with pytest.raises(AssertionError, match="no craft's data"):
        assert_hover_shows_craft(p)
    p.close()
