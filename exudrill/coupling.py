"""Co-simulation of the drill string and the circulation hydraulics (design guide sec. 4).

The string (:class:`exudrill.simulation.Simulation`, Exudyn) and the finite-volume hydraulics
(:class:`exudrill.hydraulics.transient.HydraulicsModel`) exchange the two records of the
connector (:mod:`exudrill.hydraulics.connector`) in the simulation's pre-step hook:

    string state (q, q' from Exudyn) -> StringKinematics -> hydraulics step -> FluidLoads
        -> mapped to the string's buoyancy form -> FluidField -> string step

Schemes (``CouplingOptions.scheme``, the case option ``coupling``)
    ``explicit`` (default): conventional serial staggered coupling with a first-order structure
    predictor (Farhat & Lesoinne 2000; Piperno & Farhat 2001).  Every ``coupling step``
    ``Dc`` (a multiple ``k`` of the string step) the hydraulics is advanced from ``T`` to
    ``T + Dc`` with the string kinematics of the last accepted string state, its node md
    extrapolated with its velocities (``md + v Dc``); the fluid loads at ``T`` and ``T + Dc``
    are then interpolated linearly in time for the string steps inside the interval, so the
    string sees continuous loads (no jump every ``Dc`` that would excite axial waves).  The
    error is first order in ``Dc`` (tested: it halves when ``Dc`` halves).
    ``one-way``: the hydraulics is driven by the string (surge and swab, pipe displacement,
    bottom-hole volume, rotation) and recorded, but its loads are *not* handed back: the string
    runs exactly as with ``off``.
    ``off``: no hydraulics is built or stepped.  The coupler hands over nothing -- its loads are
    :meth:`FluidLoads.zero <exudrill.hydraulics.connector.FluidLoads.zero>`: no bit pressure
    force, no viscous drag, no pressure or density change -- and the string keeps the model's
    own constant: the case mud at its reference density inside and outside the pipe,
    hydrostatic (the :class:`~exudrill.string.lumped.FluidField` the simulation starts with).
    A run with ``off`` is identical to the mechanics-only :class:`Simulation`.

What flows (explicit scheme), and how it maps onto the string model's buoyancy form
    The lumped string carries *effective* tension (Lubinski 1950; docs/string_dynamics.md
    sec. 1.3).  ``buoyancy="factor"`` (the seed's form, default): the string takes the *local*
    densities inside and outside the pipe at every node (a heavier mud front changes the
    effective weight ``g (m' + rho_i A_i - rho_o A_o)`` and the wall normal force as it passes;
    seed sec. 2.3.3) and the bit pressure force of seed eq. (21), ``F = p_bha A_bit``, in
    effective-tension form: the hydrostatic part of ``p_bha`` *is* the buoyancy the factor
    form already contains (Archimedes' force on the string is the pressure on its end,
    Lubinski 1950), so the string gets the remainder

        F_bit = (p_bha - p_hs) pi/4 d_bit^2,
        p_hs = p(top wet node) + sum_e rho_o,e g dtvd_e      (down the annulus to the bit),

    the circulating (annular friction), surge/swab and compression part of the bottom-hole
    pressure at the bit.  Pumping therefore pushes the string up and reduces the WOB.  The
    viscous torque of the annular mud (Couette, yield stress included) is handed over per node;
    the axial viscous drag is not (the factor form also omits the circulating pressure
    gradients along the pipe, which cancel the bore friction on the pipe wall).
    ``buoyancy="pressure_area"``: the string takes the node pressures (absolute; only their
    differences along each element enter), the densities (lateral weight), the full axial drag
    (bore friction plus the pipe's share of the annular friction) and the torque drag; the end
    condition of the effective tension already holds the bit pressure, so ``F_bit = 0``.
    In both forms the hydraulics is driven by the string's node md (relative to the initial
    equilibrium, so the static stretch is not mistaken for drilled hole), axial velocities
    (surge and swab, annulus level), rotation rates (Couette torque) and bit md (the
    bottom-hole volume grows as the bit drills; seed sec. 2.2.3).

Coupling step and the hydraulic CFL limit
    The hydraulics transport is exact for any step, but an explicit coupling step must not let a
    front skip string elements unseen: the coupling Courant number
    ``Co = u Dc / L`` (``u`` the largest mud velocity relative to the pipe in a bore or annulus
    cell at the scenario's largest pump rate and trip speed, ``L`` the cell length) must not
    exceed ``max_courant`` (default 1).  Cells shorter than half the median cell (the bit and
    stabiliser elements, a few tenths of a metre to 2 m) are left out: a front crosses them in
    a fraction of a second and their weight is negligible.  A larger step is a
    :class:`~exudrill.errors.ConfigError` naming the limit.

Budgets (:class:`EnergyBudget`, hydraulic mass)
    The hydraulic component masses (cells and tanks) are checked against their initial values
    every coupling step (conserved to round-off by the flux form of seed eq. 13).  The
    mechanical energy balance integrates, by the trapezoidal rule over the accepted string steps,
    the power of every generalized force of the lumped model (computed independently of its
    force function): top-drive motor, hook line, gravity and buoyancy, wall friction, bit-rock,
    fluid loads, and the damping; kinetic plus elastic energy must equal their work.  For the
    beam string, :class:`BeamCouplingBudget` does the same on the terms of
    :func:`exudrill.string.beam_energy.coupling_powers`.

References
----------
Dadfar, R. et al. (2019). Drilling Library: a Modelica library for the simulation of well
    construction (the seed paper), sec. 2.2.3 (eq. 21), 2.3.3.
Farhat, C., Lesoinne, M. (2000). Two efficient staggered algorithms for the serial and parallel
    solution of three-dimensional nonlinear transient aeroelastic problems. Comput. Methods
    Appl. Mech. Eng. 182, 499-515.
Piperno, S., Farhat, C. (2001). Partitioned procedures for the transient solution of coupled
    aeroelastic problems - Part II: energy transfer analysis and three-dimensional
    applications. Comput. Methods Appl. Mech. Eng. 190, 3147-3170.
Lubinski, A. (1950). A study of the buckling of rotary drilling strings. API Drilling and
    Production Practice (effective tension and buoyancy).
"""

from __future__ import annotations

import math
import time as clock
from dataclasses import dataclass, replace

import numpy as np

from . import variables as catalogue
from .case import COUPLING_SCHEMES
from .errors import ConfigError, ExudrillError, ModelError, SolverError
from .hydraulics.boundaries import OpenTop, Pump, Tank
from .hydraulics.connector import FluidLoads, StringKinematics
from .hydraulics.grid import ANNULUS, PIPE, build_flow_path
from .hydraulics.recorder import PROFILES as HYDRAULIC_PROFILES
from .hydraulics.recorder import SERIES as HYDRAULIC_SERIES
from .hydraulics.transient import HydraulicsModel, HydraulicsOptions
from .results import Results, ResultsRecorder
from .string import beam_energy as _beam_energy

GRAVITY = 9.80665  # m/s^2, standard gravity (as the string and hydraulics models)

