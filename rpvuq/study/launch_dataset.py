"""The launch Dataset: every source on the launch clock, per source and combined.

Schema (every variable with ``units`` and ``long_name``; z up; ``location`` in
:data:`rpvuq.constants.SENSORS` order, ``source`` the enabled sources in
:data:`rpvuq.constants.SOURCES` order, ``wheel`` always the 12 :data:`rpvuq.constants.WHEELS`):

- ``time`` [s]: the launch clock, from rocket firing (:mod:`rpvuq.study.launch_clock`);
- ``acceleration(source, location, time)`` [m/s²]: each source's z acceleration on the clock
  (zero where it does not act; the random sources: one seeded realisation);
- ``combined_acceleration(location, time)`` [m/s²]: their sum;
- ``peak_acceleration(source, location)`` [m/s²]: the expected peak (spectral, peak factor over
  the time the source acts) for ``engine`` and ``rocket_exhaust``, the largest |history| for the
  others; ``peak_kind(source)`` says which (``expected`` / ``absolute``);
- ``rms_acceleration(source, location)`` [m/s²]: the spectral (stationary) RMS for the random
  sources, the RMS of the history over the clock for the others;
  ``combined_rms_acceleration(location)`` and ``combined_peak_acceleration(location)``: RMS and
  largest |value| of the combined history over the clock;
- VSI run (when track unevenness or launcher feedback is on), on the clock, held at the static
  state before first motion and NaN after brake contact (the run ends there):
  ``wheel_load(wheel, time)`` [N, compressive positive; the coupled loads, or the rigid-rail
  ones without feedback; 0 at wheels not in contact], ``wheel_load_rigid``,
  ``static_wheel_load(wheel)``, ``wheel_load_amplification`` (NaN for a wheel whose static load
  is at or below 1e-6 of the largest), ``contact_active(wheel, time)`` (1/0, 0 for wheels of no
  contact), ``carrying(wheel)`` (1: a wheel of the contact scenario), ``wheel_position`` [m],
  ``rail_acceleration`` and ``feedback_acceleration`` [m/s², NaN at wheels of no contact],
  ``x``, ``v``, ``a`` (time) of the vehicle's reference point, and ``coupling_residual``,
  ``relaxation`` (iteration) of the iterative coupling;
- ``srs(source, location, frequency)`` and ``combined_srs(location, frequency)`` [m/s²]: the
  shock response spectra (maximax absolute acceleration, Q = ``analysis.srs_q``, 1/12 octaves
  from ``analysis.srs_low_hz`` to the band's top, :mod:`rpvuq.study.launch_srs`); with
  ``analysis.qualification_srs``: ``qualification_srs(frequency)``,
  ``srs_margin_db(location, frequency)`` = 20 log10(qualification / combined SRS) and
  ``srs_min_margin_db(location)``;
- ``maximax_psd(source, location, psd_frequency)`` and ``combined_maximax_psd(location,
  psd_frequency)`` [(m/s²)²/Hz]: the maximax PSDs (the largest, over sliding windows of
  ``analysis.psd_window`` (default 0.2 s, or the whole clock if shorter) overlapping by at
  least ``analysis.psd_overlap``, of each window's periodic-Hann periodogram,
  :func:`rpvuq.spectral.maximax.maximax_psd`) on the bins ``psd_frequency`` = k/psd_window
  in (0, band] [Hz] (a coordinate of its own: the SRS's ``frequency`` is log-spaced); with
  ``analysis.qualification_psd``: ``qualification_psd(psd_frequency)``,
  ``psd_margin_db(location, psd_frequency)`` = 10 log10(qualification / combined maximax
  PSD) and ``psd_min_margin_db(location)``;
- attributes: case name and kind, the events ``firing`` (0), ``first_motion``,
  ``brake_contact``, ``release`` (NaN with the release source off) and ``burn_end`` [s],
  ``release_kind`` (``"at_brake"``, ``"before_brake"`` or ``"none"``), ``release_arm_force``
  (the arms' x force at the release) and ``release_contact_arm_force`` (at brake contact) [N],
  ``initial_transient_end`` [s] (brake contact, or the separation when it comes first; NaN
  with the source off), ``rocket_exhaust_end`` [s] (burn-out within the clock) and
  ``rocket_exhaust_after_release`` (``"exposed_until_burn_out"``; ``"none"`` with it off),
  ``vsi_start`` [s] (the VSI run's first sample: first motion, or firing for a thrust-driven
  run, which holds the vehicle until the pin breaks),
  ``band_hz`` and ``band_low_hz`` (0) of the analysis band, ``mode_cutoff_hz`` of the transient
  and random sources, the VSI run's ``duration`` [s] and ``n_steps``, ``time_step``, scenario,
  coupling, converged, iterations, modes per body, contact method and its parameter, exit
  velocity, inertia_load, the seeds of the random sources, ``srs_q``, and of the maximax PSD
  ``psd_window`` [s] (rounded to samples), ``psd_overlap``, ``psd_windows`` (their number),
  ``psd_resolution_hz`` and ``psd_taper``.
"""

