"""Spectral random vibration: FRFs, PSD propagation, spectral moments, peak factors, realisations,
inverse input estimation, the stationary random response of modal models, maximax PSDs and shock
response spectra.

PSDs are one-sided, per Hz (unit²/Hz); frequencies are in Hz (``frequency_hz``); spectral
moments are taken in circular frequency ω = 2πf.
"""

from rpvuq.lazy import lazy_exports

# fmt: off
_EXPORTS = {
    "frf": (
        "FRF_KINDS", "direct_frf", "modal_frequency_grid", "modal_frf", "modal_frf_factors",
        "residual_flexibility",
    ),
    "inverse": (
        "InverseEstimate", "gcv_function", "inverse_input_psd",
    ),
    "maximax": (
        "MAXIMAX_TAPERS", "MaximaxPSD", "maximax_psd", "sliding_windows",
    ),
    "moments": (
        "SpectralMoments", "spectral_moment", "spectral_moments",
    ),
    "peaks": (
        "EULER_GAMMA", "PEAK_METHODS", "PeakEstimate", "PeakFactor", "davenport_peak_factor",
        "der_kiureghian_equivalent_crossings", "der_kiureghian_peak_factor", "expected_peak",
        "nonstationary_peak_factor", "oscillator_from_rest", "start_from_rest_damping",
        "vanmarcke_peak_cdf", "vanmarcke_peak_factor", "zero_crossings",
    ),
    "propagation": (
        "as_cross_psd", "check_cross_psd", "response_auto_psd", "response_psd",
    ),
    "realisation": (
        "REALISATION_METHODS", "psd_factor", "realise_psd", "representable_fraction",
    ),
    "response": (
        "RandomResponse", "modal_response", "stationary_response",
    ),
    "srs": (
        "shock_response_spectrum", "srs_coefficients",
    ),
}
# fmt: on

__getattr__, __dir__, __all__ = lazy_exports(__name__, _EXPORTS)
