"""Modal random response (modal_response, stationary_response) against the generic
FRF-and-propagation route, its labels, and realisations of the response."""

import numpy as np
import pytest

from rpvuq.errors import ConfigError
from rpvuq.spectral import (
    expected_peak,
    modal_frequency_grid,
    modal_frf,
    modal_response,
    response_psd,
    spectral_moments,
    stationary_response,
)


def _inputs(f):
    """Three correlated sources [N²/Hz]."""
    a = np.array([[1.0, 0.2, 0.1j], [0.0, 0.7, 0.3], [0.0, 0.0, 0.5]])
    g = a @ a.conj().T
    return np.repeat(g[:, :, None], f.size, axis=2) * (1 + f / 50)[None, None, :]


@pytest.mark.parametrize("n_src", [1, 3])
def test_stationary_response_equals_frf_route(two_mode, n_src):
    """Sources mapped to the two dofs by B (2 × n_src): the modal routes (n_src <= m through
    Ψ Γ, n_src > m through the modal force PSD) equal modal_frf(dofs) · B → response_psd, with
    the same moments and peaks (rtol 1e-10)."""
    _, _, b = two_mode
    f = np.linspace(0.5, 40, 400)
    rng = np.random.default_rng(0)
    bmat = rng.standard_normal((2, n_src))
    src = _inputs(f)[:n_src, :n_src]
    r = stationary_response(
        b, f, [0, 1], [0, 1], src, input_matrix=bmat, duration=10.0, kind="mobility"
    )
    h = np.einsum("oif,ia->oaf", modal_frf(b, f, [0, 1], [0, 1], kind="mobility"), bmat)
    ref = response_psd(h, src)
    np.testing.assert_allclose(r.cross_psd, ref, rtol=1e-10, atol=1e-14 * abs(ref).max())
    mom = spectral_moments(f, np.einsum("iif->if", ref).real)
    np.testing.assert_allclose(r.rms, mom.rms, rtol=1e-10)
    np.testing.assert_allclose(r.peak.mean, expected_peak(mom, 10.0).mean, rtol=1e-10)


def test_modal_response_from_a_modal_force_psd(two_mode):
    """Unit modal white noise in mode 1 only: the response of dof 0 is φ₀₁² |h₁|² S."""
    _, _, b = two_mode
    f = np.linspace(0.5, 40, 200)
    sq = np.zeros((2, 2, f.size))
    sq[0, 0] = 1.0
    r = modal_response(b, f, [0], sq, kind="receptance", duration=5.0, locations=["x0"])
    w, wn = 2 * np.pi * f, b.omega[0]
    ref = b.shapes[0, 0] ** 2 / np.abs(wn**2 - w**2 + 2j * 0.04 * wn * w) ** 2
    np.testing.assert_allclose(r.psd[0], ref, rtol=1e-12)
    assert r.locations == ("x0",)
    with pytest.raises(ConfigError, match="modal_force_psd"):
        modal_response(b, f, [0], sq[:1], duration=5.0)


def test_realisations_and_dataset(two_mode):
    """Realisations of the response carry its RMS (ensemble, 5 %); the Dataset carries units."""
    _, _, b = two_mode
    f = np.linspace(0.0, 50, 1001)
    r = stationary_response(
        b,
        f,
        [0, 1],
        [0],
        np.ones(f.size),
        duration=2.0,
        kind="accelerance",
        locations=["a", "b"],
        source="test",
    )
    x = r.realise(4096, 0.005, np.random.default_rng(5), n_samples=50)
    assert x.shape == (50, 2, 4096)
    np.testing.assert_allclose(np.sqrt(np.mean(x**2, axis=(0, 2))), r.rms, rtol=0.05)
    ds = r.to_dataset()
    for name in ("psd", "rms", "expected_peak", "peak_std", "peak_factor", "zero_crossing_rate"):
        assert "units" in ds[name].attrs and "long_name" in ds[name].attrs
    assert ds.attrs["source"] == "test" and ds.attrs["duration_s"] == 2.0
    np.testing.assert_allclose(ds["rms"].values, r.rms)
    assert ds["psd"].dims == ("location", "frequency")
    assert ds["frequency"].attrs["units"] == "Hz"
    np.testing.assert_array_equal(ds["frequency"].values, f)


