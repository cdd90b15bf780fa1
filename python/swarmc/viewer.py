"""An interactive 3-D viewer of a flight: a plotly figure, and one
self-contained HTML page (plotly.js inside, works offline) for it.

    fig = swarmc.view(res)              # a plotly.graph_objects.Figure
    fig.show()                          # in a notebook
    swarmc.write_view(res, "flight.html")        # what `swarmc_cli simulate --html` will call

What it draws: every craft's trajectory (WebGL ``Scatter3d``,
decimated to at most ``MAX_TRACE_POINTS`` points a trace), a time slider and a
play button whose frames put each craft at the selected time (at most
``MAX_FRAMES`` frames, fewer when many things move), the explicit obstacles
(spheres to scale up to ``MAX_OBSTACLE_SPHERES``, markers beyond; moving ones
along their dashed paths and moving with the frames), the obstacle fields'
particles (:func:`swarmc.plot_scene.particles`; one marker trace, its size
growing with the radius; moving fields move with the frames), the losses
(where and when each craft touched), and the formation target (the ring of
radius r normal to the axis (a, b, c) around the moving centre, or the
sphere when a = b = c = 0; docs/model.md#model-dynamics). Hovering a trajectory or a
craft shows its index (from 0, as in the results), the time and its fuel so
far (``result.fuel[:, k]``).

An :class:`~swarmc.OptimizeResult` shows before and after side by side (two
scenes, one slider); an :class:`~swarmc.EnsembleResult` shows a few sampled
flights (re-simulated) overlaid on the nominal one.
"""

from __future__ import annotations

import math
import os
import tempfile

import numpy as np

from .ensemble import EnsembleResult
from .batch import simulate_many
from .optimize_result import OptimizeResult
from .simulation import FailedSimulation, SimulationResult, fuel_unit, simulate

__all__ = ["view", "write_view", "MAX_TRACE_POINTS", "MAX_FRAMES", "MAX_FRAME_VALUES", "MAX_PARTICLE_MARKERS"]

MAX_TRACE_POINTS = 100_000  # points a trajectory trace at most (the samples decimated in time)
MAX_FRAMES = 101  # slider steps at most
MAX_FRAME_VALUES = 1_200_000  # coordinates in all the frames together at most (fewer frames when much moves)
MAX_OBSTACLE_SPHERES = 60  # explicit obstacles drawn as spheres to scale up to this many, as markers beyond
MAX_PARTICLE_MARKERS = 200_000  # particles drawn at most (a uniform subsample of bigger fields, said in the legend)
PARTICLE_COLOR = "rgb(140, 86, 75)"  # matplotlib's tab:brown, as the static figures
PARTICLE_OPACITY = 0.5  # up to 500 particles; fainter beyond (as 1 / sqrt(count), at least 0.12), so a cloud
                        # of thousands leaves the craft inside it visible
OBSTACLE_COLOR = "rgb(150, 150, 150)"
LOSS_COLOR = "crimson"
TARGET_COLOR = "rgb(40, 40, 40)"
_RING_POINTS = 97
_SPHERE_MESH = (12, 24)  # latitude, longitude divisions of an obstacle's sphere


def _f32(a) -> np.ndarray:
    """Coordinates and data as float32: half the page of float64, millimetre-exact at kilometres."""
    return np.ascontiguousarray(a, dtype=np.float32)


def _go():
    try:
        import plotly.graph_objects as go
    except ImportError as e:  # pragma: no cover - plotly is in the view and test extras
        raise ImportError("swarmc.view needs plotly: pip install 'swarmc[view]'") from e
    return go


# --- the scene's pieces -------------------------------------------------------------------


