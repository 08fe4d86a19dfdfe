"""Tests of rpvuq.vsi.moving_force: the beam under prescribed moving forces.

References: the exact static deflection of a Hermite beam under a nodal point load (P L³ / 48 EI
at mid-span), and the FE discretisation integrated by Newmark, whose difference from the exact
modal integration of the complete mode set must fall at Newmark's second order in dt.
"""

import numpy as np
import pytest

from rpvuq.errors import ConfigError
from rpvuq.fe.planar_beam import planar_beam
from rpvuq.models.beams import beam_model
from rpvuq.vsi.discretisation import finite_element_discretisation, modal_discretisation
from rpvuq.vsi.moving_force import moving_force_response

LENGTH, EI, MU = 10.0, 1.0e8, 200.0
FORCE = 1.0e4


def test_force_standing_at_midspan_keeps_the_static_deflection():
    """At rest on the mid-span node with all modes kept, the start is static and stays so:
    w = -P L³ / 48 EI (exact for cubic elements at a node) to 1e-12, velocities 1e-12 of w/dt."""
    beam = planar_beam(LENGTH, EI, MU, "simply_supported", 8)
    disc = modal_discretisation(beam, beam.n_free, 0.02)
    resp = moving_force_response(disc, [FORCE], [LENGTH / 2], 0.0, time_step=1e-3, n_steps=50)
    static = -FORCE * LENGTH**3 / (48.0 * EI)
    assert np.max(np.abs(resp.midspan_deflection / static - 1.0)) <= 1e-12
    assert np.max(np.abs(resp.velocities)) <= 1e-12 * np.max(np.abs(resp.coords)) / 1e-3


def test_newmark_converges_to_the_exact_modal_response_at_second_order():
    """Two forces crossing: the FE/Newmark mid-span history approaches the exact modal one
    (all modes of the same matrices) with an error ratio near 4 per halving of dt. Two elements
    keep the highest mode (1,420 rad/s) in Newmark's asymptotic range (its phase error
    ω³ dt² t / 12 well below 1 rad); node crossings fall on grid times. Measured rates 1.93,
    1.99."""
    elements, speed = 2, 20.0
    modal = modal_discretisation(planar_beam(LENGTH, EI, MU, "simply_supported", elements), 4, 0.0)
    fe = finite_element_discretisation(
        beam_model(LENGTH, EI, MU, "simply_supported", elements), 0.0
    )
    errors = []
    for dt in (2e-4, 1e-4, 5e-5):
        n = round(0.6 / dt)
        args = ([FORCE, 0.5 * FORCE], [0.0, -2.5], speed)
        exact = moving_force_response(modal, *args, time_step=dt, n_steps=n)
        newmark = moving_force_response(fe, *args, time_step=dt, n_steps=n)
        err = np.max(np.abs(newmark.midspan_deflection - exact.midspan_deflection))
        errors.append(err / np.max(np.abs(exact.midspan_deflection)))
    rates = np.log2(np.array(errors[:-1]) / np.array(errors[1:]))
    assert np.all((rates > 1.8) & (rates < 2.2)), (errors, rates)


@pytest.mark.parametrize(
    "kwargs, match",
    [
        ({"force": [1.0, 2.0]}, "force has shape"),
        ({"position": [np.nan]}, "position"),
        ({"time_step": 0.0}, "time_step"),
        ({"n_steps": 0}, "n_steps"),
        ({"speed": np.inf}, "speed"),
    ],
)
def test_bad_arguments_raise_config_error(kwargs, match):
    disc = modal_discretisation(planar_beam(LENGTH, EI, MU, "simply_supported", 4), 4, 0.0)
    args = {"force": [1.0], "position": [0.0], "speed": 1.0, "time_step": 1e-3, "n_steps": 5}
    args.update(kwargs)
    with pytest.raises(ConfigError, match=match):
        moving_force_response(disc, **args)
    with pytest.raises(ConfigError, match="disc"):
        moving_force_response(None, [1.0], [0.0], 1.0, time_step=1e-3, n_steps=5)