def test_start_from_rest_peaks_against_monte_carlo(two_mode, monte_carlo_peaks):
    """Two-dof chain (7.12, 14.24 Hz, ζ = 4 %), white force G₀ = 1 N²/Hz on mass 0 switched
    on at t = 0 with the system at rest, T = 0.5 s: expected max|x| at both masses against
    2000 Monte Carlo records (exact zero-order-hold stepping, Δt = 1 ms; standard error
    about 0.7 %). Measured (4000 records): Vanmarcke +0.2 % / −2.4 %, Der Kiureghian
    +0.7 % / −2.0 %, Davenport +5.7 % / +8.4 % (Poisson crossings: conservative). Tolerance 5 %
    for Vanmarcke and Der Kiureghian, Davenport in [0, +12 %]. The stationary RMS is unchanged.
    (The former equivalent-damping correction ζ_T was about 17 % high on such a case.)"""
    k, m, b = two_mode
    zeta, duration = 0.04, 0.5
    c = m @ b.shapes @ np.diag(2 * zeta * b.omega) @ b.shapes.T @ m
    minv = np.linalg.inv(m)
    a = np.block([[np.zeros((2, 2)), np.eye(2)], [-minv @ k, -minv @ c]])
    bb = np.vstack([np.zeros((2, 1)), minv[:, [0]]])
    cc = np.hstack([np.eye(2), np.zeros((2, 2))])
    mc = monte_carlo_peaks(a, bb, cc, 1.0, duration, 1e-3, 2000, 3).mean(axis=0)
    f = modal_frequency_grid(b.frequency_hz, zeta, 500.0, background_step_hz=0.01)
    kw = dict(kind="receptance", duration=duration, damping_ratio=zeta)
    rest = {
        meth: stationary_response(
            b, f, [0, 1], [0], np.ones(f.size), start_from_rest=True, method=meth, **kw
        )
        for meth in ("vanmarcke", "der_kiureghian", "davenport")
    }
    for meth in ("vanmarcke", "der_kiureghian"):
        np.testing.assert_allclose(rest[meth].peak.mean, mc, rtol=0.05)
    ratio = rest["davenport"].peak.mean / mc
    assert np.all((ratio > 1.0) & (ratio < 1.12))
    s = stationary_response(b, f, [0, 1], [0], np.ones(f.size), start_from_rest=False, **kw)
    np.testing.assert_allclose(rest["vanmarcke"].rms, s.rms)
    assert np.all(rest["vanmarcke"].peak.mean < s.peak.mean)


def test_bad_arguments(two_mode):
    """ConfigError naming the argument: decreasing frequencies, a non-Hermitian or negative
    input PSD (array or callable), a duration that is not a number, start_from_rest not a
    bool."""
    _, _, b = two_mode
    f = np.linspace(1.0, 20.0, 20)
    kw = dict(duration=1.0)
    with pytest.raises(ConfigError, match="frequency_hz"):
        stationary_response(b, f[::-1], [0], [0], np.ones(f.size), **kw)
    s = np.zeros((2, 2, f.size), complex)
    s[0, 0] = s[1, 1] = 1.0
    s[0, 1] = 0.3j
    with pytest.raises(ConfigError, match="input_psd must be Hermitian"):
        stationary_response(b, f, [0], [0, 1], s, **kw)
    with pytest.raises(ConfigError, match=r"input_psd.*>= 0"):
        stationary_response(b, f, [0], [0], -np.ones(f.size), **kw)
    with pytest.raises(ConfigError, match=r"input_psd\(f\)"):
        stationary_response(b, f, [0], [0, 1], lambda fc: s[:, :, : fc.size], **kw)
    with pytest.raises(ConfigError, match="duration"):
        stationary_response(b, f, [0], [0], np.ones(f.size), duration=None)
    with pytest.raises(ConfigError, match="start_from_rest"):
        stationary_response(b, f, [0], [0], np.ones(f.size), start_from_rest="yes", **kw)


