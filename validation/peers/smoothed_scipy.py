#!/usr/bin/env python3
"""A SciPy peer of `boomerang fly --model smoothed`: Hess's (1973) smoothed equations of
motion, integrated from the same coefficient tables, for `boomerang bench --whole-process`.

Independent of the Rust code except for its inputs: the tables CSV that `boomerang tables`
writes, and a JSON file with the boomerang's constants and the initial state. The equations
are Hess (2.24), (3.7), (3.8) and (3.10) in the quaternion form, calm air; the coefficients
are interpolated by the doubly cubic spline of Hess §8 (natural end conditions, linear
extrapolation outside the mesh), here as a tensor product of SciPy's natural cubic splines;
the integrator is SciPy's RK45 (Dormand–Prince 5(4), the method `boomerang` uses) with the
same tolerances, and the landing is the event z − a sin θ = 0.

Usage: smoothed_scipy.py INPUT.json   (prints one JSON line: solver time, evaluations,
landing). Needs numpy and scipy.
"""
import csv
import json
import sys
import time

import numpy as np
from scipy.integrate import solve_ivp
from scipy.interpolate import CubicSpline

COLUMNS = ["f_xi", "f_eta", "f_zeta", "t_xi", "t_eta", "t_zeta"]


def read_tables(path):
    """(alpha_rad, reduced_spin, values[6, n_alpha, n_spin]) from a tables CSV."""
    with open(path, newline="") as f:
        rows = list(csv.DictReader(f))
    alpha = sorted({float(r["alpha_deg"]) for r in rows})
    spin = sorted({float(r["reduced_spin"]) for r in rows})
    values = np.full((6, len(alpha), len(spin)), np.nan)
    for r in rows:
        i, j = alpha.index(float(r["alpha_deg"])), spin.index(float(r["reduced_spin"]))
        values[:, i, j] = [float(r[c]) for c in COLUMNS]
    if np.isnan(values).any():
        sys.exit(f"error: {path}: not a full rectangular mesh")
    return np.radians(alpha), np.array(spin), values


class Cardinal:
    """The natural cubic spline's cardinal functions on one axis, extrapolated linearly."""

    def __init__(self, nodes):
        self.lo, self.hi = nodes[0], nodes[-1]
        self.spline = CubicSpline(nodes, np.eye(len(nodes)), bc_type="natural")

    def weights(self, x):
        edge = min(max(x, self.lo), self.hi)
        w = self.spline(edge)
        if x != edge:
            w = w + (x - edge) * self.spline(edge, 1)
        return w


def main(path):
    with open(path) as f:
        p = json.load(f)
    alpha_nodes, spin_nodes, values = read_tables(p["tables_csv"])
    ca_w, cs_w = Cardinal(alpha_nodes), Cardinal(spin_nodes)
    m, i3, a = p["mass_kg"], p["i3_kg_m2"], p["radius_m"]
    rho, g = p["rho_kg_m3"], p["gravity_m_s2"]

    def rotation(q):
        w, x, y, z = q / np.linalg.norm(q)
        return np.array([
            [1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)],
            [2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)],
            [2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)],
        ]), np.array([w, x, y, z])

    def rhs(_t, y):
        omega, v, alpha = y[0], y[1], y[2]
        r, q = rotation(y[3:7])
        c = np.einsum("i,kij,j->k", ca_w.weights(alpha), values, cs_w.weights(abs(omega) * a / v))
        force = c[:3] * rho * v * v * a * a - m * g * r[2, :]
        torque = c[3:] * rho * v * v * a ** 3
        cos_a, sin_a = np.cos(alpha), np.sin(alpha)
        om_xi = -torque[1] / (i3 * omega)
        om_eta = torque[0] / (i3 * omega)
        om_zeta = -force[1] / (m * v * cos_a) + om_xi * np.tan(alpha)
        w, x, yq, z = q
        qdot = 0.5 * np.array([
            -x * om_xi - yq * om_eta - z * om_zeta,
            w * om_xi + yq * om_zeta - z * om_eta,
            w * om_eta + z * om_xi - x * om_zeta,
            w * om_zeta + x * om_eta - yq * om_xi,
        ])
        vel = r @ np.array([-v * cos_a, 0.0, -v * sin_a])
        return np.concatenate((
            [torque[2] / i3, -(force[0] * cos_a + force[2] * sin_a) / m,
             (force[0] * sin_a - force[2] * cos_a) / (m * v) + om_eta],
            qdot, vel))

    def lowest(_t, y):
        w, x, yq, z = y[3:7]
        zeta_z = 1 - 2 * (x * x + yq * yq) / (w * w + x * x + yq * yq + z * z)
        return y[9] - a * np.sqrt(max(0.0, 1 - zeta_z * zeta_z))

    lowest.terminal, lowest.direction = True, -1
    t0 = time.perf_counter()
    sol = solve_ivp(rhs, (0.0, p["t_max_s"]), np.array(p["y0"]), method="RK45",
                    rtol=p["rtol"], atol=p["atol"], max_step=p["h_max_s"],
                    first_step=p["h_init_s"], events=lowest)
    solver_s = time.perf_counter() - t0
    landed = len(sol.t_events[0]) > 0
    end = sol.y_events[0][0] if landed else sol.y[:, -1]
    print(json.dumps({
        "solver_s": solver_s,
        "rhs_evals": int(sol.nfev),
        "landed": landed,
        "t_end_s": float(sol.t_events[0][0] if landed else sol.t[-1]),
        "end_m": [float(end[7]), float(end[8]), float(end[9])],
    }))


if __name__ == "__main__":
    if len(sys.argv) != 2:
        sys.exit(__doc__)
    main(sys.argv[1])
