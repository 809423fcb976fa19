"""Post-processing of a periodic LP solution: branch flows, delivery, ripple, leakage paths.

Pure numpy over the mesh cycle recorded by :func:`gearpump.studies.lp.solve_lp`; flows are
volume flows [m^3/s] evaluated with the compiled branch laws of
:mod:`gearpump.fluid.flow_laws` that the integrator calls.
"""

from __future__ import annotations

import math

import numpy as np

from gearpump.fluid.flow_laws import gap_flows, opening_flows
from gearpump.lp.network import LINEAR_KINDS, ORIFICE_KINDS


def branch_flows(sol):
    """(orifice Q (n, M), linear Q (n, L)) [m^3/s] at every frame of the cycle, a -> b."""
    net = sol.network
    n = sol.tables.n_steps
    p_all = np.concatenate([sol.pressures, np.tile(_boundary_pressures(sol), (n, 1))], axis=1)
    oa, ob = net.orifice_a[:n], net.orifice_b[:n]
    rows = np.arange(n)[:, None]
    valid = oa >= 0
    pa = p_all[rows, np.where(valid, oa, 0)]
    pb = p_all[rows, np.where(valid, ob, 0)]
    q_or = opening_flows(pa, pb, sol.orifice_k[:n], net.orifice_dpt[:n], net.orifice_r[:n],
                         valid)
    la, lb = net.linear_a[:n], net.linear_b[:n]
    lvalid = la >= 0
    pa = p_all[rows, np.where(lvalid, la, 0)]
    pb = p_all[rows, np.where(lvalid, lb, 0)]
    q_lin = gap_flows(pa, pb, net.linear_g[:n], net.linear_q0[:n], sol.oil.pressure_viscosity,
                      sol.oil.reference_pressure, lvalid)
    return q_or, q_lin


def _boundary_pressures(sol):
    net = sol.network
    end = sol.inlet_pressure if net.line_node >= 0 else sol.outlet_pressure
    return np.array([sol.inlet_pressure, end])


def summarise(sol) -> dict:
    """Scalar results and the curves the result object stores."""
    net = sol.network
    tables = sol.tables
    n = tables.n_steps
    z1, z2 = tables.teeth
    q_or, q_lin = branch_flows(sol)
    kinds_o = net.orifice_kind[0]
    kinds_l = net.linear_kind[0]
    column = net.load_column if net.load_column >= 0 else net.line_column
    delivery = q_or[:, column]
    omega = sol.speed
    q_th = sol.displacement * omega / (2 * math.pi)
    mean_q = float(delivery.mean())
    p_out = sol.pressures[:, net.outlet_node]
    p_line = sol.pressures[:, net.line_node] if net.line_node >= 0 else p_out
    # flow into the outlet chamber from the spaces (ports and grooves): the pump's delivery
    into_outlet = np.zeros(n)
    for c in range(q_or.shape[1]):
        kind = ORIFICE_KINDS[kinds_o[c]]
        if kind in ("port_outlet", "groove_outlet"):
            into_outlet += q_or[:, c]
    # leakage across the tooth nearest the middle of the sealed arc, per gear and path
    leakage = {}
    zc = net.cvs_per_slice
    for g, name in ((0, "drive"), (1, "driven")):
        for path in LINEAR_KINDS:
            total = np.zeros(n)
            for c in range(q_lin.shape[1]):
                if LINEAR_KINDS[kinds_l[c]] != path:
                    continue
                b = net.linear_b[0, c]
                if b < 0:
                    b = int(np.max(net.linear_b[:, c]))
                q_local = b % zc
                if (q_local < z1) != (g == 0):
                    continue
                # the tooth between a and b; its angle from the tables of slice 0
                ang = tables.tip_angle[:, q_local]
                near = np.abs(ang - math.pi) <= math.pi / tables.teeth[g]
                total += np.where(near, q_lin[:, c], 0.0)
            leakage[f"{path}_{name}"] = float(total.mean())
    # ripple and its spectrum (periodic over one mesh cycle: harmonics of z1 n)
    spectrum = np.fft.rfft(p_out - p_out.mean()) / n
    amplitudes = 2 * np.abs(spectrum[1:min(11, n // 2)])
    f_mesh = z1 * omega / (2 * math.pi)
    cv_p = sol.pressures[:, :net.n_slices * zc]
    vapour = sol.oil.floor_pressure
    return {
        "delivery_flow": delivery, "outlet_pressure": p_out, "line_pressure": p_line,
        "flow_into_outlet": into_outlet, "orifice_flows": q_or, "linear_flows": q_lin,
        "volumetric_efficiency": mean_q / q_th, "mean_outlet_flow_m3_s": mean_q,
        "theoretical_flow_m3_s": q_th,
        "outlet_pressure_ripple_pa": float(np.ptp(p_out)),
        "line_pressure_ripple_pa": float(np.ptp(p_line)),
        "mean_outlet_pressure_pa": float(p_line.mean()),
        "ripple_harmonics_pa": amplitudes, "mesh_frequency_hz": f_mesh,
        "ripple_fundamental_hz": f_mesh * (1 + int(np.argmax(amplitudes))),
        "peak_pressure_pa": float(cv_p.max()), "min_pressure_pa": float(cv_p.min()),
        "cavitating": bool(cv_p.min() < vapour),
        "leakage_m3_s": leakage,
    }