def test_start_from_rest_closely_spaced_modes_against_monte_carlo(monte_carlo_peaks, basis_class):
    """Two unit-mass modes at 6.85 and 7.05 Hz (ζ = 4 %, one white force on both, T = 0.75 s),
    output the sum (shapes [1, 1]) or the difference (shapes [1, −1]: a beating response,
    stationary q = 0.045) of the modal coordinates; 2000 Monte Carlo records. Measured (4000):
    sum Vanmarcke +4.6 %, difference +4.4 % (exact modal cross-covariances from rest; without
    them the difference was −28 %). Tolerance: within [−5 %, +10 %]."""
    w = 2 * np.pi * np.array([6.85, 7.05])
    zeta, duration = 0.04, 0.75
    a = np.zeros((4, 4))
    for j in range(2):
        a[2 * j, 2 * j + 1] = 1.0
        a[2 * j + 1, 2 * j], a[2 * j + 1, 2 * j + 1] = -(w[j] ** 2), -2 * zeta * w[j]
    bb = np.array([[0.0], [1.0], [0.0], [1.0]])
    f = modal_frequency_grid(w / (2 * np.pi), zeta, 500.0, background_step_hz=0.01)
    basis = basis_class(np.array([[1.0, 1.0], [1.0, -1.0]]), w)
    for out, sign in ((0, 1.0), (1, -1.0)):
        cc = np.array([[1.0, 0.0, sign, 0.0]])
        mc = monte_carlo_peaks(a, bb, cc, 1.0, duration, 1e-3, 2000, 7 + out).mean()
        r = stationary_response(
            basis, f, [out], [0], np.ones(f.size), kind="receptance", damping_ratio=zeta,
            duration=duration, method="vanmarcke", start_from_rest=True,
        )  # fmt: skip
        assert 0.95 < r.peak.mean[0] / mc < 1.10


def _two_mode_state_space(two_mode, zeta):
    """ẋ = A x + B w for the two-dof chain (x = [x₀, x₁, ẋ₀, ẋ₁], force on mass 0)."""
    k, m, b = two_mode
    c = m @ b.shapes @ np.diag(2 * zeta * b.omega) @ b.shapes.T @ m
    minv = np.linalg.inv(m)
    a = np.block([[np.zeros((2, 2)), np.eye(2)], [-minv @ k, -minv @ c]])
    return a, np.vstack([np.zeros((2, 1)), minv[:, [0]]])


@pytest.mark.parametrize(("kind", "row"), [("accelerance", 3), ("mobility", 1)])
def test_start_from_rest_transfer_kinds_against_monte_carlo(two_mode, monte_carlo_peaks, kind, row):
    """The exhaust default (accelerance, from rest) and mobility: the two-dof chain of the test
    above, white force on mass 0, the acceleration / velocity of mass 1 (a transfer response,
    no white-noise feed-through, so finite variance), T = 0.5 s, 2000 Monte Carlo records
    (standard error 0.6 %). Measured on these records (Vanmarcke, Der Kiureghian): accelerance
    −3.1 %, −2.1 %; mobility −3.7 %, −3.1 % (8000 records: −2.2 %, −1.2 %; −3.2 %, −2.6 %;
    Davenport +7 % to +10 %). Tolerance 5 %. The ω powers of the from-rest moments are pinned
    exactly by the Lyapunov test below."""
    _, _, b = two_mode
    zeta, duration = 0.04, 0.5
    a, bb = _two_mode_state_space(two_mode, zeta)
    cc = a[row : row + 1] if row >= 2 else np.eye(4)[[2 + row]]  # ẍ₁ = A[3] x, or ẋ₁
    mc = monte_carlo_peaks(a, bb, cc, 1.0, duration, 1e-3, 2000, 5).mean()
    f = modal_frequency_grid(b.frequency_hz, zeta, 500.0, background_step_hz=0.01)
    for meth in ("vanmarcke", "der_kiureghian"):
        r = stationary_response(
            b, f, [1], [0], np.ones(f.size), kind=kind, duration=duration,
            damping_ratio=zeta, start_from_rest=True, method=meth,
        )  # fmt: skip
        assert r.peak.mean[0] == pytest.approx(mc, rel=0.05)


