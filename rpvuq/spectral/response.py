"""Stationary random response of a modal model: PSDs, RMS and expected peaks at output points.

The response cross-PSD is computed in modal coordinates: with the modal input matrix
``Γ = Φ_inᵀ B`` (``B`` maps the source quantities — forces, pressures — to forces at the input
dofs), the modal force cross-PSD is ``S_q = Γ S_src Γᵀ`` (m × m) and the response

    S_y(f) = Ψ(f) S_q(f) Ψ(f)ᴴ,     Ψ_oj(f) = φ_oj k(ω) h_j(ω)

(:func:`~rpvuq.spectral.frf.modal_frf_factors`), i.e. ``H S_f Hᴴ`` with ``H`` the modal FRF,
without forming the input-dof FRF. Frequencies are processed in chunks, so a source given as a
function of frequency (e.g. a frequency-dependent spatial correlation) never needs its full
(n_src, n_src, n_f) array.

With ``start_from_rest=True`` the peak is that of the **non-stationary** response of the model
started from rest when the (stationary) source switches on at ``t = 0``
(:func:`~rpvuq.spectral.peaks.nonstationary_peak_factor`: first passage with a time-varying
hazard, Rice's rate with the ``y``–``ẏ`` correlation, time-varying bandwidth). The time-varying
moments are built from the *resonant* parts of the modes, treated as unit-mass oscillators
from rest under white modal forces with the modal force cross-PSD ``S_q,jk`` taken at the
natural frequencies (mean of ``f_j`` and ``f_k``): their exact (co)variances
``E[q_j q_k](t) = (S_q,jk/2) ∫₀ᵗ h_j h_k dτ`` (and of ``q̇``, closed form; their limits are
Der Kiureghian's CQC terms) replace the stationary ones,

    λ_i,o(t) = λ_i,o(∞) − Σ_jk φ_oj φ_ok (S_q,jk/2) (ω_jω_k)^{…} [I_jk⁽ⁱ⁾(∞) − I_jk⁽ⁱ⁾(t)],
    E[y ẏ](t) = ½ dλ₀,o/dt,

(``n`` = 0, 1, 2 for displacement, velocity, acceleration sets the powers of ω), the rest of
the spectrum (quasi-static and mass-line parts) is present from the start. The bandwidth
``q(t)`` uses ``λ₁`` pair terms ``±√|λ₀λ₂|`` built up with the modes' Michaelov ratios
(:func:`~rpvuq.spectral.peaks.oscillator_from_rest`), bounded below by the modes' own ``q_j(t)``
from rest (weighted by their variance at ``t``) and by the stationary ``q(∞)``.

Against a Monte Carlo simulation of an oscillator under white noise from rest
(``experiments/spectral/start_from_rest.py``, 4000 records; ``tests/spectral/test_peaks.py``):
3.58 Hz, ζ = 4 %, T = 0.75 s (2.7 cycles; 20000-record mean 1.336 σ∞): Vanmarcke 1.311
(−1.9 %), Der Kiureghian 1.294 (−3.2 %), Davenport 1.450 (+8.5 %); T = 2 s and 6 s, and
9.26 Hz (ζ = 2 %) and 20 Hz at 0.75 s: Vanmarcke within +1.6 %, Der Kiureghian within +3.5 %,
Davenport +13 … +21 %; T = 0.3 s (about one cycle): Vanmarcke −3.4 %, Der Kiureghian −13 %,
Davenport −9 %. Two modes, 3.58 and 9.26 Hz, T = 0.75 s: Vanmarcke +2.6 %, Der Kiureghian
+2.2 %; closely spaced modes 6.85 and 7.05 Hz (one force): sum at the output +4.6 % / +5.2 %,
difference (beating, stationary q = 0.045) +4.4 % / +4.9 % at 0.75 s and +23 % / +25 % at 2 s
(conservative; the stationary formulas are −11 % there). The former equivalent-damping shortcut
(ζ_T) was +6 … +31 % on the single-oscillator cases. The RMS reported stays the stationary one
and the peak factor refers to it. Modes outside the frequency grid, rigid and undamped modes
are taken as stationary.
"""

