"""The toy launch shared by the tests that run whole launch studies (the UQ drivers, sweeps, the
command line on a cluster): every model a launch case names is a toy body of
:mod:`rpvuq.vsi.toy_bodies` (built once per process), and :data:`TOY_LAUNCH` is a small case
file on them (sine rails, monolithic coupling, no launcher feedback) that runs in a fraction of
a second."""

from rpvuq.study import launch
from rpvuq.vsi.toy_bodies import toy_launcher, toy_vehicle

TOY_LAUNCH = """
[case]
kind = "launch"
name = "toy"
[rails]
kind = "sine"
amplitude = 1e-3
wavelength = 1.5
[contact]
stiffness = 2e7
[sources]
launcher_feedback = false
[solver]
time_step = 2e-3
vehicle_modes = 10
launcher_modes = 6
coupling = "monolithic"
"""

_BODIES = {}


def toy_body(name: str):
    """The toy launcher for ``"launcher"``, the toy RPV+shuttle for any other model name."""
    key = "launcher" if name == "launcher" else "vehicle"
    if key not in _BODIES:
        _BODIES[key] = toy_launcher() if key == "launcher" else toy_vehicle()
    return _BODIES[key]


def use_toy_models(monkeypatch) -> None:
    """Make every launch in the test load the toy bodies (``rpvuq.study.launch.load_model``)."""
    monkeypatch.setattr(launch, "load_model", toy_body)