# -- catalogue entries of the coupled run -------------------------------------------------------
for _name, _quantity, _unit, _long in (
        ("bit_pressure_force", "force", "kN",
         "bit pressure force on the string (seed eq. 21 as handed over, positive up)"),
        ("bit_flow", "flow_rate", "L/min", "mud flow rate through the bit nozzles"),
        ("bit_pressure_drop", "pressure", "bar",
         "pressure drop across the bit (bore minus annulus at the bit)"),
        ("hydraulic_mass_error", "dimensionless", "",
         "relative change of the total mud mass, cells and tanks"),
        ("mud_torque", "torque", "kN*m", "viscous torque of the mud on the string (total)")):
    catalogue.register(catalogue.Variable(_name, _quantity, _unit, _long, "time_series"))
for _name, _long in (("flow_rate", "mud flow rate in the string bore (relative to the pipe, "
                                   "positive down)"),
                     ("annulus_flow_rate", "mud flow rate in the annulus (relative to the "
                                           "pipe, positive up)")):
    catalogue.register(catalogue.Variable(_name, "flow_rate", "L/min", _long, "profile"))

#: Time series the coupled run adds to the mechanics (when the hydraulics runs).
COUPLED_SERIES = HYDRAULIC_SERIES + ("bit_flow", "bit_pressure_drop", "bit_pressure_force",
                                     "hydraulic_mass_error", "mud_torque")
#: Profiles the coupled run adds (when profiles are recorded).
COUPLED_PROFILES = HYDRAULIC_PROFILES + ("flow_rate", "annulus_flow_rate")


def _positive(value, key, unit):
    if isinstance(value, bool) or not isinstance(value, (int, float)) \
            or not math.isfinite(value) or value <= 0:
        raise ConfigError(f"must be a positive number of {unit}, got {value!r}", key=key)


@dataclass(frozen=True)
class CouplingOptions:
    """Options of the string-hydraulics coupling.

    Parameters
    ----------
    scheme : {"explicit", "one-way", "off"}
        See the module docstring.
    step : float
        Coupling step ``Dc`` [s]: the hydraulics is stepped every ``k = Dc / dt`` string steps
        (``dt`` the solver step; ``Dc`` must be a multiple of it).
    max_courant : float
        Largest allowed coupling Courant number ``u Dc / L`` [-], > 0.
    record_profiles : bool
        Record the hydraulics' time x md profiles (pressure, density, ...).
    energy_budget : bool
        Integrate the mechanical energy balance (costs about a force evaluation per step).
    exchange_interval : float
        Largest time between two updates of the node loads (densities, pressures, drag) the
        string reads [s]; they are interpolated in time at that rate, the bit pressure force
        at every string step.
    still_rotation : float
        Mean rotation rates below this count as at rest for the mud's viscous torque [rad/s]
        (default 0.01, about 0.1 rpm): the yield stress of a gelled mud around a pipe that
        does not turn is a static stress (the wall friction holds far more), not a drag; as
        a load it would follow the sign of the pipe's creep and chatter.
    """

    scheme: str = "explicit"
    step: float = 0.5
    max_courant: float = 1.0
    record_profiles: bool = True
    energy_budget: bool = False
    exchange_interval: float = 0.1
    still_rotation: float = 0.01

    def __post_init__(self):
        if self.scheme not in COUPLING_SCHEMES:
            raise ConfigError(f"unknown coupling scheme {self.scheme!r}; valid: "
                              f"{', '.join(COUPLING_SCHEMES)}", key="coupling")
        _positive(self.step, "coupling_step", "s")
        _positive(self.max_courant, "max_courant", "-")
        for name, unit in (("exchange_interval", "s"), ("still_rotation", "rad/s")):
            value = getattr(self, name)
            if isinstance(value, bool) or not isinstance(value, (int, float)) \
                    or not math.isfinite(value) or value < 0:
                raise ConfigError(f"must be >= 0 {unit}, got {value!r}", key=name)


@dataclass(frozen=True)
class HydraulicsSetup:
    """How the circulation system of a run is built from its well, string and muds.

    Parameters
    ----------
    tank_volume : float
        Initial mud volume of each tank [m^3].
    tank_temperature : float or None
        Tank mud temperature [K]; None: the well's surface temperature.
    pump_ramp_rate : float
        Largest rate of change of the pump flow [m^3/s^2]; the default (0.1, 0 to 2000 L/min
        in a third of a second) lets the scenario's ramps govern.
    max_flow_rate : float
        The pump's largest flow [m^3/s].
    open_top_length : float
        Length of the open-top vessel above the annulus [m]; it limits the upward string
        travel of one run (docs/hydraulics_transient.md).
    thermal : bool
        Solve the energy balance (formation heat exchange, seed eq. 10).
    returns_to_first_tank : bool
        With two tanks: returns go to tank 1 (a displacement that keeps tank 2 pure); else they
        follow the suction valve.
    bit_valve : {"open", "float", "closed"}
        See :class:`~exudrill.hydraulics.transient.HydraulicsOptions`.
    max_cell_length : float or None
        Split string elements into hydraulic cells no longer than this [m].
    """

    tank_volume: float = 200.0
    tank_temperature: float | None = None
    pump_ramp_rate: float = 0.1
    max_flow_rate: float = 0.1
    open_top_length: float = 40.0
    thermal: bool = True
    returns_to_first_tank: bool = True
    bit_valve: str = "open"
    max_cell_length: float | None = None

    def __post_init__(self):
        for name, unit in (("tank_volume", "m^3"), ("pump_ramp_rate", "m^3/s^2"),
                           ("max_flow_rate", "m^3/s"), ("open_top_length", "m")):
            _positive(getattr(self, name), name, unit)
        if self.tank_temperature is not None:
            _positive(self.tank_temperature, "tank_temperature", "K")
        if self.max_cell_length is not None:
            _positive(self.max_cell_length, "max_cell_length", "m")


def build_hydraulics(geometry, well, muds, setup: HydraulicsSetup | None = None, *,
                     total_flow_area=None, hole_bottom_md=None) -> HydraulicsModel:
    """The transient circulation model of a string in a well.

    Parameters
    ----------
    geometry : StringGeometry
        The string's discretisation (the hydraulic cells are its elements).
    well : Well or None
        Trajectory and hole depth; None for synthetic geometries (give ``hole_bottom_md``).
    muds : Mud or (Mud, Mud)
        The first tank's mud (it fills the well at the start) and an optional second one.
    setup : HydraulicsSetup, optional
    total_flow_area : float, optional
        Bit nozzle area [m^2] (seed eq. 19); None: no nozzle loss.
    hole_bottom_md : float, optional
        Hole bottom [m]; default the well's depth.

    Returns
    -------
    HydraulicsModel
    """
    setup = setup or HydraulicsSetup()
    muds = [m for m in (muds if isinstance(muds, (tuple, list)) else (muds,)) if m is not None]
    if well is not None:
        temperature = float(well.formation_temperature(np.array([0.0]))[0])
    else:
        temperature = HydraulicsOptions().surface_temperature
    if setup.tank_temperature is not None:
        temperature = setup.tank_temperature
    tanks = tuple(Tank(f"tank_{k + 1}", mud, setup.tank_volume, temperature)
                  for k, mud in enumerate(muds))
    path = build_flow_path(geometry, well, open_top_length=setup.open_top_length,
                           hole_bottom_md=hole_bottom_md, max_cell_length=setup.max_cell_length)
    options = HydraulicsOptions(
        thermal=setup.thermal, total_flow_area=total_flow_area, bit_valve=setup.bit_valve,
        return_fraction=0.0 if (len(tanks) == 2 and setup.returns_to_first_tank) else None)
    return HydraulicsModel(path, tanks, pump=Pump(ramp_rate=setup.pump_ramp_rate,
                                                  max_flow_rate=setup.max_flow_rate),
                           outlet=OpenTop(), options=options)


