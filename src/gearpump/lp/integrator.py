"""Implicit integration of the LP network of compressible control volumes over one cycle.

A network has *state nodes* (unknown pressure, volume :math:`V_i(\\vartheta)`) and
*boundary nodes* (prescribed pressure), joined by branches. The mass of a node is
:math:`m_i = \\rho(P_i)V_i`, and with the independent variable :math:`\\vartheta = \\omega t`

.. math:: \\frac{dm_i}{d\\vartheta} = \\frac{1}{\\omega}\\sum_{b\\to i}\\dot m_b,\\qquad
          \\dot m_b = \\rho(P_{up})\\,Q_b(P_a, P_b)

(thesis Eqns 27-29 in conservative form: pressure is the unknown, mass is what is conserved).
Branch laws (volume flow from *a* to *b*): those of :mod:`gearpump.fluid.flow_laws`, called
here as compiled kernels: orifice columns :func:`~gearpump.fluid.flow_laws.opening_flow`
(regularised orifice, or the gap-orifice series law where the column has a laminar
resistance), gap columns :func:`~gearpump.fluid.flow_laws.gap_flow` (Couette-Poiseuille with
the Barus viscosity). Density law: :func:`gearpump.fluid.density_kernel.density`.

Time stepping: BDF2 (backward Euler on the very first step) with Newton iterations and the
analytic Jacobian, solved by the block-arrow linear algebra of
:mod:`gearpump.numerics.hydraulic_network`.

Volume hand-over (V_var): when a node's volume table jumps between two frames, the jump
:math:`\\Delta V_i` (zero sum over the nodes) moves mass :math:`\\bar\\rho\\Delta V_i` between
the nodes, applied to the stored history so that the BDF difference does not see it.

The tables span one *cycle* of ``n`` steps; the caller relabels nodes between cycles. SI.
"""

from __future__ import annotations

import math
from typing import NamedTuple

import numpy as np
from numba import njit

from gearpump.fluid.density_kernel import density
from gearpump.fluid.flow_laws import gap_flow, mapped_gap_flow, mapped_opening_flow, opening_flow
from gearpump.fluid.flow_maps import MapTables, no_maps
from gearpump.numerics.hydraulic_network import (
    BlockLayout,
    add_branch,
    add_entry,
    clear_blocks,
    solve_block_arrow,
)

#: Newton corrections below this [Pa] are taken whole (the laws are nearly linear there);
#: larger ones are halved until the residual falls
LINE_SEARCH_ABOVE = 50.0


@njit(cache=True)
def _book_branch(a, b, up, q, dqa, dqb, p, law, net, want_jac, node_block, node_local,
                 n_states, jb, cb, db, ee, inv_omega):
    """Book the mass flow rho(P_up) Q from a to b in ``net``, and its Jacobian; ``dqa``,
    ``dqb`` are dQ/dP_a, dQ/dP_b of the branch law."""
    rho_up, drho_up = density(p[up], law)
    mdot = rho_up * q
    net[a] -= mdot
    net[b] += mdot
    if want_jac:
        dma = rho_up * dqa
        dmb = rho_up * dqb
        if up == a:
            dma += drho_up * q
        else:
            dmb += drho_up * q
        add_branch(a, b, dma * inv_omega, dmb * inv_omega, node_block, node_local, n_states,
                    jb, cb, db, ee)


