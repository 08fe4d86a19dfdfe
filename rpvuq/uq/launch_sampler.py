"""Launch samples of a sensitivity case: one row of inputs -> one launch, set-ups reused.

:class:`LaunchSampler` maps the inputs of a :class:`rpvuq.config.SensitivityCase` (its
``inputs``, dotted keys of the base launch case) to launches. Each input is of one of three
kinds, by what it changes:

- **level** (``sources.<name>.scale`` of ``track_unevenness``, ``initial_transient``,
  ``release``, ``engine`` or ``rocket_exhaust``, whose base scale is not 0): a factor on one
  source's response,
  ``LaunchSetup.run(levels=...)`` with ``level = value / base scale`` on a prepared set-up (the
  track unevenness level scales the rails: the VSI run is repeated on the set-up's models);
- **rail field** (``rails.kl[k]``): the rails are the realisation
  ``R(x) = sum_k sqrt(lambda_k) xi_k phi_k(x)`` of the joint Karhunen-Loeve expansion of the six
  rails (:func:`rpvuq.excitation.kl_expansion.karhunen_loeve` of the base case's random-rail PSD
  and between-rail coherence, times ``sources.track_unevenness.scale``), run as
  ``LaunchSetup.run(rails=...)`` on a prepared set-up;
- **structure**: every other key (exit velocity, contact scenario, stiffness and damping, the
  modal damping ratios ``models.vehicle_damping_ratio`` / ``launcher_damping_ratio``, the
  models' declared parameters ``models.vehicle_parameters.<name>`` (and ``launcher_``,
  ``free_rpv_``: e.g. ``models.vehicle_parameters.arm_vertical``, a factor on the arms'
  vertical stiffness), pin
  strength, the release's lift and timing, solver settings): it changes the models, the motion
  or a transient's history, so the launch is prepared again,
  :func:`rpvuq.study.launch.prepare_launch` of ``base.with_values(structural values)``.

A new set-up takes from the most recent one of the same study every stage its structural values
do not change (``prepare_launch(variant, reuse=previous)``,
:class:`~rpvuq.study.launch_setup.StageMemo`): an exit-velocity, pin-strength, release or
exhaust sample rebuilds the motion, clock, problem and source histories and reuses every
eigen-solution; a contact-stiffness sample rebuilds the vehicle's modal model on its contacts
and reuses the launcher's and the transient sources' mode sets; a damping ratio or a model
parameter rebuilds the modes of its body. The set-up is bit for bit a fresh preparation's
(:attr:`LaunchSampler.reused` counts the stages taken).

Set-ups are cached per process (so a dask worker keeps them between tasks: the sampler sent
to it carries no set-up) by the base case and the structural values, the
:data:`CACHE_SIZE` most recent ones; :meth:`LaunchSampler.order` sorts a design so that rows with
equal structural values are neighbours (a Sobol design repeats each base row's structural
values in every AB matrix of a group without structural inputs), which makes the number of
preparations the number of distinct structural values (:attr:`LaunchSampler.builds` counts them
in this process). With level and rail-field inputs only, one set-up serves every sample.

A sample equals ``rpvuq run`` of the base case with its values set (``run_case`` of the
variant): the same preparation of the same variant, the levels differing by the round-off of
``value / scale * scale``. Each variant is validated as a case file, in every path.
"""

import hashlib
import json
import re
from collections import OrderedDict

import numpy as np
import xarray as xr

from rpvuq.config import SensitivityCase, case_to_dict
from rpvuq.errors import ConfigError, RpvuqError
from rpvuq.excitation import psd_models, unevenness
from rpvuq.excitation.kl_expansion import karhunen_loeve
from rpvuq.excitation.rail_profiles import HermiteGridProfile, RailSet
from rpvuq.study.launch import launch_rail_positions, prepare_launch, scaled_rails
from rpvuq.study.registry import numerical_faults

__all__ = ["CACHE_SIZE", "LEVEL_SOURCES", "LaunchSampler", "input_kind", "rail_field_expansion"]

#: Set-ups kept per process (the most recent ones): one, because :meth:`LaunchSampler.order`
#: makes rows with equal structural values neighbours, and a set-up of the bundled six-source
#: launch holds several hundred MB (the full study of experiments/uq peaked at 2.75 GB with two).
CACHE_SIZE = 1
#: Sources whose ``scale`` is a level on a prepared set-up.
LEVEL_SOURCES = ("track_unevenness", "initial_transient", "release", "engine", "rocket_exhaust")
_LEVEL_KEY = re.compile(r"sources\.([a-z_]+)\.scale")
#: Station spacing of the rail field's realisations [m] (as the random rails').
_RAIL_SPACING = 0.01
#: Longest wavelength of the rail field's band [m] (the random rails' default).
_LONGEST_WAVELENGTH = 32.0

