r"""A compiled window of the per-step contact solve on a prescribed rail (numba).

The vehicle pass of the staggered coupling with compression-only contacts (the ``unilateral``
scenario, up-stops under an :class:`~rpvuq.vsi.scenarios.UpstopLaw`) or non-diagonal damping
steps the vehicle sample by sample and solves, per step, the contact law of
:mod:`rpvuq.vsi.launch_coupling.stepping` with ``T_L = 0`` (the rail is prescribed):

    e' = (I − diag(1 − α) T_V)⁻¹ [α (n ∘ f_s + s_L) + (1 − α) s_V − α_s n ∘ f_s],
    f' = α [f_s + n ∘ (s_L − s_D − T_D e')],

the contact state ``α`` found by the active-set iteration (after ``settle_after`` sweeps only
releases of wheels in tension). :func:`rail_window` runs that recursion over a whole window in
one compiled call (:func:`_rail_kernel`, ``cache=True``): the same equations, the same order of
decisions, scalar loops over modes and wheels, no Python work per step. The inverse of
``I − diag(1 − α) T_V`` is computed once per contact state by numpy (the pure-numpy path does
the same): the kernel stops at the first state it has no inverse for, and the driver computes
it, stores it in the table kept on the problem and resumes the window at that step.

The pure-numpy path, one step at a time, is
:func:`rpvuq.vsi.launch_coupling.stepping._contact_step`; the two agree to round-off
(``tests/vsi/launch_coupling/test_active_set.py``).
"""

import numpy as np

from rpvuq.lazy import compiled

__all__ = ["compiled_available", "rail_window"]


def compiled_available() -> bool:
    """Whether numba can be imported (the compiled window is then used by default)."""
    return _kernel() is not None


def _kernel():
    """The compiled window kernel (numba imported on first use); None without numba."""
    kernels = compiled(_rail_kernel)
    return kernels and kernels[0]