def _from_rest_moments(monkeypatch, b, f, outputs, kind, duration, zeta):
    """The time-varying (t, λ₀(t), λ₂(t), E[y ẏ](t)) the from-rest peak is computed from, caught
    on their way into nonstationary_peak_factor, and the response."""
    import rpvuq.spectral.response as response_module

    seen = {}
    real = response_module.nonstationary_peak_factor

    def spy(t, v0, v2, cov, l1, **kw):
        seen.update(t=t, v0=v0, v2=v2, cov=cov)
        return real(t, v0, v2, cov, l1, **kw)

    monkeypatch.setattr(response_module, "nonstationary_peak_factor", spy)
    r = stationary_response(
        b, f, outputs, [0], np.ones(f.size), kind=kind, duration=duration,
        damping_ratio=zeta, start_from_rest=True, method="vanmarcke",
    )  # fmt: skip
    return seen, r


def test_start_from_rest_moments_against_the_lyapunov_ode(two_mode, monkeypatch):
    """Receptance of both masses of the two-dof chain, white force (G₀ = 1 N²/Hz, two-sided
    intensity ½) on mass 0 from rest: λ₀(t) = var x(t), E[x ẋ](t) = ½ d var/dt and (mass 1)
    λ₂(t) = var ẋ₁(t) against Ṗ = AP + PAᵀ + BWBᵀ, P(0) = 0 (solve_ivp, rtol 1e-11) at the
    128 times used. Measured: λ₀ 1.8e-4 relative at t = T/128 on mass 0 (the 500 Hz band
    limit of λ₀(∞), 3e-7 of it), ≤ 1.2e-6 elsewhere; covariance 2e-10 of its maximum; λ₂ 1.7e-5.
    Tolerances rtol 1e-4 with atol 1e-6 λ₀(∞) (λ₀), 1e-6 of the maximum (covariance), 1e-4
    (λ₂). Doubling or zeroing the covariance, which moved the Monte Carlo-checked peak only
    ±2.4 %, fails here by 100 %."""
    from scipy.integrate import solve_ivp

    _, _, b = two_mode
    zeta, duration = 0.04, 0.5
    a, bb = _two_mode_state_space(two_mode, zeta)
    f = modal_frequency_grid(b.frequency_hz, zeta, 500.0, background_step_hz=0.01)
    seen, r = _from_rest_moments(monkeypatch, b, f, [0, 1], "receptance", duration, zeta)
    t = seen["t"]
    q = 0.5 * bb @ bb.T
    scale = 1e6  # P ~ 1e-7 m²: solve for scale·P

    def rhs(_, p):
        p = p.reshape(4, 4)
        return (a @ p + p @ a.T + scale * q).ravel()

    sol = solve_ivp(
        rhs, (0.0, duration), np.zeros(16), t_eval=t, method="DOP853", rtol=1e-11, atol=1e-16
    )
    p = sol.y.T.reshape(-1, 4, 4) / scale
    p_dot = np.einsum("ij,tjk->tik", a, p) + np.einsum("tij,kj->tik", p, a) + q
    var = np.stack([p[:, 0, 0], p[:, 1, 1]])
    cov = 0.5 * np.stack([p_dot[:, 0, 0], p_dot[:, 1, 1]])
    np.testing.assert_allclose(
        seen["v0"], var, rtol=1e-4, atol=1e-6 * np.asarray(r.moments.lambda0).max()
    )
    np.testing.assert_allclose(seen["cov"], cov, rtol=1e-4, atol=1e-6 * np.abs(cov).max())
    np.testing.assert_allclose(seen["v2"][1], p[:, 3, 3], rtol=1e-4)