_SETUPS: OrderedDict = OrderedDict()  # (base token, structural key) -> LaunchSetup
_FIELDS: dict = {}  # base token -> KarhunenLoeve


def input_kind(item, base) -> str:
    """``"level"``, ``"rail_field"`` or ``"structure"`` (module docstring) of one input."""
    if item.kl:
        return "rail_field"
    match = _LEVEL_KEY.fullmatch(item.key)
    if match and match.group(1) in LEVEL_SOURCES:
        if getattr(base.sources, match.group(1)).scale != 0.0:
            return "level"
    return "structure"


def _rail_psd(spec):
    scale = 1.0 if spec.scale is None else spec.scale
    if spec.psd == "fra":
        return psd_models.fra_psd(int(spec.psd_class), scale=scale)
    if spec.psd == "german":
        return psd_models.german_psd(str(spec.psd_class), scale=scale)
    return psd_models.iso8608_psd(str(spec.psd_class), scale=scale)


def rail_field_expansion(case: SensitivityCase):
    """The joint Karhunen-Loeve expansion of the six rails behind ``rails.kl`` (its first
    ``terms`` eigenpairs; 2 pi / 32 m .. 2 pi / shortest_wavelength rad/m), from the base case's
    random-rail PSD and coherence (the rails' positions of the base case's launcher)."""
    field, base = case.rail_field, case.base
    if field is None:
        raise ConfigError(f"{case.name}: the case has no rails.kl input")
    spec = base.rails
    alpha = (
        unevenness.DEFAULT_COHERENCE_ALPHA if spec.coherence_alpha is None else spec.coherence_alpha
    )
    positions = launch_rail_positions(base)
    coherence = unevenness.ExponentialCoherence(alpha=alpha, positions=positions)
    return karhunen_loeve(
        _rail_psd(spec),
        length=16.0,
        omega_min=2.0 * np.pi / _LONGEST_WAVELENGTH,
        omega_max=2.0 * np.pi / field.shortest_wavelength,
        variance_fraction=1.0,
        coherence=coherence,
        rails=tuple(positions),
        max_terms=field.terms,
    )


def field_rails(expansion, xi: np.ndarray) -> RailSet:
    """The rails of coordinates ``xi`` (n_terms,): R, R', R'' of the series at stations 0.01 m
    apart, quintic Hermite between them (the random rails' representation)."""
    n = round(expansion.length / _RAIL_SPACING) + 1
    x = np.linspace(0.0, expansion.length, n)
    r, r_x, r_xx = expansion.evaluate(np.asarray(xi, float), x)  # each (n_rails, n)
    step = expansion.length / (n - 1)
    profiles = {
        rail: HermiteGridProfile(0.0, step, r[j], r_x[j], r_xx[j])
        for j, rail in enumerate(expansion.rails)
    }
    return RailSet(
        profiles,
        x_range=(0.0, expansion.length),
        kind="generated",
        description=f"Karhunen-Loeve rail field, {expansion.n_terms} terms",
    )


