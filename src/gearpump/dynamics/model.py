"""Assembly of the Chapter 2 dynamic model for one pump and its operating points.

Chains geometry -> pressure-load tables -> parameters -> the generic clearance integrator
(:mod:`gearpump.numerics.clearance_rk4`), and post-processes the periodic steady state:
mesh force, dynamic transmission error, bearing forces along and off the line of action, mesh
harmonics 1-5 and their true RMS, contact loss, back-side contact and impacts.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from gearpump.dynamics.excitation import (
    UnitLoadTables,
    force_table,
    static_load_angles,
    unit_load_tables,
)
from gearpump.dynamics.linear import evaluate_periodic, linear_periodic_response, modal_analysis
from gearpump.dynamics.parameters import DynamicParameters, gear_mass_properties, shaft_stiffness
from gearpump.errors import ModelError
from gearpump.geometry.gear_pair import GearPair
from gearpump.loads.analytical import TrappedPressureLaw, default_pressurizing_zone_angle

#: ISO 6336-1 mean mesh stiffness per facewidth for steel spur gears [N/m^2] (20 N/(mm um))
MEAN_MESH_STIFFNESS_PER_WIDTH = 2.0e10
#: samples of the steady-state period kept for post-processing [-]
SAMPLES_PER_PERIOD = 128
#: number of mesh harmonics reported [-]
N_HARMONICS = 5
#: RK4 steps per mesh period above which a point is refused (about 30 rpm for Table 1) [-]
MAX_STEPS_PER_PERIOD = 400_000  # equal to config.dynamics_schema.MAX_STEPS_PER_MESH_PERIOD


@dataclass(frozen=True)
class DynamicsInputs:
    r"""SI inputs of the dynamic model of thesis Chapter 2.

    Built from a pump file by :func:`gearpump.studies.inputs.dynamics_inputs`. None: derived
    (see the fields).

    Attributes
    ----------
    mesh_stiffness : float or None
        Mesh stiffness :math:`k_m` [N/m]; None: the ISO 6336 mean per facewidth.
    mesh_damping_ratio : float
        Mesh damping ratio :math:`\zeta_m` [-].
    bearing_stiffness_ratio : float
        Bearing stiffness :math:`k_{xx}/k_m` [-].
    bearing_stiffness_pattern : tuple
        Per gear, the 2x2 stiffness ratios to :math:`k_{xx}` [-].
    bearing_damping_pattern : tuple
        Per gear, the 2x2 damping ratios [-] (times :math:`k_{xx}/\omega`).
    bearing_load_angle : str or tuple of float
        ``"auto"`` (from the static load) or the load angles [rad] of the two gears.
    shaft_torsional_stiffness : float or None
        Torsional stiffness [N m/rad] of the input shaft; None: from the shaft diameter.
    shaft_diameter : float or None
        Input-shaft diameter [m].
    shaft_length : float
        Input-shaft length [m].
    shear_modulus : float
        Shear modulus [Pa] of the shaft.
    shaft_damping_ratio : float
        Shaft damping ratio [-].
    masses : tuple of float or None
        Gear masses [kg]; None: from the gear bodies.
    inertias : tuple of float or None
        Gear polar inertias [kg m^2]; None: from the gear bodies.
    density : float
        Gear material density [kg/m^3].
    pressurizing_zone_angle : float or None
        Pressurizing-zone angle [rad]; None: from the pair (thesis §2.4.2).
    steps_per_mesh_period : int or None
        Fixed RK4 steps per mesh period; None: from the eigenvalues.
    steady_state_tolerance : float
        Relative change [-] between periods that counts as steady.
    max_mesh_periods : int
        Mesh periods simulated at most.
    drag : tuple of float
        Drag law (a1 [N s/m (rad/s)^a2], a2 [-], a3 [N s/m]) of thesis Eqn 18.
    outlet_port_angle : float
        Angle [rad] from the line of centres to the outlet-port edge.
    axial_slices : int
        Axial slices of a helical pair.
    inlet_pressure : float
        Absolute inlet pressure [Pa].
    """

    mesh_stiffness: float | None            # k_m [N/m]; None: ISO 6336 mean per facewidth
    mesh_damping_ratio: float               # zeta_m [-]
    bearing_stiffness_ratio: float          # k_xx / k_m [-]
    bearing_stiffness_pattern: tuple        # per gear, 2x2 ratios to k_xx [-]
    bearing_damping_pattern: tuple          # per gear, 2x2 ratios [-] (x k_xx / omega)
    bearing_load_angle: object              # "auto" or (rad, rad)
    shaft_torsional_stiffness: float | None  # [N m/rad]; None: from the shaft diameter
    shaft_diameter: float | None            # [m]
    shaft_length: float                     # [m]
    shear_modulus: float                    # [Pa]
    shaft_damping_ratio: float              # [-]
    masses: tuple | None                    # [kg]; None: from the gear bodies
    inertias: tuple | None                  # [kg m^2]; None: from the gear bodies
    density: float                          # gear material [kg/m^3]
    pressurizing_zone_angle: float | None   # [rad]; None: from the pair
    steps_per_mesh_period: int | None       # fixed RK4 steps; None: from the eigenvalues
    steady_state_tolerance: float           # [-]
    max_mesh_periods: int                   # [-]
    drag: tuple                             # (a1 [N s/m], a2 [-], a3 [N s/m])
    outlet_port_angle: float                # [rad]
    axial_slices: int                       # slices of a helical pair [-]
    inlet_pressure: float                   # [Pa] absolute


def model_parameters(d: DynamicsInputs, pair: GearPair) -> DynamicParameters:
    """Return the SI parameters of the dynamic model (thesis Eqns 1-8).

    Parameters
    ----------
    d : DynamicsInputs
        The inputs of the model.
    pair : GearPair
        The gear pair.

    Returns
    -------
    DynamicParameters
        Masses, stiffnesses, damping and drag of the 6-DOF model.

    Raises
    ------
    ModelError
        Field ``shaft_torsional_stiffness``: neither it nor the shaft diameter is given.
    """
    if d.masses is not None and d.inertias is not None:
        masses, inertias = d.masses, d.inertias
    else:
        mg, jg = gear_mass_properties(pair, d.density)
        masses = d.masses if d.masses is not None else mg
        inertias = d.inertias if d.inertias is not None else jg
    km = d.mesh_stiffness if d.mesh_stiffness is not None else MEAN_MESH_STIFFNESS_PER_WIDTH * pair.facewidth
    if d.shaft_torsional_stiffness is not None:
        ks = d.shaft_torsional_stiffness
    elif d.shaft_diameter is not None:
        ks = shaft_stiffness(d.shaft_diameter, d.shaft_length, d.shear_modulus)
    else:
        raise ModelError("shaft_torsional_stiffness", "<missing>",
                         "the dynamic model needs the input shaft: give "
                         "{shaft_torsional_stiffness} or {shaft_diameter}")
    r1, r2 = pair.base_radius
    me = 1.0 / (r1 * r1 / inertias[0] + r2 * r2 / inertias[1])
    return DynamicParameters(
        masses=tuple(masses), inertias=tuple(inertias), base_radii=(r1, r2),
        mesh_stiffness=km, mesh_damping=2.0 * d.mesh_damping_ratio * math.sqrt(km * me),
        half_backlash=0.5 * pair.transverse_backlash_along_loa,
        bearing_xx=d.bearing_stiffness_ratio * km,
        stiffness_pattern=d.bearing_stiffness_pattern, damping_pattern=d.bearing_damping_pattern,
        shaft_stiffness=ks, shaft_damping=2.0 * d.shaft_damping_ratio * math.sqrt(ks * inertias[0]),
        teeth=pair.teeth, operating_pressure_angle=pair.operating_pressure_angle,
        drag=tuple(d.drag))


@dataclass(frozen=True)
class OperatingSetup:
    """Everything the integrator needs for one operating point.

    Attributes
    ----------
    speed : float
        Driving-gear speed [rad/s].
    outlet_pressure : float
        Absolute outlet pressure [Pa].
    pressure_rise : float
        Outlet minus inlet pressure [Pa].
    overpressure : float
        Peak trapped overpressure [Pa] (thesis Eqn 25).
    load_angles : tuple
        Bearing load angles [rad] of the two gears.
    period : float
        Mesh period [s].
    steps : int
        RK4 steps per mesh period.
    table : ndarray
        (n_table, 6) external-force table [N, N, N m per gear] over the mesh cycle.
    minv : ndarray
        (6, 6) inverse mass matrix [1/kg, 1/(kg m^2)].
    c_bear : ndarray
        (6, 6) damping matrix [N s/m, N m s/rad] of the bearings and shaft, no mesh.
    k_bear : ndarray
        (6, 6) stiffness matrix [N/m, N m/rad] of the bearings and shaft, no mesh.
    q0 : ndarray
        (6,) start displacements [m, rad] from the linear periodic response.
    v0 : ndarray
        (6,) start velocities [m/s, rad/s].
    natural_frequencies : ndarray
        Natural frequencies [Hz] of the linearised model.
    """

    speed: float                # [rad/s]
    outlet_pressure: float      # [Pa] absolute
    pressure_rise: float        # [Pa]
    overpressure: float         # [Pa]
    load_angles: tuple          # [rad]
    period: float               # mesh period [s]
    steps: int
    table: np.ndarray           # (n_table, 6)
    minv: np.ndarray
    c_bear: np.ndarray          # bearings + shaft, no mesh
    k_bear: np.ndarray
    q0: np.ndarray
    v0: np.ndarray
    natural_frequencies: np.ndarray


class DynamicModel:
    """The 6-DOF model of one pump (thesis Eqns 1-8).

    Parameters
    ----------
    inputs : DynamicsInputs
        The inputs of the model.
    pair : GearPair
        The gear pair.
    n_table : int
        Frames of the unit load tables over the mesh cycle.

    Raises
    ------
    ModelError
        Field ``outlet_port_angle`` (port edge inside the mesh zone) or
        ``pressurizing_zone_angle`` (outlet plus pressurizing zone of 180 deg or more).
    """

    def __init__(self, inputs: DynamicsInputs, pair: GearPair, n_table: int = 1024):
        self.inputs = inputs
        self.pair = pair
        self.params = model_parameters(inputs, pair)
        d = inputs
        self.pressurizing_zone_angle = ((d.pressurizing_zone_angle,) * 2
                                        if d.pressurizing_zone_angle is not None
                                        else default_pressurizing_zone_angle(pair))
        self.outlet_zone_angle = d.outlet_port_angle
        ra1, ra2 = pair.tip_radius
        a = pair.center_distance
        lens = math.acos(min(1.0, (a * a + ra1 * ra1 - ra2 * ra2) / (2 * a * ra1)))
        if self.outlet_zone_angle <= lens:
            raise ModelError("outlet_port_angle", f"{math.degrees(self.outlet_zone_angle):.4g} deg",
                             f"the outlet port edge must lie outside the mesh zone "
                             f"(> {math.degrees(lens):.3f} deg)")
        if self.outlet_zone_angle + max(self.pressurizing_zone_angle) >= math.pi:
            raise ModelError("pressurizing_zone_angle",
                             f"{math.degrees(max(self.pressurizing_zone_angle)):.4g} deg",
                             "outlet zone plus pressurizing zone must be < 180 deg")
        slices = d.axial_slices if pair.helix_angle > 0 else 1
        self.tables: UnitLoadTables = unit_load_tables(
            pair, self.params, self.pressurizing_zone_angle, self.outlet_zone_angle, n_table,
            axial_slices=slices)

    def _too_many_steps(self, speed, steps, limiting) -> ModelError:
        """Return the refusal of a point that needs more than MAX_STEPS_PER_PERIOD RK4 steps.

        It is blamed on the input really at fault: a stiff oscillatory mode comes from the mesh
        stiffness and the masses; an over-damped (real) eigenvalue from the bearing damping
        pattern x k_xx / omega, which grows as the speed falls.
        """
        rpm = speed * 60 / (2 * math.pi)
        kind, rate = limiting
        need = f"needs {steps} RK4 steps per mesh period (limit {MAX_STEPS_PER_PERIOD})"
        if kind == "oscillatory":
            return ModelError(
                "mesh_stiffness", f"{self.params.mesh_stiffness:.6g} N/m",
                f"the fastest mode ({rate / (2 * math.pi):.4g} Hz, from the mesh stiffness and "
                f"the gear masses/inertias) {need} at {rpm:.6g} rpm; check {{mesh_stiffness}}, "
                "{masses}, {inertias} and {density}")
        masses = ", ".join(f"{m:.4g}" for m in self.params.masses)
        return ModelError(
            "speed", f"{rpm:.6g} rpm",
            f"too slow for the explicit integrator: the bearing damping (pattern x k_xx / omega) "
            f"on gear masses of {masses} kg makes an over-damped rate of {rate:.4g} 1/s that "
            f"{need}; use higher speeds, or check {{masses}}, "
            "{bearing_stiffness_ratio} and {bearing_damping_pattern}")

    def mesh_frequency(self, speed: float) -> float:
        r"""Return the mesh frequency :math:`z_1\omega/(2\pi)`.

        Parameters
        ----------
        speed : float
            Driving-gear speed [rad/s].

        Returns
        -------
        float
            Mesh frequency [Hz].
        """
        return self.pair.teeth[0] * speed / (2 * math.pi)

    def setup(self, speed: float, outlet_pressure: float, trap: TrappedPressureLaw,
              steps_per_period: int | None = None,
              check_steps: bool = True) -> OperatingSetup:
        """Return the tables, matrices, linear periodic start and step count for one operating point.

        A point the explicit integrator cannot afford is refused; ``check_steps=False`` skips
        that check (modal analyses integrate nothing).

        Parameters
        ----------
        speed : float
            Driving-gear speed [rad/s].
        outlet_pressure : float
            Absolute outlet pressure [Pa].
        trap : TrappedPressureLaw
            The trapped-pressure law (thesis Fig. 12, Eqn 25).
        steps_per_period : int or None
            RK4 steps per mesh period (never below the stability limit); None: the inputs'.
        check_steps : bool
            Refuse a point that needs more than :data:`MAX_STEPS_PER_PERIOD` steps.

        Returns
        -------
        OperatingSetup
            Everything the integrator needs.

        Raises
        ------
        ModelError
            Field ``speed`` or ``mesh_stiffness``: too many RK4 steps per mesh period.
        """
        p = self.params
        dp = outlet_pressure - self.inputs.inlet_pressure
        over = trap.peak_overpressure(speed)
        table = force_table(self.tables, p, speed, dp, over)
        angles = self.inputs.bearing_load_angle
        if angles == "auto":
            angles = static_load_angles(p, table.mean(axis=0))
        m, c, k = p.linear_matrices(speed, angles, in_contact=True)
        period = 1.0 / self.mesh_frequency(speed)
        freq, _, _ = modal_analysis(p, speed, angles)
        stable, limiting = stable_steps(m, c, k, period, return_limit=True)
        if steps_per_period is None:
            steps_per_period = self.inputs.steps_per_mesh_period
        # a user count can refine the step, never go below RK4's stability limit
        steps_per_period = max(steps_per_period or 0, stable)
        if check_steps and steps_per_period > MAX_STEPS_PER_PERIOD:
            raise self._too_many_steps(speed, steps_per_period, limiting)
        per = SAMPLES_PER_PERIOD
        steps = int(math.ceil(max(steps_per_period, per) / per)) * per
        q_mean, coeff = linear_periodic_response(m, c, k, table, period, p.half_backlash,
                                                 p.mesh_stiffness, p.mesh_vector, n_harmonics=64)
        q0, v0 = evaluate_periodic(q_mean, coeff, period, np.array([0.0]))
        mb, cb, kb = p.linear_matrices(speed, angles, in_contact=False)
        return OperatingSetup(speed=speed, outlet_pressure=outlet_pressure, pressure_rise=dp,
                              overpressure=over, load_angles=tuple(angles), period=period,
                              steps=steps, table=table, minv=np.linalg.inv(mb), c_bear=cb,
                              k_bear=kb, q0=q0[0], v0=v0[0], natural_frequencies=freq)


#: RK4 step limits: |h lambda| for (nearly) real eigenvalues (stability boundary 2.785) and
#: for oscillatory ones (accuracy of the fastest mode, which rings after every torque jump;
#: 0.5 keeps bearing-force harmonics within 0.1 % of the step-converged value)
RK4_REAL_LIMIT = 2.5
RK4_OSCILLATORY_LIMIT = 0.5


def stable_steps(m, c, k, period, return_limit: bool = False):
    r"""Return the fixed RK4 steps per period from the eigenvalues of the first-order system.

    The step keeps :math:`|h\lambda|` within :data:`RK4_REAL_LIMIT` for (nearly) real
    eigenvalues and :data:`RK4_OSCILLATORY_LIMIT` for oscillatory ones.

    Parameters
    ----------
    m : ndarray
        (6, 6) mass matrix [kg, kg m^2].
    c : ndarray
        (6, 6) damping matrix [N s/m, N m s/rad].
    k : ndarray
        (6, 6) stiffness matrix [N/m, N m/rad].
    period : float
        Period [s].
    return_limit : bool
        Also return the eigenvalue that sets the step.

    Returns
    -------
    steps : int
        RK4 steps per period.
    limit : tuple
        Only with ``return_limit``: ``(kind, |lambda|)`` [-, 1/s], kind ``"real"``
        (over-damped) or ``"oscillatory"``.

    Raises
    ------
    ModelError
        Field ``dynamic_model``: non-finite eigenvalues.
    """
    a = np.block([[np.zeros((6, 6)), np.eye(6)],
                  [-np.linalg.solve(m, k), -np.linalg.solve(m, c)]])
    lam = np.linalg.eigvals(a)
    if not np.all(np.isfinite(lam)):
        raise ModelError("dynamic_model", "matrices", "the linearised model has non-finite "
                         "eigenvalues; check the masses, stiffnesses and damping patterns")
    real = np.abs(lam.imag) < 0.2 * np.abs(lam.real)
    real_rate = np.max(np.abs(lam[real]), initial=0.0)
    osc_rate = np.max(np.abs(lam[~real]), initial=0.0)
    rate = max(real_rate / RK4_REAL_LIMIT, osc_rate / RK4_OSCILLATORY_LIMIT)
    steps = int(math.ceil(period * rate))
    if not return_limit:
        return steps
    if real_rate / RK4_REAL_LIMIT >= osc_rate / RK4_OSCILLATORY_LIMIT:
        return steps, ("real", float(real_rate))
    return steps, ("oscillatory", float(osc_rate))


def harmonics(signal: np.ndarray, n: int = N_HARMONICS) -> np.ndarray:
    """Return the amplitudes of harmonics 1..n of a signal sampled over exactly one period.

    Parameters
    ----------
    signal : ndarray
        Samples (..., N) [any unit] over one period.
    n : int
        Number of harmonics.

    Returns
    -------
    ndarray
        Amplitudes (..., n) [units of signal].
    """
    spec = np.fft.rfft(signal, axis=-1) / signal.shape[-1]
    return 2.0 * np.abs(spec[..., 1:n + 1])


def true_rms(amplitudes: np.ndarray) -> np.ndarray:
    r"""Return the RMS of a sum of harmonics, :math:`\sqrt{\sum A_v^2 / 2}` (thesis Eqn 22).

    The thesis prints the sum of squares without the root (SEED-NOTES).

    Parameters
    ----------
    amplitudes : ndarray
        Harmonic amplitudes :math:`A_v` (..., n) [units of the signal].

    Returns
    -------
    ndarray
        RMS (...) [units of the signal].
    """
    return np.sqrt(0.5 * np.sum(amplitudes ** 2, axis=-1))


def postprocess(setup: OperatingSetup, params: DynamicParameters, q, v, fm, delta):
    """Return the metrics of one steady-state period (arrays over SAMPLES_PER_PERIOD samples).

    Parameters
    ----------
    setup : OperatingSetup
        The operating point (its bearing matrices).
    params : DynamicParameters
        The model parameters (its half backlash).
    q : ndarray
        (N, 6) displacements [m, rad].
    v : ndarray
        (N, 6) velocities [m/s, rad/s].
    fm : ndarray
        (N,) mesh force [N].
    delta : ndarray
        (N,) dynamic transmission error [m] along the line of action.

    Returns
    -------
    dict
        ``mesh_force`` [N], ``dte`` [m], ``bearing_force`` (2 gears, [LOA, OLOA], N) [N], their
        harmonics 1-5 and true RMS, means, ``contact_loss_fraction`` and
        ``back_contact_fraction`` [-], ``impacts_per_period``.
    """
    b = params.half_backlash
    bearing = np.empty((2, 2, q.shape[0]))  # gear, [LOA (y), OLOA (x)], time
    for i in range(2):
        sl = slice(3 * i, 3 * i + 2)
        force = q[:, sl] @ setup.k_bear[sl, sl].T + v[:, sl] @ setup.c_bear[sl, sl].T
        bearing[i, 0] = force[:, 1]
        bearing[i, 1] = force[:, 0]
    h_mesh = harmonics(fm)
    h_bear = harmonics(bearing)
    in_contact = delta > b
    back = delta < -b
    loss = ~(in_contact | back)
    engaged = in_contact | back
    impacts = int(np.sum(engaged & ~np.roll(engaged, 1)))
    return {
        "mesh_force": fm, "dte": delta, "bearing_force": bearing,
        "mesh_force_harmonics": h_mesh, "mesh_force_rms": float(true_rms(h_mesh)),
        "mesh_force_mean": float(fm.mean()),
        "dte_harmonics": harmonics(delta), "dte_rms": float(true_rms(harmonics(delta))),
        "bearing_force_harmonics": h_bear, "bearing_force_rms": true_rms(h_bear),
        "bearing_force_mean": bearing.mean(axis=-1),
        "contact_loss_fraction": float(loss.mean()), "back_contact_fraction": float(back.mean()),
        "impacts_per_period": impacts,
    }