# -- the pure functions of the exchange ---------------------------------------------------------
def string_kinematics(node_md, q, qt, q_initial, predict: float = 0.0,
                      model=None) -> StringKinematics:
    """The connector record of a lumped string state.

    Parameters
    ----------
    node_md : ndarray (n+1,)
        Reference md of the nodes [m] (the hydraulics' flow path was built there).
    q, qt : ndarray (2(n+1),)
        Coordinates ``[u0, phi0, u1, ...]`` [m, rad] and rates [m/s, rad/s].
    q_initial : ndarray (2(n+1),)
        Coordinates at t = 0: node md are taken relative to the initial equilibrium, so the
        static stretch of the string is not mistaken for string travel.
    predict : float
        Extrapolate the node md by ``v * predict`` [s] (the explicit scheme's predictor).
    model : optional
        The string model whose ``node_kinematics(q, qt)`` reads the coordinates (the beam
        string's are not ``[u0, phi0, ...]``); default the lumped layout.

    Returns
    -------
    StringKinematics
    """
    if model is None:
        u, v, w = q[0::2], qt[0::2], qt[1::2]
        u0 = q_initial[0::2]
    else:
        u, v, _, w = model.node_kinematics(q, qt)
        u0 = model.node_kinematics(q_initial, np.zeros_like(q_initial))[0]
    u = np.asarray(u, dtype=float)
    v = np.asarray(v, dtype=float)
    md = np.asarray(node_md, dtype=float) + (u - np.asarray(u0, dtype=float)) + v * predict
    return StringKinematics(md, v.copy(), np.array(w, dtype=float), float(md[-1]))


def hydrostatic_bit_pressure(loads: FluidLoads, node_tvd) -> float:
    """Gauge hydrostatic annulus pressure at the bit implied by the local densities [Pa].

    ``p(top wet node) + sum_e rho_o,e g dtvd_e`` from the first node below the mud level down
    to the bit, ``rho_o,e`` the element mean of the node densities (the densities the factor
    form of the string model uses); starting from the hydraulics' pressure at the first wet
    node puts the free surface exactly where the hydraulics has it.

    Parameters
    ----------
    loads : FluidLoads
        Annulus pressures [Pa abs] and densities [kg/m^3] at the nodes.
    node_tvd : ndarray (n+1,)
        True vertical depth of the nodes at their current md [m].
    """
    rho = np.asarray(loads.density_outside, dtype=float)
    wet = np.flatnonzero(rho > 0.0)
    if wet.size == 0:
        return 0.0
    first = int(wet[0])
    rho_e = 0.5 * (rho[first:-1] + rho[first + 1:])
    head = float(np.sum(rho_e * GRAVITY * np.diff(np.asarray(node_tvd, float)[first:])))
    return float(loads.pressure_outside[first] - loads.atmospheric_pressure) + head


def string_loads(loads: FluidLoads, node_tvd, bit_diameter: float, buoyancy: str
                 ) -> FluidLoads:
    """The hydraulics' loads mapped onto the string model's buoyancy form (module docstring).

    Parameters
    ----------
    loads : FluidLoads
        From :meth:`HydraulicsModel.fluid_loads` at the string's current node md.
    node_tvd : ndarray (n+1,)
        tvd of the nodes at their current md [m].
    bit_diameter : float
        [m].
    buoyancy : {"factor", "pressure_area"}
        The string model's form.

    Returns
    -------
    FluidLoads
        What the string's :class:`~exudrill.string.lumped.FluidField` receives.
    """
    zero = np.zeros_like(loads.axial_drag_per_length)
    if buoyancy == "factor":
        p_bit = float(loads.pressure_outside[-1] - loads.atmospheric_pressure)
        force = (p_bit - hydrostatic_bit_pressure(loads, node_tvd)) * 0.25 * math.pi \
            * bit_diameter**2
        drag = zero
    elif buoyancy == "pressure_area":
        force = 0.0
        drag = loads.axial_drag_per_length
    else:
        raise ConfigError(f"unknown buoyancy form {buoyancy!r}; valid: factor, pressure_area",
                          key="buoyancy")
    return replace(loads, bit_pressure_force=float(force), axial_drag_per_length=drag)


@dataclass(frozen=True)
class CourantCheck:
    """The coupling Courant number of a run (see :func:`coupling_courant`)."""

    courant: float
    limit_step: float
    cell: int
    kind: str
    md: float
    length: float
    velocity: float


def coupling_courant(path, step: float, max_flow: float, max_trip_speed: float
                     ) -> CourantCheck:
    """Largest coupling Courant number ``u Dc / L`` over the bore and annulus cells.

    Parameters
    ----------
    path : FlowPath
        The hydraulic grid.
    step : float
        Coupling step ``Dc`` [s].
    max_flow : float
        Largest pump flow of the run [m^3/s].
    max_trip_speed : float
        Largest string speed of the run [m/s] (its displaced volume adds to the annulus flow).

    Returns
    -------
    CourantCheck
        The number, the step at which it would be 1, and the limiting cell.
    """
    kind = path.kind
    cells = np.flatnonzero((kind == PIPE) | (kind == ANNULUS))
    length = path.length[cells]
    keep = length >= 0.5 * np.median(length)
    cells, length = cells[keep], length[keep]
    area = path.area[cells]
    displaced = np.where(kind[cells] == ANNULUS,
                         0.25 * math.pi * path.pipe_outer_diameter[cells]**2, 0.0)
    velocity = (max_flow + max_trip_speed * displaced) / area + max_trip_speed
    transit = length / np.maximum(velocity, 1e-300)
    worst = int(np.argmin(transit))
    cell = int(cells[worst])
    return CourantCheck(courant=float(step / transit[worst]), limit_step=float(transit[worst]),
                        cell=cell, kind="bore" if kind[cell] == PIPE else "annulus",
                        md=float(path.md_centre[cell]), length=float(length[worst]),
                        velocity=float(velocity[worst]))


def check_coupling_step(path, options: CouplingOptions, solver_step: float, max_flow: float,
                        max_trip_speed: float, source: str | None = None) -> CourantCheck:
    """Validate the coupling step: a multiple of the solver step, within the CFL limit.

    Raises
    ------
    ConfigError
        Naming ``coupling_step``, the limit and the cell that sets it.
    """
    ratio = options.step / solver_step
    if abs(ratio - round(ratio)) > 1e-6 * max(ratio, 1.0) or round(ratio) < 1:
        raise ConfigError(f"coupling_step {options.step:g} s must be a whole multiple of the "
                          f"solver step {solver_step:g} s", source, "options.coupling_step")
    check = coupling_courant(path, options.step, max_flow, max_trip_speed)
    if check.courant > options.max_courant * (1.0 + 1e-9):
        raise ConfigError(
            f"coupling_step {options.step:g} s exceeds the hydraulic CFL limit "
            f"{options.max_courant * check.limit_step:.3g} s (Courant number "
            f"{check.courant:.3g} > {options.max_courant:g}: {check.kind} cell of "
            f"{check.length:.3g} m at md {check.md:.0f} m, mud velocity {check.velocity:.3g} "
            f"m/s at {max_flow * 60000:.0f} L/min and {max_trip_speed:.3g} m/s trip speed); "
            f"use coupling_step <= {options.max_courant * check.limit_step:.3g} s",
            source, "options.coupling_step")
    return check


