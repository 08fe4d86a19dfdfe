"""Compiled kernel of :func:`rpvuq.dynamics.modal.integrate_modal` for the displacement alone,
with the lanes in SIMD registers (needs numba).

The recursion of each (sample, mode) lane is sequential in time, so the vector axis has to be the
lanes, while the load and the response lie along time in every lane's row (``(lanes, nt)``,
C-contiguous). numba's loop vectoriser does not bridge the two on its own: a lane-innermost
loop over a transposed tile vectorises, but the tile transposes it needs stay scalar and cost
more than the recursion saves (see ``experiments/benchmarks/modal_integration.py``). Here the
transposes are written out as LLVM vector code (a numba ``intrinsic``): per chunk of 8 steps
and per vector of 8 lanes, the 8 rows' next 8 load samples are read (one 64-byte load per row)
and transposed in registers (three rounds of 8 shuffles) into 8 vectors, one per step, that
feed 8 steps of the recursion with the 8 lanes' state in registers; the 8 displacement vectors
are transposed back and written to the 8 rows (one 64-byte store per row). Each chunk also
prefetches its rows ``_PREFETCH`` samples ahead: 8 rows streamed at once per thread are more
than the hardware prefetcher follows well (without it the kernel gained 1.1-1.4x over the
scalar one at scale instead of 1.6-2.1x). ``_VECTORS`` vectors of lanes can run side by side
(overlapping their dependency chains: fewer cycles in cache, but no faster from memory).

Arithmetic. Each step is the one of the scalar kernel in :mod:`rpvuq.dynamics.modal`, with its
two fused multiply-adds spelled out (:func:`fma`) so that both kernels round alike by
construction, not by the compiler's choice of which product to fuse:

    x' = fma(b_hold, f_k, b_ramp · d) + fma(a12, q̇, a11 · q),  d = f_{k+1} - f_k,

and the same for the velocity, lane by lane in the vectors as in the scalars: the samples equal
the scalar kernel's bit for bit.
"""

import numpy as np
from llvmlite import ir
from numba import njit, prange, types
from numba.core import cgutils
from numba.extending import intrinsic

__all__ = ["GROUP", "fma", "lane_kernel"]

_WIDTH = 8  # doubles per SIMD vector (AVX-512; LLVM splits it on narrower machines)
_VECTORS = 1  # vectors of lanes advanced side by side
_PREFETCH = 256  # samples ahead along each load row that are prefetched (software prefetch)
#: Lanes per task of :func:`lane_kernel`; the lanes of a last, shorter group are left to the
#: scalar kernel.
GROUP = _WIDTH * _VECTORS
_DOUBLE = ir.DoubleType()
_VEC = ir.VectorType(_DOUBLE, _WIDTH)
_INT32 = ir.IntType(32)
_BYTE_POINTER = ir.IntType(8).as_pointer()
# work buffer of a task, in rows of GROUP lanes: the state (q, q̇, f) at the next sample, then
# the coefficients a11, a12, b_hold, b_ramp, a21, a22, c_hold, c_ramp
_STATE_ROWS = 3
_WORK = (_STATE_ROWS + 8) * GROUP
G = GROUP  # (short name inside the kernel)


@intrinsic
def fma(typingctx, a, b, c):
    """``a · b + c`` with one rounding (float64; LLVM's ``llvm.fma``)."""
    if not all(isinstance(t, types.Float) for t in (a, b, c)):
        return None
    sig = types.float64(types.float64, types.float64, types.float64)

    def codegen(context, builder, signature, args):
        args = [
            context.cast(builder, v, t, types.float64)
            for v, t in zip(args, signature.args, strict=True)
        ]
        fn = cgutils.get_or_insert_function(
            builder.module, ir.FunctionType(_DOUBLE, [_DOUBLE] * 3), "llvm.fma.f64"
        )
        return builder.call(fn, args)

    return sig, codegen


def _shuffle(builder, a, b, mask):
    return builder.shuffle_vector(a, b, ir.Constant(ir.VectorType(ir.IntType(32), _WIDTH), mask))


