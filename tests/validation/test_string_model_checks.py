"""Model checks every drill-string model must pass (docs/string_dynamics.md, "Model checks").

The checks go through the facade (``Simulation.from_geometry``) and the string-model protocol
(``exudrill.models``), so a new model (the 3-D beam string) is checked by adding its registry
name to ``STRING_MODELS_UNDER_TEST``:

1. steady pick-up, slack-off and rotation off bottom reproduce the static soft-string
   torque-and-drag (``exudrill.torque_drag``) on the 3-D friction-test well: hook load within
   1 %, off-bottom torque within 2 %;
2. fixed top, free bit, no friction: first axial and torsional natural frequencies within 1 %
   of ``c/(4L)`` and of the two-section (pipe + BHA) transcendental solution;
3. only damping removes energy: kinetic + elastic + gravity potential + damping work is
   constant (trapezoidal rule, which adds no numerical dissipation);
4. torsional stick-slip with the bit off bottom appears for a kinetic/static friction ratio of
   0.65 and not for 1 (Aarsnes & Shor 2018), with the period of the analytical estimate;
5. a string twisted against friction and at rest unwinds when pulled axially (seed sec.
   2.3.4) -- and does not with decoupled (per-coordinate) friction.
The independent scipy reference (check 6) is in ``test_lumped_reference.py``.

The 3-D beam string runs checks 4 and 5 here (parametrised with ``"beam"``, the slower cases
marked slow; its check 5 with 25 m elements, as the beam's static start takes at most 30 m);
its checks 1-3 are in
``tests/integration/test_simulation_beam.py``, ``test_beam_dynamics.py`` and
``test_beam_energy.py``.
"""

import math

import numpy as np
import pytest
from scipy.optimize import brentq

from exudrill.scenario import Hoist, Rotate, Scenario, StopRotation
from exudrill.simulation import Simulation, SimulationOptions, _HoldSetpoints
from exudrill.string.discretise import discretise
from exudrill.string.drillstring import bundled_string
from exudrill.string.lumped import StringDamping
from exudrill.string.synthetic import (
    STEEL_DENSITY,
    STEEL_SHEAR_MODULUS,
    STEEL_YOUNGS_MODULUS,
    UniformSection,
    planar_geometry,
)
from exudrill.torque_drag import soft_string
from exudrill.wellbore import bundled_well

STRING_MODELS_UNDER_TEST = ["lumped"]
MUD = 1200.0  # kg/m^3
PIPE = dict(outer_diameter=0.127, inner_diameter=0.1086)          # 5" drill pipe body
COLLAR = dict(outer_diameter=0.1651, inner_diameter=0.0714)       # 6 1/2" x 2 13/16" collar


@pytest.fixture(params=STRING_MODELS_UNDER_TEST)
def model_name(request):
    return request.param


# --- check 1 ---------------------------------------------------------------------------------
@pytest.fixture(scope="module")
def deviated_geometry():
    well = bundled_well("friction_test_3d")  # build to 60 deg with a 45 deg turn, 3000 m
    bit_md = well.depth - 10.0
    string = bundled_string("friction_test_3d", well=well, bit_md=bit_md)
    return discretise(well, string, bit_md, max_element_length=30.0)


@pytest.mark.parametrize("mode, velocity, rotation", [("pick_up", -0.2, 0.0),
                                                      ("slack_off", 0.2, 0.0),
                                                      ("rotating_off_bottom", 0.0, 2 * np.pi)])
def test_steady_states_reproduce_soft_string(model_name, deviated_geometry, mode, velocity,
                                             rotation):
    static = soft_string(deviated_geometry, mode, mud_density_outside=MUD)
    options = SimulationOptions(string_model=model_name, step=0.01, end_time=3.0,
                                regularisation_velocity=1e-3, record_profiles=False)
    sim = Simulation.from_geometry(deviated_geometry, _HoldSetpoints(velocity, rotation),
                                   options, mud_density=MUD)
    results = sim.run()
    hook = results["hook_load"]
    # steady: the run starts in equilibrium and stays there
    assert np.ptp(hook) < 1e-6 * hook[0]
    assert abs(hook[-1] - static.hook_load) < 0.01 * static.hook_load
    if rotation:
        torque = results["surface_torque"][-1]
        assert abs(torque - static.surface_torque) < 0.02 * static.surface_torque
        np.testing.assert_allclose(results["bit_rpm"][-1], rotation, rtol=1e-6)