def face_flow_profiles(model: HydraulicsModel, node_md) -> tuple[np.ndarray, np.ndarray]:
    """Bore and annulus flow rates at the string nodes [m^3/s] (relative to the pipe).

    The face flows of the bore cells (positive down) and of the annulus cells (positive up),
    interpolated linearly in md from the faces (which move with the string) to ``node_md``.
    """
    path = model.path
    flows = model.face_flows
    shift = float(np.asarray(node_md)[-1] - path.bit_md)
    pipe = path.cells_of(PIPE)
    pipe_md = np.append(path.md_in[pipe], path.md_out[pipe[-1]]) + shift
    pipe_q = flows[np.append(pipe, pipe[-1] + 1)]
    annulus = path.cells_of(ANNULUS)
    ann_md = np.append(path.md_in[annulus], path.md_out[annulus[-1]]) + shift
    ann_q = flows[np.append(annulus, annulus[-1] + 1)]
    return (np.interp(node_md, pipe_md, pipe_q),
            np.interp(node_md, ann_md[::-1], ann_q[::-1]))


def cell_profiles(model: HydraulicsModel, node_md, loads: FluidLoads) -> dict:
    """The hydraulics' recorded profiles at the string nodes (the names of
    :data:`exudrill.hydraulics.recorder.PROFILES`).

    Pressures and densities are those of ``loads`` (:meth:`HydraulicsModel.fluid_loads` at the
    same node md, which interpolates the pressures hydrostatically beyond the end cells);
    temperatures and solids fractions are interpolated linearly in md between the centres of
    the bore cells and of the bottom-hole, annulus and open-top cells, as
    :meth:`HydraulicsModel.profiles` does (the open-top vessel referred to its inlet face),
    without evaluating the pressures twice.
    """
    path = model.path
    centre = model.cell_md()
    if path.open_top >= 0:
        # the free-surface vessel is referred to its inlet face (its md_out is the flow line)
        top = path.open_top
        centre[top] = 2.0 * centre[top] - path.md_out[top]
    solids = model.solids_fraction()
    bore = path.cells_of(PIPE)
    outside = np.concatenate([[path.bottom_hole], path.cells_of(ANNULUS),
                              [path.open_top] if path.open_top >= 0 else []]).astype(int)

    def along(cells, values):
        order = np.argsort(centre[cells])
        return np.interp(node_md, centre[cells][order], values[cells][order])

    return {"pressure": loads.pressure_inside, "annulus_pressure": loads.pressure_outside,
            "density": loads.density_inside, "annulus_density": loads.density_outside,
            "temperature": along(bore, model.temperature),
            "annulus_temperature": along(outside, model.temperature),
            "solids_fraction": along(bore, solids), "annulus_solids_fraction": along(outside,
                                                                                     solids)}


# -- the coupler ---------------------------------------------------------------------------------
class _Snapshot:
    """Hydraulic outputs at one time: series values and node profiles (for interpolation)."""

    __slots__ = ("time", "series", "profiles")

    def __init__(self, time, series, profiles):
        self.time = time
        self.series = series
        self.profiles = profiles