@pytest.mark.parametrize("kind", ["receptance", "mobility", "accelerance"])
def test_start_from_rest_moment_deficits_carry_the_kind_powers_of_omega(
    two_mode, monkeypatch, kind
):
    """Each kind's from-rest moments are its stationary ones less the resonant deficit of the
    modal oscillators q_j started from rest, with the response written through the modes as
    y = Σφ q (receptance), Σφ q̇ (mobility; ẏ ≈ −Σφω²q) or −Σφω²q (accelerance; ẏ = −Σφω²q̇):
    λ_y(∞) − λ_y(t) = c (P∞ − P(t)) cᵀ and E[y ẏ](t) = ½ c Ṗ(t) cᵀ for the modal-state
    Lyapunov solution P(t) = P∞ − e^{At} P∞ e^{Aᵀt}. Both dofs (the driving point included),
    rtol 1e-6 with atol 1e-9 of the stationary moment / of the maximum covariance; measured
    ≤ 1.1e-14 of that scale. A wrong power of ω (e.g. ω^{n/2} in the accelerance deficit) fails
    by O(1)."""
    import scipy.linalg as la

    _, _, b = two_mode
    zeta, duration = 0.04, 0.5
    f = modal_frequency_grid(b.frequency_hz, zeta, 500.0, background_step_hz=0.01)
    seen, r = _from_rest_moments(monkeypatch, b, f, [0, 1], kind, duration, zeta)
    t = seen["t"]
    w, phi, gam = b.omega, b.shapes, b.shapes[0]
    z2 = np.zeros((2, 2))
    am = np.block([[z2, np.eye(2)], [-np.diag(w**2), -np.diag(2 * zeta * w)]])
    bm = np.concatenate([np.zeros(2), gam])[:, None]
    q = 0.5 * bm @ bm.T
    p_inf = la.solve_continuous_lyapunov(am, -q)
    e = np.stack([la.expm(am * tk) for tk in t])
    deficit = np.einsum("tij,jk,tlk->til", e, p_inf, e)
    p = p_inf - deficit
    p_dot = np.einsum("ij,tjk->tik", am, p) + np.einsum("tij,kj->tik", p, am) + q
    pos, vel = np.hstack([phi, np.zeros((2, 2))]), np.hstack([np.zeros((2, 2)), phi])
    pos_w2 = np.hstack([-phi * w**2, np.zeros((2, 2))])
    vel_w2 = np.hstack([np.zeros((2, 2)), -phi * w**2])
    cy, cyd = {
        "receptance": (pos, vel),
        "mobility": (vel, pos_w2),
        "accelerance": (pos_w2, vel_w2),
    }[kind]

    def quad(c, m):
        return np.einsum("oi,tij,oj->ot", c, m, c)

    lam0 = np.asarray(r.moments.lambda0)[:, None]
    lam2 = np.asarray(r.moments.lambda2)[:, None]
    want = {
        "v0": np.clip(lam0 - quad(cy, deficit), 0, None),
        "v2": np.clip(lam2 - quad(cyd, deficit), 0, None),
        "cov": 0.5 * quad(cy, p_dot),
    }
    for name, ref in want.items():
        for o in range(2):
            scale = (lam0 if name == "v0" else lam2)[o, 0] if name != "cov" else abs(ref[o]).max()
            np.testing.assert_allclose(
                seen[name][o], ref[o], rtol=1e-6, atol=1e-9 * scale, err_msg=f"{name}[{o}]"
            )


