"""Scenarios: the swarm, its field, the horizon, constraints and optimiser settings.

The C++ engine parses and validates every scenario (files, TOML text and dicts
alike), so Python and ``swarmc_cli`` accept and reject exactly the same input.
"""

from __future__ import annotations

import copy
import numbers
import math
import os
import tomllib
from typing import Any, Mapping

import numpy as np

from . import _core

__all__ = ["Scenario", "parameter_names"]


def parameter_names() -> list[str]:
    """Names accepted by ``simulate(params=...)`` and optimiser bounds."""
    return list(_core.parameter_names())


def _merge(base: dict, update: Mapping) -> dict:
    out = copy.deepcopy(base)
    for key, value in update.items():
        if isinstance(value, Mapping) and isinstance(out.get(key), dict):
            out[key] = _merge(out[key], value)
        else:
            out[key] = copy.deepcopy(value)
    return out


class Scenario:
    """A validated scenario (docs/model.md#model-paper-scenario and #model-scenario-file).

    Build one with :meth:`paper`, :meth:`load`, :meth:`from_toml`,
    :meth:`from_dict` or keywords (``Scenario(swarm={"count": 5})``; every
    missing key takes the paper's value, and no ``obstacles`` means none).
    Scenarios are immutable: :meth:`replace` and :meth:`with_parameters`
    return changed copies. Invalid values raise ``ValueError`` (or
    ``TypeError`` for a wrong type) naming the key and the value.
    """

    __slots__ = ("_core", "_dict")

    def __init__(self, **sections: Any):
        self._core = _core.Scenario.from_dict(sections)
        self._dict = None

    @classmethod
    def _wrap(cls, core: "_core.Scenario") -> "Scenario":
        obj = cls.__new__(cls)
        obj._core = core
        obj._dict = None
        return obj

    # --- construction -------------------------------------------------------
    @classmethod
    def paper(cls) -> "Scenario":
        """The paper scenario (docs/model.md#model-paper-scenario); ``scenarios/paper.toml`` is the same as a file."""
        return cls._wrap(_core.Scenario.paper())

    @classmethod
    def scaled(cls, n: int, formation: str = "ring") -> "Scenario":
        """The paper's setting for n craft, so that everyone measures the same thing.

        ``formation="ring"``: the paper scenario with its spacings kept. The
        launch circle grows to radius 4 n / 20 m (neighbours 2 pi 4 / 20 =
        1.26 m apart, as in the paper) and the formation ring to radius
        r = 10 max(1, n / 20) m (neighbours pi m apart, as in the paper, from
        20 craft on; below 20 the paper's ring). The horizon and the
        obstacles' x grow with the ring (t_final = 60 r / 10 s: the swarm
        flies at the paper's speeds, so it needs time in proportion to the
        distance from launch to ring, and meets the obstacles at the same
        stage of that flight); the obstacles keep their polar angle about the
        axis and the paper's distance from the ring. Keeping the ring's
        spacing is what keeps the formation feasible: a ring only 6 m outside
        the launch circle packs the craft 1.3 m apart from about 100 craft
        on, where their repulsion buckles it in its plane beyond the 0.5 m
        tolerance however long the swarm flies.
        ``formation="sphere"``: the dense variant. The craft start on a sphere
        (a Fibonacci lattice, about 1.26 m apart) and k = 0 makes the target
        set a sphere 6 m further out; no obstacles. ``scaled(20)`` is the paper
        scenario.
        """
        if isinstance(n, bool) or not isinstance(n, numbers.Integral):
            raise TypeError(f"n = {n!r}: expected an int")
        if not 1 <= n <= 1_000_000:
            raise ValueError(f"n = {n!r}: must be in [1, 1000000]")
        if not isinstance(formation, str) or formation not in ("ring", "sphere"):
            raise ValueError(f"formation = {formation!r}: expected 'ring' or 'sphere'")
        paper = cls.paper()
        spacing = 2 * math.pi * 4.0 / 20  # the paper's neighbour distance at launch
        if formation == "ring":
            if n == 20:
                return paper
            launch_r = spacing * n / (2 * math.pi)
            grow = max(1.0, n / 20)  # ring radius / the paper's 10 m
            ring_r = 10.0 * grow
            obstacles = []
            for o in paper.obstacles:
                x, y, z = o["position"]
                rho = math.hypot(y, z)
                out = (rho + ring_r - 10.0) / rho
                obstacles.append({**o, "position": [x * grow, y * out, z * out]})
            return paper.replace(swarm={"count": n, "launch": {"radius": launch_r}},
                                 potential={"r": ring_r}, obstacles=obstacles,
                                 simulation={"t_final": paper.t_final * grow})
        # Fibonacci lattice on a sphere whose area gives each craft spacing^2.
        radius = spacing * math.sqrt(n / (4 * math.pi))
        i = np.arange(n) + 0.5
        polar = np.arccos(1 - 2 * i / n)
        azimuth = math.pi * (1 + math.sqrt(5)) * i
        pos = radius * np.stack([np.cos(azimuth) * np.sin(polar), np.sin(azimuth) * np.sin(polar),
                                 np.cos(polar)], axis=1)
        d = paper.to_dict()
        d["swarm"] = {"positions": pos.tolist(), "mass": d["swarm"]["mass"], "radius": d["swarm"]["radius"]}
        d["potential"].update(a=0.0, b=0.0, c=0.0, r=radius + 6.0)
        d.pop("obstacles", None)
        return cls.from_dict(d)

    @classmethod
    def load(cls, path: str | os.PathLike) -> "Scenario":
        """Read a scenario TOML file."""
        return cls._wrap(_core.Scenario.load(os.fspath(path)))

    @classmethod
    def from_toml(cls, text: str, source: str = "<string>") -> "Scenario":
        """Parse scenario TOML text; ``source`` names it in error messages."""
        if not isinstance(text, str):
            raise TypeError(f"text = {text!r}: expected a str of TOML")
        return cls._wrap(_core.Scenario.parse(text, source))

    @classmethod
    def from_dict(cls, d: Mapping[str, Any]) -> "Scenario":
        """Build from a dict shaped like the TOML file (``to_dict`` gives one)."""
        if not isinstance(d, Mapping):
            raise TypeError(f"scenario = {d!r}: expected a dict of sections")
        return cls._wrap(_core.Scenario.from_dict(dict(d)))

    def to_toml(self) -> str:
        """Full TOML text; ``Scenario.from_toml(s.to_toml()) == s``."""
        return self._core.to_toml()

    def to_dict(self) -> dict:
        """The scenario as nested dicts and lists, every key explicit."""
        if self._dict is None:
            self._dict = tomllib.loads(self.to_toml())
        return copy.deepcopy(self._dict)

    def save(self, path: str | os.PathLike) -> None:
        """Write the scenario as TOML."""
        _core.write_file(os.fspath(path), self.to_toml().encode())  # whole or not at all

    def replace(self, **sections: Any) -> "Scenario":
        """A copy with sections merged in, e.g. ``replace(potential={"C_h": 0.5})``.

        Lists (positions, obstacles, outputs) are replaced whole. Giving
        ``swarm.positions`` drops ``count``/``launch`` and vice versa.
        """
        base = self.to_dict()
        swarm_update = sections.get("swarm") or {}
        if isinstance(swarm_update, Mapping):
            if "positions" in swarm_update:
                base["swarm"].pop("count", None)
                base["swarm"].pop("launch", None)
            if "count" in swarm_update or "launch" in swarm_update:
                base["swarm"].pop("positions", None)
        return Scenario.from_dict(_merge(base, sections))

    def expand(self) -> "Scenario":
        """The scenario with every ``[[obstacle_fields]]`` drawn as explicit obstacles.

        Its own obstacles come first, then each field's particles in draw
        order; the copy has no fields and simulates to the same bits as this
        scenario. Raises ``ValueError`` when a field cannot be drawn.
        """
        return Scenario._wrap(self._core.expanded())

    def with_parameters(self, params: Mapping[str, float]) -> "Scenario":
        """A copy with potential parameters (or u_x, u_y, u_z) set by name."""
        return Scenario._wrap(self._core.with_parameters(params))

    def parameter(self, name: str) -> float:
        """The value of a parameter by name (see :func:`parameter_names`)."""
        return self._core.get_parameter(name)

    # --- attributes -----------------------------------------------------------
    @property
    def count(self) -> int:
        """Number of craft N."""
        return self._core.count

    @property
    def positions(self) -> np.ndarray:
        """Initial positions, (N, 3)."""
        return self._core.positions

    @property
    def mass(self) -> float:
        """Mass of each craft m [kg]."""
        return self.to_dict()["swarm"]["mass"]

    @property
    def craft_radius(self) -> float:
        """Radius of each craft rho [m] (used by the separation and clearance observables)."""
        return self.to_dict()["swarm"]["radius"]

    @property
    def potential(self) -> dict:
        """The ``[potential]`` table: the parameters of :func:`parameter_names` but u_x, u_y, u_z, by name."""
        return self.to_dict()["potential"]

    @property
    def motion(self) -> dict:
        """The virtual leader: ``center`` c_0 and ``velocity`` u_c."""
        return self.to_dict()["motion"]

    @property
    def obstacles(self) -> list[dict]:
        """The obstacles as dicts: position (at t = 0), velocity, C, L, radius."""
        return self.to_dict().get("obstacles", [])

    @property
    def uncertainty(self) -> dict | None:
        """The [uncertainty] table (samples, seed and the three sigmas), or None for a deterministic scenario."""
        return self.to_dict().get("uncertainty")

    @property
    def obstacle_fields(self) -> list[dict]:
        """The ``[[obstacle_fields]]`` tables as dicts (count, box_min, box_max, radius_min, ...)."""
        return self.to_dict().get("obstacle_fields", [])

    @property
    def simulation(self) -> dict:
        """The [simulation] table: t_final, rtol, atol, outputs, fuel_metric, launch_from_rest."""
        return self.to_dict()["simulation"]

    @property
    def t_final(self) -> float:
        """The horizon t_f [s]."""
        return self.simulation["t_final"]

    @property
    def output_times(self) -> np.ndarray:
        """The output sample times [s], as the engine computes them."""
        return self._core.output_times

    @property
    def collisions(self) -> dict:
        """The [collisions] table: model ("none", the paper's, or "lose": craft in contact are lost)."""
        return self.to_dict().get("collisions", {"model": "none"})

    @property
    def constraints(self) -> dict:
        """The [constraints] table: min_separation, min_clearance, formation_tolerance (and any optional ones set)."""
        return self.to_dict()["constraints"]

    @property
    def optimizer(self) -> dict:
        """The [optimizer] table: method, seed, max_evaluations, the method options set, bounds."""
        return self.to_dict()["optimizer"]

    def __reduce__(self):
        # Pickles (and deep-copies) as its TOML text, which parses back to the same scenario.
        return (Scenario.from_toml, (self.to_toml(),))

    def __eq__(self, other: object) -> bool:
        return isinstance(other, Scenario) and self.to_toml() == other.to_toml()

    def __hash__(self) -> int:
        return hash(self.to_toml())

    def __repr__(self) -> str:
        p = self.potential
        sim = self.simulation
        return (
            f"Scenario({self.count} craft, {len(self.obstacles)} obstacles, "
            + "".join(f"a field of {f['count']} particles, " for f in self.obstacle_fields)
            + f"t_final={sim['t_final']:g} s, k=({p['a']:g}, {p['b']:g}, {p['c']:g}), "
            f"C_h={p['C_h']:g}, C_e={p['C_e']:g}, L_e={p['L_e']:g}, r={p['r']:g}, "
            f"fuel_metric={sim['fuel_metric']!r}, rtol={sim['rtol']:g}"
            + self._optional_tables()
            + ")"
        )

    def _optional_tables(self) -> str:
        """The tables a scenario may leave out, each named when it is set (for the repr)."""
        out = ""
        if self.collisions.get("model", "none") != "none":
            out += f", collisions={self.collisions['model']!r}"
        if self.uncertainty:
            out += f", uncertainty={{{', '.join(f'{k}: {v:g}' for k, v in self.uncertainty.items())}}}"
        robust = self.optimizer.get("robust")
        if robust is not None:
            out += f", optimizer.robust={{{', '.join(f'{k}: {v}' for k, v in robust.items())}}}"
        return out