class Coupler:
    """Couples a :class:`~exudrill.simulation.Simulation` with a hydraulics model.

    Parameters
    ----------
    simulation : Simulation
        The string (built or not); the coupler registers its hooks on it.
    hydraulics : HydraulicsModel or None
        None only with ``scheme="off"``.
    options : CouplingOptions

    Notes
    -----
    Use through :class:`CoupledSimulation`; :meth:`prepare` must run before the string's
    initial equilibrium is computed, so that the run starts in equilibrium with the coupled
    fluid loads.
    """

    def __init__(self, simulation, hydraulics: HydraulicsModel | None,
                 options: CouplingOptions | None = None):
        self.simulation = simulation
        self.hydraulics = hydraulics
        self.options = options or CouplingOptions()
        if self.options.scheme != "off" and hydraulics is None:
            raise ConfigError(f"coupling {self.options.scheme!r} needs a hydraulics model",
                              key="coupling")
        geometry = simulation.geometry
        self.node_md = geometry.node_md.copy()
        self.bit_diameter = float(geometry.bit_diameter)
        self.buoyancy = simulation.options.buoyancy
        self.feedback = self.options.scheme == "explicit"
        #: The loads handed to the string at the latest coupling time (FluidLoads.zero until
        #: a hydraulics step; always with ``off``) and the hydraulics' own record before the
        #: mapping onto the string's buoyancy form.
        self.loads = FluidLoads.zero(self.node_md)
        self.hydraulic_loads: FluidLoads | None = None
        self._tvd = None
        self._field_time = -math.inf
        self.error: ExudrillError | None = None
        self.timings = {"hydraulics": 0.0, "fluid_loads": 0.0, "exchange": 0.0,
                        "recording": 0.0}
        self.hydraulic_steps = 0
        self.max_mass_error = 0.0
        self._q_initial = None
        self._bottom_initial = math.inf
        self._drive_bit = math.nan
        self._last_phi = None
        self._time = 0.0            # hydraulics time T_h
        self._previous_time = 0.0   # T_prev
        self._start = None          # (string loads at T_prev, at T_h)
        self._snapshots = None      # (snapshot at T_prev, at T_h)
        self._last_accepted = 0.0
        self._next_output = 0.0
        self._initial_mass = None
        self._recorder = None

    # ------------------------------------------------------------------ set-up
    def prepare(self):
        """Hand the initial fluid loads to the string (before its initial equilibrium)."""
        if self.hydraulics is None:
            return
        sim = self.simulation
        self._initial_mass = float(np.sum(self.hydraulics.component_masses()))
        kinematics = StringKinematics.at_rest(self.node_md)
        mapped = self._string_loads(kinematics)
        if self.feedback:
            sim.fluid.update(mapped)
        self._start = (mapped, mapped)

    def attach(self):
        """Register the hooks on the simulation (after :meth:`prepare`)."""
        if self.hydraulics is not None:
            self.simulation.add_hook(pre_step=self._pre_step, post_step=self._post_step)

    def _tvd_table(self):
        """(md, tvd) of the flow path every metre from above the rig floor (string pulled
        up by the open-top length) to below the hole bottom (drilled hole): a trajectory
        query costs about 0.2 ms, the table lookup a few microseconds; linear between 1 m
        samples, the error is below 1 mm for doglegs of a few degrees per 30 m."""
        if self._tvd is None:
            path = self.hydraulics.path
            top = float(path.geometry.node_md[0]) - path.length[path.open_top] - 10.0 \
                if path.open_top >= 0 else float(path.geometry.node_md[0]) - 50.0
            bottom = float(path.hole_bottom_md) + 200.0
            md = np.linspace(top, bottom, int(np.ceil(bottom - top)) + 1)
            self._tvd = (md, np.asarray(path.tvd(md), dtype=float))
        return self._tvd

    def _string_loads(self, kinematics) -> FluidLoads:
        started = clock.perf_counter()
        loads = self.hydraulics.fluid_loads(kinematics)
        tvd = np.interp(kinematics.node_md, *self._tvd_table())
        mapped = string_loads(loads, tvd, self.bit_diameter, self.buoyancy)
        self.loads = mapped
        self.hydraulic_loads = loads
        self.timings["fluid_loads"] += clock.perf_counter() - started
        return mapped

    # ------------------------------------------------------------------ recording
    def start_recording(self, q0, output_interval: float, step: float):
        """Record the hydraulics at t = 0 (the string's initial state ``q0``) and then every
        ``output_interval`` [s] at the string's output times (solver step ``step`` [s])."""
        self._q_initial = np.asarray(q0, dtype=float).copy()
        self._output_interval = float(output_interval)
        self._step = float(step)
        if self.hydraulics is None:
            return
        self._bottom_initial = float(self.simulation.model.state.bottom_md)
        self._drive_bit = float(self.hydraulics.path.bit_md)
        kinematics = StringKinematics.at_rest(self.node_md)
        snapshot = self._snapshot(0.0, kinematics)
        self._snapshots = (snapshot, snapshot)
        profiles = ({name: self.node_md for name in COUPLED_PROFILES}
                    if self.options.record_profiles else None)
        self._recorder = ResultsRecorder(COUPLED_SERIES, profiles)
        self._record(0.0)
        self._next_output = self._output_interval

    def _snapshot(self, time, kinematics) -> _Snapshot:
        started = clock.perf_counter()
        m = self.hydraulics
        volumes = list(m.tank_volumes) + [0.0]
        densities = list(m.tank_densities) + [0.0]
        raw = self.hydraulic_loads
        tributary = np.zeros(self.node_md.size)
        h = np.diff(self.node_md)
        tributary[:-1] += 0.5 * h
        tributary[1:] += 0.5 * h
        mass = float(np.sum(m.component_masses()))
        error = (mass - self._initial_mass) / self._initial_mass
        self.max_mass_error = max(self.max_mass_error, abs(error))
        series = {
            "standpipe_pressure": m.standpipe_pressure,
            "bottomhole_pressure": m.bottom_hole_pressure,
            "ecd": m.ecd, "flow_in": m.flow_in, "flow_out": m.flow_out,
            "annulus_level": m.annulus_level, "mixing_fraction": m.mixing_fraction,
            "tank_1_volume": volumes[0], "tank_2_volume": volumes[1],
            "tank_1_density": densities[0], "tank_2_density": densities[1],
            "bit_flow": float(m.face_flows[m.path.bottom_hole]),
            "bit_pressure_drop": float(raw.pressure_inside[-1] - raw.pressure_outside[-1]),
            "bit_pressure_force": float(self.loads.bit_pressure_force) if self.feedback
            else 0.0,
            "hydraulic_mass_error": error,
            "mud_torque": float(np.sum(raw.torque_drag_per_length * tributary)),
        }
        profiles = None
        if self.options.record_profiles:
            profiles = cell_profiles(m, kinematics.node_md, raw)
            bore, annulus = face_flow_profiles(m, kinematics.node_md)
            profiles["flow_rate"] = bore
            profiles["annulus_flow_rate"] = annulus
        self.timings["recording"] += clock.perf_counter() - started
        return _Snapshot(time, series, profiles)

    def _record(self, t):
        started = clock.perf_counter()
        before, after = self._snapshots
        span = after.time - before.time
        w = 1.0 if span <= 0.0 else min(max((t - before.time) / span, 0.0), 1.0)
        series = {k: (1.0 - w) * before.series[k] + w * after.series[k] for k in before.series}
        profiles = None
        if before.profiles is not None:
            profiles = {k: (1.0 - w) * before.profiles[k] + w * after.profiles[k]
                        for k in COUPLED_PROFILES}
        self._recorder.record(t, series, profiles)
        self.timings["recording"] += clock.perf_counter() - started

    def finish(self, mechanics: Results) -> Results:
        """Merge the recorded hydraulics into the mechanics' results."""
        metadata = {"coupling": self.options.scheme, "coupling_step": self.options.step,
                    "buoyancy": self.buoyancy}
        if self._recorder is None:
            return Results(mechanics.time, dict(mechanics.series), dict(mechanics.profiles),
                           dict(mechanics.profile_md), {**mechanics.metadata, **metadata})
        hydraulic = self._recorder.finish()
        metadata.update({"hydraulic_steps": self.hydraulic_steps,
                         "hydraulic_cells": int(self.hydraulics.path.cell_count),
                         "max_hydraulic_mass_error": self.max_mass_error,
                         "coupling_timings": dict(self.timings)})
        time = mechanics.time
        series = dict(mechanics.series)
        profiles = dict(mechanics.profiles)
        axes = dict(mechanics.profile_md)
        same = hydraulic.time.shape == time.shape and np.allclose(hydraulic.time, time,
                                                                  rtol=0, atol=1e-9)
        for name, values in hydraulic.series.items():
            series[name] = values if same else np.interp(time, hydraulic.time, values)
        for name, values in hydraulic.profiles.items():
            if not same:
                values = np.stack([np.interp(time, hydraulic.time, column)
                                   for column in values.T], axis=1)
            profiles[name] = values
            axes[name] = hydraulic.profile_md[name]
        return Results(time, series, profiles, axes, {**mechanics.metadata, **metadata})

    # ------------------------------------------------------------------ hooks
    def _pre_step(self, t, simulation):
        if self.error is not None:
            return False
        try:
            if t > self._time + 1e-9 * self.options.step:
                self._advance(simulation)
            if self.feedback:
                self._interpolate(t, simulation)
        except ExudrillError as exc:
            self.error = exc
            return False
        return True

    def _advance(self, simulation):
        """Step the hydraulics from T_h to T_h + Dc with the last accepted string state."""
        started = clock.perf_counter()
        q, qt = simulation.system.state(copy=True)
        new_time = self._time + self.options.step
        ahead = new_time - self._last_accepted
        drive = self._drive_kinematics(simulation.model.state, new_time)
        rotation = self._mean_rotation(q, qt)
        setpoints = simulation.scenario.setpoints(new_time)
        tank = float(setpoints.mixing_fraction) if len(self.hydraulics.tanks) == 2 else None
        self.hydraulics.step(new_time - self._time, replace(drive, rotation_rate=rotation),
                             pump_flow=float(setpoints.flow_rate), tank_fraction=tank)
        self.timings["hydraulics"] += clock.perf_counter() - started
        self.hydraulic_steps += 1
        actual = string_kinematics(self.node_md, q, qt, self._q_initial, predict=ahead,
                                   model=simulation.model)
        mapped = self._string_loads(replace(actual, rotation_rate=rotation))
        self._start = (self._start[1], mapped)
        self._previous_time, self._time = self._time, new_time
        if self._recorder is not None:
            self._snapshots = (self._snapshots[1], self._snapshot(new_time, actual))

    def _drive_kinematics(self, state, time) -> StringKinematics:
        """The rigid-body string motion that drives the hydraulics at ``time`` (module docs).

        The bit follows the hook set-point (block position: the scenario's at ``time``, or
        the autodriller's extrapolated) but cannot go below the hole bottom of the bit-rock
        model (extrapolated at the ROP); the velocity is the change of that position over
        the coupling step.
        """
        path = self.hydraulics.path
        ahead = time - state.reference_time
        scenario = self.simulation.scenario
        now = scenario.setpoints(state.reference_time)
        if now.wob_control:   # the autodriller moves the block: extrapolate its motion
            hook = state.hook_position + state.hook_velocity * ahead
        else:                 # a scheduled motion: the set-point at ``time`` (plus the offset
            # a WOB-controlled drill step left between the schedule and the block)
            offset = state.hook_position - float(now.block_position)
            hook = float(scenario.setpoints(time).block_position) + offset
        bit = path.bit_md + hook
        if math.isfinite(state.bottom_md) and math.isfinite(self._bottom_initial):
            hole = path.hole_bottom_md + (state.bottom_md + state.rop * ahead
                                          - self._bottom_initial)
            bit = min(bit, hole)
        velocity = (bit - self._drive_bit) / self.options.step
        self._drive_bit = bit
        shift = bit - path.bit_md
        return StringKinematics(self.node_md + shift, np.full(self.node_md.size, velocity),
                                np.zeros(self.node_md.size), bit)

    def _mean_rotation(self, q, qt) -> np.ndarray:
        """Rotation rates averaged over the last coupling interval [rad/s] (the instantaneous
        ones at the first step); below ``still_rotation`` zero."""
        _, _, angle, omega = self.simulation.model.node_kinematics(q, qt)
        phi = np.array(angle, dtype=float)
        if self._last_phi is None:
            rate = np.array(omega, dtype=float)
        else:
            span = self._last_accepted - self._last_phi[0]
            rate = (phi - self._last_phi[1]) / span if span > 0 else np.array(omega, float)
        self._last_phi = (self._last_accepted, phi)
        return np.where(np.abs(rate) < self.options.still_rotation, 0.0, rate)

    def _interpolate(self, t, simulation):
        """Fluid loads at the string step's end time ``t``, linear between T_prev and T_h.

        The bit pressure force (a scalar the string reads directly) every step; the node
        arrays every ``exchange_interval`` of simulated time (writing them makes the string
        model recompute its weights), and always at the coupling times.
        """
        started = clock.perf_counter()
        before, after = self._start
        span = self._time - self._previous_time
        w = 1.0 if span <= 0.0 else min(max((t - self._previous_time) / span, 0.0), 1.0)
        fluid = simulation.fluid
        fluid.bit_pressure_force = (1.0 - w) * before.bit_pressure_force \
            + w * after.bit_pressure_force
        due = t >= self._field_time + self.options.exchange_interval - 1e-9 \
            or t >= self._time - 1e-9 or t < self._field_time
        if due:
            for name in ("pressure_inside", "pressure_outside", "density_inside",
                         "density_outside", "axial_drag_per_length", "torque_drag_per_length"):
                a, b = getattr(before, name), getattr(after, name)
                target = getattr(fluid, name)
                np.subtract(b, a, out=target)
                target *= w
                target += a
            fluid.changed()
            self._field_time = t
        self.timings["exchange"] += clock.perf_counter() - started

    def _post_step(self, t, simulation):
        self._last_accepted = t
        if self._recorder is not None and t >= self._next_output - 0.5 * self._step:
            self._record(t)
            self._next_output += self._output_interval
        return self.error is None