def _transpose(builder, rows):
    """The 8 × 8 transpose of 8 vectors (element c of the result r is element r of row c)."""
    pairs = []
    for r in range(0, 8, 2):  # interleave the elements of rows 2i and 2i+1
        pairs.append(_shuffle(builder, rows[r], rows[r + 1], [0, 8, 2, 10, 4, 12, 6, 14]))
        pairs.append(_shuffle(builder, rows[r], rows[r + 1], [1, 9, 3, 11, 5, 13, 7, 15]))
    quads = [None] * 8
    for g in (0, 4):  # then pairs of elements of the pairs of rows
        for h in (0, 1):
            a, b = pairs[g + h], pairs[g + 2 + h]
            quads[g + h] = _shuffle(builder, a, b, [0, 1, 8, 9, 4, 5, 12, 13])
            quads[g + 2 + h] = _shuffle(builder, a, b, [2, 3, 10, 11, 6, 7, 14, 15])
    cols = [None] * 8
    for c in range(4):  # then the halves of the quads of rows
        cols[c] = _shuffle(builder, quads[c], quads[4 + c], [0, 1, 2, 3, 8, 9, 10, 11])
        cols[c + 4] = _shuffle(builder, quads[c], quads[4 + c], [4, 5, 6, 7, 12, 13, 14, 15])
    return cols


def _is_c_float_array(t, ndim):
    return (
        isinstance(t, types.Array)
        and t.dtype == types.float64
        and t.ndim == ndim
        and t.layout == "C"
    )


@intrinsic
def _advance_chunks(typingctx, force, q, work, lane0, n_chunks):
    """Lanes ``lane0 … lane0 + GROUP - 1`` of the C-contiguous (lanes, nt) arrays, from sample
    0: writes q at samples 0 … 8 n_chunks - 1 and leaves the state at sample 8 n_chunks in
    ``work`` (which holds it at sample 0 on entry, and the coefficients). Needs
    8 n_chunks <= nt - 1; no bounds checks."""
    if not (_is_c_float_array(force, 2) and _is_c_float_array(q, 2) and _is_c_float_array(work, 1)):
        return None
    sig = types.void(force, q, work, types.intp, types.intp)

    def codegen(context, builder, signature, args):
        f_arr, q_arr, w_arr = (
            context.make_array(t)(context, builder, v)
            for t, v in zip(signature.args[:3], args[:3], strict=True)
        )
        lane0, n_chunks = args[3], args[4]
        intp = lane0.type
        nt = cgutils.unpack_tuple(builder, f_arr.shape, 2)[1]
        fma_vec = cgutils.get_or_insert_function(
            builder.module, ir.FunctionType(_VEC, [_VEC] * 3), "llvm.fma.v8f64"
        )

        def const(i):
            return ir.Constant(intp, i)

        def pointer(data, offset):
            return builder.bitcast(builder.gep(data, [offset]), _VEC.as_pointer())

        prefetch = cgutils.get_or_insert_function(
            builder.module,
            ir.FunctionType(ir.VoidType(), [_BYTE_POINTER, _INT32, _INT32, _INT32]),
            "llvm.prefetch.p0",
        )

        def pair(a, b, c, d):  # fma(a, b, c · d)
            return builder.call(fma_vec, [a, b, builder.fmul(c, d)])

        def work_row(r, g):
            return builder.load(pointer(w_arr.data, const(r * GROUP + _WIDTH * g)), align=8)

        coef = [[work_row(_STATE_ROWS + r, g) for r in range(8)] for g in range(_VECTORS)]
        state = []
        for g in range(_VECTORS):
            cells = [cgutils.alloca_once(builder, _VEC) for _ in range(_STATE_ROWS)]
            for r, cell in enumerate(cells):
                builder.store(work_row(r, g), cell)
            state.append(cells)
        rows = [
            [builder.mul(builder.add(lane0, const(_WIDTH * g + r)), nt) for r in range(_WIDTH)]
            for g in range(_VECTORS)
        ]
        ahead_by = const(_PREFETCH)
        flags = [ir.Constant(_INT32, i) for i in (0, 3, 1)]
        with cgutils.for_range(builder, n_chunks) as loop:
            k = builder.mul(loop.index, const(_WIDTH))
            k1 = builder.add(k, const(1))
            for g in range(_VECTORS):
                a11, a12, bh, br, a21, a22, ch, cr = coef[g]
                x, v, p = (builder.load(cell) for cell in state[g])
                loads = [
                    builder.load(pointer(f_arr.data, builder.add(row, k1)), align=8)
                    for row in rows[g]
                ]
                for row in rows[g]:  # read, keep in all cache levels, data
                    ahead = builder.gep(f_arr.data, [builder.add(row, builder.add(k1, ahead_by))])
                    builder.call(prefetch, [builder.bitcast(ahead, _BYTE_POINTER), *flags])
                history = []
                for nxt in _transpose(builder, loads):  # the load at samples k+1 … k+8
                    history.append(x)
                    d = builder.fsub(nxt, p)
                    x, v = (
                        builder.fadd(pair(bh, p, br, d), pair(a12, v, a11, x)),
                        builder.fadd(pair(ch, p, cr, d), pair(a22, v, a21, x)),
                    )
                    p = nxt
                for row, values in zip(rows[g], _transpose(builder, history), strict=True):
                    builder.store(values, pointer(q_arr.data, builder.add(row, k)), align=8)
                for cell, value in zip(state[g], (x, v, p), strict=True):
                    builder.store(value, cell)
        for g in range(_VECTORS):
            for r, cell in enumerate(state[g]):
                builder.store(
                    builder.load(cell),
                    pointer(w_arr.data, const(r * GROUP + _WIDTH * g)),
                    align=8,
                )
        return context.get_dummy_value()

    return sig, codegen