@pytest.mark.parametrize("pair_elements", [None, 3 * 130])
def test_start_from_rest_pair_sums_over_many_modes_against_lyapunov(
    chain, monkeypatch, pair_elements
):
    """The from-rest deficit is summed over the mode pairs j <= k only (the terms are symmetric,
    j < k counted twice), in blocks of pairs. Five-mode chain, force on mass 0, all five outputs,
    correlated modes (one input drives all of them): λ₀(∞) − λ₀(t) = c (P∞ − P(t)) cᵀ and
    E[y ẏ](t) = ½ c Ṗ(t) cᵀ with P(t) = P∞ − e^{At} P∞ e^{Aᵀt} (the modal-state Lyapunov
    solution, no pair integral in it), rtol 1e-6 with atol 1e-9 of the stationary moment / of
    the largest covariance (round-off of the sums scaled by their largest term; measured
    3.7e-13 and 1.4e-12); with 3 pairs per block (the 15 pairs split over five blocks, each
    block mixing diagonal and off-diagonal pairs) the result equals the one-block sum to 1e-12
    of each output's largest value (measured 5.6e-16). Counting the j < k pairs once fails by
    a factor 4 (measured)."""
    import scipy.linalg as la

    import rpvuq.spectral.response as response_module

    _, _, b = chain([4.0, 3.0, 2.0, 1.5, 1.0], [4e4, 3e4, 2.5e4, 2e4, 1e4])
    zeta, duration = 0.03, 0.4
    f = modal_frequency_grid(b.frequency_hz, zeta, 500.0, background_step_hz=0.01)
    outputs = [0, 1, 2, 3, 4]
    if pair_elements is not None:
        seen_one, _ = _from_rest_moments(monkeypatch, b, f, outputs, "receptance", duration, zeta)
        seen_one = dict(seen_one)  # the next call's spy wraps this one's and would refill it
        monkeypatch.setattr(response_module, "_PAIR_ELEMENTS", pair_elements)
    seen, r = _from_rest_moments(monkeypatch, b, f, outputs, "receptance", duration, zeta)
    t, w, phi = seen["t"], b.omega, b.shapes
    n = w.size
    am = np.block([[np.zeros((n, n)), np.eye(n)], [-np.diag(w**2), -np.diag(2 * zeta * w)]])
    bm = np.concatenate([np.zeros(n), phi[0]])[:, None]
    q = 0.5 * bm @ bm.T
    p_inf = la.solve_continuous_lyapunov(am, -q)
    e = np.stack([la.expm(am * tk) for tk in t])
    deficit = np.einsum("tij,jk,tlk->til", e, p_inf, e)
    p_dot = np.einsum("ij,tjk->tik", am, p_inf - deficit)
    p_dot = p_dot + np.swapaxes(p_dot, 1, 2) + q
    cy = np.hstack([phi, np.zeros((n, n))])
    lam0 = np.asarray(r.moments.lambda0)[:, None]
    want_v0 = np.clip(lam0 - np.einsum("oi,tij,oj->ot", cy, deficit, cy), 0, None)
    want_cov = 0.5 * np.einsum("oi,tij,oj->ot", cy, p_dot, cy)
    for o in outputs:
        np.testing.assert_allclose(seen["v0"][o], want_v0[o], rtol=1e-6, atol=1e-9 * lam0[o, 0])
        big = np.abs(want_cov[o]).max()
        np.testing.assert_allclose(seen["cov"][o], want_cov[o], rtol=1e-6, atol=1e-9 * big)
        if pair_elements is not None:
            for name in ("v0", "v2", "cov"):
                ref = seen_one[name][o]
                np.testing.assert_allclose(
                    seen[name][o], ref, rtol=0, atol=1e-12 * np.abs(ref).max(), err_msg=name
                )