def _rail_kernel(
    i0,
    diag,
    a4,
    a_v,
    hold_t,
    gr_t,
    rho_t,
    wd_t,
    bd_t,
    tdv_t,
    n,
    only,
    alpha_s,
    s_l,
    fs,
    dt,
    unilateral,
    max_sweeps,
    settle_after,
    slots,
    inv_t,
    y_h,
    f_h,
    e_h,
    act_h,
    e_prev0,
):
    """Steps ``i0 .. w − 1`` of a window, histories sample-major (``y_h`` (w, 2m), ``f_h``,
    ``e_h``, ``act_h`` (w, n_w), row ``i0 − 1`` the state to start from); the maps transposed
    (``hold_t = Pᵀ``, ``gr_t``, ``rho_t``, ``wd_t``, ``bd_t``, ``tdv_t``: every product an
    update of contiguous rows, no long serial sums); the contact state of key ``Σ α_i 2^i``
    uses ``inv_t[slots[key]]`` (the inverse, transposed). Returns ``(-1, 0)`` when the window is
    done, or ``(i, key)``: step ``i`` needs the inverse of state ``key`` (rows ``< i`` done)."""
    width, n_w = f_h.shape
    m2 = y_h.shape[1]
    m = m2 // 2
    av = np.empty(m2)
    s_v = np.empty(n_w)
    sd_v = np.empty(n_w)
    acc_w = np.empty(n_w)
    de = np.empty(n_w)
    alpha = np.empty(n_w)
    new_alpha = np.empty(n_w)
    rhs_f = np.empty(n_w)
    rhs_e = np.empty(n_w)
    e_new = np.empty(n_w)
    f_new = np.empty(n_w)
    td_e = np.empty(n_w)
    for i in range(i0, width):
        # the vehicle's predictor A y + P e_k and its contact rows s_V, s_D
        if diag:
            for r in range(m):
                q, qd = y_h[i - 1, r], y_h[i - 1, m + r]
                av[r] = a4[0, r] * q + a4[1, r] * qd
                av[m + r] = a4[2, r] * q + a4[3, r] * qd
        else:
            for r in range(m2):
                av[r] = 0.0
            for s in range(m2):
                y_s = y_h[i - 1, s]
                for r in range(m2):
                    av[r] += a_v[s, r] * y_s
        for w in range(n_w):
            e_w = e_h[i - 1, w]
            for r in range(m2):
                av[r] += hold_t[w, r] * e_w
        for w in range(n_w):
            before = e_prev0[w] if i == 1 else e_h[i - 2, w]
            de[w] = 4.0 * e_h[i - 1, w] - before
            s_v[w] = 0.0
            acc_w[w] = 0.0
            sd_v[w] = 0.0
            alpha[w] = 1.0 if act_h[i - 1, w] else 0.0
        for r in range(m2):
            a_r = av[r]
            for w in range(n_w):
                s_v[w] += rho_t[r, w] * a_r
        for r in range(m):
            a_r = av[m + r]
            for w in range(n_w):
                acc_w[w] += wd_t[r, w] * a_r
        for u in range(n_w):
            d_u = de[u]
            for w in range(n_w):
                sd_v[w] += bd_t[u, w] * d_u
        for w in range(n_w):
            sd_v[w] = s_v[w] + acc_w[w] + sd_v[w] / (2.0 * dt)
        # the active-set iteration on the contact state
        sweeps = 0
        settle = False
        for _ in range(max_sweeps):
            key = 0
            for w in range(n_w):
                if alpha[w] > 0.0:
                    key += 1 << w
            slot = slots[key]
            if slot < 0:
                return i, key
            for w in range(n_w):
                f_s, s_lw = fs[i, w], s_l[i, w]
                rhs_f[w] = alpha[w] * (f_s + n[w] * (s_lw - sd_v[w]))
                rhs_e[w] = (
                    alpha[w] * (n[w] * f_s + s_lw)
                    + (1.0 - alpha[w]) * s_v[w]
                    - alpha_s[w] * n[w] * f_s
                )
                e_new[w] = 0.0
                td_e[w] = 0.0
            for u in range(n_w):
                r_u = rhs_e[u]
                for w in range(n_w):
                    e_new[w] += inv_t[slot, u, w] * r_u
            for u in range(n_w):
                e_u = e_new[u]
                for w in range(n_w):
                    td_e[w] += tdv_t[u, w] * e_u
            for w in range(n_w):
                f_new[w] = rhs_f[w] - alpha[w] * n[w] * td_e[w]
            if not unilateral:
                break
            if settle:  # cycling: only release wheels in tension until none is left
                tension = False
                for w in range(n_w):
                    release = only[w] and f_new[w] < 0.0
                    tension = tension or release
                    new_alpha[w] = 0.0 if release else alpha[w]
                if not tension:
                    break
            else:
                same = True
                for w in range(n_w):
                    trial = fs[i, w] + n[w] * (s_l[i, w] - sd_v[w] - td_e[w])
                    new_alpha[w] = (1.0 if trial > 0.0 else 0.0) if only[w] else 1.0
                    same = same and new_alpha[w] == alpha[w]
                if same:
                    break
            sweeps += 1
            settle = settle or sweeps >= settle_after
            for w in range(n_w):
                alpha[w] = new_alpha[w]
        # the new state
        for r in range(m2):
            y_h[i, r] = 0.0
        for w in range(n_w):
            e_w = e_new[w]
            for r in range(m2):
                y_h[i, r] += gr_t[w, r] * e_w
        for r in range(m2):
            y_h[i, r] += av[r]
        for w in range(n_w):
            f_h[i, w] = f_new[w]
            e_h[i, w] = e_new[w]
            act_h[i, w] = alpha[w] > 0.0
    return -1, 0


