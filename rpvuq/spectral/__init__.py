"""Spectral random vibration: FRFs, PSD propagation, spectral moments, peak factors, realisations,
inverse input estimation, the stationary random response of modal models, maximax PSDs and shock
response spectra.

PSDs are one-sided, per Hz (unit²/Hz); frequencies are in Hz (``frequency_hz``); spectral
moments are taken in circular frequency ω = 2πf.
"""

from rpvuq.spectral.frf import (
    FRF_KINDS,
    direct_frf,
    modal_frequency_grid,
    modal_frf,
    modal_frf_factors,
    residual_flexibility,
)
from rpvuq.spectral.inverse import InverseEstimate, gcv_function, inverse_input_psd
from rpvuq.spectral.maximax import MAXIMAX_TAPERS, MaximaxPSD, maximax_psd, sliding_windows
from rpvuq.spectral.moments import SpectralMoments, spectral_moment, spectral_moments
from rpvuq.spectral.peaks import (
    EULER_GAMMA,
    PEAK_METHODS,
    PeakEstimate,
    PeakFactor,
    davenport_peak_factor,
    der_kiureghian_equivalent_crossings,
    der_kiureghian_peak_factor,
    expected_peak,
    nonstationary_peak_factor,
    oscillator_from_rest,
    start_from_rest_damping,
    vanmarcke_peak_cdf,
    vanmarcke_peak_factor,
    zero_crossings,
)
from rpvuq.spectral.propagation import (
    as_cross_psd,
    check_cross_psd,
    response_auto_psd,
    response_psd,
)
from rpvuq.spectral.realisation import (
    REALISATION_METHODS,
    psd_factor,
    realise_psd,
    representable_fraction,
)
from rpvuq.spectral.response import RandomResponse, modal_response, stationary_response
from rpvuq.spectral.srs import shock_response_spectrum, srs_coefficients

__all__ = [  # noqa: RUF022 (grouped by module)
    # FRFs
    "FRF_KINDS",
    "direct_frf",
    "modal_frequency_grid",
    "modal_frf",
    "modal_frf_factors",
    "residual_flexibility",
    # propagation
    "as_cross_psd",
    "check_cross_psd",
    "response_auto_psd",
    "response_psd",
    # moments
    "SpectralMoments",
    "spectral_moment",
    "spectral_moments",
    # peaks
    "EULER_GAMMA",
    "PEAK_METHODS",
    "PeakEstimate",
    "PeakFactor",
    "davenport_peak_factor",
    "der_kiureghian_equivalent_crossings",
    "der_kiureghian_peak_factor",
    "expected_peak",
    "nonstationary_peak_factor",
    "oscillator_from_rest",
    "start_from_rest_damping",
    "vanmarcke_peak_cdf",
    "vanmarcke_peak_factor",
    "zero_crossings",
    # realisations
    "REALISATION_METHODS",
    "psd_factor",
    "realise_psd",
    "representable_fraction",
    # inverse
    "InverseEstimate",
    "gcv_function",
    "inverse_input_psd",
    # random response
    "RandomResponse",
    "modal_response",
    "stationary_response",
    # maximax PSD
    "MAXIMAX_TAPERS",
    "MaximaxPSD",
    "maximax_psd",
    "sliding_windows",
    # shock response spectra
    "shock_response_spectrum",
    "srs_coefficients",
]
