"""A plain numpy + scipy.integrate.solve_ivp implementation of docs/model.md
(sections 1-3), written the way a user would: vectorised over craft pairs,
with the exact acceleration from the analytic derivative of each radial term.

It is the speed baseline of bench/ and an independent implementation the
tests hold swarmc against. It reads a swarmc.Scenario's dict, nothing else.
"""

from __future__ import annotations

import numpy as np
from scipy.integrate import solve_ivp


class NumpySwarm:
    def __init__(self, scenario_dict: dict):
        d = scenario_dict
        p = d["potential"]
        self.p = p
        self.k = np.array([p["a"], p["b"], p["c"]], float)
        kn = np.linalg.norm(self.k)
        self.k_hat = self.k / kn if kn > 0 else np.zeros(3)
        self.c0 = np.array(d["motion"]["center"], float)
        self.u_c = np.array(d["motion"]["velocity"], float)
        obs = d.get("obstacles", [])
        self.op = np.array([o["position"] for o in obs], float).reshape(-1, 3)
        self.ow = np.array([o["velocity"] for o in obs], float).reshape(-1, 3)
        self.oC = np.array([o["C"] for o in obs], float)
        self.oL = np.array([o["L"] for o in obs], float)
        self.mass = d["swarm"]["mass"]

    @staticmethod
    def _unit(w, rho):
        safe = np.where(rho > 0, rho, 1.0)
        return np.where(rho[..., None] > 0, w / safe[..., None], 0.0), safe

    @staticmethod
    def _deriv(u, dphi, phi_r, d):
        """Derivative of phi(|w|) w/|w| along d: phi_r d + (dphi - phi_r)(u.d) u."""
        ud = np.sum(u * d, axis=-1)
        return phi_r[..., None] * d + ((dphi - phi_r) * ud)[..., None] * u

    def velocity_and_acceleration(self, t, x):
        """x: (N, 3). Returns v and a = dv/dt along the flow, both (N, 3)."""
        p = self.p
        y = x - (self.c0 + self.u_c * t)
        # Exponential term.
        rho = np.linalg.norm(y, axis=1)
        u, safe = self._unit(y, rho)
        s = rho - p["r"]
        g = 2 * p["mu"] * p["C_e"] / p["L_e"] * np.exp(-s * s / p["L_e"])
        phi_e, dphi_e = g * s, g * (1 - 2 * s * s / p["L_e"])
        phi_r_e = np.where(rho > 0, phi_e / safe, 0.0)
        v = self.u_c + phi_e[:, None] * u
        parts = [(u, np.where(rho > 0, dphi_e, 0.0), phi_r_e, "frame")]
        # Hyperbolic term: axial and normal parts.
        sigma = y @ self.k
        q = sigma * sigma + 1
        v = v - p["C_h"] * (sigma / np.sqrt(q))[:, None] * self.k
        axial = -p["C_h"] / (q * np.sqrt(q))
        yn = y - np.outer(y @ self.k_hat, self.k_hat)
        rn = np.linalg.norm(yn, axis=1)
        un, safe_n = self._unit(yn, rn)
        sn = rn - p["r"]
        qn = sn * sn + 1
        psi, dpsi = -p["C_h"] * sn / np.sqrt(qn), -p["C_h"] / (qn * np.sqrt(qn))
        v = v + psi[:, None] * un
        # Inter-craft repulsion, all pairs.
        w = x[:, None, :] - x[None, :, :]
        dist = np.linalg.norm(w, axis=2)
        np.fill_diagonal(dist, np.inf)
        e = p["C_r"] / p["L_r"] * np.exp(-dist / p["L_r"])
        uij = w / dist[..., None]
        v = v + np.sum(e[..., None] * uij, axis=1)
        # Obstacles.
        if len(self.oC):
            wo = x[:, None, :] - (self.op + self.ow * t)[None, :, :]
            do = np.linalg.norm(wo, axis=2)
            eo = self.oC / self.oL * np.exp(-do / self.oL)
            uo = wo / do[..., None]
            v = v + np.sum(eo[..., None] * uo, axis=1)

        # Acceleration: derivative of each term along the motion it sees.
        d_frame = v - self.u_c
        a = self._deriv(u, np.where(rho > 0, dphi_e, 0.0), phi_r_e, d_frame)
        a += (axial * (d_frame @ self.k))[:, None] * self.k
        pd = d_frame - np.outer(d_frame @ self.k_hat, self.k_hat)
        a += self._deriv(un, np.where(rn > 0, dpsi, 0.0), np.where(rn > 0, psi / safe_n, 0.0), pd)
        dv = v[:, None, :] - v[None, :, :]
        a += np.sum(self._deriv(uij, -e / p["L_r"], e / dist, dv), axis=1)
        if len(self.oC):
            dvo = v[:, None, :] - self.ow[None, :, :]
            a += np.sum(self._deriv(uo, -eo / self.oL, eo / do, dvo), axis=1)
        return v, a

    def rhs(self, t, z, n):
        x = z[: 3 * n].reshape(n, 3)
        v, a = self.velocity_and_acceleration(t, x)
        work_rate = self.mass * np.abs(np.sum(a * v, axis=1))
        dv_rate = np.linalg.norm(a, axis=1)
        return np.concatenate([v.ravel(), work_rate, dv_rate])


def simulate_numpy(scenario, rtol=1e-6, atol=1e-8, method="RK45", t_eval=None):
    """Integrate with solve_ivp, the fuel integrals as extra states.
    Returns (total work, solve_ivp solution)."""
    d = scenario.to_dict()
    model = NumpySwarm(d)
    x0 = np.asarray(scenario.positions, float)
    n = len(x0)
    z0 = np.concatenate([x0.ravel(), np.zeros(2 * n)])
    sol = solve_ivp(model.rhs, (0.0, d["simulation"]["t_final"]), z0, method=method,
                    rtol=rtol, atol=atol, t_eval=t_eval, args=(n,))
    if not sol.success:
        raise RuntimeError(sol.message)
    work = sol.y[3 * n : 4 * n, -1]
    return float(work.sum()), sol