def rail_window(iface, veh, table, start, s_l, fs, dt, max_sweeps, settle_after):
    """The per-step contact solve on a prescribed rail over a window, compiled.

    Parameters
    ----------
    iface : stepping._SpringInterface
        The vehicle side of a step (``a_v``, ``hold_v``, ``gr_phi``, ``rho_v``, ``w_d``, ``b_d``,
        ``t_v``, ``td_v``).
    veh : VehicleModal
    table : dict
        The inverses per contact state, kept between calls (on the problem): filled here.
    start : tuple
        ``(y_v (2m,), f (n_w,), e (n_w,), alpha (n_w,), e_prev (n_w,))`` at the window's first
        sample.
    s_l : ndarray, shape (n_w, w)
        The rails' ``k_c r + c_c ṙ`` [N] at the window's samples.
    fs : ndarray, shape (n_w, w)
        The static trial forces [N] at the window's samples.
    dt : float
        Time step [s].
    max_sweeps, settle_after : int
        Active-set sweeps at most per step; sweeps after which only releases are allowed.

    Returns
    -------
    y_v : ndarray, shape (2m, w)
    f, e : ndarray, shape (n_w, w)
        Contact forces and weights [N].
    act : ndarray of bool, shape (n_w, w)
    alpha : ndarray, shape (n_w,)
        The contact state at the last sample (1 closed, 0 open).
    """
    kernel = _kernel()
    if kernel is None:  # pragma: no cover - numba is a dependency
        raise RuntimeError("rail_window needs numba")
    y0, f0, e0, alpha0, e_prev = start
    n_w, width = s_l.shape
    m2 = y0.size
    if "maps" not in table:
        table["maps"] = _kernel_maps(iface, veh)
        table["slots"] = np.full(1 << n_w, -1, np.int64)
        table["stack"] = np.zeros((0, n_w, n_w))
    y_h = np.empty((width, m2))
    f_h, e_h = np.empty((width, n_w)), np.empty((width, n_w))
    act_h = np.empty((width, n_w), bool)
    y_h[0], f_h[0], e_h[0], act_h[0] = y0, f0, e0, alpha0 > 0
    args = (
        *table["maps"],
        np.ascontiguousarray(s_l.T),
        np.ascontiguousarray(fs.T),
        float(dt),
        bool(veh.unilateral),
        int(max_sweeps),
        int(settle_after),
    )
    eye = np.eye(n_w)
    e_prev = np.ascontiguousarray(e_prev, float)
    i = 1
    while True:
        i, key = kernel(i, *args, table["slots"], table["stack"], y_h, f_h, e_h, act_h, e_prev)
        if i < 0:
            break
        alpha = ((key >> np.arange(n_w)) & 1).astype(float)
        inverse = np.linalg.inv(eye - (1.0 - alpha)[:, None] * iface.t_v)
        table["slots"][key] = table["stack"].shape[0]
        table["stack"] = np.concatenate([table["stack"], inverse.T[None]])
    alpha_end = act_h[-1].astype(float)
    return y_h.T.copy(), f_h.T.copy(), e_h.T.copy(), act_h.T.copy(), alpha_end


def _kernel_maps(iface, veh):
    """The fixed arguments of :func:`_rail_kernel` from the vehicle side of a step."""
    m = veh.n_modes
    a_v = iface.a_v
    a4 = np.ascontiguousarray(
        [np.diag(a_v[:m, :m]), np.diag(a_v[:m, m:]), np.diag(a_v[m:, :m]), np.diag(a_v[m:, m:])]
    )
    return (
        bool(veh.diagonal),
        a4,
        np.ascontiguousarray(a_v.T),
        np.ascontiguousarray(iface.hold_v.T),
        np.ascontiguousarray(iface.gr_phi.T),
        np.ascontiguousarray(iface.rho_v.T),
        np.ascontiguousarray(iface.w_d.T),
        np.ascontiguousarray(iface.b_d.T),
        np.ascontiguousarray(iface.td_v.T),
        np.ascontiguousarray(veh.normal, float),
        np.ascontiguousarray(veh.compression_only, bool),
        veh.static_active.astype(float),
    )
