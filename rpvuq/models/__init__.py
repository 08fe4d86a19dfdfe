"""Structural models: reference beams; the launch bodies (launcher, RPV+shuttle, free RPV) read
from their definitions in ``data/models/``; their calibration to target frequencies and masses.

The names below are loaded on first use (PEP 562 ``__getattr__``), so that importing one
submodule (``rpvuq.models.beams`` for a beam case's check) does not import the definitions,
the launch bodies and their solvers as well.
"""

__all__ = [  # noqa: RUF022 - grouped by topic
    # reference beams
    "SUPPORTS",
    "BeamModel",
    "beam_model",
    "euler_bernoulli_frequencies_hz",
    "euler_bernoulli_roots",
    "planar_free_dofs",
    # launch bodies
    "BUNDLED_MODELS",
    "MODEL_DIRECTORY",
    "RAILS",
    "SENSORS",
    "WHEELS",
    "BodyModel",
    "ModelDefinition",
    "Rail",
    "Surface",
    "Wheel",
    "load_definition",
    "load_model",
    "read_definition",
]

_BEAMS = frozenset(__all__[:6])
_BODY = frozenset({"RAILS", "SENSORS", "WHEELS", "BodyModel", "Rail", "Surface", "Wheel"})
_DEFINITION = frozenset({"ModelDefinition", "read_definition"})
_LIBRARY = frozenset({"BUNDLED_MODELS", "MODEL_DIRECTORY", "load_definition", "load_model"})


def __getattr__(name: str):
    """The public name ``name``, imported from its submodule on first use."""
    if name in _BEAMS:
        from rpvuq.models import beams as module
    elif name in _BODY:
        from rpvuq.models import body as module
    elif name in _DEFINITION:
        from rpvuq.models import definition as module
    elif name in _LIBRARY:
        from rpvuq.models import library as module
    else:
        raise AttributeError(f"module 'rpvuq.models' has no attribute {name!r}")
    value = getattr(module, name)
    globals()[name] = value
    return value


def __dir__():
    return sorted(set(globals()) | set(__all__))
