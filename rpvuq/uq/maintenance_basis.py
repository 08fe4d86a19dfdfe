r"""The exact linear segment basis of the track response (the maintenance study's launches).

The track response is linear in the rail unevenness, and the segmented rails
(:class:`rpvuq.excitation.rail_segments.SegmentedRails`) are linear in the segment gains g and
in the weights h of a replacement profile P, so the track source's z acceleration at the
sensor points is exactly

    a(g, h; t) = a_fixed(t) + Σ_rk g_rk a_rk(t) + Σ_rk h_rk p_rk(t),

with a_rk the response to segment k of rail r alone (gain 1 there, 0 on every other studied
segment), a_fixed that of the rails not studied (every studied gain 0). A what-if that replaces
the segments S by a profile needs Σ_{rk ∈ S} p_rk only: one launch with h = 1 on S, g = 0
everywhere, minus a_fixed (:attr:`SegmentBasis.replacements`). Launches: one per segment, the
fixed one, the case's own rails (to check the superposition) and one per replacing what-if.
"""

import numpy as np

from rpvuq.errors import ConfigError
from rpvuq.excitation.rail_profiles import load_rail_set
from rpvuq.excitation.rail_segments import SegmentedRails
from rpvuq.study.launch import launch_rails, prepare_launch, scaled_rails

__all__ = ["SegmentBasis", "segment_basis"]


class SegmentBasis:
    """The track response per segment and per replacement.

    Attributes
    ----------
    segments : list of (str, int)
        The K studied (rail, segment) pairs, in the order of ``basis``.
    fixed : ndarray, shape (L, T)
        a_fixed [m/s²] at the L sensor points over the T steps of the track source's window.
    basis : ndarray, shape (K, L, T)
        a_rk [m/s²].
    locations : list of str
        The sensor points.
    replacements : dict of str to ndarray (L, T)
        What-if name -> the response to its replacement profile on its segments [m/s²].
    """

    def __init__(self, segments, fixed, basis, locations, replacements=None):
        self.segments, self.fixed, self.basis = list(segments), fixed, basis
        self.locations = locations
        self.replacements = dict(replacements or {})

    def response(self, gains: np.ndarray, extra: np.ndarray | None = None) -> np.ndarray:
        """a(g) [m/s²] for gains (n, K), plus ``extra`` (L, T) if given: (n, L, T)."""
        out = self.fixed[None] + np.einsum("nk,klt->nlt", gains, self.basis)
        return out if extra is None else out + extra[None]

    def evaluate(self, gains: np.ndarray, extra: np.ndarray | None = None, chunk: int = 256):
        """(n, L, 2): peak |a| and RMS of a [m/s²] over the window, for gains (n, K) (and a
        replacement's response ``extra`` (L, T) added)."""
        gains = np.atleast_2d(np.asarray(gains, float))
        out = np.empty((gains.shape[0], self.fixed.shape[0], 2))
        for start in range(0, gains.shape[0], chunk):
            a = self.response(gains[start : start + chunk], extra)
            out[start : start + chunk, :, 0] = np.abs(a).max(axis=-1)
            out[start : start + chunk, :, 1] = np.sqrt(np.mean(a * a, axis=-1))
        return out


def _track(ds) -> np.ndarray:
    """The track source's acceleration (L, T) over its window (zeros outside it)."""
    a = ds["acceleration"].sel(source="track_unevenness").transpose("location", "time").values
    return np.nan_to_num(a, nan=0.0)


def replacement_profile(case, whatif):
    """The rails of a what-if's replacement profile file (smoothed like measured rails, scaled
    like the case's track unevenness)."""
    rails = sorted({r for r, _ in whatif.segments})
    try:
        profile = load_rail_set(whatif.profile, rails=rails)
    except ConfigError as exc:
        raise ConfigError(f"whatif {whatif.name!r}: profile: {exc}") from None
    return scaled_rails(profile, case.base.sources.track_unevenness.scale)


def segment_basis(case) -> tuple[SegmentBasis, float, int]:
    """The segment basis of a :class:`~rpvuq.config.MaintenanceCase`, the superposition error
    (max |rebuilt − launch| over the track response's peak, all gains 1) and the number of
    launches it took."""
    setup = prepare_launch(case.base)
    rails = launch_rails(case.base)
    n = case.n_segments
    off = {n: 0.0 for n in setup.sources if n not in ("track_unevenness", "launcher_feedback")}

    def run(gains, profile=None, profile_gains=None):
        segmented = SegmentedRails(
            rails,
            gains,
            segment_length=case.segment_length,
            profile=profile,
            profile_gains=profile_gains,
        )
        return setup.run(rails=segmented, levels=off)

    def zeros():
        return {r: np.zeros(n) for r in case.rails}

    fixed_ds = run(zeros())
    fixed = _track(fixed_ds)
    segments = [(r, k) for r in case.rails for k in range(n)]
    basis = np.empty((len(segments), *fixed.shape))
    for i, (rail, k) in enumerate(segments):
        gains = zeros()
        gains[rail][k] = 1.0
        basis[i] = _track(run(gains)) - fixed
    replacements = {}
    for whatif in case.whatifs:
        if whatif.profile is None:
            continue
        weights = zeros()
        for rail, k in whatif.segments:
            weights[rail][k] = 1.0
        profile = replacement_profile(case, whatif)
        replacements[whatif.name] = _track(run(zeros(), profile, weights)) - fixed
    nominal = _track(setup.run(levels=off))
    rebuilt = fixed + basis.sum(axis=0)
    scale = np.abs(nominal).max()
    error = float(np.abs(rebuilt - nominal).max() / scale) if scale > 0 else 0.0
    locations = list(fixed_ds["location"].values)
    launches = len(segments) + 2 + len(replacements)
    return SegmentBasis(segments, fixed, basis, locations, replacements), error, launches
