"""A launch prepared once and run many times: :class:`LaunchSetup` and :func:`prepare_sources`.

:func:`rpvuq.study.launch.prepare_launch` builds what does not change between the samples of a
study: the bodies, the VSI problem's modal models and motion, the thrust profile and the clock,
and, with :func:`prepare_sources`, the mode sets of the transient and random sources, the
initial transient and release histories and the random sources' spectra.
:meth:`LaunchSetup.run` then computes one launch from them: the VSI run (for the rails of the
case, or another rail set), the seeded realisations of the random sources, each source times its
level, and the Dataset (:mod:`rpvuq.study.launch_dataset`). A different exit velocity or source
parameter is a different case: prepare it again, with ``prepare_launch(variant, reuse=setup)``
to take from a set-up of a case that differs in a few keys every stage those keys do not
change (:class:`StageMemo`).

What a level does not change is computed once: the initial transient's and the release's
histories are linear in their level, so their shock response spectra (SRS, × |level|) and
maximax PSDs (× level²) are computed in the set-up (:attr:`LaunchSetup.spectra`); so are the VSI
sources' of the case's own run (its rails at level 1, solved once, at the first run that needs
it). A run computes only the SRS and maximax PSD of the random sources (a seed or level changes
their realisation) and of the combined history. The results equal those of computing every
spectrum afresh to round-off (the same lanes of the same kernels; bit for bit at level 1).
"""

from dataclasses import dataclass, field

import numpy as np

from rpvuq.errors import ConfigError
from rpvuq.excitation.transient import free_along_x, free_along_x_modes
from rpvuq.fe.assembly import assemble
from rpvuq.study import launch_sources as src
from rpvuq.study.keys import case_keys
from rpvuq.study.launch_dataset import launch_dataset, source_spectra, vsi_histories
from rpvuq.study.stage_memo import FREE_BODY_KEYS, VEHICLE_BODY_KEYS, VSI_SOURCES, StageMemo

__all__ = ["VSI_SOURCES", "LaunchSetup", "StageMemo", "modes_reaching", "prepare_sources"]

_SOURCE_KEYS = {
    "band_hz": "analysis.band_hz",
    "break_duration": "sources.initial_transient.break_duration",
    "lift_fraction": "sources.release.lift_fraction",
    "basis": "analysis.max_frequency_hz",
    "free_basis (free RPV)": "analysis.max_frequency_hz",
    "free_basis": "analysis.max_frequency_hz",
}