# --- check 2 ---------------------------------------------------------------------------------
def _frictionless(model_name, **changes):
    values = dict(string_model=model_name, friction_factor=0.0,
                  damping=StringDamping(0.0, 0.0), record_profiles=False)
    values.update(changes)
    return SimulationOptions(**values)


def _eigen(sim):
    """Natural frequencies [Hz] with the top node clamped, and whether each mode is axial."""
    system = sim.build()
    mbs = system.mbs
    mbs.Assemble()
    index = np.arange(sim.model.dof_count)[system.coordinate_index()]
    # a positive numberOfEigenvalues: with 0, exudyn 1.13.6 returns no eigenvectors when
    # constrainedCoordinates are given (the remapped array gets 0 columns)
    frequencies, vectors = mbs.ComputeODE2Eigenvalues(
        constrainedCoordinates=[int(index[0]), int(index[1])], convert2Frequencies=True,
        numberOfEigenvalues=12)
    vectors = np.asarray(vectors)  # full length, zeros at the clamped coordinates
    axial_share = np.sum(vectors[index[0::2]] ** 2, axis=0) / np.sum(vectors**2, axis=0)
    return np.asarray(frequencies), axial_share > 0.5


def _two_section_frequency(l1, c1, z1, l2, c2, z2):
    """Lowest root of Z1 cot(w l1/c1) = Z2 tan(w l2/c2): fixed top, free bit, two sections."""
    def f(w):
        return z1 * math.cos(w * l1 / c1) * math.cos(w * l2 / c2) \
            - z2 * math.sin(w * l1 / c1) * math.sin(w * l2 / c2)
    grid = np.linspace(1e-6, 0.5 * math.pi * c1 / l1 * 1.01, 2000)
    values = [f(w) for w in grid]
    k = next(i for i in range(len(grid) - 1) if values[i] * values[i + 1] < 0)
    return brentq(f, grid[k], grid[k + 1], xtol=1e-14) / (2 * math.pi)


def test_natural_frequencies_uniform_string(model_name):
    length = 3000.0
    geometry = planar_geometry([UniformSection(length, **PIPE)], 30.0)
    sim = Simulation.from_geometry(geometry, None, _frictionless(model_name, end_time=1.0))
    frequencies, axial = _eigen(sim)
    f_axial = math.sqrt(STEEL_YOUNGS_MODULUS / STEEL_DENSITY) / (4 * length)
    f_torsion = math.sqrt(STEEL_SHEAR_MODULUS / STEEL_DENSITY) / (4 * length)
    assert abs(frequencies[axial][0] / f_axial - 1.0) < 0.01
    assert abs(frequencies[~axial][0] / f_torsion - 1.0) < 0.01


def test_natural_frequencies_pipe_and_bha(model_name):
    l1, l2 = 2700.0, 300.0
    geometry = planar_geometry([UniformSection(l1, **PIPE),
                                UniformSection(l2, **COLLAR, name="collar")], 30.0)
    sim = Simulation.from_geometry(geometry, None, _frictionless(model_name, end_time=1.0))
    frequencies, axial = _eigen(sim)
    e, gm, rho = STEEL_YOUNGS_MODULUS, STEEL_SHEAR_MODULUS, STEEL_DENSITY
    area = [0.25 * math.pi * (s["outer_diameter"] ** 2 - s["inner_diameter"] ** 2)
            for s in (PIPE, COLLAR)]
    polar = [math.pi / 32 * (s["outer_diameter"] ** 4 - s["inner_diameter"] ** 4)
             for s in (PIPE, COLLAR)]
    ca, ct = math.sqrt(e / rho), math.sqrt(gm / rho)
    f_axial = _two_section_frequency(l1, ca, area[0] * e / ca, l2, ca, area[1] * e / ca)
    f_torsion = _two_section_frequency(l1, ct, polar[0] * gm / ct, l2, ct, polar[1] * gm / ct)
    # the BHA lowers the frequencies well below c/(4L): the check can tell the two apart
    assert f_torsion < 0.8 * ct / (4 * (l1 + l2))
    assert abs(frequencies[axial][0] / f_axial - 1.0) < 0.01
    assert abs(frequencies[~axial][0] / f_torsion - 1.0) < 0.01