@njit(cache=True)
def _branch_flows(i, p, law, oa, ob, ok, odpt, orr, la, lb, lg, lq, visc_alpha, p_ref,
                  n_states, net, want_jac, node_block, node_local, jb, cb, db, ee, inv_omega,
                  maps):
    """Net mass inflow of every node at frame ``i`` (into ``net``); Jacobian of -net/omega.
    The branch laws are those of :mod:`gearpump.fluid.flow_laws`; a column with a user flow
    map (``maps``, :class:`~gearpump.fluid.flow_maps.MapTables`) takes its mapped form."""
    o_mapped = maps.orifice_map.shape[0] > 0
    l_mapped = maps.linear_map.shape[0] > 0
    for c in range(oa.shape[1]):
        a = oa[i, c]
        if a < 0:
            continue
        b = ob[i, c]
        k = ok[i, c]
        if k <= 0.0:
            continue
        if o_mapped and maps.orifice_map[c] >= 0:
            q, dqa, dqb = mapped_opening_flow(p[a], p[b], k, odpt[i, c], orr[i, c], maps,
                                              maps.orifice_map[c], maps.orifice_h[i, c])
        else:
            q, dqa, dqb = opening_flow(p[a], p[b], k, odpt[i, c], orr[i, c])
        _book_branch(a, b, a if p[a] - p[b] >= 0.0 else b, q, dqa, dqb, p, law, net, want_jac,
                     node_block, node_local, n_states, jb, cb, db, ee, inv_omega)
    for c in range(la.shape[1]):
        a = la[i, c]
        if a < 0:
            continue
        b = lb[i, c]
        if l_mapped and maps.linear_map[c] >= 0:
            q, dqa, dqb = mapped_gap_flow(p[a], p[b], lg[i, c], lq[i, c], visc_alpha, p_ref,
                                          maps, maps.linear_map[c], maps.linear_h[i, c])
        else:
            q, dqa, dqb = gap_flow(p[a], p[b], lg[i, c], lq[i, c], visc_alpha, p_ref)
        _book_branch(a, b, a if q >= 0.0 else b, q, dqa, dqb, p, law, net,
                     want_jac, node_block, node_local, n_states, jb, cb, db, ee, inv_omega)


@njit(cache=True)
def _residual_norm(inew, p, law, oa, ob, ok, odpt, orr, la, lb, lg, lq, visc_alpha, p_ref,
                   n_states, net, node_block, node_local, jb, cb, db, ee, inv_omega, volume,
                   m1, m2, bdf2, step, weight, maps):
    """Euclidean norm of the residual of the new step, in pressure units (x weight)."""
    for q in range(net.shape[0]):
        net[q] = 0.0
    _branch_flows(inew, p, law, oa, ob, ok, odpt, orr, la, lb, lg, lq, visc_alpha, p_ref,
                  n_states, net, False, node_block, node_local, jb, cb, db, ee, inv_omega, maps)
    worst = 0.0
    for q in range(n_states):
        rho_q, _ = density(p[q], law)
        v = volume[inew, q]
        if bdf2:
            rq = (3.0 * rho_q * v - 4.0 * m1[q] + m2[q]) / (2.0 * step) - net[q] * inv_omega
        else:
            rq = (rho_q * v - m1[q]) / step - net[q] * inv_omega
        rq = rq * weight[q]
        worst += rq * rq
    return math.sqrt(worst)


class Branches(NamedTuple):
    """The network over one cycle: node volumes and branch tables, frames 0..n (SI).

    volume : (n + 1, N) node volumes [m^3]; frame n is the next cycle's frame 0 in this
        cycle's numbering (the branch arrays likewise). jump : (n, N) hand-over volumes.
    orifice_a, orifice_b, orifice_k, orifice_dpt : (n + 1, M) orifice ends (-1: none),
        coefficients k and transition pressures [Pa]; linear_a, linear_b, linear_g,
        linear_q0 : (n + 1, L) gap ends, conductances [m^3/(s Pa)] and shear flows [m^3/s];
        orifice_r : (n + 1, M) laminar resistances [Pa s/m^3] of the orifice columns (0: the
        regularised orifice with ``orifice_dpt``, > 0: the gap-orifice series law).
    maps : :class:`~gearpump.fluid.flow_maps.MapTables` of the user flow maps (default none).
    """

    volume: np.ndarray
    jump: np.ndarray
    orifice_a: np.ndarray
    orifice_b: np.ndarray
    orifice_k: np.ndarray
    orifice_dpt: np.ndarray
    linear_a: np.ndarray
    linear_b: np.ndarray
    linear_g: np.ndarray
    linear_q0: np.ndarray
    orifice_r: np.ndarray
    maps: MapTables = no_maps()