# -- mechanical energy budget ---------------------------------------------------------------------
def axial_fluid_load(model) -> np.ndarray:
    """Gravity and buoyancy axial load per node of a lumped string model [N].

    Written out from docs/string_dynamics.md sec. 1.3 (independently of the model's force
    function): ``factor``: element load ``w_e dz``, ``w_e = g (m' + rho_i A_i - rho_o A_o)``;
    ``pressure_area``: ``m' g dz - A_o dp_o + A_i dp_i``; half to each node; the travelling
    equipment's weight along the top tangent on node 0.
    """
    g = model.geometry
    fluid = model.fluid
    rho_o = 0.5 * (fluid.density_outside[:-1] + fluid.density_outside[1:])
    rho_i = 0.5 * (fluid.density_inside[:-1] + fluid.density_inside[1:])
    displaced = g.internal_area + g.steel_area
    dz = np.diff(g.node_tvd)
    if model.buoyancy == "factor":
        element = model.gravity * (g.linear_mass + rho_i * g.internal_area
                                   - rho_o * displaced) * dz
    else:
        element = (model.gravity * g.linear_mass * dz
                   - displaced * np.diff(fluid.pressure_outside)
                   + g.internal_area * np.diff(fluid.pressure_inside))
    load = np.zeros(model.node_count)
    load[:-1] += 0.5 * element
    load[1:] += 0.5 * element
    load[0] += model.drawworks.block_mass * model.gravity * g.node_tangent[0, 2]
    return load


class EnergyBudget:
    """Mechanical energy balance of the lumped string, integrated over the accepted steps.

    ``E = 1/2 q'^T M q' + 1/2 q^T K_s q`` (kinetic and string elastic energy; the hook line is
    an external force) changes by the work of: the top-drive motor ``tau_m phi_0'``, the hook
    line ``-F_line u_0'``, gravity and buoyancy ``f_g . u'``, the wall friction
    ``sum (f_a u' + f_t r_c phi')``, the bit-rock contact ``-WOB u_n' - TOB phi_n'``, the fluid
    loads ``-F_bit u_n' + sum l (d_a u' + d_t phi')`` and the damping ``-q'^T D_s q'``
    (structural and fluid viscous damping, without the line damper).  Each power is computed
    from the model's public state and parameters (not its force function), so the residual
    ``Delta E - sum W`` checks the equations, the integrator and the coupling together.
    """

    TERMS = ("motor", "hook", "gravity", "friction", "bit", "fluid", "damping")

    def __init__(self, simulation):
        self.simulation = simulation
        self.work = dict.fromkeys(self.TERMS, 0.0)
        self._last = None
        self.initial_energy = None
        self.energy = None

    def _powers(self, t, q, qt):
        model = self.simulation.model
        s = model.sensors(t, q, qt)
        u_t, w = qt[0::2], qt[1::2]
        profiles = model.profiles(t, q, qt)
        rc = model.contact_radius
        fa, ft = model.friction_law.forces(profiles.contact_force, u_t, w * rc,
                                           model.mu_axial, model.mu_rotational,
                                           model.viscous_friction)
        fluid = model.fluid
        tributary = model.tributary
        line_damping = model.drawworks.line_damping
        damping = float(qt @ (model.damping_matrix @ qt)) - line_damping * u_t[0] ** 2
        powers = {
            "motor": s.motor_torque * w[0],
            "hook": -s.line_force * u_t[0],
            "gravity": float(axial_fluid_load(model) @ u_t),
            "friction": float(fa @ u_t + (ft * rc) @ w),
            "bit": -s.wob * u_t[-1] - s.tob * w[-1],
            "fluid": -fluid.bit_pressure_force * u_t[-1]
            + float((fluid.axial_drag_per_length * tributary) @ u_t
                    + (fluid.torque_drag_per_length * tributary) @ w),
            "damping": -damping,
        }
        kinetic = 0.5 * float(np.sum(model.mass * qt * qt))
        elastic = 0.5 * float(q @ (model.string_stiffness @ q))
        return powers, kinetic + elastic

    def start(self, q0, qt0):
        powers, energy = self._powers(0.0, np.asarray(q0), np.asarray(qt0))
        self._last = (0.0, powers)
        self.initial_energy = self.energy = energy

    def post_step(self, t, simulation):
        q, qt = simulation.system.state(copy=True)
        powers, energy = self._powers(t, q, qt)
        last_t, last = self._last
        dt = t - last_t
        for key in self.TERMS:
            self.work[key] += 0.5 * dt * (last[key] + powers[key])
        self._last = (t, powers)
        self.energy = energy
        return True

    def summary(self) -> dict:
        """Energy change, work by source and the residual [J]."""
        change = self.energy - self.initial_energy
        total = sum(self.work.values())
        scale = max(sum(abs(v) for v in self.work.values()), abs(change), 1e-300)
        return {"energy_change": change, "work": dict(self.work), "total_work": total,
                "residual": change - total, "relative_residual": (change - total) / scale}