def test_axial_period_in_the_time_domain(model_name):
    """Released unstretched under gravity with the top clamped: the bit oscillates at c/(4L)."""
    length = 3000.0
    geometry = planar_geometry([UniformSection(length, **PIPE)], 30.0)
    options = _frictionless(model_name, fixed_top=True, initial_state="rest", solver="newmark",
                            step=0.005, output_interval=0.005, end_time=7.5)
    results = Simulation.from_geometry(geometry, None, options, mud_density=MUD).run()
    depth = results["bit_depth"] - np.mean(results["bit_depth"])
    t = results.time
    rising = np.nonzero((depth[:-1] < 0) & (depth[1:] >= 0))[0]
    crossings = t[rising] - depth[rising] * (t[rising + 1] - t[rising]) / (
        depth[rising + 1] - depth[rising])
    period = np.mean(np.diff(crossings))
    expected = 4 * length / math.sqrt(STEEL_YOUNGS_MODULUS / STEEL_DENSITY)
    assert len(crossings) >= 3
    assert abs(period / expected - 1.0) < 0.01


# --- check 3 ---------------------------------------------------------------------------------
@pytest.mark.parametrize("damping", [StringDamping(0.0, 0.0),
                                     StringDamping(0.05, 0.05, fluid_axial=2.0,
                                                   fluid_torsional=0.5)])
def test_only_damping_removes_energy(model_name, damping):
    geometry = planar_geometry([UniformSection(1800.0, **PIPE),
                                UniformSection(200.0, **COLLAR, name="collar")], 40.0,
                               start_inclination=0.1, build_rate=0.0003)
    options = _frictionless(model_name, damping=damping, fixed_top=True, solver="newmark",
                            step=0.002, output_interval=0.01, end_time=4.0)
    sim = Simulation.from_geometry(geometry, None, options, mud_density=MUD)
    model = sim.model
    q0 = np.zeros(model.dof_count)
    q0[1::2] = -0.004 * (geometry.node_md - geometry.node_md[0])  # twisted, unstretched
    sim.set_initial_state(q0, np.zeros(model.dof_count))
    log = {"energy": [sum(model.energy(q0, np.zeros_like(q0)))], "work": [0.0],
           "last": (0.0, np.zeros_like(q0))}

    def account(t, simulation):
        q, qt = simulation.system.state()
        t_last, qt_last = log["last"]
        mid = 0.5 * (qt + qt_last)  # exact damping work of the trapezoidal rule
        log["work"].append(log["work"][-1] + (t - t_last) * model.damping_power(mid))
        log["energy"].append(sum(model.energy(q, qt)))
        log["last"] = (t, qt)

    sim.add_hook(post_step=account)
    sim.run()
    energy, work = np.array(log["energy"]), np.array(log["work"])
    scale = np.max(np.abs(energy - energy[0])) + 1.0
    balance = energy + work - energy[0]
    assert np.max(np.abs(balance)) < 1e-6 * scale
    if damping.axial_ratio == 0.0:
        assert work[-1] < 1e-12 * scale  # only the clamped top node has line damping
    else:
        assert work[-1] > 0.05 * scale  # damping did remove a real amount of energy
        assert np.all(np.diff(energy) <= 1e-9 * scale)  # and nothing put energy back


# --- check 4 ---------------------------------------------------------------------------------
def _stick_slip_geometry():
    """2500 m J-shaped well (build to 60 deg at the bit), 5" pipe and 200 m of collars."""
    return planar_geometry([UniformSection(2300.0, **PIPE),
                            UniformSection(200.0, **COLLAR, name="collar")], 25.0,
                           build_rate=math.radians(60.0) / 2500.0, friction=0.3)


def stick_slip_period_estimate(geometry, static_torque, dynamic_ratio, speed):
    """Analytical stick-slip period [s] and torque band [N m] (docs/string_dynamics.md).

    Aarsnes & Shor (2018): at break-away the string holds the full static friction torque,
    tau_max(s) = integral of mu_s N r_c below s, and the top drive is twisted by phi_max =
    integral of tau_max/GJ; after the slip the torque has fallen to (2 f - 1) tau_max.  Stick:
    the top drive rewinds 2 (1 - f) phi_max at the speed Omega.  Slip: one-mode free vibration
    of the string (top as a velocity source) about the kinetic-friction state, started at rest
    with the released twist D = (1 - f) phi_max; it ends when the bit speed returns to zero,
    after (2 pi - 2 atan(omega_1 D / Omega)) / omega_1.
    """
    f = dynamic_ratio
    tau = static_torque
    phi_max = float(np.sum(0.5 * (tau[:-1] + tau[1:]) * geometry.element_length
                           / geometry.torsional_stiffness))
    ct = math.sqrt(STEEL_SHEAR_MODULUS / STEEL_DENSITY)
    sections = [(l, s) for l, s in ((2300.0, PIPE), (200.0, COLLAR))]
    z = [math.pi / 32 * (s["outer_diameter"] ** 4 - s["inner_diameter"] ** 4)
         * STEEL_SHEAR_MODULUS / ct for _, s in sections]
    omega_1 = 2 * math.pi * _two_section_frequency(sections[0][0], ct, z[0], sections[1][0], ct,
                                                   z[1])
    released = (1.0 - f) * phi_max
    stick = 2.0 * released / speed
    slip = (2 * math.pi - 2 * math.atan(omega_1 * released / speed)) / omega_1
    return stick + slip, (2 * f - 1) * tau[0], tau[0]