def _frame_indices(t: np.ndarray, moving_values: int) -> np.ndarray:
    """Output-sample indices of the frames: evenly spread, the first and last kept, at most
    MAX_FRAMES and at most MAX_FRAME_VALUES / moving_values of them."""
    cap = min(MAX_FRAMES, max(2, MAX_FRAME_VALUES // max(1, moving_values)))
    if len(t) <= cap:
        return np.arange(len(t))
    return np.unique(np.linspace(0, len(t) - 1, cap).round().astype(int))


def _decimated(t: np.ndarray, craft: int) -> np.ndarray:
    """Sample indices a trajectory keeps: every s-th and the last, at most MAX_TRACE_POINTS in all."""
    per_craft = max(2, MAX_TRACE_POINTS // max(1, craft) - 1)
    if len(t) <= per_craft:
        return np.arange(len(t))
    return np.unique(np.linspace(0, len(t) - 1, per_craft).round().astype(int))


def _craft_colors(n: int) -> np.ndarray:
    # matplotlib (under plot_scene) is imported when a figure is made, not with swarmc
    from .plot_scene import craft_colors

    return craft_colors(n)


def _colorscale(n: int):
    """Craft k's colour at value k: the static figures' colours (the cycle up to ten, viridis beyond)."""
    rgba = _craft_colors(n)
    if n == 1:
        c = _css(rgba[0])
        return [[0.0, c], [1.0, c]]
    scale = []
    for k, c in enumerate(rgba):
        scale += [[k / n, _css(c)], [(k + 1) / n, _css(c)]]
    return scale


def _css(rgba) -> str:
    r, g, b = (int(round(255 * v)) for v in rgba[:3])
    return f"rgb({r}, {g}, {b})"


def _target_points(scenario, t: float) -> np.ndarray:
    """The formation target at time t (docs/model.md#model-dynamics): the ring of radius r normal to
    k = (a, b, c) around c(t) = c_0 + u_c t, or (k = 0) the sphere as three great circles;
    rows of NaN between pieces."""
    p, m = scenario.potential, scenario.motion
    centre = np.asarray(m["center"], float) + np.asarray(m["velocity"], float) * t
    k = np.array([p["a"], p["b"], p["c"]], float)
    r = float(p["r"])
    phi = np.linspace(0.0, 2 * np.pi, _RING_POINTS)[:, None]
    if np.linalg.norm(k) == 0:
        e = np.eye(3)
        pieces = [centre + r * (np.cos(phi) * e[i] + np.sin(phi) * e[j]) for i, j in ((0, 1), (0, 2), (1, 2))]
        gap = np.full((1, 3), np.nan)
        return np.vstack([pieces[0], gap, pieces[1], gap, pieces[2]])
    n = k / np.linalg.norm(k)
    helper = np.array([0.0, 0.0, 1.0]) if abs(n[2]) < 0.9 else np.array([1.0, 0.0, 0.0])
    e1 = np.cross(helper, n)
    e1 /= np.linalg.norm(e1)
    e2 = np.cross(n, e1)
    return centre + r * (np.cos(phi) * e1 + np.sin(phi) * e2)


def _sphere_mesh(centres: np.ndarray, radii: np.ndarray):
    """One mesh of all the spheres: vertices (V, 3) and triangles i, j, k."""
    nu, nv = _SPHERE_MESH
    theta = np.linspace(0, np.pi, nu + 1)
    phi = np.linspace(0, 2 * np.pi, nv, endpoint=False)
    th, ph = np.meshgrid(theta, phi, indexing="ij")
    unit = np.stack([np.sin(th) * np.cos(ph), np.sin(th) * np.sin(ph), np.cos(th)], -1).reshape(-1, 3)
    a = np.arange(nu)[:, None] * nv + np.arange(nv)[None, :]
    b = np.arange(nu)[:, None] * nv + (np.arange(nv)[None, :] + 1) % nv
    c, d = a + nv, b + nv
    tri = np.concatenate([np.stack([a, b, c], -1).reshape(-1, 3), np.stack([b, d, c], -1).reshape(-1, 3)])
    verts = [cen + r * unit for cen, r in zip(centres, radii)]
    faces = [tri + s * len(unit) for s in range(len(radii))]
    return np.vstack(verts), np.vstack(faces), len(unit)


class _Group:
    """One flight's traces in one scene, and what its frames change."""

    def __init__(self, result, *, scene="scene", prefix="", colorbar=True, legend=True):
        from .plot_scene import particles

        self.r, self.scene, self.prefix, self.legend = result, scene, prefix, legend
        self.colorbar = colorbar
        sc = result.scenario
        self.n = result.positions.shape[1]
        self.unit = fuel_unit(result.fuel_metric)
        self.loss_t = result.loss_times()
        obstacles = sc.obstacles
        self.ob_p0 = np.array([o["position"] for o in obstacles], float).reshape(-1, 3)
        self.ob_w = np.array([o["velocity"] for o in obstacles], float).reshape(-1, 3)
        self.ob_r = np.array([o["radius"] for o in obstacles], float)
        self.ob_moving = bool(np.any(self.ob_w))
        self.ob_spheres = len(obstacles) <= MAX_OBSTACLE_SPHERES
        field = particles(result)
        self.fields = field.fields
        self.pa_r, self.pa_end = field.radii, field.centres
        self.pa_moving = field.moving
        self.pa_count = field.count
        self.pa_w = np.zeros((0, 3))
        if self.pa_count:
            drawn = sc.expand().obstacles[len(obstacles):]
            self.pa_w = np.array([o["velocity"] for o in drawn], float).reshape(-1, 3)
            self.pa_keep = np.arange(self.pa_count)
            if self.pa_count > MAX_PARTICLE_MARKERS:
                self.pa_keep = np.sort(np.random.default_rng(0).choice(self.pa_count, MAX_PARTICLE_MARKERS, False))
        mv = sc.motion["velocity"]
        self.target_moving = bool(np.any(np.asarray(mv, float)))
        self.traces: list = []  # built by build()
        self.moving: list = []  # (trace position in self.traces, function of the sample index -> dict)

    def moving_values(self) -> int:
        """Coordinates one frame carries."""
        v = 4 * self.n  # craft x, y, z and the fuel
        if self.target_moving:
            v += 3 * 3 * _RING_POINTS
        if self.ob_moving:
            v += 3 * (len(self.ob_r) * (_SPHERE_MESH[0] + 1) * _SPHERE_MESH[1] if self.ob_spheres else len(self.ob_r))
        if self.pa_moving:
            v += 3 * len(self.pa_keep)
        return v

    def _name(self, s: str) -> str:
        return f"{self.prefix}{s}"

    def _common(self, **kw) -> dict:
        kw.setdefault("legendgroup", self.prefix + kw.get("name", ""))
        return dict(scene=self.scene, showlegend=self.legend, **kw)

    def build(self, k0: int) -> list:
        """The static traces and the moving ones at sample k0."""
        go = _go()
        r, n = self.r, self.n
        x = r.positions
        keep = _decimated(r.t, n)
        tk = len(keep)
        # Trajectories: one trace, the craft separated by a NaN row, the colour by craft number.
        pts = np.full((n, tk + 1, 3), np.nan)
        pts[:, :tk] = np.transpose(x[keep], (1, 0, 2))
        data = np.full((n, tk + 1, 3), np.nan)
        data[:, :tk, 0] = np.arange(n)[:, None]
        data[:, :tk, 1] = r.t[keep][None, :]
        data[:, :tk, 2] = r.fuel[keep].T
        pts, data = pts.reshape(-1, 3)[:-1], data.reshape(-1, 3)[:-1]
        colour = np.repeat(np.arange(n, dtype=float), tk + 1)[:-1]
        hover = ("craft %{customdata[0]}<br>t = %{customdata[1]:.4g} s<br>fuel so far %{customdata[2]:.4g} "
                 + self.unit + "<br>(%{x:.3g}, %{y:.3g}, %{z:.3g}) m<extra>" + self._name("trajectory") + "</extra>")
        line = dict(width=2 if n <= 100 else 1, color=_f32(colour), colorscale=_colorscale(n), cmin=-0.5,
                    cmax=n - 0.5)
        if self.colorbar and n > 1:
            ticks = np.unique(np.linspace(0, n - 1, min(n, 11)).round().astype(int))
            line["colorbar"] = dict(title=dict(text="craft<br>(from 0)"), tickvals=ticks.tolist(), len=0.6,
                                    thickness=14, x=1.0)
        stride = "" if tk == len(r.t) else f", {tk} of {len(r.t)} samples"
        name = self._name(f"trajectories ({n} craft{stride})")
        common = self._common(name=name)
        common["showlegend"] = False  # plotly.js cannot draw a legend line of a colour array: an entry of its own
        self.traces.append(go.Scatter3d(
            x=_f32(pts[:, 0]), y=_f32(pts[:, 1]), z=_f32(pts[:, 2]), mode="lines", line=line,
            customdata=_f32(data), hovertemplate=hover, **common))
        legend_entry = go.Scatter3d(x=[None], y=[None], z=[None], mode="lines", hoverinfo="skip", legendrank=1,
                                    line=dict(color=_css(_craft_colors(n)[n // 2]), width=4), meta="legend entry",
                                    **self._common(name=name))
        # The craft at the selected time.
        colours = [_css(c) for c in _craft_colors(n)]
        self._add_moving(go.Scatter3d(
            mode="markers", marker=dict(size=4 if n <= 100 else 2.5, color=colours, line=dict(width=0)),
            hovertemplate=("craft %{customdata[0]}<br>t = %{customdata[1]:.4g} s<br>fuel so far "
                           "%{customdata[2]:.4g} " + self.unit + "<extra>" + self._name("craft") + "</extra>"),
            **self._common(name=self._name("craft at the slider's time"))), self._craft_at, k0)
        # The formation target.
        p = r.scenario.potential
        shape = "sphere" if p["a"] == p["b"] == p["c"] == 0 else "ring"
        target = go.Scatter3d(mode="lines", line=dict(color=TARGET_COLOR, width=3, dash="dash"),
                              hovertemplate=f"formation target ({shape}, r = {p['r']:g} m)<extra></extra>",
                              **self._common(name=self._name(f"formation target ({shape}, r = {p['r']:g} m)")))
        if self.target_moving:
            self._add_moving(target, self._target_at, k0)
        else:
            target.update(self._target_at(k0))
            self.traces.append(target)
        # Explicit obstacles.
        if len(self.ob_r):
            self._obstacles(go, k0)
        # Obstacle-field particles: one marker trace.
        if self.pa_count:
            self._particles(go, k0)
        # Losses: where and when.
        if r.lost:
            pos = np.array([loss.position for loss in r.lost], float).reshape(-1, 3)
            info = np.array([[loss.craft, loss.time, loss.other] for loss in r.lost], float)
            what = [f"{loss.cause} {loss.other}" for loss in r.lost]
            self.traces.append(go.Scatter3d(
                x=pos[:, 0], y=pos[:, 1], z=pos[:, 2], mode="markers", customdata=info, text=what,
                marker=dict(symbol="x", size=6, color=LOSS_COLOR),
                hovertemplate="craft %{customdata[0]} lost at t = %{customdata[1]:.4g} s<br>touched %{text}"
                              "<extra></extra>",
                **self._common(name=self._name(f"lost ({len(r.lost)}): where a craft touched"))))
        self.traces.append(legend_entry)  # last: the moving traces' indices stay the same with or without
        return self.traces

    def _add_moving(self, trace, at, k0):
        trace.update(at(k0))
        self.moving.append((len(self.traces), at))
        self.traces.append(trace)

    def _craft_at(self, k: int) -> dict:
        r = self.r
        x = r.positions[k].copy()
        x[self.loss_t <= r.t[k]] = np.nan  # a lost craft leaves the scene
        data = np.column_stack([np.arange(self.n), np.full(self.n, r.t[k]), r.fuel[k]])
        return dict(x=_f32(x[:, 0]), y=_f32(x[:, 1]), z=_f32(x[:, 2]), customdata=_f32(data))

    def _target_at(self, k: int) -> dict:
        pts = _target_points(self.r.scenario, float(self.r.t[k]))
        return dict(x=_f32(pts[:, 0]), y=_f32(pts[:, 1]), z=_f32(pts[:, 2]))

    def _obstacles(self, go, k0):
        r, count = self.r, len(self.ob_r)
        name = self._name(f"obstacles ({count}{', moving' if self.ob_moving else ''})")
        if self.ob_spheres:
            verts, faces, per = _sphere_mesh(self.ob_p0, self.ob_r)
            ids = np.repeat(np.arange(count), per)
            text = [f"obstacle {m}, R = {R:g} m" for m, R in zip(ids, self.ob_r[ids])]
            trace = go.Mesh3d(i=faces[:, 0], j=faces[:, 1], k=faces[:, 2], color=OBSTACLE_COLOR, opacity=0.45,
                              flatshading=True, text=text, hovertemplate="%{text}<extra></extra>",
                              **self._common(name=name))

            def at(k, verts=verts, per=per):
                shift = np.repeat(self.ob_w * r.t[k], per, axis=0)
                v = verts + shift
                return dict(x=_f32(v[:, 0]), y=_f32(v[:, 1]), z=_f32(v[:, 2]))
        else:
            size = 3 + 9 * np.sqrt(self.ob_r / self.ob_r.max())
            trace = go.Scatter3d(mode="markers", marker=dict(size=_f32(size), color=OBSTACLE_COLOR, opacity=0.6),
                                 customdata=_f32(np.column_stack([np.arange(count), self.ob_r])),
                                 hovertemplate="obstacle %{customdata[0]}, R = %{customdata[1]:.3g} m<extra></extra>",
                                 **self._common(name=name))

            def at(k):
                c = self.ob_p0 + self.ob_w * r.t[k]
                return dict(x=_f32(c[:, 0]), y=_f32(c[:, 1]), z=_f32(c[:, 2]))
        if self.ob_moving:
            self._add_moving(trace, at, k0)
            moving = np.flatnonzero(np.any(self.ob_w != 0, axis=1))
            path = np.full((len(moving), 3, 3), np.nan)
            path[:, 0] = self.ob_p0[moving] + self.ob_w[moving] * r.t[0]
            path[:, 1] = self.ob_p0[moving] + self.ob_w[moving] * r.t[-1]
            path = path.reshape(-1, 3)
            self.traces.append(go.Scatter3d(
                x=path[:, 0], y=path[:, 1], z=path[:, 2], mode="lines", hoverinfo="skip",
                line=dict(color="rgb(90, 90, 90)", width=2, dash="dash"),
                **self._common(name=self._name(f"obstacle paths, t = {r.t[0]:g} to {r.t[-1]:g} s"))))
        else:
            trace.update(at(k0))
            self.traces.append(trace)

    def _particles(self, go, k0):
        keep = self.pa_keep
        radii = self.pa_r[keep]
        size = 2 + 8 * np.sqrt(radii / radii.max())
        fields = f"{self.fields} field" + ("s" if self.fields > 1 else "")
        shown = "" if len(keep) == self.pa_count else f", {len(keep)} drawn"
        name = self._name(f"particles ({self.pa_count} of {fields}{shown}{', moving' if self.pa_moving else ''})")
        opacity = max(0.12, PARTICLE_OPACITY * min(1.0, math.sqrt(500 / len(keep))))
        trace = go.Scatter3d(mode="markers", marker=dict(size=_f32(size), color=PARTICLE_COLOR, opacity=opacity,
                                                         line=dict(width=0)),
                             customdata=_f32(np.column_stack([keep, radii])),
                             hovertemplate="particle %{customdata[0]}, R = %{customdata[1]:.3g} m<extra></extra>",
                             **self._common(name=name))
        p0 = self.pa_end[keep] - self.pa_w[keep] * self.r.t[-1]
        w = self.pa_w[keep]

        def at(k):
            c = p0 + w * self.r.t[k]
            return dict(x=_f32(c[:, 0]), y=_f32(c[:, 1]), z=_f32(c[:, 2]))
        if self.pa_moving:
            self._add_moving(trace, at, k0)
        else:
            trace.update(at(k0))
            self.traces.append(trace)


# --- the figure ------------------------------------------------------------------------------


def _check(result):
    if isinstance(result, FailedSimulation):
        raise ValueError(f"result = {result!r}: a failed simulation has no flight to show")
    if not isinstance(result, (SimulationResult, OptimizeResult, EnsembleResult)):
        raise TypeError(f"result = {result!r}: expected a swarmc.SimulationResult, OptimizeResult or EnsembleResult")
    if isinstance(result, SimulationResult) and len(result.t) < 2:
        raise ValueError(f"result has {len(result.t)} output sample(s): the viewer needs at least 2")


def _scene_layout() -> dict:
    return dict(aspectmode="data", xaxis_title="x [m]", yaxis_title="y [m]", zaxis_title="z [m]")


def _animate(fig, groups, times_of, title_of):
    """Frames, the slider and the play button over the groups' moving traces."""
    go = _go()
    offsets, at = [], 0
    for g in groups:
        offsets.append(at)
        at += len(g.traces)
    frames = []
    for f, ks in enumerate(times_of):  # ks: each group's sample index at this frame
        data, indices = [], []
        for g, off, k in zip(groups, offsets, ks):
            for pos, fn in g.moving:
                data.append(go.Scatter3d(**fn(k)) if g.traces[pos].type == "scatter3d" else go.Mesh3d(**fn(k)))
                indices.append(off + pos)
        frames.append(go.Frame(data=data, traces=indices, name=str(ks[0])))  # the first group's sample index
    fig.frames = frames
    steps = [dict(method="animate", label=title_of(f),
                  args=[[frame.name], dict(mode="immediate", frame=dict(duration=0, redraw=True),
                                           transition=dict(duration=0))]) for f, frame in enumerate(frames)]
    fig.update_layout(
        # Beyond ~20 steps their labels would overlap: the current value says the time instead.
        sliders=[dict(active=0, steps=steps, currentvalue=dict(prefix="t = ", suffix=" s"), pad=dict(t=30),
                      x=0.08, len=0.9, font=dict(color="rgba(0,0,0,0)") if len(steps) > 21 else None)],
        updatemenus=[dict(type="buttons", direction="left", x=0.0, y=0.0, xanchor="left", yanchor="top",
                          pad=dict(t=60), showactive=False, buttons=[
                              dict(label="Play", method="animate",
                                   args=[None, dict(frame=dict(duration=80, redraw=True), fromcurrent=True,
                                                    transition=dict(duration=0), mode="immediate")]),
                              dict(label="Pause", method="animate",
                                   args=[[None], dict(frame=dict(duration=0, redraw=False), mode="immediate",
                                                      transition=dict(duration=0))])])])


def _nearest(t: np.ndarray, times: np.ndarray) -> np.ndarray:
    k = np.clip(np.searchsorted(t, times), 1, len(t) - 1)
    return np.where(np.abs(t[k - 1] - times) <= np.abs(t[k] - times), k - 1, k)


def _flight(result, title: str):
    go = _go()
    g = _Group(result)
    g.build(0)
    fig = go.Figure(data=g.traces)
    ks = _frame_indices(result.t, g.moving_values())
    _animate(fig, [g], [[k] for k in ks], lambda f: f"{result.t[ks[f]]:.4g}")
    fig.update_layout(title=dict(text=title), scene=_scene_layout(), legend=dict(x=0, y=1, itemsizing="constant"),
                      margin=dict(l=0, r=0, t=50, b=0), height=750)
    return fig, g


def _total(result) -> str:
    return f"total fuel {result.total_fuel:.4g} {fuel_unit(result.fuel_metric)}"


def _simulation_title(result) -> str:
    lost = f", {len(result.lost)} lost" if result.lost else ""
    return f"{result.positions.shape[1]} craft (numbered from 0){lost}, {_total(result)}"


def _optimize_view(opt):
    from plotly.subplots import make_subplots

    before, after = opt.initial, opt.result
    if after is None:
        raise ValueError("result: the optimisation has no successful simulation to show")
    go = _go()
    fig = make_subplots(rows=1, cols=2, specs=[[{"type": "scene"}, {"type": "scene"}]], horizontal_spacing=0.02,
                        subplot_titles=[f"Before: {_total(before)}", f"After ({opt.method}): {_total(after)}"])
    groups = [_Group(before, scene="scene", prefix="before: "),
              _Group(after, scene="scene2", prefix="after: ", colorbar=False)]
    for g in groups:
        g.build(0)
        fig.add_traces(g.traces)
    ks = _frame_indices(before.t, sum(g.moving_values() for g in groups))
    times = before.t[ks]
    after_ks = _nearest(after.t, times)
    _animate(fig, groups, list(zip(ks, after_ks)), lambda f: f"{times[f]:.4g}")
    fig.update_layout(title=dict(text=f"{opt.method}: {opt.cut:.1%} less fuel in {opt.nfev} simulations "
                                      f"({before.positions.shape[1]} craft, numbered from 0)"),
                      scene=_scene_layout(), scene2=_scene_layout(), legend=dict(x=0, y=1, itemsizing="constant"),
                      margin=dict(l=0, r=0, t=70, b=0), height=750)
    return fig


def _ensemble_view(e, samples: int, threads):
    go = _go()
    if isinstance(samples, bool) or not isinstance(samples, int) or samples < 0:
        raise ValueError(f"samples = {samples!r}: expected an int >= 0")
    nominal = simulate(e.nominal)
    k = min(samples, e.samples)
    runs = [r for r in simulate_many([e.scenario(s) for s in range(k)], threads=threads) if not r.failed]
    fig, g = _flight(nominal, f"{len(runs)} sampled flights (thin, grey) over the nominal, nominal "
                              f"{_total(nominal)} ({nominal.positions.shape[1]} craft, numbered from 0)")
    for s, r in enumerate(runs):
        x = r.positions
        keep = _decimated(r.t, x.shape[1] * max(1, len(runs)))
        tk = len(keep)
        pts = np.full((x.shape[1], tk + 1, 3), np.nan)
        pts[:, :tk] = np.transpose(x[keep], (1, 0, 2))
        pts = pts.reshape(-1, 3)[:-1]
        craft = np.repeat(np.arange(x.shape[1]), tk + 1)[:-1]
        fig.add_trace(go.Scatter3d(
            x=_f32(pts[:, 0]), y=_f32(pts[:, 1]), z=_f32(pts[:, 2]), mode="lines", customdata=craft,
            line=dict(color="rgba(120, 120, 120, 0.5)", width=1), legendgroup="samples", showlegend=s == 0,
            hovertemplate=f"sample {s}, craft %{{customdata}}<br>fuel {r.total_fuel:.4g} "
                          f"{fuel_unit(r.fuel_metric)}<extra></extra>",
            name=f"sampled flights ({len(runs)} of {e.samples})"))
    return fig


def view(result, *, samples: int = 5, threads: int | None = None):
    """A plotly Figure of a flight: 3-D trajectories, a time slider with a play button, the
    obstacles and particles (moving ones move), the losses, the formation target, hover with
    the craft index, time and fuel so far (see the module's doc).

    result: a :class:`~swarmc.SimulationResult`; an :class:`~swarmc.OptimizeResult` (before and
    after side by side); an :class:`~swarmc.EnsembleResult` (its first ``samples`` samples
    re-simulated with ``threads`` and overlaid on the nominal flight).
    ``fig.write_html(path)`` writes a self-contained page; :func:`write_view` writes it whole or
    not at all.
    """
    _check(result)
    if isinstance(result, OptimizeResult):
        return _optimize_view(result)
    if isinstance(result, EnsembleResult):
        return _ensemble_view(result, samples, threads)
    return _flight(result, _simulation_title(result))[0]


def _check_path(path) -> str:
    if not isinstance(path, (str, os.PathLike)):
        raise TypeError(f"path = {path!r}: expected a str or os.PathLike")
    path = os.fspath(path)
    if isinstance(path, bytes):
        path = os.fsdecode(path)
    if not path or os.path.isdir(path):
        raise ValueError(f"path = {path!r}: expected a file name")
    folder = os.path.dirname(os.path.abspath(path))
    if not os.path.isdir(folder):
        raise ValueError(f"path = {path!r}: its folder {folder} does not exist")
    if not os.access(folder, os.W_OK):
        raise ValueError(f"path = {path!r}: its folder {folder} is not writable")
    return path


def write_view(result, path, **options) -> str:
    """Write :func:`view`'s page to ``path``: one self-contained HTML file (plotly.js inside,
    works offline), written to a temporary file beside it and renamed, so the file is whole
    or not there. options: :func:`view`'s. Returns the path."""
    path = _check_path(path)
    fig = view(result, **options)
    folder = os.path.dirname(os.path.abspath(path))
    fd, tmp = tempfile.mkstemp(prefix=".swarmc-view-", suffix=".html.tmp", dir=folder)
    try:
        with os.fdopen(fd, "w", encoding="utf-8") as f:
            fig.write_html(f, include_plotlyjs=True, full_html=True, auto_play=False,
                           config={"displaylogo": False, "responsive": True})
        os.chmod(tmp, 0o644)
        os.replace(tmp, path)
    except BaseException:
        try:
            os.unlink(tmp)
        except FileNotFoundError:
            pass
        raise
    return path