_KERNELS = {}


def lane_kernel(parallel: bool):
    """The displacement-only kernel ``kernel(force, coef, q0, qd0, q)`` on lanes
    ``0 … GROUP · (lanes // GROUP) - 1`` of the C-contiguous (lanes, nt) arrays ``force`` [N/kg]
    and ``q`` [m √kg], from the initial states ``q0``, ``qd0`` (lanes,) and the coefficient rows
    ``coef`` (8, m) of lane ``i``'s mode ``i % m``; groups of GROUP lanes in parallel
    (``parallel``) or on the calling thread. Built once per variant."""
    if parallel not in _KERNELS:
        tasks = prange if parallel else range

        @njit(parallel=parallel, cache=True)
        def kernel(force, coef, q0, qd0, q):
            n_lanes, nt = force.shape
            m = coef.shape[1]
            n_chunks = (nt - 1) // _WIDTH
            for g in tasks(n_lanes // GROUP):
                work = np.empty(_WORK)
                base = g * GROUP
                for lane in range(GROUP):
                    i = base + lane
                    work[lane] = q0[i]
                    work[GROUP + lane] = qd0[i]
                    work[2 * GROUP + lane] = force[i, 0]
                    for r in range(8):
                        work[(_STATE_ROWS + r) * GROUP + lane] = coef[r, i % m]
                _advance_chunks(force, q, work, base, n_chunks)
                # the last (nt - 1) % 8 steps and the last sample, lane by lane
                for lane in range(GROUP):
                    i = base + lane
                    o = _STATE_ROWS * GROUP + lane
                    a11, a12, b_hold, b_ramp = (
                        work[o],
                        work[o + G],
                        work[o + 2 * G],
                        work[o + 3 * G],
                    )
                    a21, a22 = work[o + 4 * G], work[o + 5 * G]
                    c_hold, c_ramp = work[o + 6 * G], work[o + 7 * G]
                    x, v, p = work[lane], work[GROUP + lane], work[2 * GROUP + lane]
                    for k in range(_WIDTH * n_chunks, nt):
                        q[i, k] = x
                        if k + 1 < nt:
                            nxt = force[i, k + 1]
                            d = nxt - p
                            x, v = (
                                fma(b_hold, p, b_ramp * d) + fma(a12, v, a11 * x),
                                fma(c_hold, p, c_ramp * d) + fma(a22, v, a21 * x),
                            )
                            p = nxt

        _KERNELS[parallel] = kernel
    return _KERNELS[parallel]
