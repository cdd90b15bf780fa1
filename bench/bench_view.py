"""The interactive viewer's page: its size, the time to build and write it,
the time headless Chromium takes to load and draw it, and to redraw one slider step.

    python3 bench/bench_view.py [--big-craft 1000] [--particles 10000] [--outputs 21] [--t-final 4]
                                [--moving 0.05] [--steps 5] [--out out/bench_view]

Two pages: the paper scenario (swarmc.Scenario.paper(), 601 samples) and
Scenario.scaled(--big-craft) among a field of --particles particles (box x in
[8, 80], y and z across the launch circle plus 30 m, radii 0.05-1 m, n(R) ~ R^-3,
velocities N(0, --moving^2) on each axis so the particles move with the frames),
a short horizon and few outputs. The browser is Debian's chromium driven by
playwright, software WebGL (SwiftShader), a 1200 x 800 viewport, the same
flags as tests/python/test_view.py; "load" is from navigation to the plot's
WebGL canvas being there (plotly.js parsed, the figure drawn), "slider step" from
a click on the slider's rail to two animation frames after the redraw
(median of --steps clicks). A first row, "baseline", is plotly's own page of one
3-D point (plotly.js inline, no frames): what parsing plotly.js and starting
software WebGL cost on this machine, whatever the figure. The machine may be
shared: the timings are wall times.
"""

import argparse
import json
import os
import shutil
import statistics
import sys
import time

import swarmc

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(HERE, "..", "tests", "python"))

FIELD = """
[[obstacle_fields]]
count = {count}
box_min = [8.0, {lo}, {lo}]
box_max = [80.0, {hi}, {hi}]
radius_min = 0.05
radius_max = 1.0
q = 3.0
C = 2.0
L = 1.0
velocity = [0.0, 0.0, 0.0]
velocity_sigma = {sigma}
seed = 1
"""


def big_scenario(craft, particles, t_final, outputs, sigma):
    base = swarmc.Scenario.scaled(craft)
    half = float(abs(base.positions[:, 1:]).max()) + 30.0
    fields = swarmc.Scenario.from_toml(FIELD.format(count=particles, lo=-half, hi=half, sigma=sigma)).obstacle_fields
    return base.replace(obstacle_fields=fields, simulation={"t_final": t_final, "outputs": outputs})


def measure_page(browser, path, steps):
    from test_view import Page, move_slider, assert_canvas_drawn

    page = Page(browser, path, timeout=120_000)
    assert page.drawn and page.errors == [], page.errors
    assert_canvas_drawn(page)
    times = [move_slider(page, f) for f in [0.2, 0.8, 0.4, 0.6, 0.5, 0.9, 0.1][:steps]]
    out = {"load_s": round(page.load_seconds, 2), "slider_step_s": round(statistics.median(times), 2),
           "slider_steps_s": [round(t, 2) for t in times], "console_errors": len(page.errors)}
    page.close()
    return out


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--big-craft", type=int, default=1000)
    ap.add_argument("--particles", type=int, default=10000)
    ap.add_argument("--outputs", type=int, default=21)
    ap.add_argument("--t-final", type=float, default=4.0)
    ap.add_argument("--moving", type=float, default=0.05, help="velocity_sigma of the particles [m/s]")
    ap.add_argument("--steps", type=int, default=5)
    ap.add_argument("--out", default="out/bench_view")
    a = ap.parse_args()
    os.makedirs(a.out, exist_ok=True)
    cases = [("paper", swarmc.Scenario.paper()),
             (f"{a.big_craft} craft, {a.particles} particles",
              big_scenario(a.big_craft, a.particles, a.t_final, a.outputs, a.moving))]
    from playwright.sync_api import sync_playwright
    from test_view import SWIFTSHADER

    chromium = shutil.which("chromium") or shutil.which("chromium-browser")
    rows = []
    with sync_playwright() as p:
        browser = p.chromium.launch(executable_path=chromium, args=SWIFTSHADER)
        import plotly.graph_objects as go

        baseline = os.path.join(a.out, "baseline.html")
        go.Figure(go.Scatter3d(x=[0], y=[0], z=[0])).write_html(baseline, include_plotlyjs=True)
        from test_view import Page

        page = Page(browser, baseline, timeout=120_000)
        rows.append({"case": "baseline (plotly's page of one 3-D point)", "samples": 1, "frames": 0,
                     "page_MB": round(os.path.getsize(baseline) / 1e6, 2), "view_s": "", "write_view_s": "",
                     "load_s": round(page.load_seconds, 2), "slider_step_s": ""})
        page.close()
        print(json.dumps(rows[-1]), flush=True)
        for name, sc in cases:
            t = time.perf_counter()
            r = swarmc.simulate(sc)
            sim = time.perf_counter() - t
            path = os.path.join(a.out, name.split(",")[0].replace(" ", "_") + ".html")
            t = time.perf_counter()
            fig = swarmc.view(r)
            built = time.perf_counter() - t
            t = time.perf_counter()
            swarmc.write_view(r, path)
            written = time.perf_counter() - t
            row = {"case": name, "craft": r.positions.shape[1], "samples": len(r.t),
                   "particles": len(sc.expand().obstacles) - len(sc.obstacles),
                   "traces": len(fig.data), "frames": len(fig.frames), "simulate_s": round(sim, 2),
                   "view_s": round(built, 2), "write_view_s": round(written, 2),
                   "page_MB": round(os.path.getsize(path) / 1e6, 2)}
            row.update(measure_page(browser, path, a.steps))
            rows.append(row)
            print(json.dumps(row), flush=True)
        browser.close()
    print(f"\n| case | page [MB] | view() [s] | write_view [s] | load + draw [s] | slider step [s] |")
    print("|---|---|---|---|---|---|")
    for row in rows:
        print(f"| {row['case']} ({row['samples']} sample(s), {row['frames']} frames) | {row['page_MB']} | "
              f"{row['view_s']} | {row['write_view_s']} | {row['load_s']} | {row['slider_step_s']} |")
    with open(os.path.join(a.out, "bench_view.json"), "w") as f:
        json.dump(rows, f, indent=1)


if __name__ == "__main__":
    main()