import numpy as np
import xarray as xr

from rpvuq.constants import WHEELS
from rpvuq.errors import RpvuqError
from rpvuq.spectral.maximax import maximax_psd
from rpvuq.study.launch_sources import EXHAUST_AFTER_RELEASE
from rpvuq.study.launch_srs import (
    interpolate_log,
    load_qualification_psd,
    load_qualification_srs,
    psd_margin_db,
    psd_window,
    qualification_margin_db,
    shock_response_spectrum,
    srs_frequencies,
)

__all__ = ["launch_dataset", "source_spectra", "variable", "vsi_histories"]

_RANDOM = ("engine", "rocket_exhaust")


def variable(dims, values, units, long_name):
    """``(dims, values, attrs)`` of a Dataset variable with its ``units`` and ``long_name``."""
    return (dims, np.asarray(values), {"units": units, "long_name": long_name})


def _rms(x):
    return np.sqrt(np.mean(np.square(x), axis=-1))


def vsi_histories(setup, response):
    """The VSI sources' histories on the clock: {``track_unevenness``, ``launcher_feedback``:
    ndarray (n_loc, n_time) [m/s²]}, zero outside the VSI run."""
    clock = setup.clock
    out = {}
    for name, values in (
        ("track_unevenness", response.acceleration_rigid),
        ("launcher_feedback", response.acceleration_feedback),
    ):
        history = np.zeros((values.shape[0], clock.n_time))
        history[:, clock.vsi_start : clock.vsi_start + values.shape[1]] = values
        out[name] = history
    return out


def _wheel_rows(setup, values, fill_off, *, before="first", dtype=float):
    """(n_carrying, nt_vsi) rows -> (12, n_time): carrying wheels at their rows, ``fill_off``
    at the others; before the run the first column (or ``before``), NaN after it."""
    clock = setup.clock
    veh_wheels = list(setup.problem.vehicle.wheels)
    n0, n1 = clock.vsi_start, clock.vsi_start + values.shape[1]
    out = np.full((len(WHEELS), clock.n_time), fill_off, dtype=float)
    for i, wheel in enumerate(WHEELS):
        if wheel in veh_wheels:
            row = values[veh_wheels.index(wheel)]
            out[i, n0:n1] = row
            out[i, :n0] = row[0] if before == "first" else before
            out[i, n1:] = np.nan
        else:
            out[i, n1:] = np.nan
    return out