class BeamCouplingBudget(EnergyBudget):
    """Mechanical energy balance of the 3-D beam string, integrated over the accepted steps.

    The same bookkeeping as :class:`EnergyBudget` (trapezoidal rule over the accepted steps,
    the same summary) on the powers of :func:`exudrill.string.beam_energy.coupling_powers`,
    each written from the node states independently of the beam's force function:
    ``E = T + U + V_c`` (kinetic energy with Exudyn's consistent mass, SE(3) strain energy,
    wall-spring potential) changes by the work of the lumped budget's terms -- ``motor``,
    ``hook`` (drill line, its damper included, as in the lumped budget), ``gravity`` (buoyed
    weights times the vertical node velocities, a power because the coupler rewrites the
    densities at every exchange), ``friction``, ``bit``, ``fluid``, ``damping`` (section and
    viscous fluid drag) -- and of the beam-only ``wall`` (dashpot), ``imbalance`` and
    ``mass_matrix`` (the element's spurious ``1/2 q'^T dM/dt q'``).

    The integrator's numerical dissipation (generalized-alpha, spectral radius <= 0.6 for the
    beam; Chung & Hulbert 1993, Arnold & Brüls 2007) is not a term: it is part of the
    residual ``Delta E - sum W`` (it would make it negative), which therefore bounds it,
    together with the ``O(dt^2)`` error of the trapezoidal rule on the powers.  Measured on a
    1200 m string spinning up on bottom with the pumps on (42 nodes, 10 ms steps,
    tests/integration/test_coupling_energy_beam.py): +22.7 J, 1.4e-4 of the summed |work|
    (5.8 J at 5 ms; spectral radius 0.6 / 0 change it by 5 J).  It costs about 2 ms per step
    on 42 nodes (half the run's time again).

    Raises
    ------
    ConfigError
        Pipe-body contact (``string_options.body_contact``): its contact between the nodes
        has no written-out energy (key ``energy_budget``).

    References
    ----------
    Chung, J., Hulbert, G.M. (1993). A time integration algorithm for structural dynamics with
        improved numerical dissipation: the generalized-alpha method. J. Appl. Mech. 60,
        371-375.
    Arnold, M., Brüls, O. (2007). Convergence of the generalized-alpha scheme for constrained
        mechanical systems. Multibody Syst. Dyn. 18, 185-202.
    """

    TERMS = _beam_energy.COUPLING_TERMS

    def __init__(self, simulation):
        beam = simulation.model.beam
        if beam.body_contact is not None:
            raise ConfigError("the beam energy budget does not cover the pipe-body contact "
                              "between the nodes (string_options.body_contact): switch "
                              "energy_budget or body_contact off", key="energy_budget")
        super().__init__(simulation)
        self.beam = beam

    def _powers(self, t, q, qt):
        return _beam_energy.coupling_powers(self.beam, t, q, qt)