from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from rpvuq.errors import ConfigError
from rpvuq.spectral.frf import (
    _basis,
    _damping,
    _dofs,
    _frequencies,
    _increasing,
    modal_frf_factors,
)
from rpvuq.spectral.moments import SpectralMoments, spectral_moments
from rpvuq.spectral.peaks import (
    PEAK_METHODS,
    PeakEstimate,
    PeakFactor,
    _duration,
    expected_peak,
    nonstationary_peak_factor,
    oscillator_from_rest,
)
from rpvuq.spectral.propagation import as_cross_psd, check_cross_psd

__all__ = ["RandomResponse", "modal_response", "stationary_response"]

_CHUNK_ELEMENTS = 4_000_000
_N_TIMES = 128  # time points of the start-from-rest hazard integral
_PAIR_ELEMENTS = 1_000_000  # mode pairs × times per block of the start-from-rest integrals
_KIND_ORDER = {"receptance": 0, "mobility": 1, "accelerance": 2}


@dataclass(frozen=True, eq=False)
class RandomResponse:
    """Stationary random response at named output points.

    Attributes
    ----------
    locations : tuple of str
        Output names (``n_loc``).
    frequency_hz : ndarray, shape (n_f,)
        [Hz].
    cross_psd : ndarray of complex, shape (n_loc, n_loc, n_f)
        One-sided response cross-PSD [unit²/Hz] (stationary).
    moments : SpectralMoments
        Of the auto-PSDs, shape (n_loc,).
    peak : PeakEstimate
        Expected peak of ``|y|`` over ``peak.duration`` (with the start-from-rest correction
        when ``start_from_rest``), shape (n_loc,).
    units : str
        Unit of the response (e.g. ``"m/s²"``).
    source : str or None
        Name of the source (``"engine"``, ``"rocket_exhaust"``).
    start_from_rest : bool
        Whether the peak is that of the response started from rest (non-stationary first
        passage, :func:`~rpvuq.spectral.peaks.nonstationary_peak_factor`).
    """

    locations: tuple
    frequency_hz: np.ndarray
    cross_psd: np.ndarray
    moments: SpectralMoments
    peak: PeakEstimate
    units: str
    source: str | None
    start_from_rest: bool

    @property
    def psd(self):
        """Auto-PSDs, shape (n_loc, n_f) [unit²/Hz]."""
        return np.real(np.einsum("iif->if", self.cross_psd))

    @property
    def rms(self):
        """Stationary RMS, shape (n_loc,) [unit]."""
        return self.moments.rms

    def realise(self, n_time, time_step, rng, *, n_samples=1, method="phase"):
        """Stationary time histories with this response's cross-PSD (all locations jointly),
        e.g. to add a random source to a transient
        (:func:`~rpvuq.spectral.realisation.realise_psd`).

        Parameters
        ----------
        n_time : int
            Samples, even.
        time_step : float
            [s]; ``1/(2 time_step)`` should exceed the response's band.
        rng : numpy.random.Generator
        n_samples : int
        method : {"phase", "gaussian"}

        Returns
        -------
        ndarray, shape (n_samples, n_loc, n_time)
            [unit].
        """
        from rpvuq.spectral.realisation import realise_psd

        return realise_psd(
            self.frequency_hz,
            self.cross_psd,
            n_time,
            time_step,
            rng,
            n_samples=n_samples,
            method=method,
        )

    def to_dataset(self):
        """The response as an ``xarray.Dataset`` (dims ``location``, ``frequency``).

        Returns
        -------
        xarray.Dataset
            ``psd`` (location, frequency) with the coordinate ``frequency`` in Hz
            (``units = "Hz"``), ``rms``, ``expected_peak``, ``peak_std``,
            ``peak_factor``, ``zero_crossing_rate``, ``bandwidth_q`` (location); each with
            ``units`` and ``long_name``.
        """
        import xarray as xr

        u = self.units
        loc = {"location": list(self.locations)}

        def var(dims, data, units, long_name):
            return xr.Variable(dims, np.asarray(data), {"units": units, "long_name": long_name})

        ds = xr.Dataset(
            {
                "psd": var(
                    ("location", "frequency"), self.psd, f"({u})²/Hz", "one-sided response PSD"
                ),
                "rms": var(("location",), self.rms, u, "stationary RMS response"),
                "expected_peak": var(
                    ("location",), self.peak.mean, u, "expected peak |response| over the duration"
                ),
                "peak_std": var(("location",), self.peak.std, u, "standard deviation of the peak"),
                "peak_factor": var(("location",), self.peak.factor.mean, "1", "mean peak factor"),
                "zero_crossing_rate": var(
                    ("location",), self.moments.zero_crossing_rate_hz, "Hz", "zero up-crossing rate"
                ),
                "bandwidth_q": var(
                    ("location",), self.moments.vanmarcke_q, "1", "Vanmarcke bandwidth q"
                ),
            },
            coords={
                **loc,
                "frequency": xr.Variable(
                    ("frequency",), self.frequency_hz, {"units": "Hz", "long_name": "frequency"}
                ),
            },
            attrs={
                "source": self.source or "",
                "peak_method": self.peak.method,
                "duration_s": self.peak.duration,
                "start_from_rest": int(self.start_from_rest),
            },
        )
        return ds


