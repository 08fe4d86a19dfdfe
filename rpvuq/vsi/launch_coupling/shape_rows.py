r"""The launcher's mode shapes at the moving wheels applied over a window, compiled (numba).

Each pass of the staggered coupling needs, over its window of samples ``t``, the launcher's
deflection terms at the wheels (:meth:`~rpvuq.vsi.launch_coupling.problem.LaunchProblem.feedback`)

    Y = Ψ(t) q_L,  Y_t = Ψ q̇_L,  Y_tt = Ψ q̈_L,  Y_x = Ψ_x q_L,  Y_xt = Ψ_x q̇_L,  Y_xx = Ψ_xx q_L

(one (n_w, m_L) row block per sample, ``Ψ`` stored (n_w, nt, m_L)), and the launcher's modal
force of the wheel loads, ``u_L(t) = −Ψ(t)ᵀ (n ∘ f(t))``. Six ``einsum`` calls per window were a
third of a launch's solve (profile in ``experiments/benchmarks/contact_options.py``); the kernels
here read each shape row once for all six products (six independent sums per row). Without
numba the same products by ``einsum``; both agree to round-off
(``tests/vsi/launch_coupling/test_shape_rows.py``).
"""

import numpy as np

from rpvuq.lazy import compiled

__all__ = ["deflection_terms", "modal_wheel_force"]


def _kernels():
    """The compiled kernels (numba imported on first use); None without numba."""
    return compiled(_terms_kernel, _force_kernel)


def _terms_kernel(psi, psi_x, psi_xx, j0, q_t, qd_t, qdd_t, out):
    n_w = psi.shape[0]
    width, m = q_t.shape
    for a in range(n_w):
        for t in range(width):
            j = j0 + t
            y = yt = ytt = yx = yxt = yxx = 0.0
            for k in range(m):
                p, px = psi[a, j, k], psi_x[a, j, k]
                qk, qdk = q_t[t, k], qd_t[t, k]
                y += p * qk
                yt += p * qdk
                ytt += p * qdd_t[t, k]
                yx += px * qk
                yxt += px * qdk
                yxx += psi_xx[a, j, k] * qk
            out[0, a, t] = y
            out[1, a, t] = yt
            out[2, a, t] = yx
            out[3, a, t] = yxt
            out[4, a, t] = yxx
            out[5, a, t] = ytt


def _force_kernel(psi, j0, load, out_t):
    n_w = psi.shape[0]
    width, m = out_t.shape
    for t in range(width):
        j = j0 + t
        for k in range(m):
            out_t[t, k] = 0.0
        for a in range(n_w):
            c = load[a, t]
            for k in range(m):
                out_t[t, k] -= psi[a, j, k] * c


def deflection_terms(psi, psi_x, psi_xx, j0, q, qd, qdd, backend="auto"):
    """``Y, Y_t, Y_x, Y_xt, Y_xx, Y_tt`` at the wheels over samples ``j0 .. j0 + w − 1``.

    Parameters
    ----------
    psi, psi_x, psi_xx : ndarray, shape (n_w, nt, m_L)
        Launcher mode shapes at the wheels [m/(m √kg)] and their x-derivatives (per m, m²).
    j0 : int
        The window's first sample.
    q, qd, qdd : ndarray, shape (m_L, w)
        Launcher modal coordinates, velocities, accelerations over the window.
    backend : {"auto", "numba", "numpy"}

    Returns
    -------
    ndarray, shape (6, n_w, w)
        ``Y`` [m], ``Y_t`` [m/s], ``Y_x`` [-], ``Y_xt`` [1/s], ``Y_xx`` [1/m], ``Y_tt`` [m/s²].
    """
    width = q.shape[1]
    kernels = _kernels() if backend != "numpy" else None
    if kernels is None:
        sl = slice(j0, j0 + width)
        p, px, pxx = psi[:, sl], psi_x[:, sl], psi_xx[:, sl]
        return np.stack(
            [
                np.einsum("wtm,mt->wt", p, q),
                np.einsum("wtm,mt->wt", p, qd),
                np.einsum("wtm,mt->wt", px, q),
                np.einsum("wtm,mt->wt", px, qd),
                np.einsum("wtm,mt->wt", pxx, q),
                np.einsum("wtm,mt->wt", p, qdd),
            ]
        )
    out = np.empty((6, psi.shape[0], width))
    kernels[0](
        psi,
        psi_x,
        psi_xx,
        int(j0),
        np.ascontiguousarray(q.T),
        np.ascontiguousarray(qd.T),
        np.ascontiguousarray(qdd.T),
        out,
    )
    return out


def modal_wheel_force(psi, j0, load, backend="auto"):
    """The launcher's modal force ``u_L = −Ψᵀ load`` over samples ``j0 .. j0 + w − 1``.

    Parameters
    ----------
    psi : ndarray, shape (n_w, nt, m_L)
    j0 : int
    load : ndarray, shape (n_w, w)
        ``n ∘ f``, the wheel loads along the contact normals [N].
    backend : {"auto", "numba", "numpy"}

    Returns
    -------
    ndarray, shape (m_L, w)
        [N/√kg].
    """
    width = load.shape[1]
    kernels = _kernels() if backend != "numpy" else None
    if kernels is None:
        return -np.einsum("wtm,wt->mt", psi[:, j0 : j0 + width], load)
    out_t = np.empty((width, psi.shape[2]))
    kernels[1](psi, int(j0), np.ascontiguousarray(load, float), out_t)
    return out_t.T.copy()
