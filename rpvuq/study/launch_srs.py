"""What equipment is qualified against: the shock response spectra and maximax PSDs of the
launch histories, and their margins against qualification spectra.

The shock response spectrum (SRS) of a base acceleration history at natural frequency ``f_n``
is the largest absolute acceleration of a single-degree-of-freedom oscillator (damping ratio
``ζ = 1/(2Q)``, Q = 10 by default) on that base, over the history and the free vibration after
it: :func:`rpvuq.spectral.srs.shock_response_spectrum` (Smallwood's ramp-invariant recursion,
compiled, vectorised over histories and frequencies), imported here so that the study layer's
name stays. Its frequencies are :func:`srs_frequencies` (1/12 octaves).

The maximax PSD (:func:`rpvuq.spectral.maximax.maximax_psd`: one periodic-Hann periodogram per
sliding window of ``analysis.psd_window`` overlapping by ``analysis.psd_overlap``, the largest
over the windows at each frequency) is reported on its bins in (0, band], in (m/s²)²/Hz; its
margin against a qualification PSD is ``10 log10(qualification / maximax)`` [dB] (a power
ratio, where the SRS's margin is an amplitude ratio, 20 log10). Qualification tables are CSV
files: ``#`` comment lines, one header line, rows ``frequency_hz, value``, read log-log between
their rows and NaN outside them.
"""

import numpy as np

from rpvuq.checks import out_of_range
from rpvuq.config.launch_sources import PSD_BINS_IN_BAND, PSD_WINDOW_DEFAULT
from rpvuq.errors import ConfigError
from rpvuq.spectral.srs import shock_response_spectrum

__all__ = [
    "SRS_OCTAVE_FRACTION",
    "check_psd_window",
    "interpolate_log",
    "load_qualification_psd",
    "load_qualification_srs",
    "psd_margin_db",
    "psd_window",
    "qualification_margin_db",
    "shock_response_spectrum",
    "srs_frequencies",
]

#: Spacing of the default SRS frequencies: 1/12 octave.
SRS_OCTAVE_FRACTION = 12


def srs_frequencies(low_hz, high_hz, per_octave=SRS_OCTAVE_FRACTION):
    """Log-spaced frequencies [Hz] from ``low_hz``, ``per_octave`` per octave, and ``high_hz``
    (the last)."""
    if not (0.0 < low_hz < high_hz):
        raise ConfigError(f"srs frequencies: need 0 < low_hz < high_hz, got {low_hz}, {high_hz}")
    n = int(np.floor(per_octave * np.log2(high_hz / low_hz) + 1e-9)) + 1
    f = low_hz * 2.0 ** (np.arange(n) / per_octave)
    return f if f[-1] >= high_hz * (1.0 - 1e-9) else np.append(f, high_hz)


def qualification_margin_db(srs, qualification):
    """``20 log10(qualification / srs)`` [dB]: positive where the qualification covers the SRS.

    Parameters
    ----------
    srs : array_like, shape (..., n_f)
    qualification : array_like, shape (n_f,)
        The qualification SRS at the same frequencies [same unit], > 0.
    """
    qual = np.asarray(qualification, dtype=float)
    with np.errstate(divide="ignore"):
        return 20.0 * np.log10(qual / np.asarray(srs, dtype=float))


def psd_margin_db(psd, qualification):
    """``10 log10(qualification / psd)`` [dB]: positive where the qualification PSD covers it.

    Parameters
    ----------
    psd : array_like, shape (..., n_f)
        [(m/s²)²/Hz].
    qualification : array_like, shape (n_f,)
        The qualification PSD at the same frequencies [same unit], > 0.
    """
    qual = np.asarray(qualification, dtype=float)
    with np.errstate(divide="ignore"):
        return 10.0 * np.log10(qual / np.asarray(psd, dtype=float))


def _load_table(path, what, column):
    """Rows ``frequency_hz, <column>`` of a qualification CSV (module docstring)."""
    from rpvuq.files import read_text

    rows = []
    for number, line in enumerate(read_text(path, what=what).splitlines(), 1):
        text = line.strip()
        if not text or text.startswith("#"):
            continue
        cells = text.split(",")
        try:
            rows.append((float(cells[0]), float(cells[1])))
        except (ValueError, IndexError):
            if rows or len(cells) != 2:
                raise ConfigError(
                    f"{path}, line {number}: expected 'frequency_hz, {column}', got {text!r}"
                ) from None
    data = np.array(rows, dtype=float).reshape(-1, 2)
    f, a = data[:, 0], data[:, 1]
    if f.size < 2 or np.any(np.diff(f) <= 0) or f[0] <= 0 or np.any(a <= 0):
        raise ConfigError(f"{path}: need >= 2 rows, increasing frequencies > 0 Hz, values > 0")
    return f, a


def load_qualification_srs(path):
    """A qualification SRS table: ``#`` comment lines, one header line, rows
    ``frequency_hz, acceleration`` [Hz, m/s²], frequencies increasing, values > 0.

    Returns
    -------
    frequency_hz, acceleration : ndarray, shape (n,)
    """
    return _load_table(path, "qualification SRS", "acceleration")


def load_qualification_psd(path):
    """A qualification PSD table: as :func:`load_qualification_srs` with rows
    ``frequency_hz, psd`` [Hz, (m/s²)²/Hz].

    Returns
    -------
    frequency_hz, psd : ndarray, shape (n,)
    """
    return _load_table(path, "qualification PSD", "psd")


def psd_window(analysis, clock):
    """The maximax PSD's window [s] of a case on its clock: ``analysis.psd_window``, refused
    if longer than the clock's record, or by default
    :data:`~rpvuq.config.launch_sources.PSD_WINDOW_DEFAULT` (0.2 s) or the record if shorter.

    Parameters
    ----------
    analysis : rpvuq.config.launch_sources.AnalysisSpec
    clock : rpvuq.study.launch_clock.LaunchClock
        Its ``n_time`` samples of ``dt`` are the record, ``n_time dt`` [s] long.

    Raises
    ------
    ConfigError
        Naming ``analysis.psd_window`` and the accepted range [10/band_hz, n_time dt] [s].
    """
    record = clock.n_time * clock.dt
    if analysis.psd_window is None:
        return min(PSD_WINDOW_DEFAULT, record)
    if round(analysis.psd_window / clock.dt) > clock.n_time:
        shortest = PSD_BINS_IN_BAND / analysis.band_hz
        raise out_of_range(
            "analysis.psd_window",
            analysis.psd_window,
            f"a duration in [{shortest:g}, {record:.6g}] [s] (at most the launch clock: "
            f"{clock.n_time} samples of solver.time_step = {clock.dt:g} s, from firing to "
            "sources.release.after past brake contact)",
        )
    return float(analysis.psd_window)


def check_psd_window(analysis, clock) -> None:
    """:func:`psd_window`'s check alone (what :func:`rpvuq.study.launch.prepare_launch` runs
    as soon as the clock is built, before any source is computed)."""
    psd_window(analysis, clock)


def interpolate_log(f_table, values, frequency_hz):
    """Log-log interpolation of a table at ``frequency_hz`` (NaN outside it)."""
    f = np.asarray(frequency_hz, dtype=float)
    out = np.exp(np.interp(np.log(f), np.log(f_table), np.log(values), left=np.nan, right=np.nan))
    return out