class LaunchSampler:
    """``x (n, d) -> DataArray (sample, location)``: the peak |combined z acceleration| [m/s²]
    of the base launch's variants at the sampled inputs (module docstring).

    Attributes
    ----------
    kinds : tuple of str
        Each input's kind (:func:`input_kind`).
    builds : int
        Set-ups prepared by this object in this process.
    reused : int
        Stages those preparations took from the previous set-up (module docstring).
    x, peaks : list of ndarray
        What this object evaluated in this process (per call).
    errors : list of str
        ``"TypeName: message"`` of each sample the launch refused or could not solve (an
        :class:`~rpvuq.errors.RpvuqError`: a variant the models refuse, no convergence, a
        numerical fault): its peaks are NaN (the drivers leave it out and count it); other
        exceptions (bugs) propagate.
    """

    def __init__(self, case: SensitivityCase):
        if not isinstance(case, SensitivityCase):
            raise ConfigError(f"case = {type(case).__name__}: expected a SensitivityCase")
        self.case, self.base, self.inputs = case, case.base, case.inputs
        self.kinds = tuple(input_kind(item, self.base) for item in self.inputs)
        self.token = hashlib.sha256(
            json.dumps(
                [case_to_dict(self.base), [vars(i) for i in self.inputs]],
                sort_keys=True,
                default=str,
            ).encode()
        ).hexdigest()[:16]
        self.builds = 0
        self.reused = 0
        self.x: list[np.ndarray] = []
        self.peaks: list[np.ndarray] = []
        self.errors: list[str] = []
        self.locations = None

    @property
    def level_of(self) -> list[str] | None:
        """The source of each input when every input is a level (one set-up for every sample),
        else None."""
        if any(kind != "level" for kind in self.kinds):
            return None
        return [_LEVEL_KEY.fullmatch(item.key).group(1) for item in self.inputs]

    def __getstate__(self):  # what a dask worker receives: no set-ups, no records
        state = dict(self.__dict__)
        state.update(x=[], peaks=[], errors=[], builds=0, reused=0)
        return state

    def values(self, row) -> dict:
        """The case values of one sample's non-rail-field inputs."""
        out = {}
        for item, kind, x in zip(self.inputs, self.kinds, row, strict=True):
            if kind != "rail_field":
                value = item.value(x)
                out[item.key] = list(value) if isinstance(value, tuple) else value
        return out

    def structure(self, row) -> dict:
        """The structural values of one sample (those whose change rebuilds the set-up)."""
        values = self.values(row)
        keys = [i.key for i, k in zip(self.inputs, self.kinds, strict=True) if k == "structure"]
        return {key: values[key] for key in keys}

    def _key(self, row) -> str:
        return json.dumps(self.structure(row), sort_keys=True)

    def order(self, x) -> np.ndarray:
        """A permutation of the rows of ``x`` (n, d) that puts rows with equal structural values
        next to each other (stable: first appearance order of each value)."""
        keys = [self._key(row) for row in np.atleast_2d(x)]
        first = {}
        for i, key in enumerate(keys):
            first.setdefault(key, i)
        return np.array(sorted(range(len(keys)), key=lambda i: (first[keys[i]], i)), dtype=int)

    def setup(self, row):
        """The prepared launch of a sample's structural values (cached per process)."""
        key = (self.token, self._key(row))
        if key in _SETUPS:
            _SETUPS.move_to_end(key)
            return _SETUPS[key]
        variant = self.base.with_values(self.structure(row))
        previous = next((_SETUPS[k] for k in reversed(_SETUPS) if k[0] == self.token), None)
        with numerical_faults(f"{variant.name}: the launch set-up"):
            setup = prepare_launch(variant, reuse=previous)
        self.builds += 1
        self.reused += len(setup.reused)
        _SETUPS[key] = setup
        while len(_SETUPS) > CACHE_SIZE:
            _SETUPS.popitem(last=False)
        return setup

    def expansion(self):
        """The rail field's Karhunen-Loeve expansion (built once per process)."""
        if self.token not in _FIELDS:
            _FIELDS[self.token] = rail_field_expansion(self.case)
        return _FIELDS[self.token]

    def run(self, row) -> xr.Dataset:
        """The launch Dataset of one sample (:mod:`rpvuq.study.launch_dataset`)."""
        values = self.values(row)
        self.base.with_values(values)  # the whole variant is validated as a case file
        setup = self.setup(row)
        levels, xi = {}, []
        for item, kind, x in zip(self.inputs, self.kinds, row, strict=True):
            if kind == "level":
                source = _LEVEL_KEY.fullmatch(item.key).group(1)
                levels[source] = values[item.key] / getattr(self.base.sources, source).scale
            elif kind == "rail_field":
                xi.append(float(x))
        rails = None
        if xi:
            field = field_rails(self.expansion(), np.array(xi))
            rails = scaled_rails(field, self.base.sources.track_unevenness.scale)
        with numerical_faults(f"{self.base.name}: a sensitivity sample"):
            return setup.run(rails=rails, levels=levels)

    def __call__(self, x) -> xr.DataArray:
        x = np.atleast_2d(np.asarray(x, dtype=float))
        rows: list = []
        for row in x:
            try:
                ds = self.run(row)
            except RpvuqError as exc:  # recorded, its peaks NaN: the drivers count it
                self.errors.append(f"{type(exc).__name__}: {exc}")
                rows.append(None)
                continue
            peak = np.abs(ds["combined_acceleration"]).max("time")
            self.locations = peak["location"].values
            rows.append(peak.values)
        if self.locations is None:
            raise ConfigError(
                f"every sample of the batch failed; the first: {self.errors[-len(x)]}"
            )
        width = len(self.locations)
        peaks = np.stack([np.full(width, np.nan) if r is None else r for r in rows])
        self.x.append(x)
        self.peaks.append(peaks)
        return xr.DataArray(
            peaks,
            dims=("sample", "location"),
            coords={"location": self.locations},
            attrs={"units": "m/s^2", "long_name": "peak |combined z acceleration|"},
            name="peak",
        )
