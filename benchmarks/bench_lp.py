"""Benchmark of the LP fluid model (issue #4).

1. One operating point of ``examples/ch3_table6.toml`` at 0.1 deg, run to the periodic
   steady state by ``gearpump.studies.lp.run_lp`` (geometry tables from the cache, as in
   any second run on a geometry; the cold pre-processing time is printed separately).
2. A straightforward ``scipy.integrate.solve_ivp(method="BDF")`` implementation of the same
   equations (same network, same tables, Python right-hand side, finite-difference
   Jacobian, rtol 1e-6, atol 1 Pa), one call per frame interval with the V_var hand-over
   applied between calls,
   started from the same state and run for the same number of mesh cycles as the package's
   fine run. Both give eta_v from the load flow of the last cycle; they must agree within
   0.1 percentage point.

3. With ``--cost``: the cost of a *cold* LP run (tables built, not read from the cache; numba
   already compiled) against the teeth count and the angular step, on
   ``examples/ch2_table1.toml`` (spur, 25 deg) with its teeth changed, and one helical pair
   (z 14/40, beta 28 deg, radial clearances 142/8 um, lateral 8 um): the table printed in
   docs/lp-model.md. Wall and CPU time of this process (table building uses all cores from
   60 frames on; its workers' CPU time is not counted).

Run:  python benchmarks/bench_lp.py [--repeats 3] [--step "0.1 deg"]
      python benchmarks/bench_lp.py --cost
Prints medians over the repeats (the machine is shared and noisy).
"""

from __future__ import annotations

import argparse
import math
import statistics
import time
from pathlib import Path

import numpy as np
from scipy.integrate import solve_ivp

from gearpump.config import load_pump_file
from gearpump.fluid.flow_laws import gap_flows, opening_flows
from gearpump.lp.cache import cached_cycle_tables
from gearpump.lp.network import to_current_inverse
from gearpump.parallel import all_cores
from gearpump.studies.geometry import gear_pair_from_input
from gearpump.studies.inputs import table_inputs
from gearpump.studies.lp import relief_groove_polygons, run_lp, solve_lp

ROOT = Path(__file__).resolve().parents[1]


def _rho(p, law):
    """Vectorised density law of gearpump.fluid.density_kernel (constant-K kind)."""
    p = np.asarray(p, dtype=float)
    rho_r, p_r, k, p_f, k_c = law[1], law[2], law[3], law[5], law[6]
    q = np.maximum(p, p_f)
    rho = rho_r * np.exp((q - p_r) / k)
    drho = rho / k
    below = p < p_f
    return np.where(below, rho * (1 + (p - p_f) / k_c), rho), np.where(below, rho / k_c, drho)


def _pressure_of(rho, law):
    """Inverse of :func:`_rho`."""
    rho_r, p_r, k, p_f, k_c = law[1], law[2], law[3], law[5], law[6]
    rho_f = rho_r * math.exp((p_f - p_r) / k)
    liquid = p_r + k * np.log(np.maximum(rho, 1e-300) / rho_r)
    return np.where(rho >= rho_f, liquid, p_f - k_c * (1 - rho / rho_f))