def _interpolate(f, s, x):
    """``s[..., :]`` on ``f`` linearly interpolated to ``x`` (held constant outside)."""
    x = np.asarray(x, dtype=float)
    i = np.clip(np.searchsorted(f, x, side="right") - 1, 0, max(f.size - 2, 0))
    if f.size == 1:
        return s[..., np.zeros(x.size, dtype=int)]
    w = np.clip((x - f[i]) / (f[i + 1] - f[i]), 0.0, 1.0)
    return s[..., i] * (1.0 - w) + s[..., i + 1] * w


def _sandwich(psi, sq):
    """``Ψ S Ψᴴ`` per frequency by batched matrix products: psi (o, m, k), sq (m, m, k) ->
    (o, o, k)."""
    pf = np.ascontiguousarray(np.moveaxis(psi, -1, 0))  # (k, o, m)
    sf = np.ascontiguousarray(np.moveaxis(sq, -1, 0))  # (k, m, m)
    z = sf @ np.conj(np.swapaxes(pf, 1, 2))  # (k, m, o)
    return np.moveaxis(pf @ z, 0, -1)


def _chunks(n_f, per_frequency):
    size = max(1, int(_CHUNK_ELEMENTS // max(per_frequency, 1)))
    return [slice(a, min(a + size, n_f)) for a in range(0, n_f, size)]


def modal_response(
    basis,
    frequency_hz,
    output_dofs,
    modal_force_psd,
    *,
    damping_ratio=0.04,
    kind="accelerance",
    duration,
    method="der_kiureghian",
    start_from_rest=False,
    locations=None,
    units="m/s²",
    source=None,
):
    """Random response from a modal force cross-PSD.

    Parameters
    ----------
    basis : ModalBasis
        ``m`` mass-normalised modes.
    frequency_hz : array_like, shape (n_f,)
        Increasing frequencies [Hz] for the response (refine it at the resonances).
    output_dofs : sequence of int, shape (n_out,)
        Global dofs of the outputs.
    modal_force_psd : ndarray, shape (m, m, n_f), or callable
        One-sided modal force cross-PSD ``S_q`` [N²/(kg Hz)] on ``frequency_hz``, or a function
        ``f -> S_q(f)`` of a frequency chunk (shape (k,)) returning shape (m, m, k).
    damping_ratio : float or array_like, shape (m,)
        Modal damping [-].
    kind : {"receptance", "mobility", "accelerance"}
        Response quantity (displacement, velocity, acceleration).
    duration : float
        Duration for the expected peak [s].
    method : {"davenport", "vanmarcke", "der_kiureghian"}
        Peak factor.
    start_from_rest : bool
        Peak of the response started from rest (non-stationary first passage,
        :func:`~rpvuq.spectral.peaks.nonstationary_peak_factor`); the RMS stays the stationary
        one.
    locations : sequence of str, optional
        Names of the outputs (default ``"dof<k>"``).
    units : str
        Unit of the response, for the labels.
    source : str, optional

    Returns
    -------
    RandomResponse
    """
    shapes, _ = _basis(basis)
    m = shapes.shape[1]
    f = _increasing(_frequencies(frequency_hz))
    if not callable(modal_force_psd):
        sq_all = np.asarray(modal_force_psd)
        if sq_all.shape != (m, m, f.size):
            raise ConfigError(
                f"modal_force_psd must have shape ({m}, {m}, {f.size}), got {sq_all.shape}"
            )
        check_cross_psd(sq_all, name="modal_force_psd")

    def chunk(fc, sl, psi):
        sq = modal_force_psd(fc) if callable(modal_force_psd) else sq_all[:, :, sl]
        sq = np.asarray(sq)
        if sq.shape != (m, m, fc.size):
            raise ConfigError(
                f"modal_force_psd(f) must return shape ({m}, {m}, {fc.size}), got {sq.shape}"
            )
        if callable(modal_force_psd):
            check_cross_psd(sq, name="modal_force_psd(f)")
        return _sandwich(psi, sq)

    def modal_input_at(fj, idx):
        if callable(modal_force_psd):
            return np.asarray(modal_force_psd(fj))[np.ix_(idx, idx)]
        return _interpolate(f, sq_all[np.ix_(idx, idx)], fj)

    return _respond(
        basis,
        f,
        output_dofs,
        chunk,
        m * m,
        damping_ratio,
        kind,
        duration,
        method,
        start_from_rest,
        locations,
        units,
        source,
        modal_input_at,
    )


def _respond(
    basis,
    f,
    output_dofs,
    chunk,
    per_frequency,
    damping_ratio,
    kind,
    duration,
    method,
    start_from_rest,
    locations,
    units,
    source,
    modal_input_at=None,
):
    """Loop over frequency chunks: ``chunk(fc, slice, Ψ)`` returns S_y (n_out, n_out, k) for
    the modal output factors Ψ (n_out, m, k); ``modal_input_at(f_l, j)`` returns the modal
    force cross-PSDs ``S_q,jk(f_l)`` (j, k, l) of the modes ``j`` at their natural frequencies
    (start from rest)."""
    shapes, omega = _basis(basis)
    n_dof, m = shapes.shape
    out = _dofs("output_dofs", output_dofs, n_dof)
    zeta = _damping(damping_ratio, m)
    names = tuple(f"dof{d}" for d in out) if locations is None else tuple(locations)
    if len(names) != out.size:
        raise ConfigError(f"locations has {len(names)} names for {out.size} output dofs")
    if not isinstance(start_from_rest, bool | np.bool_):
        raise ConfigError(f"start_from_rest must be True or False, got {start_from_rest!r}")
    duration = _duration(duration)
    if method not in PEAK_METHODS:
        raise ConfigError(f"method = {method!r} is not accepted; accepted: {PEAK_METHODS}")
    phi_out = shapes[out]
    s_y = np.empty((out.size, out.size, f.size), dtype=complex)
    for sl in _chunks(f.size, per_frequency + out.size * m):
        fc = f[sl]
        psi = phi_out[:, :, None] * modal_frf_factors(omega, zeta, fc, kind)[None]
        s_y[:, :, sl] = chunk(fc, sl, psi)
    diag = np.real(np.einsum("iif->if", s_y))
    moments = spectral_moments(f, diag)
    if start_from_rest:
        peak = _start_from_rest_peak(
            moments, phi_out, omega, zeta, f, kind, duration, method, modal_input_at
        )
    else:
        peak = expected_peak(moments, duration, method=method)
    return RandomResponse(
        locations=names,
        frequency_hz=f,
        cross_psd=s_y,
        moments=moments,
        peak=peak,
        units=units,
        source=source,
        start_from_rest=bool(start_from_rest),
    )


def _pair_integrals(omega, zeta, t, jp, kp):
    """For unit-mass modal oscillators ``h_j(τ) = e^{−ζ_jω_jτ} sin(ω_dj τ)/ω_dj`` and the mode
    pairs ``(jp[p], kp[p])``: the integrals ``∫₀ᵗ h_j h_k dτ`` and ``∫₀ᵗ ḣ_j ḣ_k dτ`` (closed
    form, shape (n_pair, n_t + 1), the last column being t = ∞), and the products ``h_j h_k``,
    ``ḣ_j ḣ_k`` at ``t`` (shape (2, n_pair, n_t)). All are symmetric in ``j, k``."""
    wd = omega * np.sqrt(1.0 - zeta**2)
    s_all = -zeta * omega + 1j * wd
    sj, sk = s_all[jp][:, None], s_all[kp][:, None]
    scale = -0.5 / (wd[jp] * wd[kp])[:, None]
    ee = np.exp(s_all[:, None] * t[None, :])  # e^{s t} of each mode once, (m, n_t)
    ej, ek = ee[jp], ee[kp]

    def e(a, growth):
        # (e^{a t} - 1)/a at the finite times (e^{a t} = e^{s_j t} e^{s_k t} or its conjugate
        # pair: |e^{a t}| <= 1, so the error is round-off of the t = ∞ value), -1/a at t = ∞
        out = np.empty((a.shape[0], t.size + 1), dtype=complex)
        np.subtract(growth, 1.0, out=out[:, :-1])
        out[:, :-1] /= a
        np.divide(-1.0, a[:, 0], out=out[:, -1])
        return out

    e1, e2 = e(sj + sk, ej * ek), e(sj + np.conj(sk), ej * np.conj(ek))
    ii = scale * np.real(e1 - e2)
    jj = scale * np.real(sj * sk * e1 - sj * np.conj(sk) * e2)
    u = np.imag(ee) / wd[:, None]
    ud = np.imag(s_all[:, None] * ee) / wd[:, None]
    return ii, jj, np.stack([u[jp] * u[kp], ud[jp] * ud[kp]])


def _start_from_rest_peak(moments, phi_out, omega, zeta, f, kind, duration, method, modal_input_at):
    """Peak of the response from rest (module docstring)."""
    n = _KIND_ORDER[kind]
    t = np.linspace(0.0, duration, _N_TIMES + 1)
    fn = omega / (2.0 * np.pi)
    live_mode = (omega > 0) & (zeta > 0) & (fn >= f[0]) & (fn <= f[-1])
    lam0 = np.asarray(moments.lambda0, dtype=float)[:, None] * np.ones(t.size)
    lam1 = np.asarray(moments.lambda1, dtype=float)[:, None] * np.ones(t.size)
    lam2 = np.asarray(moments.lambda2, dtype=float)[:, None] * np.ones(t.size)
    cov = np.zeros_like(lam0)
    if np.any(live_mode):
        idx = np.flatnonzero(live_mode)
        w, z = omega[idx], zeta[idx]
        sq = np.real(np.asarray(modal_input_at(fn[idx], idx)))  # (j, k, at f_l)
        diag = np.clip(np.einsum("jjj->j", sq), 0.0, None)
        pair = 0.5 * (np.einsum("jkj->jk", sq) + np.einsum("jkk->jk", sq))
        pair[np.arange(w.size), np.arange(w.size)] = diag
        phi = phi_out[:, idx]
        # exact white-noise (co)variances of modes j, k from rest: (S_jk/2) ∫₀ᵗ h_j h_k dτ, ...
        weight = np.einsum("oj,ok,jk->ojk", phi, phi, 0.5 * pair)
        g = {zj: oscillator_from_rest(zj, w[z == zj][:, None] * t[None, :]) for zj in np.unique(z)}
        g2, q2 = np.empty((w.size, t.size)), np.empty((w.size, t.size))
        for zj, rows in g.items():
            g2[z == zj], q2[z == zj] = rows[2], 1.0 - rows[5] ** 2
        own = np.empty((w.size, t.size))  # each mode's own a0_jj(t)
        # every term is symmetric in (j, k): the pairs j <= k, those with j < k counted twice
        jp_all, kp_all = np.triu_indices(w.size)
        block = max(1, int(_PAIR_ELEMENTS // (t.size + 1)))
        for start in range(0, jp_all.size, block):
            jp, kp = jp_all[start : start + block], kp_all[start : start + block]
            ii, jj, hh = _pair_integrals(w, z, t, jp, kp)  # (p, t): ∫hh, ∫ḣḣ; h h, ḣ ḣ (t)
            wkp = (w[jp] * w[kp])[:, None]
            if n % 2 == 0:
                a0, a2, d0, p0 = ii * wkp**n, jj * wkp**n, hh[0], n
            else:
                a0, a2, d0, p0 = jj * wkp ** (n - 1), ii * wkp ** (n + 1), hh[1], n - 1
            wb = weight[:, jp, kp] * np.where(jp == kp, 1.0, 2.0)[None, :]  # (o, p)
            lam0 -= wb @ (a0[:, -1:] - a0[:, :-1])
            lam2 -= wb @ (a2[:, -1:] - a2[:, :-1])
            cov += 0.5 * (wb @ (d0 * wkp**p0))
            # bandwidth moment λ₁: pair terms of size sign·√|λ₀ λ₂| (exact for one mode),
            # built up with the modes' mean Michaelov ratio ...
            c1 = np.sign(a0[:, -1]) * np.sqrt(np.abs(a0[:, -1] * a2[:, -1]))
            grow = 1.0 - 0.5 * (g2[jp] + g2[kp])
            lam1 -= (wb * c1[None, :]) @ grow
            diagonal = jp == kp
            own[jp[diagonal]] = a0[diagonal, :-1]
        lam0 = np.clip(lam0, 0.0, None)
        lam2 = np.clip(lam2, 0.0, None)
        # ... and q(t) never below the modes' own q_j(t) from rest mixed by their resonant
        # variance at t, nor below the stationary output's q(∞)
        u = (phi**2 * (0.5 * diag)[None])[:, :, None] * own[None]
        with np.errstate(divide="ignore", invalid="ignore"):
            usum = u.sum(axis=1)
            mix = np.where(usum > 0, np.einsum("ojt,jt->ot", u, q2) / usum, 1.0)
            q_b = np.where(lam0 * lam2 > 0, 1.0 - lam1**2 / (lam0 * lam2), 1.0)
        q_inf = np.nan_to_num(np.asarray(moments.vanmarcke_q, dtype=float), nan=1.0)[:, None]
        q_sq = np.clip(np.maximum(np.maximum(mix, q_inf**2), q_b), 0.0, 1.0)
        lam1 = np.sqrt((1.0 - q_sq) * lam0 * lam2)
    rms = np.asarray(moments.rms, dtype=float)
    live = rms > 0
    pf = nonstationary_peak_factor(
        t[1:],
        lam0[live, 1:],
        lam2[live, 1:],
        cov[live, 1:],
        lam1[live, 1:],
        rms=rms[live],
        method=method,
    )
    mean, std, crossings = (np.full(rms.shape, np.nan) for _ in range(3))
    mean[live], std[live], crossings[live] = pf.mean, pf.std, pf.crossings
    factor = PeakFactor(mean=mean, std=std, crossings=crossings)
    return PeakEstimate(
        mean=np.where(live, mean * rms, 0.0),
        std=np.where(live, std * rms, 0.0),
        factor=factor,
        rms=rms,
        method=method,
        duration=duration,
    )


def stationary_response(
    basis,
    frequency_hz,
    output_dofs,
    input_dofs,
    input_psd,
    *,
    input_matrix=None,
    damping_ratio=0.04,
    kind="accelerance",
    duration,
    method="der_kiureghian",
    start_from_rest=False,
    locations=None,
    units="m/s²",
    source=None,
):
    """Random response to stationary (correlated) inputs: ``S_y = H S_f Hᴴ``, RMS and peaks.

    Parameters
    ----------
    basis : ModalBasis
        ``m`` mass-normalised modes.
    frequency_hz : array_like, shape (n_f,)
        Increasing frequencies [Hz] of the response (and of ``input_psd`` when an array).
    output_dofs : sequence of int, shape (n_out,)
        Global dofs of the outputs.
    input_dofs : sequence of int, shape (n_in,)
        Global dofs the forces act on.
    input_psd : array_like or callable
        One-sided source cross-PSD [source²/Hz]: (n_src, n_src, n_f), (n_src, n_f)
        (uncorrelated) or (n_f,) (one source) on ``frequency_hz``; or a function of a frequency
        chunk ``f`` (shape (k,)) returning (n_src, n_src, k).
    input_matrix : array_like, shape (n_in, n_src), optional
        Forces at the input dofs per unit source quantity (default identity: the sources are
        the forces [N] at ``input_dofs``).
    damping_ratio, kind, duration, method, start_from_rest, locations, units, source
        As in :func:`modal_response`.

    Returns
    -------
    RandomResponse
    """
    shapes, _ = _basis(basis)
    n_dof = shapes.shape[0]
    inp = _dofs("input_dofs", input_dofs, n_dof)
    f = _increasing(_frequencies(frequency_hz))
    b = np.eye(inp.size) if input_matrix is None else np.asarray(input_matrix, dtype=float)
    if b.ndim != 2 or b.shape[0] != inp.size or not np.all(np.isfinite(b)):
        raise ConfigError(
            f"input_matrix must be a finite array of shape ({inp.size}, n_src), got {b.shape}"
        )
    n_src = b.shape[1]
    m = shapes.shape[1]
    gamma = shapes[inp].T @ b  # (m, n_src)
    if callable(input_psd):
        source_psd: Callable = input_psd
    else:
        s_all = as_cross_psd(input_psd, n_src, f.size, "input_psd")

        def source_psd(fc, _s=s_all, _f=f):
            return _interpolate(_f, _s, fc)

    def chunk(fc, sl, psi):
        s = np.asarray(source_psd(fc))
        if s.shape != (n_src, n_src, fc.size):
            raise ConfigError(
                f"input_psd(f) must return shape ({n_src}, {n_src}, {fc.size}), got {s.shape}"
            )
        check_cross_psd(s, name="input_psd(f)")
        if n_src <= m:  # through the source-to-output FRF G = Ψ Γ
            g = np.einsum("omf,ma->oaf", psi, gamma, optimize=True)
            return _sandwich(g, s)
        return _sandwich(psi, np.einsum("ma,abf,nb->mnf", gamma, s, gamma, optimize=True))

    def modal_input_at(fj, idx):
        s = np.moveaxis(np.asarray(source_psd(np.asarray(fj, dtype=float))), -1, 0)
        g = gamma[idx]
        return np.moveaxis(g[None] @ s @ g.T[None], 0, -1)

    return _respond(
        basis,
        f,
        output_dofs,
        chunk,
        min(n_src, m) ** 2 + n_src * m,
        damping_ratio,
        kind,
        duration,
        method,
        start_from_rest,
        locations,
        units,
        source,
        modal_input_at,
    )
