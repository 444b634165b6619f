"""examples/custom_component: user Exudyn items on the lumped string change the response as
the closed form predicts (rod with a spring-mass at its end)."""

import math

import pytest


@pytest.fixture(scope="module")
def example(load_example):
    return load_example("custom_component/shock_sub.py")


def test_shock_sub_frequency_matches_the_closed_form(example):
    bare = example.natural_frequencies()[0]
    previous = 0.0
    for stiffness in (2e5, 2e6, 5e7):
        f = example.natural_frequencies(stiffness, 5000.0)[0]
        expected = example.closed_form_frequency(stiffness, 5000.0)
        assert abs(f / expected - 1.0) < 0.005
        assert f < bare  # the attached mass lowers the first axial mode ...
        assert f > previous  # ... the more, the softer the shock sub
        previous = f
    c = math.sqrt(example.STEEL_YOUNGS_MODULUS / example.STEEL_DENSITY)
    assert abs(bare / (c / (4 * example.LENGTH)) - 1.0) < 0.005


def test_soft_shock_sub_isolates_the_bit_excitation(example):
    """Excitation at 3 Hz: a sub tuned to 1 Hz passes much less force to the string than a
    stiff one (transmissibility 1/((f/f_n)^2 - 1) ~ 0.1 for the sub alone)."""
    stiff = example.bit_excitation(5e7, 5e3, 5000.0, end_time=6.0)
    soft = example.bit_excitation(2e5, 5e3, 5000.0, end_time=6.0)
    assert stiff > 10e3  # the stiff sub passes the 20 kN excitation on to the string
    assert soft < 0.3 * stiff


def test_example_runs_quick(example, capsys):
    example.main(quick=True)
    assert "closed form" in capsys.readouterr().out