@dataclass(eq=False)
class LaunchSetup:
    """Everything of a launch that does not change between samples (module docstring).

    Attributes
    ----------
    case : LaunchCase
    scenario : str or tuple or None
        The contact scenario (None: the case's).
    vehicle_body, launcher_body, free_body : BodyModel (launcher/free None if not needed)
    problem : LaunchProblem or None
        The VSI problem for the case's rails (None when both VSI sources are off).
    motion, thrust_profile
        The VSI run's motion and the thrust-driven profile (the same object for ``thrust``).
    clock : LaunchClock
    locations : tuple of str
        The sensor points.
    transient_basis, free_x_basis, free_basis : ModalBasis or None
        The RPV+shuttle on its rails (thrust point held), free along x, and the free RPV, to
        ``analysis.max_frequency_hz`` (built when a transient or random source is on).
    histories : dict
        ``initial_transient`` / ``release`` histories on the clock at level 1, (n_loc, n_time).
    random : dict
        ``engine`` / ``rocket_exhaust`` :class:`~rpvuq.spectral.response.RandomResponse` (the
        exhaust's at scale 1: :meth:`run` applies ``sources.rocket_exhaust.scale`` as a level).
    kernel_results : dict
        The transient kernels' results (``TransientResponse``, ``ReleaseResponse``).
    spectra : dict
        Per source whose history changes only by its level, its SRS (n_loc, n_f) and maximax
        PSD (n_loc, n_psd) at level 1 (:func:`~rpvuq.study.launch_dataset.source_spectra`):
        ``initial_transient``, ``release`` (set-up), and the VSI sources of the case's run
        (filled at the first run on the case's rails).
    timings : dict
        Seconds per stage of the preparation.
    stages : dict
        ``name -> (key, value)`` of the stages another preparation may reuse
        (:class:`StageMemo`): the bodies, the VSI modal models and the sources' mode sets.
    reused : tuple of str
        The stages taken from another set-up (``prepare_launch(..., reuse=...)``).
    vsi : callable
        ``vsi(rails, level) -> (problem, response)``: the VSI run for other rails (None: the
        case's) times ``level`` (set by :func:`rpvuq.study.launch.prepare_launch`; the case's
        run is solved once and kept).
    """

    case: object
    scenario: object
    vehicle_body: object
    launcher_body: object
    problem: object
    motion: object
    thrust_profile: object
    clock: object
    locations: tuple
    vsi_duration: float
    contact_velocity: float
    contact_acceleration: float
    vsi: object = None
    free_body: object = None
    transient_basis: object = None
    free_x_basis: object = None
    free_basis: object = None
    histories: dict = field(default_factory=dict)
    random: dict = field(default_factory=dict)
    kernel_results: dict = field(default_factory=dict)
    spectra: dict = field(default_factory=dict)
    timings: dict = field(default_factory=dict)
    stages: dict = field(default_factory=dict)
    reused: tuple = ()

    @property
    def sources(self) -> tuple[str, ...]:
        """The enabled sources, in :data:`rpvuq.constants.SOURCES` order."""
        return self.case.sources.names

    def run(self, *, rails=None, levels=None, seeds=None):
        """One launch from this set-up.

        Parameters
        ----------
        rails : object, optional
            A rail set (``evaluate(rail, x) -> (R, R', R'')``) instead of the case's (track
            unevenness must be on).
        levels : mapping of str to float, optional
            A factor per source on top of the case's ``scale`` (``track_unevenness``: on the
            rails, so the VSI run is repeated; ``launcher_feedback`` has none), >= 0.
        seeds : mapping of str to int, optional
            Seeds of the ``engine`` / ``rocket_exhaust`` realisations instead of the case's.

        Returns
        -------
        xarray.Dataset
            See :mod:`rpvuq.study.launch_dataset`.
        """
        levels = _check_levels(self.sources, levels)
        exhaust = self.case.sources.rocket_exhaust.scale  # the case's, on the response (1: none)
        if exhaust != 1.0 and "rocket_exhaust" in self.random:
            levels["rocket_exhaust"] = levels.get("rocket_exhaust", 1.0) * exhaust
        seeds = dict(seeds or {})
        problem, response = None, None
        spectra = {}
        if self.problem is not None:
            problem, response = self.vsi(rails, levels.get("track_unevenness", 1.0))
            if response is self.kernel_results.get("vsi"):  # the case's own run, kept
                spectra.update(self._vsi_spectra(response))
        histories = {}
        for name in ("initial_transient", "release"):
            if name in self.histories:
                level = levels.get(name, 1.0)
                histories[name] = level * self.histories[name]
                srs, psd = self.spectra[name]
                spectra[name] = (level * srs, level**2 * psd)
        specs = self.case.sources
        for name, until in (("engine", None), ("rocket_exhaust", self.clock.burn_end)):
            if name in self.random:
                seed = seeds.get(name, getattr(specs, name).seed)
                history = src.random_history(self.random[name], self.clock, seed, until=until)
                histories[name] = levels.get(name, 1.0) * history
        return launch_dataset(self, problem, response, histories, levels, spectra)

    def _vsi_spectra(self, response):
        """The VSI sources' spectra of the case's own run (computed at the first call)."""
        names = [s for s in VSI_SOURCES if s in self.sources]
        if any(s not in self.spectra for s in names):
            vsi = vsi_histories(self, response)
            for name in names:
                self.spectra[name] = source_spectra(self.case, self.clock, vsi[name])
        return {name: self.spectra[name] for name in names}


def modes_reaching(modes, cutoff_hz, n_free):
    """The smallest mode set whose highest mode is at or above ``cutoff_hz`` (or all
    ``n_free``): ``modes(max_frequency_hz=cutoff_hz)``, then one mode more until it reaches.

    Parameters
    ----------
    modes : callable
        ``modes(n_modes=..., max_frequency_hz=...)`` -> ModalBasis (e.g. ``BodyModel.modes``).
    cutoff_hz : float
        [Hz].
    n_free : int
        Size of the complete set.
    """
    basis = modes(max_frequency_hz=cutoff_hz * _CUTOFF_MARGIN)
    while basis.n_modes < n_free and float(basis.frequency_hz.max()) < cutoff_hz:
        basis = modes(n_modes=basis.n_modes + 1)
    return basis


#: Modes asked for first, as a factor on the cut-off (so that one eigen-solve usually reaches it).
_CUTOFF_MARGIN = 1.1


def _held_and_free_x(body, cutoff, transients):
    """The held RPV+shuttle modes reaching ``cutoff`` and (``transients``) the free-along-x
    modes to the same frequency reaching it too (one constraint fewer: by interlacing, one held
    mode more is always enough)."""
    n_held = assemble(free_along_x(body)).n_free - 1
    held = body.modes(max_frequency_hz=_CUTOFF_MARGIN * cutoff)
    held = modes_reaching(
        lambda **kw: held if "max_frequency_hz" in kw else body.modes(**kw), cutoff, n_held
    )
    if not transients:
        return held, None
    free_x = free_along_x_modes(body, held)
    while free_x.n_modes < n_held + 1 and float(free_x.frequency_hz.max()) < cutoff:
        held = body.modes(n_modes=held.n_modes + 1)
        free_x = free_along_x_modes(body, held)
    return held, free_x