def _vsi_variables(setup, problem, resp):
    """The wheel and motion variables and the iteration history on the clock."""
    clock = setup.clock
    veh = problem.vehicle
    veh_wheels = list(veh.wheels)
    carrying = np.array([w in veh_wheels for w in WHEELS])
    static = np.zeros(len(WHEELS))
    static[carrying] = [resp.static_load[veh_wheels.index(w)] for w in WHEELS if w in veh_wheels]
    load = _wheel_rows(setup, resp.wheel_load, 0.0)
    big = np.max(np.abs(static)) if static.size else 0.0
    significant = static > 1e-6 * big
    with np.errstate(divide="ignore", invalid="ignore"):
        amplification = np.where(
            significant[:, None], load / np.where(significant, static, 1.0)[:, None], np.nan
        )
    n0, n1 = clock.vsi_start, clock.vsi_start + problem.time.size
    wheel_x = {w.name: float(w.x) for w in setup.vehicle_body.wheels}
    position = np.full((len(WHEELS), clock.n_time), np.nan)
    s_clock = np.full(clock.n_time, np.nan)
    s_clock[n0:n1] = problem.s
    s_clock[:n0] = problem.s[0]
    for i, wheel in enumerate(WHEELS):
        if wheel in wheel_x:
            position[i] = s_clock + wheel_x[wheel]
    contact = _wheel_rows(setup, resp.contact_active.astype(float), 0.0)
    contact = np.where(np.isnan(contact), 0.0, contact).astype(np.int8)

    def motion(values, before):
        out = np.full(clock.n_time, np.nan)
        out[n0:n1] = values
        out[:n0] = before
        return out

    data = {
        "wheel_load": variable(("wheel", "time"), load, "N", "wheel load (compressive positive)"),
        "wheel_load_rigid": variable(
            ("wheel", "time"),
            _wheel_rows(setup, resp.wheel_load_rigid, 0.0),
            "N",
            "wheel load on rigid uneven rails (compressive positive)",
        ),
        "static_wheel_load": variable(("wheel",), static, "N", "static wheel load under gravity"),
        "wheel_load_amplification": variable(
            ("wheel", "time"), amplification, "1", "dynamic over static wheel load"
        ),
        "contact_active": variable(("wheel", "time"), contact, "1", "wheel in contact (1/0)"),
        "carrying": variable(
            ("wheel",), carrying.astype(np.int8), "1", "wheel of the contact scenario (1/0)"
        ),
        "wheel_position": variable(("wheel", "time"), position, "m", "wheel position on its rail"),
        "rail_acceleration": variable(
            ("wheel", "time"),
            _wheel_rows(setup, resp.rail_acceleration, np.nan, before=0.0),
            "m/s^2",
            "rail unevenness acceleration at the wheel, a R' + v^2 R''",
        ),
        "feedback_acceleration": variable(
            ("wheel", "time"),
            _wheel_rows(setup, resp.feedback_acceleration, np.nan, before=0.0),
            "m/s^2",
            "launcher feedback acceleration at the wheel, Y_tt + 2 v Y_xt + v^2 Y_xx + a Y_x",
        ),
        "x": variable(("time",), s_clock, "m", "position of the vehicle reference point"),
        "v": variable(("time",), motion(problem.v, 0.0), "m/s", "vehicle velocity"),
        "a": variable(("time",), motion(problem.a, 0.0), "m/s^2", "vehicle acceleration"),
    }
    coords, attrs = {}, {}
    history = resp.history
    iterations, converged = 0, 1
    if history is not None:
        iterations, converged = history.iterations, int(history.converged)
        coords["iteration"] = (
            "iteration",
            np.arange(1, iterations + 1),
            {"units": "1", "long_name": "coupling iteration"},
        )
        data["coupling_residual"] = variable(
            ("iteration",),
            history.residual,
            "1",
            "relative change of the wheel-load histories (max over windows)",
        )
        data["relaxation"] = variable(
            ("iteration",), history.relaxation, "1", "relaxation factor (NaN: quasi-Newton/none)"
        )
    sc = veh.scenario
    attrs.update(
        scenario=",".join(sc.wheels) if sc.name == "custom" else sc.name,
        coupling=resp.method,
        converged=converged,
        iterations=int(iterations),
        n_steps=int(problem.time.size - 1),
        vehicle_modes=int(veh.n_modes),
        launcher_modes=0 if problem.launcher is None else int(problem.launcher.n_modes),
        contact_method=veh.method,
    )
    if veh.method == "large_mass":
        attrs["contact_mass_ratio"] = float(veh.mass_ratio)
    else:
        attrs["contact_stiffness"] = float(setup.case.contact.stiffness)
    if "window_iterations" in resp.extra:
        attrs["windows"] = int(resp.extra["window_iterations"].size)
        attrs["window_iterations_max"] = int(resp.extra["window_iterations"].max())
        attrs["vehicle_passes"] = int(resp.extra["window_iterations"].sum())
    return data, coords, attrs


