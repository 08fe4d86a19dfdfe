"""Stages of a launch set-up keyed by the case values they depend on: :class:`StageMemo`.

A study that prepares many variants of one case (other exit velocities, pin strengths, release
parameters) rebuilds only the stages whose inputs changed and takes the others, bit for bit,
from the previous set-up: the bodies by ``models.*``, the vehicle's modal model by its body,
``contact.*``, the scenario and ``solver.vehicle_*``, the launcher's by its body and
``solver.launcher_*`` (:func:`rpvuq.study.launch.prepare_launch` with ``reuse``). Light on
imports: ``rpvuq check`` builds the VSI problem through it without the run layer.
"""

from rpvuq.config import case_to_dict

__all__ = ["FREE_BODY_KEYS", "VEHICLE_BODY_KEYS", "VSI_SOURCES", "StageMemo"]

#: The sources the VSI run gives.
VSI_SOURCES = ("track_unevenness", "launcher_feedback")


def _flat(mapping, prefix=""):
    """The dotted keys of a nested mapping and their values."""
    out = {}
    for key, value in mapping.items():
        if isinstance(value, dict):
            out.update(_flat(value, f"{prefix}{key}."))
        else:
            out[prefix + key] = value
    return out


class StageMemo:
    """The stages of one preparation, each keyed by the case values it depends on, taken from a
    previous set-up where its key is equal (the same deterministic build of the same inputs:
    the value is bit-identical to building it again).

    ``memo(name, keys, build, *extra)``: the stage ``name`` whose inputs are the case's dotted
    ``keys`` (a key also stands for every key below it, e.g. ``"contact"``) and the hashable
    ``extra`` values (inputs that are not case keys: a scenario override, an acceleration);
    ``build()`` makes it. Model names are keys: a model file changed between the two
    preparations is not seen (reuse within one study, one process).

    Attributes
    ----------
    stages : dict
        ``name -> (key, value)`` of this preparation (:attr:`LaunchSetup.stages`).
    reused : list of str
        The stages taken from the previous set-up.
    """

    def __init__(self, case, previous=None):
        self.flat = _flat(case_to_dict(case))
        self.previous = {} if previous is None else previous.stages
        self.stages: dict = {}
        self.reused: list[str] = []

    def key(self, keys, *extra):
        """The values of the case's ``keys`` (and those below them) and ``extra``."""
        found = tuple(
            (k, v)
            for k, v in sorted(self.flat.items())
            if any(k == p or k.startswith(p + ".") for p in keys)
        )
        return (tuple(keys), found, extra)

    def __call__(self, name, keys, build, *extra):
        key = self.key(keys, *extra)
        old = self.previous.get(name)
        if old is not None and old[0] == key:
            value = old[1]
            self.reused.append(name)
        else:
            value = build()
        self.stages[name] = (key, value)
        return value


#: The case keys of the bodies (the vehicle's damping ratio is the free RPV's too).
VEHICLE_BODY_KEYS = ("models.vehicle", "models.vehicle_parameters", "models.vehicle_damping_ratio")
FREE_BODY_KEYS = ("models.free_rpv", "models.free_rpv_parameters", "models.vehicle_damping_ratio")