# -- the coupled simulation -----------------------------------------------------------------------
class CoupledSimulation:
    """A string simulation coupled with the circulation hydraulics.

    Parameters
    ----------
    simulation : Simulation
        The mechanics (not yet run).
    hydraulics : HydraulicsModel or None
        None with ``options.scheme == "off"``.
    options : CouplingOptions
    end_time : float, optional
        Simulated time [s]; default the simulation's.
    metadata : mapping, optional
        Added to the results' metadata.
    """

    def __init__(self, simulation, hydraulics=None, options: CouplingOptions | None = None,
                 *, end_time=None, metadata=None):
        self.simulation = simulation
        self.options = options or CouplingOptions()
        self.hydraulics = hydraulics if self.options.scheme != "off" else None
        self.end_time = end_time
        self.metadata = dict(metadata or {})
        self.coupler = Coupler(simulation, self.hydraulics, self.options)
        self.budget = None
        if self.options.energy_budget:
            budgets = {"lumped": EnergyBudget, "beam": BeamCouplingBudget}
            string_model = simulation.options.string_model
            if string_model not in budgets:
                raise ConfigError(f"the mechanical energy budget is written for the "
                                  f"{' and '.join(budgets)} strings; switch energy_budget off "
                                  f"for the {string_model!r} model", key="energy_budget")
            self.budget = budgets[string_model](simulation)
        #: The coupling Courant number (set by :meth:`from_case`).
        self.courant: CourantCheck | None = None
        #: The case, its options and models (well, string, mud, second mud) when built by
        #: :meth:`from_case`.
        self.case_options = None
        self.case = None
        self.models = None
        #: Wall time spent in the string model's force and Jacobian functions [s] (measured
        #: when ``run(measure_costs=True)``).
        self.user_function_time = 0.0
        self._own_timer = None

    @classmethod
    def from_case(cls, case, *, quick: bool = False, options=None, coupling=None,
                  setup: HydraulicsSetup | None = None) -> CoupledSimulation:
        """A coupled run of an :class:`exudrill.case.Case`, checked before it starts.

        Parameters
        ----------
        case : Case
        quick : bool
            A coarse, short version for CI (:func:`quick_case_options`).
        options : SimulationOptions, optional
            Mechanics options; the case's solver step, output interval, element length,
            friction and regularisation replace theirs.
        coupling : CouplingOptions, optional
            Default from the case (scheme and step).
        setup : HydraulicsSetup, optional
            Default from the case (tank volume, open-top vessel from the block travel).

        Raises
        ------
        ConfigError
            Scenario past the rig's or the well's limits (``check_limits``), a coupling step
            above the CFL limit, bad options -- all before any simulation.
        """
        from .simulation import Simulation, SimulationOptions

        case_options = quick_case_options(case) if quick else case.options
        scenario = case.scenario
        scenario.check_limits(-case_options.block_travel, case_options.bit_off_bottom,
                              source=f"{case.source}: options.block_travel / bit_off_bottom")
        end_time = case_options.quick_end_time if quick else None
        if end_time is None:
            end_time = scenario.duration
        end_time = min(end_time, scenario.duration) if scenario.duration else end_time
        options = options if options is not None else SimulationOptions()
        changes = {"step": case_options.solver_step,
                   "output_interval": case_options.output_interval,
                   "element_length": case_options.element_length, "end_time": end_time,
                   "string_model": case_options.string_model}
        if case_options.regularisation_velocity is not None:
            changes["regularisation_velocity"] = case_options.regularisation_velocity
        if case_options.friction:
            changes["friction"] = {**dict(options.friction), **case_options.friction}
        try:
            options = options.replace(**changes)
        except ConfigError as exc:
            raise ConfigError(exc.bare_message, case.source, f"options.{exc.key}") from None
        well, string, mud, second = case.load_models()
        simulation = Simulation(well, string, mud, scenario, options,
                                bit_md=well.depth - case_options.bit_off_bottom)
        simulation.metadata["case"] = case.name
        coupling = coupling or CouplingOptions(scheme=case_options.coupling,
                                               step=case_options.coupling_step)
        hydraulics = None
        courant = None
        if coupling.scheme != "off":
            # the open-top vessel must hold the string's upward travel plus the level drop of
            # a closed-ended pull (displaced / annulus area, about half the travel)
            rise = highest_block(scenario, end_time)
            setup = setup or HydraulicsSetup(tank_volume=case_options.tank_volume,
                                             open_top_length=max(40.0, 2.0 * rise + 10.0))
            hydraulics = build_hydraulics(simulation.geometry, well, (mud, second), setup,
                                          total_flow_area=string.total_flow_area)
            max_flow, max_speed = scenario_extremes(scenario, end_time)
            courant = check_coupling_step(hydraulics.path, coupling, options.step, max_flow,
                                          max_speed, source=case.source)
        run = cls(simulation, hydraulics, coupling, end_time=end_time,
                  metadata={"scenario_file": case.source, "quick": bool(quick),
                            "description": case.description})
        run.courant = courant
        run.case_options = case_options
        run.case = case
        run.models = (well, string, mud, second)
        if courant is not None:
            run.metadata["courant"] = {"number": courant.courant,
                                       "limit_step": courant.limit_step,
                                       "cell_kind": courant.kind, "cell_md": courant.md}
        return run

    def add_progress(self, callback):
        """Call ``callback(t)`` after accepted steps (the CLI's progress bar)."""
        self.simulation.add_hook(post_step=lambda t, s: callback(t) is not False)

    def _instrument(self):
        """Time the string model's force and Jacobian user functions.

        A model that times its own user functions (``user_function_seconds()``, the beam
        string, whose Exudyn callbacks are closures an instance wrapper would not see) is read
        at the end; the lumped string's methods are wrapped.
        """
        model = self.simulation.model
        own_timer = getattr(model, "user_function_seconds", None)
        if own_timer is not None:
            self._own_timer = (own_timer, own_timer())
            return

        def timed(function):
            def wrapper(*args):
                started = clock.perf_counter()
                try:
                    return function(*args)
                finally:
                    self.user_function_time += clock.perf_counter() - started
            return wrapper

        model.generalized_force = timed(model.generalized_force)
        model.jacobian_triplets = timed(model.jacobian_triplets)

    def run(self, measure_costs: bool = False) -> Results:
        """Run to the end; return the merged results.

        Parameters
        ----------
        measure_costs : bool
            Time the string's user functions too; ``metadata["cost_split"]`` then splits the
            wall time into the Exudyn solver (with the simulation's own hooks), the user
            functions, the hydraulics and the coupling [s].

        Returns
        -------
        Results
            Mechanics and hydraulics series and profiles on one time axis; ``metadata``
            holds the coupling facts, the mass and energy budgets and the cost split.

        Raises
        ------
        SolverError, ModelError
            A failed string solve or hydraulics step, with ``error.results`` (the outputs
            up to the failure).
        """
        sim = self.simulation
        coupler = self.coupler
        if measure_costs:
            self._instrument()
        coupler.prepare()
        q0, qt0 = sim.initial_state()
        coupler.start_recording(q0, sim.options.output_interval, sim.options.step)
        coupler.attach()
        if self.budget is not None:
            self.budget.start(q0, qt0)
            sim.add_hook(post_step=self.budget.post_step)
        started = clock.perf_counter()
        failure = None
        try:
            mechanics = sim.run(self.end_time)
        except SolverError as exc:
            failure = exc
            mechanics = getattr(exc, "results", None)
            if mechanics is None:
                raise
        wall = clock.perf_counter() - started
        results = coupler.finish(mechanics)
        meta = results.metadata
        meta.update(self.metadata)
        meta["wall_time"] = wall
        simulated = float(meta.get("simulated_time", results.time[-1] if len(results.time)
                                   else 0.0))
        meta["simulated_time"] = simulated
        meta["real_time_factor"] = simulated / wall if wall > 0 else float("nan")
        if self.budget is not None:
            meta["energy_budget"] = self.budget.summary()
        if measure_costs:
            if self._own_timer is not None:
                timer, start = self._own_timer
                self.user_function_time = timer() - start
            timings = coupler.timings
            coupling = timings["fluid_loads"] + timings["exchange"] + timings["recording"]
            meta["cost_split"] = {
                "wall": wall, "user_functions": self.user_function_time,
                "hydraulics": timings["hydraulics"], "coupling": coupling,
                "exudyn_and_simulation_hooks": wall - self.user_function_time
                - timings["hydraulics"] - coupling}
        if coupler.error is not None:
            meta["completed"] = False
            meta["message"] = str(coupler.error)
            results = Results(results.time, results.series, results.profiles,
                              results.profile_md, meta)
            error = coupler.error if isinstance(coupler.error, (ModelError, SolverError)) \
                else ModelError(str(coupler.error))
            error.results = results
            raise error
        if failure is not None:
            failure.results = Results(results.time, results.series, results.profiles,
                                      results.profile_md, meta)
            raise failure
        return results


def scenario_extremes(scenario, end_time: float, samples: int = 4001) -> tuple[float, float]:
    """Largest pump flow [m^3/s] and block speed [m/s] of a scenario up to ``end_time``."""
    times = np.linspace(0.0, max(float(end_time), 1e-9), samples)
    sp = scenario.setpoints(times)
    return float(np.max(sp.flow_rate)), float(np.max(np.abs(sp.block_velocity)))


def highest_block(scenario, end_time: float, samples: int = 4001) -> float:
    """How far the block rises above its start in a scenario up to ``end_time`` [m] (>= 0)."""
    times = np.linspace(0.0, max(float(end_time), 1e-9), samples)
    return float(max(0.0, -np.min(scenario.setpoints(times).block_position)))


def quick_case_options(case):
    """The case options of a quick run: coarser string and grid, shorter, larger steps.

    Element length at least 90 m (the beam string keeps its own), solver step at least 20 ms,
    coupling step at least 1 s
    (each a multiple of the solver step), output interval at least 0.5 s, and the case's
    ``quick_end_time`` (default: the first 60 s of the scenario).
    """
    o = case.options
    solver = max(o.solver_step, 0.02)
    coupling = max(o.coupling_step, 1.0)
    coupling = solver * max(1, round(coupling / solver))
    output = max(o.output_interval, 0.5)
    end = o.quick_end_time if o.quick_end_time is not None else min(
        60.0, case.scenario.duration or 60.0)
    # the beam string keeps its mesh: its static start needs short elements
    element = max(o.element_length, 90.0) if o.string_model == "lumped" else o.element_length
    return replace(o, element_length=element, solver_step=solver,
                   coupling_step=coupling, output_interval=output, quick_end_time=end)