def _srs_frequencies(case, clock):
    """The SRS frequencies [Hz]: twelfth octaves from ``analysis.srs_low_hz`` to the band's top
    (or the recursion's 1/(8 dt))."""
    a = case.analysis
    return srs_frequencies(a.srs_low_hz, min(a.band_hz, 0.125 / clock.dt))


def _srs_rows(case, clock, x):
    """The SRS of ``x`` (..., n_time) [m/s²], (..., n_f)."""
    f = _srs_frequencies(case, clock)
    return shock_response_spectrum(x, clock.dt, f, case.analysis.srs_q)


def _psd_rows(case, clock, x):
    """(the :class:`~rpvuq.spectral.maximax.MaximaxPSD` of ``x`` (..., n_time), the mask of
    its bins in (0, band])."""
    a = case.analysis
    both = maximax_psd(x, clock.dt, psd_window(a, clock), overlap=a.psd_overlap)
    f = both.frequency_hz
    return both, (f > 0) & (f <= min(clock.band_hz, 0.5 / clock.dt) * (1.0 + 1e-12))


def source_spectra(case, clock, history):
    """The SRS and maximax PSD of one source's history as the Dataset has them: what
    :class:`~rpvuq.study.launch_setup.LaunchSetup` computes once for a source that changes
    only by its level (both spectra are linear in the history's scale: the SRS by |level|, the
    PSD by level²).

    Parameters
    ----------
    case : LaunchCase
    clock : LaunchClock
    history : ndarray, shape (n_loc, n_time)
        [m/s²] on the clock.

    Returns
    -------
    srs : ndarray, shape (n_loc, n_f)
        [m/s²] at the ``frequency`` coordinate.
    psd : ndarray, shape (n_loc, n_psd)
        [(m/s²)²/Hz] at the ``psd_frequency`` coordinate.
    """
    srs = _srs_rows(case, clock, history)
    both, keep = _psd_rows(case, clock, history)
    return srs, both.psd[..., keep]


def _with_known(stacked, combined, known, rows_of):
    """The rows of the sources (``known[i]`` where given, else computed) and of the combined
    history, the computed ones in one call of ``rows_of`` (lanes are independent)."""
    todo = [i for i in range(stacked.shape[0]) if i not in known]
    rows = rows_of(np.concatenate([stacked[todo], combined[None]]))
    per_source = np.empty((stacked.shape[0], *rows.shape[1:]))
    per_source[todo] = rows[:-1]
    for i, values in known.items():
        per_source[i] = values
    return per_source, rows[-1]


def _srs_variables(case, clock, stacked, combined, known):
    """The SRS (maximax, Q of the case) of each source (``known``: {index: SRS} of the sources
    given) and of the combined history, and the margin against the case's qualification SRS."""
    a = case.analysis
    f = _srs_frequencies(case, clock)
    per_source, whole = _with_known(stacked, combined, known, lambda x: _srs_rows(case, clock, x))
    data = {
        "srs": variable(
            ("source", "location", "frequency"),
            per_source,
            "m/s^2",
            f"shock response spectrum (maximax, Q = {a.srs_q:g})",
        ),
        "combined_srs": variable(
            ("location", "frequency"),
            whole,
            "m/s^2",
            f"shock response spectrum of the combined history (maximax, Q = {a.srs_q:g})",
        ),
    }
    if a.qualification_srs is not None:
        f_q, a_q = load_qualification_srs(a.qualification_srs)
        qual = interpolate_log(f_q, a_q, f)
        margin = qualification_margin_db(whole, qual)
        data["qualification_srs"] = variable(
            ("frequency",), qual, "m/s^2", "qualification SRS (NaN outside its table)"
        )
        data["srs_margin_db"] = variable(
            ("location", "frequency"),
            margin,
            "dB",
            "20 log10(qualification / combined SRS): > 0 where the qualification covers it",
        )
        data["srs_min_margin_db"] = variable(
            ("location",),
            np.nanmin(margin, axis=-1),
            "dB",
            "smallest margin of the qualification over the combined SRS",
        )
    coords = {"frequency": ("frequency", f, {"units": "Hz", "long_name": "SRS frequency"})}
    return data, coords, {"srs_q": float(a.srs_q)}