def reference_cycles(sol, p_start, cycles):
    """The same equations with scipy BDF, frame interval by frame interval."""
    net, law, oil = sol.network, sol.oil.law, sol.oil
    n = sol.tables.n_steps
    n_states = net.n_states
    zc, z1, z2 = net.cvs_per_slice, net.z1, net.z2
    h = sol.tables.step
    omega = sol.speed
    p_b = np.array([sol.inlet_pressure, sol.inlet_pressure if net.line_node >= 0
                    else sol.outlet_pressure])
    k_or = sol.orifice_k

    def rhs(theta, p_states, i):
        frac = (theta - i * h) / h
        jump = np.zeros(n_states)
        jump[:net.jump.shape[1]] = net.jump[i]
        start = net.volume[i] + jump                 # the hand-over happens at the start
        vol = start + frac * (net.volume[i + 1] - start)
        dvol = (net.volume[i + 1] - start) / h
        p = np.concatenate([p_states, p_b])
        rho, drho = _rho(p, law)
        net_in = np.zeros(len(p))
        a, b = net.orifice_a[i + 1], net.orifice_b[i + 1]
        ok = a >= 0
        a, b = a[ok], b[ok]
        dp = p[a] - p[b]
        q = opening_flows(p[a], p[b], k_or[i + 1][ok], net.orifice_dpt[i + 1][ok],
                          net.orifice_r[i + 1][ok])
        mdot = np.where(dp >= 0, rho[a], rho[b]) * q
        np.add.at(net_in, a, -mdot)
        np.add.at(net_in, b, mdot)
        a, b = net.linear_a[i + 1], net.linear_b[i + 1]
        ok = a >= 0
        a, b = a[ok], b[ok]
        q = gap_flows(p[a], p[b], net.linear_g[i + 1][ok], net.linear_q0[i + 1][ok],
                      oil.pressure_viscosity, oil.reference_pressure)
        mdot = np.where(q >= 0, rho[a], rho[b]) * q
        np.add.at(net_in, a, -mdot)
        np.add.at(net_in, b, mdot)
        r, dr = rho[:n_states], drho[:n_states]
        return (net_in[:n_states] / omega - r * dvol) / (dr * vol)

    p = p_start.copy()
    record = np.zeros((n, n_states))
    for _ in range(cycles):
        for i in range(n):
            record[i] = p
            if np.any(net.jump[i] != 0.0):   # V_var hand-over: move mass at a common density
                hit = net.jump[i] != 0.0
                rho_bar = _rho(p[hit], law)[0].mean()
                v_old = net.volume[i]
                m = _rho(p, law)[0] * v_old + rho_bar * net.jump[i]
                rho_new = m / (v_old + net.jump[i])
                p = np.where(hit, _pressure_of(rho_new, law), p)
            out = solve_ivp(rhs, (i * h, (i + 1) * h), p, method="BDF", args=(i,),
                            rtol=1e-6, atol=1.0)
            p = out.y[:, -1]
        # next cycle: renumber the CVs (gear-1 space k becomes k+1, gear-2 space j, j-1)
        new = p.copy()
        new[to_current_inverse(np.arange(zc * net.n_slices), zc, z1, z2)] = p[:zc * net.n_slices]
        p = new
    return record


def eta_from_record(sol, record):
    net = sol.network
    column = net.load_column if net.load_column >= 0 else net.line_column
    n = sol.tables.n_steps
    p_b = sol.inlet_pressure if net.line_node >= 0 else sol.outlet_pressure
    a, b = net.orifice_a[:n, column], net.orifice_b[:n, column]
    p = np.concatenate([record, np.full((n, 2), p_b)], axis=1)
    q = opening_flows(p[np.arange(n), a], p[np.arange(n), b], sol.orifice_k[:n, column],
                      net.orifice_dpt[:n, column], net.orifice_r[:n, column])
    return float(q.mean()) / (sol.displacement * sol.speed / (2 * math.pi))


HELICAL = ('gears.teeth=[14, 40]', 'gears.helix_angle="28 deg"',
           'casing.radial_clearance=["142 um", "8 um"]', 'casing.lateral_clearance="8 um"')