class Fluid(NamedTuple):
    """The density law array, the reference density [kg/m^3] of the orifice coefficients,
    the Barus coefficient [1/Pa] and its reference pressure [Pa]."""

    law: np.ndarray
    rho_ref: float
    visc_alpha: float
    p_ref: float


class StepControl(NamedTuple):
    """Step [rad], speed omega [rad/s], Newton tolerance [Pa], Newton iterations per
    attempt, attempts per step, and the damping: a Newton iteration changes no pressure by
    more than ``max_change`` or by more than the pressure itself [Pa]."""

    step: float
    omega: float
    newton_tol: float
    max_newton: int
    attempts: int
    max_change: float


@njit(cache=True)
def integrate_cycle(p, m1, m2, started, p_boundary, branches, layout, fluid, control,
                    p_record, flow_record):
    """Integrate one cycle of ``n = branches.volume.shape[0] - 1`` steps in place.

    p : (N + Nb,) pressures (states, then boundaries, which are reset from ``p_boundary``).
    m1, m2 : (N,) masses at the last two steps (history); ``started`` False: first step BE.
    branches : :class:`Branches`; the step from frame i to i+1 uses row i+1 and the
        hand-over ``jump[i]``; the caller renumbers the nodes after.
    layout : :class:`BlockLayout`; fluid : :class:`Fluid`; control : :class:`StepControl`.
    p_record : (n, N) pressures at each frame (output); flow_record : (n, Nb) net mass
        inflow of each boundary node at each frame (output, kg/s).
    Returns (most Newton iterations of a step, failed steps, total Newton iterations).
    """
    volume, jump, oa, ob, ok, odpt, la, lb, lg, lq, orr, maps = branches
    node_block, node_local, block_nodes, block_size, block_band, border_nodes = layout
    law, _rho_ref, visc_alpha, p_ref = fluid
    step, omega, newton_tol, max_newton, attempts, max_change = control
    n = volume.shape[0] - 1
    n_states = volume.shape[1]
    n_total = p.shape[0]
    nb = block_nodes.shape[0]
    bmax = block_nodes.shape[1]
    nbord = border_nodes.shape[0]
    jb = np.zeros((nb, bmax, bmax))
    cb = np.zeros((nb, bmax, nbord))
    dbt = np.zeros((nb, nbord, bmax))
    ee = np.zeros((nbord, nbord))
    net = np.zeros(n_total)
    r = np.zeros(n_states)
    weight = np.zeros(n_states)
    p_last = p[:n_states].copy()
    steps_done = 2 if started else 0
    total_iterations = 0
    p_try = p.copy()
    dx = np.zeros(n_states)
    inv_omega = 1.0 / omega
    worst = 0
    failures = 0
    for k in range(p_boundary.shape[0]):
        p[n_states + k] = p_boundary[k]
    for i in range(n):
        inew = i + 1
        # record the state at frame i (after the hand-over of the previous step)
        for q in range(n_states):
            p_record[i, q] = p[q]
        # V_var hand-over between frame i and i+1
        rho_sum = 0.0
        cnt = 0
        for q in range(n_states):
            if jump[i, q] != 0.0:
                rho_q, _ = density(p[q], law)
                rho_sum += rho_q
                cnt += 1
        if cnt > 0:
            rho_bar = rho_sum / cnt
            for q in range(n_states):
                if jump[i, q] != 0.0:
                    dm = rho_bar * jump[i, q]
                    m1[q] += dm
                    m2[q] += dm
        bdf2 = started
        # predictor: linear extrapolation of the last two steps
        if steps_done >= 2:
            for q in range(n_states):
                dp_last = p[q] - p_last[q]
                p_last[q] = p[q]
                if abs(dp_last) < max_change:
                    p[q] += dp_last
        else:
            for q in range(n_states):
                p_last[q] = p[q]
        converged_step = False
        last_dx = 0.0
        for _attempt in range(attempts):
            for it in range(max_newton):
                total_iterations += 1
                for q in range(n_total):
                    net[q] = 0.0
                clear_blocks(jb, block_size, block_band)
                cb[:] = 0.0
                dbt[:] = 0.0
                ee[:] = 0.0
                _branch_flows(inew, p, law, oa, ob, ok, odpt, orr, la, lb, lg, lq, visc_alpha,
                              p_ref, n_states, net, True, node_block, node_local, jb, cb, dbt, ee,
                              inv_omega, maps)
                for q in range(n_states):
                    rho_q, drho_q = density(p[q], law)
                    v = volume[inew, q]
                    if bdf2:
                        r[q] = (3.0 * rho_q * v - 4.0 * m1[q] + m2[q]) / (2.0 * step) - net[q] * inv_omega
                        dd = 3.0 * drho_q * v / (2.0 * step)
                    else:
                        r[q] = (rho_q * v - m1[q]) / step - net[q] * inv_omega
                        dd = drho_q * v / step
                    add_entry(q, q, dd, node_block, node_local, n_states, jb, cb, dbt, ee)
                    weight[q] = 1.0 / dd
                norm0 = 0.0
                for q in range(n_states):
                    norm0 += (r[q] * weight[q]) ** 2
                norm0 = math.sqrt(norm0)
                solve_block_arrow(jb, cb, dbt, ee, r, block_nodes, block_size, block_band,
                                   border_nodes, dx)
                big = 0.0
                scale = 1.0
                big_q = 0
                for q in range(n_states):
                    if abs(dx[q]) > big:
                        big = abs(dx[q])
                        big_q = q
                    allowed = max(max_change, abs(p[q]))   # damped Newton: at most doubling
                    if abs(dx[q]) * scale > allowed:
                        scale = allowed / abs(dx[q])
                if not (big == big):  # NaN: give up this attempt
                    break
                # a correction that flips sign without shrinking is an orifice cycle: halve it
                if it > 0 and dx[big_q] * last_dx < 0.0 and abs(dx[big_q]) > 0.5 * abs(last_dx):
                    scale *= 0.5
                last_dx = dx[big_q]
                # backtracking: halve the step until the residual falls (orifices make Newton cycle)
                for _ls in range(5 if big > LINE_SEARCH_ABOVE else 0):
                    for q in range(n_total):
                        p_try[q] = p[q]
                    for q in range(n_states):
                        p_try[q] = p[q] - scale * dx[q]
                    norm1 = _residual_norm(inew, p_try, law, oa, ob, ok, odpt, orr, la, lb, lg,
                                           lq, visc_alpha, p_ref, n_states, net, node_block,
                                           node_local, jb, cb, dbt, ee, inv_omega, volume, m1, m2,
                                           bdf2, step, weight, maps)
                    if norm1 < (1.0 - 1e-4 * scale) * norm0 or norm0 == 0.0:
                        break
                    scale *= 0.5
                if big <= LINE_SEARCH_ABOVE:
                    for q in range(n_states):
                        p_try[q] = p[q] - scale * dx[q]
                for q in range(n_states):
                    p[q] = p_try[q]
                if big < newton_tol:
                    if it + 1 > worst:
                        worst = it + 1
                    converged_step = True
                    break
            if converged_step:
                break
            # the predicted start failed: retry from the last state
            for q in range(n_states):
                p[q] = p_last[q]
        if not converged_step:
            failures += 1
        # shift the history
        for q in range(n_states):
            rho_q, _ = density(p[q], law)
            m2[q] = m1[q]
            m1[q] = rho_q * volume[inew, q]
        started = True
        steps_done += 1
        # boundary inflows at the new frame (kg/s), for the balance and the delivery flow
        for q in range(n_total):
            net[q] = 0.0
        _branch_flows(inew, p, law, oa, ob, ok, odpt, orr, la, lb, lg, lq, visc_alpha,
                      p_ref, n_states, net, False, node_block, node_local, jb, cb, dbt, ee,
                      inv_omega, maps)
        for k in range(n_total - n_states):
            flow_record[inew % n, k] = net[n_states + k]
    return worst, failures, total_iterations



__all__ = ["BlockLayout", "Branches", "Fluid", "MapTables", "StepControl", "density", "integrate_cycle"]