def _maximax_variables(case, clock, stacked, combined, known):
    """The maximax PSD of each source (``known``: {index: PSD} of the sources given) and of the
    combined history on the bins in (0, band], and the margin against the case's
    qualification PSD."""
    a = case.analysis
    found = {}

    def rows_of(x):
        found["both"], found["keep"] = _psd_rows(case, clock, x)
        return found["both"].psd[..., found["keep"]]

    per_source, whole = _with_known(stacked, combined, known, rows_of)
    both = found["both"]
    f = both.frequency_hz[found["keep"]]
    psd = np.concatenate([per_source, whole[None]])
    unit = "(m/s^2)^2/Hz"
    data = {
        "maximax_psd": variable(
            ("source", "location", "psd_frequency"),
            psd[:-1],
            unit,
            "maximax PSD of z acceleration (sliding Hann windows: attrs psd_*)",
        ),
        "combined_maximax_psd": variable(
            ("location", "psd_frequency"),
            psd[-1],
            unit,
            "maximax PSD of the combined z acceleration (sliding Hann windows: attrs psd_*)",
        ),
    }
    if a.qualification_psd is not None:
        f_q, g_q = load_qualification_psd(a.qualification_psd)
        qual = interpolate_log(f_q, g_q, f)
        margin = psd_margin_db(psd[-1], qual)
        data["qualification_psd"] = variable(
            ("psd_frequency",), qual, unit, "qualification PSD (NaN outside its table)"
        )
        data["psd_margin_db"] = variable(
            ("location", "psd_frequency"),
            margin,
            "dB",
            "10 log10(qualification / combined maximax PSD): > 0 where the qualification covers it",
        )
        data["psd_min_margin_db"] = variable(
            ("location",),
            np.nanmin(margin, axis=-1),
            "dB",
            "smallest margin of the qualification over the combined maximax PSD",
        )
    coords = {
        "psd_frequency": (
            "psd_frequency",
            f,
            {"units": "Hz", "long_name": "maximax PSD frequency (bin centre)"},
        )
    }
    attrs = {
        "psd_window": float(both.window_duration),
        "psd_overlap": float(a.psd_overlap),
        "psd_windows": int(both.n_windows),
        "psd_resolution_hz": float(both.resolution_hz),
        "psd_taper": both.taper,
    }
    return data, coords, attrs


