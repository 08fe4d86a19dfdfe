"""Excitation sources of the launch analysis.

Rail unevenness (issue 5): PSD models (:mod:`rpvuq.excitation.psd_models`), random fields —
one rail by the spectral representation (:mod:`~rpvuq.excitation.spectral_fields`), six
correlated rails (:mod:`~rpvuq.excitation.correlated_rails`), Karhunen–Loève
(:mod:`~rpvuq.excitation.kl_expansion`), estimation and fit
(:mod:`~rpvuq.excitation.psd_estimation`), all re-exported by
:mod:`rpvuq.excitation.unevenness` — and measured/generated rail profiles with the wheel support
motion (:mod:`rpvuq.excitation.rail_profiles`).

The transient sources (issue 7): the thrust curve, shear pin and thrust-driven motion
(:mod:`rpvuq.excitation.thrust`, re-exporting :mod:`~rpvuq.excitation.thrust_curve`,
:mod:`~rpvuq.excitation.shear_pin`, :mod:`~rpvuq.excitation.thrust_motion`,
:mod:`~rpvuq.excitation.thrust_scale`); the initial transient
(:mod:`rpvuq.excitation.transient`); the brake and the release
(:mod:`rpvuq.excitation.release`, with its pieces in ``release_*``; its flat-keyword front
``release`` is not re-exported here, where the name is the submodule's).

The stationary random sources are used as submodules, since they build on the spectral layer:
:mod:`rpvuq.excitation.engine` (inverse estimate of the engine force PSD, random response) and
:mod:`rpvuq.excitation.exhaust` (acoustic power η·½FVₑ, surface pressure PSD, random response).
"""

from rpvuq.lazy import lazy_exports

# fmt: off
_EXPORTS = {
    "psd_models": (
        "FRAPSD", "GermanPSD", "PowerLawPSD", "PSDModel", "TablePSD", "fra_psd", "german_psd",
        "iso8608_psd",
    ),
    "rail_profiles": (
        "CosineDefect", "GaussianDefect", "HermiteGridProfile", "JointDefect", "RailSet",
        "ShapedProfile", "SmoothStepEnvelope", "SplineProfile", "TrigSeriesProfile",
        "load_rail_set", "read_rail_csv", "support_motion_of_wheels", "wheel_support_motion",
        "write_rail_csv",
    ),
    "release": (
        "BrakeContact", "BrakeHistory", "KelvinVoigtBrake", "ReleaseBodies", "ReleaseOptions",
        "ReleaseProjection", "ReleaseRecord", "ReleaseResponse", "brake_response", "project_state",
        "simulate_release",
    ),
    "thrust": (
        "ShearPin", "ThrustCurve", "ThrustProfile", "load_thrust_curve", "pin_break_time",
        "thrust_scale_for_exit",
    ),
    "transient": (
        "TransientResponse", "band_limit", "free_along_x", "free_along_x_modes",
        "initial_transient", "rocket_vector",
    ),
    "unevenness": (
        "ExponentialCoherence", "FitResult", "KarhunenLoeve", "SpectralGrid", "estimate_psd",
        "fit_psd", "generate_rail_set", "karhunen_loeve", "multi_rail_field", "spectral_field",
        "spectral_grid",
    ),
}
# fmt: on

__getattr__, __dir__, __all__ = lazy_exports(__name__, _EXPORTS)
