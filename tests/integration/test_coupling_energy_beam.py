"""Mechanical energy budget of the coupled run with the 3-D beam string (BeamCouplingBudget).

A 1200 m string (1100 m of 5" pipe, 100 m of collars, 30 m elements, 42 nodes) in a planar
hole building to 55 deg, on bottom under a 30 kN WOB, explicit coupling with the hydraulics
(0.5 s coupling step): the pumps ramp to 2000 L/min and the top drive to 60 rpm over 2 s,
4 s simulated at 10 ms steps (generalized-alpha, spectral radius 0.6, the beam's default).

Measured (exudyn 1.13.6): work [kJ] motor +104, friction -49.8, fluid -3.30, gravity -1.69,
damping -1.09, bit -0.53, hook +0.21; wall -4.1 J, imbalance +1.0e-3 J, mass matrix
3.5e-6 J; energy change +47.89 kJ; residual +22.7 J, relative residual 1.41e-4 (of the
summed |work|, 161 kJ).  At 5 ms steps the residual is 5.8 J (3.6e-5): it falls as
``dt^2`` (ratio 3.9), the error of the trapezoidal rule on the powers (the friction and the
wall contact of a string spinning up are stiff).  The integrator's numerical dissipation is
part of the residual, not a term; it is smaller than the quadrature error here: spectral
radius 0.6 / 0.3 / 0 gives 22.7 / 23.7 / 27.4 J.  The tolerance 5e-4 is 3.5 times the
measured residual; every term above 1e-3 of the scale (160 J: all but wall, imbalance and
mass matrix) would break it if it were dropped (checked by breaking terms on purpose, see
test_the_tolerance_sees_every_large_term).
"""

import math

import numpy as np
import pytest

from exudrill.coupling import (
    BeamCouplingBudget,
    CoupledSimulation,
    CouplingOptions,
    EnergyBudget,
    HydraulicsSetup,
    build_hydraulics,
)
from exudrill.errors import ConfigError
from exudrill.mud import bundled_mud
from exudrill.scenario import Pump, Rotate, Scenario
from exudrill.simulation import Simulation, SimulationOptions
from exudrill.string import beam_energy as be
from exudrill.string.synthetic import UniformSection, planar_geometry

MUD = bundled_mud("wbm_1200")
FLOW = 2000e-3 / 60.0   # m^3/s
TFA = 4.3e-4            # m^2, the bundled PDC bit
TOLERANCE = 5e-4        # relative residual (measured 1.41e-4, module docstring)
LUMPED_KEYS = {"energy_change", "work", "total_work", "residual", "relative_residual"}


@pytest.fixture(scope="module")
def geometry():
    return planar_geometry([UniformSection(1100.0), UniformSection(100.0, 0.1651, 0.0714,
                                                                   name="collar")],
                           30.0, build_rate=0.0008, friction=0.25)


def make(geometry, *, string_options=None, end_time=4.0, scheme="explicit"):
    scenario = Scenario((Pump(flow=FLOW, ramp=2.0), Rotate(speed=2 * math.pi, ramp=2.0,
                                                           at=0.0)))
    options = SimulationOptions(step=0.01, output_interval=0.1, end_time=end_time,
                                regularisation_velocity=1e-3, record_profiles=False,
                                string_model="beam", initial_wob=30e3,
                                string_options=string_options or {})
    sim = Simulation.from_geometry(geometry, scenario, options, mud_density=MUD.density,
                                   hole_depth=geometry.bit_md)
    hydraulics = None
    if scheme != "off":
        hydraulics = build_hydraulics(geometry, None, (MUD, None),
                                      HydraulicsSetup(thermal=False, tank_volume=50.0),
                                      total_flow_area=TFA, hole_bottom_md=geometry.bit_md)
    coupling = CouplingOptions(scheme=scheme, step=0.5, energy_budget=True,
                               record_profiles=False)
    return CoupledSimulation(sim, hydraulics, coupling, end_time=end_time)


@pytest.fixture(scope="module")
def coupled(geometry):
    """The run (with a small mass imbalance near the bit, so that its term is evaluated)."""
    run = make(geometry, string_options={"imbalances": [
        {"node": -3, "mass": 5.0, "eccentricity": 0.02, "phase": 0.0}]})
    results = run.run()
    return run, results.metadata["energy_budget"]