def cost_table(steps=("1 deg", "0.5 deg")):
    """Cold LP runs (no table cache) against teeth count and angular step (see docstring)."""
    pump_file = ROOT / "examples" / "ch2_table1.toml"
    run_lp(load_pump_file(pump_file, ['kinematics.angular_step="2 deg"']), use_cache=False,
           workers=all_cores())
    designs = [(f"spur {z}/{z}", (f"gears.teeth=[{z}, {z}]",)) for z in (14, 30, 60, 150)]
    designs.append(("helical 14/40, 28 deg", HELICAL))
    print("| design | step | frames | slices | cycles (fine) | tables [s] | wall [s] | CPU [s] "
          "| eta_v |")
    print("|---|---|---|---|---|---|---|---|---|")
    for name, overrides in designs:
        for step in steps:
            pump = load_pump_file(pump_file, [*overrides, f'kinematics.angular_step="{step}"'])
            t0, c0 = time.perf_counter(), time.process_time()
            d = run_lp(pump, use_cache=False, workers=all_cores()).to_dict()
            wall, cpu = time.perf_counter() - t0, time.process_time() - c0
            print(f"| {name} | {step} | {d['budget']['table_frames']} | "
                  f"{pump.lp.axial_slices if pump.gears.helix_angle else 1} | {d['cycles']} | "
                  f"{d['preprocessing_time_s']:.1f} | {wall:.1f} | {cpu:.1f} | "
                  f"{d['volumetric_efficiency']:.4f} |", flush=True)


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--pump", default=str(ROOT / "examples" / "ch3_table6.toml"))
    parser.add_argument("--step", default="0.1 deg")
    parser.add_argument("--repeats", type=int, default=3)
    parser.add_argument("--cost", action="store_true",
                        help="cold-run cost against teeth count and angular step")
    args = parser.parse_args()
    if args.cost:
        cost_table()
        return
    pump = load_pump_file(args.pump, [f'kinematics.angular_step="{args.step}"'])
    pair = gear_pair_from_input(pump.gears)
    t0 = time.perf_counter()
    cached_cycle_tables(pair, table_inputs(pump), relief_groove_polygons(pump, pair), use_cache=False,
                        workers=all_cores())
    cold = time.perf_counter() - t0
    run_lp(pump, workers=all_cores())                            # compile, fill the cache
    times = []
    for _ in range(args.repeats):
        t0 = time.perf_counter()
        result = run_lp(pump)
        times.append(time.perf_counter() - t0)
    d = result.to_dict()
    print(f"pump {pump.pump.name}, step {args.step}: eta_v = {d['volumetric_efficiency']:.6f}, "
          f"{d['cycles']} fine mesh cycles after the 1 deg start")
    print(f"  package run_lp (tables cached): median {statistics.median(times):.3f} s "
          f"over {args.repeats} (min {min(times):.3f}, max {max(times):.3f})")
    print(f"  geometry pre-processing, cold (once per geometry): {cold:.2f} s")
    # same start, same number of cycles: the package's solver alone against scipy BDF
    coarse = pump.model_copy(update={"kinematics": pump.kinematics.model_copy(
        update={"angular_step": math.radians(1.0)})})
    start = solve_lp(coarse, sequencing=False)
    fine = solve_lp(pump, sequencing=False, initial=start.pressures[0].copy(),
                    initial_load=start.load_k)
    fine_times = []
    for _ in range(args.repeats):
        t0 = time.perf_counter()
        fine = solve_lp(pump, sequencing=False, initial=start.pressures[0].copy(),
                        initial_load=start.load_k)
        fine_times.append(time.perf_counter() - t0)
    cycles = fine.cycles
    t0 = time.perf_counter()
    record = reference_cycles(fine, start.pressures[0].copy(), cycles)
    t_ref = time.perf_counter() - t0
    eta_pkg = eta_from_record(fine, fine.pressures)
    eta_ref = eta_from_record(fine, record)
    t_pkg = statistics.median(fine_times)
    print(f"  same start, {cycles} cycles of {fine.tables.n_steps} steps: package "
          f"{t_pkg:.3f} s (median), scipy BDF reference {t_ref:.1f} s -> ratio "
          f"{t_ref / t_pkg:.0f}x")
    print(f"  eta_v package {eta_pkg:.6f}, reference {eta_ref:.6f}, difference "
          f"{abs(eta_pkg - eta_ref) * 100:.4f} percentage points")


if __name__ == "__main__":
    main()