def _free_modes(free_body, transient_basis, cutoff):
    """The free RPV's modes to the RPV+shuttle's top (the projected state holds nothing above
    it), reaching the cut-off."""
    n_free = assemble(free_body.structure).n_free
    top = float(transient_basis.frequency_hz.max()) * (1.0 + 1e-9)
    first = free_body.modes(max_frequency_hz=top)
    return modes_reaching(
        lambda **kw: first if "max_frequency_hz" in kw else free_body.modes(**kw),
        cutoff,
        n_free,
    )


def _check_nyquist(basis, dt, what):
    """The highest kept mode must lie below the clock's Nyquist frequency (else it aliases into
    the band before the band limit can remove it)."""
    top, nyquist = float(basis.frequency_hz.max()), 0.5 / dt
    if top >= nyquist:
        raise ConfigError(
            f"analysis.max_frequency_hz: {what}'s modes reach {top:.4g} Hz, at or above the "
            f"clock's Nyquist frequency 1/(2 solver.time_step) = {nyquist:.4g} Hz: expected a "
            "lower analysis.max_frequency_hz (>= 2 analysis.band_hz) or a smaller "
            "solver.time_step"
        )


def _check_levels(sources, levels):
    out = {}
    for name, value in dict(levels or {}).items():
        if name not in sources or name == "launcher_feedback":
            accepted = ", ".join(s for s in sources if s != "launcher_feedback")
            raise ConfigError(f"levels: {name!r} is not accepted: expected one of {accepted}")
        number = float(value)
        if not (np.isfinite(number) and number >= 0.0):
            raise ConfigError(f"levels[{name!r}] = {value!r}: expected a number >= 0")
        out[name] = number
    return out


def prepare_sources(setup, free_body=None, stage=None, memo=None):
    """Fill a :class:`LaunchSetup` with the sources beside the VSI run: their mode sets,
    the initial transient and release histories and the random sources' spectra.

    Parameters
    ----------
    setup : LaunchSetup
        With its case, bodies, thrust profile and clock.
    free_body : BodyModel, optional
        The free RPV (needed when the release is on).
    stage : callable, optional
        ``stage(name)`` called after each stage (timings).
    memo : StageMemo, optional
        Where the mode sets come from when a previous set-up has them for the same inputs
        (default: built here).
    """
    stage = stage or (lambda name: None)
    memo = memo or StageMemo(setup.case)
    setup.stages = memo.stages
    case, clock = setup.case, setup.clock
    analysis = case.analysis
    others = [s for s in case.sources.names if s not in VSI_SOURCES]
    if not others:
        return setup
    if not analysis.band_hz < 0.5 / clock.dt:
        raise ConfigError(
            f"analysis.band_hz = {analysis.band_hz:g} is out of range: expected a number "
            f"< 1/(2 solver.time_step) = {0.5 / clock.dt:g} [Hz]"
        )
    cutoff = analysis.mode_cutoff_hz
    transients = bool({"initial_transient", "release"} & set(others))
    setup.transient_basis, setup.free_x_basis = memo(
        "transient_modes",
        VEHICLE_BODY_KEYS,
        lambda: _held_and_free_x(setup.vehicle_body, cutoff, transients),
        cutoff,
        transients,
    )
    _check_nyquist(setup.transient_basis, clock.dt, "the RPV+shuttle")
    stage("transient_modes")
    specs = case.sources
    with case_keys(_SOURCE_KEYS):
        if "initial_transient" in others:
            history, result = src.initial_transient_history(setup, specs.initial_transient)
            setup.histories["initial_transient"] = history
            setup.kernel_results["initial_transient"] = result
            setup.spectra["initial_transient"] = source_spectra(case, clock, history)
            stage("initial_transient")
        if "release" in others:
            setup.free_body = free_body
            setup.free_basis = memo(
                "free_modes",
                VEHICLE_BODY_KEYS + FREE_BODY_KEYS,
                lambda: _free_modes(free_body, setup.transient_basis, cutoff),
                cutoff,
                transients,
            )
            _check_nyquist(setup.free_basis, clock.dt, "the free RPV")
            history, result = src.release_history(setup, specs.release)
            setup.histories["release"] = history
            setup.kernel_results["release"] = result
            setup.spectra["release"] = source_spectra(case, clock, history)
            stage("release")
        if "engine" in others:
            setup.random["engine"] = src.engine_random_response(setup, specs.engine, analysis)
            stage("engine")
        if "rocket_exhaust" in others:
            setup.random["rocket_exhaust"] = src.exhaust_random_response(
                setup, specs.rocket_exhaust, analysis
            )
            stage("rocket_exhaust")
    return setup