def test_beam_budget_closes_with_the_lumped_summary(coupled):
    """``Delta E - sum W`` within 5e-4 of the summed |work| (measured 1.41e-4, which includes
    the integrator's numerical dissipation); the summary has the lumped budget's keys and
    terms, plus the beam-only ``wall``, ``imbalance`` and ``mass_matrix``."""
    run, budget = coupled
    assert isinstance(run.budget, BeamCouplingBudget)
    assert set(budget) == LUMPED_KEYS
    assert set(EnergyBudget.TERMS) < set(budget["work"])
    assert set(budget["work"]) - set(EnergyBudget.TERMS) == {"wall", "imbalance",
                                                             "mass_matrix"}
    assert budget["total_work"] == pytest.approx(sum(budget["work"].values()), rel=1e-12)
    assert budget["residual"] == pytest.approx(budget["energy_change"] - budget["total_work"],
                                               rel=1e-12)
    assert budget["energy_change"] > 10e3  # J: the string spins up (measured 47.9 kJ)
    assert abs(budget["relative_residual"]) < TOLERANCE


def test_work_terms_have_the_right_signs(coupled):
    """The motor drives, friction, damping, the wall dashpot and the bit-rock contact take
    energy out; the fluid loads (torque drag, bit pressure force) too here."""
    _, budget = coupled
    work = budget["work"]
    assert work["motor"] > 0.0
    for term in ("friction", "damping", "wall", "bit", "fluid"):
        assert work[term] <= 0.0, term
    assert work["damping"] < 0.0 and work["bit"] < 0.0 and work["friction"] < 0.0


def test_the_tolerance_sees_every_large_term(coupled):
    """Leaving out any of motor, hook, gravity, friction, bit, fluid or damping would move the
    relative residual past the tolerance (each term's work exceeds twice the tolerance times
    the scale).  Checked by breaking terms in ``coupling_powers`` on purpose (relative
    residual, then the closure test fails): damping dropped -6.7e-3, bit dropped -3.2e-3,
    hook dropped 1.46e-3, fluid dropped -2.1e-2, gravity's sign flipped -2.1e-2, friction
    doubled 0.24.  The wall dashpot (4 J: dropped, 1.16e-4), the imbalance and the element's
    mass-matrix term are below the resolution of this run."""
    _, budget = coupled
    work = budget["work"]
    scale = sum(abs(value) for value in work.values())
    for term in ("motor", "hook", "gravity", "friction", "bit", "fluid", "damping"):
        assert abs(work[term]) > 2.0 * TOLERANCE * scale, term


def test_powers_add_up_to_the_force_functions_power(coupled):
    """At the final state the terms of ``coupling_powers`` plus the wall spring's power (its
    potential is in E) equal ``qt . f`` of the beam's force function (all its loads) within
    1e-9 relative: no load of the run is missing from the budget."""
    run, _ = coupled
    sim = run.simulation
    beam = sim.model.beam
    q, qt = sim.system.state()
    q6, qt6 = q.reshape(-1, 6), qt.reshape(-1, 6)
    t = run.end_time
    powers, _ = be.coupling_powers(beam, t, q6, qt6)
    state = beam.contact_state(q6, qt6)
    spring = be._elastic_wall_force(be._wall(beam), state.penetration)
    spring_power = -float(np.sum(spring * np.einsum("ni,ni->n", qt6[:, :3], state.normal)))
    total = sum(v for k, v in powers.items() if k != "mass_matrix") + spring_power
    force_power = float(np.sum(beam.node_forces(t, q6, qt6) * qt6))
    assert abs(force_power) > 1e3  # W
    assert total == pytest.approx(force_power, rel=1e-9)


def test_body_contact_with_the_energy_budget_is_refused(geometry):
    """Pipe-body contact between the nodes has no written-out energy: ConfigError naming
    ``energy_budget`` before anything runs."""
    with pytest.raises(ConfigError, match="body_contact") as info:
        make(geometry, string_options={"body_contact": True}, scheme="off")
    assert info.value.key == "energy_budget"