@pytest.mark.parametrize("model_name, dynamic_ratio", [
    ("lumped", 0.65), ("lumped", 1.0), ("beam", 0.65),
    pytest.param("beam", 1.0, marks=pytest.mark.slow)])
def test_stick_slip_off_bottom(model_name, dynamic_ratio):
    geometry = _stick_slip_geometry()
    speed = 2 * math.pi  # 60 rpm
    options = SimulationOptions(string_model=model_name, step=0.01, output_interval=0.02,
                                end_time=42.0, regularisation_velocity=1e-3,
                                friction={"dynamic_ratio": dynamic_ratio,
                                          "stribeck_velocity": 0.05},
                                record_profiles=False)
    scenario = Scenario(steps=(Rotate(speed=speed, ramp=2.0, at=0.0),))
    results = Simulation.from_geometry(geometry, scenario, options, mud_density=MUD).run()
    t, bit, torque = results.time, results["bit_rpm"], results["surface_torque"]
    late = t > 15.0
    if dynamic_ratio == 1.0:
        assert bit[late].min() > 0.15 * speed  # the bit never stops
        return
    static = soft_string(geometry, "rotating_off_bottom", mud_density_outside=MUD).torque
    period, tau_min, tau_max = stick_slip_period_estimate(geometry, static, dynamic_ratio, speed)
    assert bit[late].min() < 0.01 * speed  # the bit sticks ...
    assert bit[late].max() > 2.0 * speed  # ... and slips at more than twice the top speed
    x = bit[late] - 0.5 * speed
    starts = t[late][1:][(x[:-1] < 0) & (x[1:] >= 0)]
    assert len(starts) >= 4  # a limit cycle, not a start-up transient
    measured = np.mean(np.diff(starts))
    assert abs(measured / period - 1.0) < 0.20
    # the torque swings between the static torque and (2 f - 1) times it (Aarsnes & Shor)
    assert abs(torque[late].max() / tau_max - 1.0) < 0.10
    assert abs(torque[late].min() / tau_min - 1.0) < 0.20


# --- check 5 ---------------------------------------------------------------------------------
@pytest.mark.parametrize("model_name, law", [
    ("lumped", "elliptic"), ("lumped", "decoupled"), ("beam", "elliptic"),
    pytest.param("beam", "decoupled", marks=pytest.mark.slow)])
def test_twisted_string_unwinds_when_pulled(model_name, law):
    element = 25.0 if model_name == "beam" else 50.0
    geometry = planar_geometry([UniformSection(2300.0, **PIPE),
                                UniformSection(200.0, **COLLAR, name="collar")], element,
                               build_rate=math.radians(60.0) / 2500.0, friction=0.3)
    scenario = Scenario(steps=(Rotate(speed=2 * math.pi, ramp=2.0, at=0.0),
                               StopRotation(ramp=2.0, at=15.0),
                               Hoist(speed=0.3, ramp=1.0, at=30.0)))
    options = SimulationOptions(string_model=model_name, step=0.01, output_interval=0.1,
                                end_time=45.0, friction_law=law, regularisation_velocity=1e-4,
                                record_profiles=False)
    results = Simulation.from_geometry(geometry, scenario, options, mud_density=MUD).run()
    t, torque = results.time, results["surface_torque"]
    held = torque[(t > 20.0) & (t < 29.9)]
    before = held[-1]
    assert before > 5000.0  # twisted: friction holds a large torque with the string at rest
    assert np.ptp(held) < 0.02 * before  # and keeps holding it (little creep)
    after = torque[-1]
    if law == "elliptic":
        assert after < 0.05 * before  # pulled: axial slip saturates the ellipse, it unwinds
    else:
        assert after > 0.95 * before  # per-coordinate friction keeps it twisted