def launch_dataset(setup, problem, response, histories, levels, spectra=None) -> xr.Dataset:
    """The Dataset of one launch (module docstring).

    Parameters
    ----------
    setup : LaunchSetup
    problem, response : LaunchProblem, LaunchResponse or None
        The VSI run (None when both VSI sources are off).
    histories : dict of str to ndarray, shape (n_loc, n_time)
        The other sources' histories on the clock (levels applied).
    levels : dict of str to float
        The run's factors per source (for the random sources' RMS and peak).
    spectra : dict of str to (ndarray, ndarray), optional
        Per source, its SRS (n_loc, n_f) and maximax PSD (n_loc, n_psd) where they are known
        already (:func:`source_spectra` of its history, levels applied); the others' and the
        combined history's are computed.
    """
    case, clock = setup.case, setup.clock
    sources = setup.sources
    acc = dict(histories)
    if response is not None:
        vsi = vsi_histories(setup, response)
        acc.update({k: v for k, v in vsi.items() if k in sources})
    stacked = np.stack([acc[s] for s in sources])
    peak = np.abs(stacked).max(-1)
    rms = _rms(stacked)
    for i, name in enumerate(sources):
        if name in _RANDOM:
            r, level = setup.random[name], levels.get(name, 1.0)
            peak[i], rms[i] = level * r.peak.mean, level * r.rms
    combined = stacked.sum(0)
    coords = {
        "time": ("time", clock.time, {"units": "s", "long_name": "time from rocket firing"}),
        "location": ("location", np.array(setup.locations), {"long_name": "sensor point"}),
        "source": ("source", np.array(sources), {"long_name": "source of excitation"}),
    }
    data = {
        "acceleration": variable(
            ("source", "location", "time"), stacked, "m/s^2", "z acceleration at the sensor point"
        ),
        "combined_acceleration": variable(
            ("location", "time"), combined, "m/s^2", "z acceleration, sum of the sources"
        ),
        "peak_acceleration": variable(
            ("source", "location"),
            peak,
            "m/s^2",
            "peak |z acceleration| (expected peak for random sources)",
        ),
        "peak_kind": variable(
            ("source",),
            np.array(["expected" if s in _RANDOM else "absolute" for s in sources]),
            "1",
            "expected (spectral) or absolute peak",
        ),
        "rms_acceleration": variable(
            ("source", "location"),
            rms,
            "m/s^2",
            "RMS z acceleration (spectral for random sources, over the clock otherwise)",
        ),
        "combined_rms_acceleration": variable(
            ("location",), _rms(combined), "m/s^2", "RMS of the combined history over the clock"
        ),
        "combined_peak_acceleration": variable(
            ("location",), np.abs(combined).max(-1), "m/s^2", "peak |combined z acceleration|"
        ),
    }
    release = setup.kernel_results.get("release")
    transient = setup.kernel_results.get("initial_transient")
    exhaust = "rocket_exhaust" in sources
    attrs = {
        "case_name": case.name,
        "case_kind": case.kind,
        "firing": 0.0,
        "first_motion": float(clock.first_motion),
        "brake_contact": float(clock.brake_contact),
        "release": float(release.t_star) if release is not None else float("nan"),
        "release_kind": release.kind if release is not None else "none",
        "release_arm_force": float(release.arm_force_at_release) if release else float("nan"),
        "release_contact_arm_force": (
            float(release.contact_arm_force) if release else float("nan")
        ),
        "burn_end": float(clock.burn_end),
        "initial_transient_end": float(transient.t_end) if transient else float("nan"),
        "rocket_exhaust_end": float(clock.burn_duration) if exhaust else float("nan"),
        "rocket_exhaust_after_release": EXHAUST_AFTER_RELEASE if exhaust else "none",
        "band_low_hz": 0.0,
        "band_hz": float(clock.band_hz),
        "mode_cutoff_hz": float(case.analysis.mode_cutoff_hz),
        "peak_method": case.analysis.peak_method,
        "time_step": float(clock.dt),
        "vsi_start": float(clock.vsi_start * clock.dt),
        "duration": float(setup.vsi_duration),
        "exit_velocity": float(case.motion.exit_velocity),
        "inertia_load": int(case.motion.inertia_load),
    }
    for name in _RANDOM:
        if name in sources:
            attrs[f"{name}_seed"] = int(getattr(case.sources, name).seed)
    if response is not None:
        vsi_data, vsi_coords, vsi_attrs = _vsi_variables(setup, problem, response)
        data.update(vsi_data)
        coords.update(vsi_coords)
        attrs.update(vsi_attrs)
        coords["wheel"] = ("wheel", np.array(WHEELS), {"long_name": "wheel"})
    spectra = spectra or {}
    for j, part in enumerate((_srs_variables, _maximax_variables)):
        known = {i: spectra[s][j] for i, s in enumerate(sources) if s in spectra}
        part_data, part_coords, part_attrs = part(case, clock, stacked, combined, known)
        data.update(part_data)
        coords.update(part_coords)
        attrs.update(part_attrs)
    ds = xr.Dataset(data, coords=coords, attrs=attrs)
    if not np.all(np.isfinite(stacked)):
        raise RpvuqError(f"the {case.name} case produced non-finite acceleration values")
    if response is not None and not np.all(np.isfinite(response.wheel_load)):
        raise RpvuqError(f"the {case.name} case produced non-finite wheel_load values")
    return ds
