"""Toy bodies for the launch study's tests: the toy RPV+shuttle of rpvuq.vsi.toy_bodies with an
exposed surface (for the rocket exhaust) and the free toy RPV (its fuselage alone, for the
release), small enough that a launch with all six sources runs in about a second."""

import dataclasses

import numpy as np

from rpvuq.fe.structure import Structure
from rpvuq.models.body import SENSORS, BodyModel, Surface
from rpvuq.vsi.toy_bodies import toy_launcher, toy_vehicle

_N_FUSELAGE = 10  # the toy vehicle's first nodes: the RPV fuselage, x from 2.0 to -1.6 m
_RPV_MASS = 230.0


def _tube(r_out, r_in):
    area = np.pi * (r_out**2 - r_in**2)
    i = np.pi / 4 * (r_out**4 - r_in**4)
    return {"A": area, "Iy": i, "Iz": i, "J": 2 * i}


def toy_vehicle_with_surface():
    """The toy RPV+shuttle with one 0.2 m² patch per fuselage node, normals alternating up and
    to the side (an exposed surface for the exhaust)."""
    body = toy_vehicle()
    nodes = np.arange(_N_FUSELAGE)
    normal = np.zeros((_N_FUSELAGE, 3))
    normal[::2, 2] = -1.0  # under side, facing the rockets
    normal[1::2, 1] = 1.0
    surface = Surface(nodes=nodes, area=np.full(_N_FUSELAGE, 0.2), normal=normal)
    return dataclasses.replace(body, surface=surface)


def toy_free_rpv():
    """The toy RPV alone: the fuselage beam and its masses, free, nodes numbered as in the
    RPV+shuttle."""
    coords = toy_vehicle().structure.nodes[:_N_FUSELAGE]
    s = Structure(np.array(coords))
    conn = np.stack([np.arange(_N_FUSELAGE - 1), np.arange(1, _N_FUSELAGE)], 1)
    s = s.with_frame_elements(
        conn, E=70e9, G=27e9, **_tube(0.12, 0.112), rho=1000.0, orientation=[0, 0, 1]
    )
    s = s.with_point_masses(np.arange(_N_FUSELAGE), _RPV_MASS / _N_FUSELAGE, inertia=0.05)
    index = np.round(np.linspace(0, _N_FUSELAGE - 1, len(SENSORS))).astype(int)
    points = {name: int(i) for name, i in zip(SENSORS, index, strict=True)}
    return BodyModel(name="toy_free_rpv", structure=s, points=points, damping_ratio=0.04)


_BODIES = {}


def toy_model(name):
    """``load_model`` for the tests: the toy launcher, vehicle (with surface) or free RPV."""
    if name not in _BODIES:
        makers = {"launcher": toy_launcher, "free_rpv": toy_free_rpv}
        _BODIES[name] = makers.get(name, toy_vehicle_with_surface)()
    return _BODIES[name]


#: The base launch of the maintenance tests: the toy bodies on measured-format rails read from
#: ``rails.csv`` beside the case (each test writes its own), rigid launcher, 0-100 Hz.
MAINTENANCE_BASE = """
[case]
kind = "launch"
name = "toy"
[rails]
kind = "measured"
file = "rails.csv"
[contact]
stiffness = 2e7
[sources]
launcher_feedback = false
[solver]
time_step = 5e-4
vehicle_modes = 10
coupling = "monolithic"
[analysis]
band_hz = 100.0
"""
