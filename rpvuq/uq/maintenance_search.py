r"""The fewest segments to maintain, proven by branch and bound over subsets of increasing size.

Grinding the segments S to the factor c turns a draw's track response into

    a_S(d; t) = a(d; t) − (1 − c) Σ_{k ∈ S} g_dk a_k(t)

(draw d's baseline a, its gain g_dk on segment k, the segment's basis response a_k), at no
launch: the basis is linear. A set S *meets* the requirement when every point l with a level
keeps the ``probability``-quantile q_l(S) of its peak |a_S| over the draws at or below its
level: f(S) = max_l q_l(S) / level_l ≤ 1. The search returns the set with the smallest key

    (0, |S|, f(S)) if f(S) ≤ 1, else (1, f(S), |S|),

that is the fewest segments that meet (and of those the one with the largest margin), or, when
no set of at most ``max_segments`` meets, the set that comes closest (then the smaller one).
Grinding is not monotone (a segment's contribution may cancel another's), so neither greedy
choice nor "more is better" is safe; the search is exact:

- sizes m = 1, 2, ... in turn (the empty set first); sets of size m are enumerated once each,
  as increasing sequences in a candidate order (single segments by f, best first);
- a node S with r segments still to add, all from the candidates after its last, is pruned by
  a lower bound: at each t, |a_{S ∪ T}(d; t)| ≥ |a_S(d; t)| − E_r(t), with E_r(t) the sum of
  the r largest (1 − c) ĝ_k |a_k(t)| over those candidates (ĝ_k the largest gain of segment k
  over the draws; triangle inequality), so the peak of every completion is at least
  max_t (|a_S| − E_r) per draw, and, the empirical quantile being monotone in each draw, f of
  every completion is at least that bound's f. When the best key a completion could reach is no
  better than the incumbent's, the branch is dropped;
- segments whose response is zero (a rail no wheel runs on) change nothing and are left out;
  two sets whose f differ by less than :data:`RTOL` (relative) count as equally good;
- the incumbent starts from the greedy choice (:func:`greedy_segments`); the search stops at a
  size larger than the incumbent's once the incumbent meets (nothing smaller exists: every
  smaller size was searched), or when ``budget`` subsets (a bound counts as one) have been
  evaluated after the start.

``proven`` says whether the search ran to its end (then the answer is minimal, or the best
achievable within ``max_segments``); otherwise it is the best found within the budget.
"""

from dataclasses import dataclass

import numpy as np
from scipy.linalg import blas

from rpvuq.checks import Integer, Real
from rpvuq.errors import ConfigError

__all__ = ["SearchResult", "brute_force_segments", "greedy_segments", "search_segments"]


@dataclass(frozen=True)
class SearchResult:
    """The answer of :func:`search_segments`.

    Attributes
    ----------
    chosen : tuple of int
        Indices of the segments to maintain (into the basis' K segments), in the order found.
    value : float
        f(chosen) = max over points of (p-quantile of the peak) / level [1].
    meets : bool
        f ≤ 1: every point below its level with the required probability.
    proven : bool
        The search ran to its end: the answer is minimal (or the best achievable).
    evaluations : int
        Subsets whose response was evaluated (the greedy start included).
    pruned : int
        Branches dropped by the bound.
    greedy : tuple of int
        The greedy choice the search started from.
    complete_size : int
        Every set of up to this many segments was searched (evaluated or bounded out): none of
        them beats the answer, whether or not the search is ``proven``.
    candidates : int
        Segments searched over: those whose response is not zero.
    """

    chosen: tuple[int, ...]
    value: float
    meets: bool
    proven: bool
    evaluations: int
    pruned: int
    greedy: tuple[int, ...]
    complete_size: int = 0
    candidates: int = 0


#: Relative difference of f below which two sets count as equally good (then the smaller one
#: wins): far above the round-off of the in-place updates (~1e-15), far below any margin that
#: matters. Segments that change no response (a rail without wheels on it) so never enter.
RTOL = 1e-9
#: A segment whose largest |a_k| is at most NULL times the largest segment's is left out.
NULL = 1e-12


def better(value: float, size: int, than_value: float, than_size: int) -> bool:
    """Whether (f, size) beats (than_f, than_size) in the order of the module docstring."""
    meets, than_meets = value <= 1.0, than_value <= 1.0
    if meets != than_meets:
        return meets
    lower = value < than_value * (1.0 - RTOL)
    tied = not lower and value <= than_value * (1.0 + RTOL)
    if meets:
        return size < than_size or (size == than_size and lower)
    return lower or (tied and size < than_size)


class _Problem:
    """The arrays of a search and the objective f, with an evaluation counter."""

    def __init__(self, response, basis, gains, levels, probability, factor):
        self.a = np.array(response, dtype=float, order="C")  # (D, L, T), updated in place
        self.basis = np.asarray(basis, dtype=float)  # (K, L, T)
        self.gains = np.asarray(gains, dtype=float)  # (D, K)
        self.levels = np.asarray(levels, dtype=float)  # (L,)
        self.p = probability
        self.cut = 1.0 - factor
        self.evaluations = 0
        self._buffer = np.empty_like(self.a)
        self._view = self.a.reshape(self.a.shape[0], -1).T  # (L T, D), Fortran order
        self._flat = np.ascontiguousarray(self.basis.reshape(self.basis.shape[0], -1))

    def value_of(self, peaks) -> float:
        """f from the peaks (D, L)."""
        return float(np.max(np.quantile(peaks, self.p, axis=0) / self.levels))

    def step(self, k: int, sign: float) -> None:
        """Grind (sign = +1) or un-grind (-1) segment k in the current response: a rank-one
        update in place (BLAS ``dger`` on the (L T, D) Fortran view of the C-ordered array;
        the arrays are large and the steps many)."""
        out = blas.dger(
            -sign * self.cut, self._flat[k], self.gains[:, k], a=self._view, overwrite_a=1
        )
        if not np.shares_memory(out, self.a):  # BLAS made a copy: keep the result
            self._view[...] = out

    def current(self) -> float:
        self.evaluations += 1
        return self.value_of(np.maximum(self.a.max(axis=-1), -self.a.min(axis=-1)))

    def with_segment(self, k: int) -> float:
        """f of the current set with segment k ground too, leaving the current response as it
        is: draws in blocks small enough to stay in cache (one read of the response instead of
        the write, read and undo of :meth:`step`)."""
        self.evaluations += 1
        d = self.a.shape[0]
        peaks = np.empty(self.a.shape[:2])
        block = max(1, int(2**18 // max(self.a[0].size, 1)))
        part = self.basis[k][None]
        for start in range(0, d, block):
            stop = min(start + block, d)
            tmp = self.a[start:stop] - (self.cut * self.gains[start:stop, k])[:, None, None] * part
            peaks[start:stop] = np.abs(tmp, out=tmp).max(axis=-1)
        return self.value_of(peaks)

    def lower(self, slack) -> float:
        """f of max_t (|a| − slack), slack (L, T): the bound of the module docstring."""
        self.evaluations += 1
        np.abs(self.a, out=self._buffer)
        self._buffer -= slack[None]
        return self.value_of(self._buffer.max(axis=-1))

    def value(self, chosen) -> float:
        """f of a set, computed from scratch."""
        for k in chosen:
            self.step(k, 1.0)
        out = self.current()
        for k in chosen:
            self.step(k, -1.0)
        return out


def _check(response, basis, gains, levels, probability, factor, max_segments, budget):
    a, b, g = (np.asarray(v, dtype=float) for v in (response, basis, gains))
    lv = np.asarray(levels, dtype=float)
    if a.ndim != 3 or b.ndim != 3 or b.shape[1:] != a.shape[1:]:
        raise ConfigError(
            f"response {a.shape}, basis {b.shape}: expected (D, L, T) and (K, L, T) arrays"
        )
    if g.shape != (a.shape[0], b.shape[0]):
        raise ConfigError(f"gains {g.shape}: expected (D, K) = {(a.shape[0], b.shape[0])}")
    if lv.shape != (a.shape[1],) or not np.all(np.isfinite(lv) & (lv > 0)):
        raise ConfigError(f"levels: expected {a.shape[1]} finite levels > 0 [m/s²]")
    if np.any(g < 0):
        raise ConfigError("gains: expected gains >= 0")
    Real(0.0, 1.0, lo_open=True, hi_open=True).check(probability, "probability")
    Real(0.0, 1.0).check(factor, "factor")
    Integer(1).check(max_segments, "max_segments")
    Integer(1).check(budget, "budget")


def greedy_segments(response, basis, gains, levels, probability, factor, max_segments):
    """The greedy choice: at each step grind the segment that lowers f most, while it lowers it
    (arguments as :func:`search_segments`). Returns (chosen, f, evaluations)."""
    _check(response, basis, gains, levels, probability, factor, max_segments, 1)
    problem = _Problem(response, basis, gains, levels, probability, factor)
    return _greedy(problem, max_segments)


def _greedy(problem: _Problem, max_segments: int, candidates=None):
    chosen: list[int] = []
    current = problem.current()
    k_all = problem.basis.shape[0]
    candidates = range(k_all) if candidates is None else [int(k) for k in candidates]
    while current > 1.0 and len(chosen) < min(max_segments, len(candidates)):
        trials = np.full(k_all, np.inf)
        for k in candidates:
            if k not in chosen:
                trials[k] = problem.with_segment(k)
        best = int(np.argmin(trials))
        if not trials[best] < current * (1.0 - RTOL):
            break
        chosen.append(best)
        problem.step(best, 1.0)
        current = float(trials[best])
    for k in chosen:
        problem.step(k, -1.0)
    return tuple(chosen), current, problem.evaluations


def _slack(problem: _Problem, order: np.ndarray, depth: int) -> np.ndarray:
    """E[i, r] (len(order) + 1, depth + 1, L, T): the sum of the r largest (1 − c) ĝ_k |a_k(t)|
    over the candidates order[i:] (module docstring)."""
    top = problem.cut * problem.gains.max(axis=0)[:, None, None] * np.abs(problem.basis)
    top = top[order]
    k_all = order.size
    out = np.zeros((k_all + 1, depth + 1, *problem.basis.shape[1:]))
    for i in range(k_all):
        tail = -np.sort(-top[i:], axis=0)  # largest first
        r = min(depth, k_all - i)
        out[i, 1 : r + 1] = np.cumsum(tail[:r], axis=0)
        out[i, r + 1 :] = out[i, r]
    return out


def search_segments(
    response,
    basis,
    gains,
    levels,
    probability: float,
    factor: float,
    max_segments: int,
    budget: int = 100_000,
) -> SearchResult:
    """The fewest segments to grind so that every point meets its level (module docstring).

    Parameters
    ----------
    response : array_like, shape (D, L, T)
        Each draw's track response a [m/s²] at the L points with a level, over T time steps.
    basis : array_like, shape (K, L, T)
        Each segment's basis response a_k [m/s²].
    gains : array_like, shape (D, K)
        Each draw's segment gains g_dk >= 0 [1].
    levels : array_like, shape (L,)
        Allowable peak |a| per point [m/s²], > 0.
    probability : float
        p in (0, 1): each point below its level with it.
    factor : float
        The grinding factor c in [0, 1].
    max_segments : int
        Largest set considered, >= 1.
    budget : int
        Most subsets (and bounds) the branch and bound evaluates after its start (the greedy
        choice and the K single segments), >= 1.

    Returns
    -------
    SearchResult
    """
    _check(response, basis, gains, levels, probability, factor, max_segments, budget)
    problem = _Problem(response, basis, gains, levels, probability, factor)
    size_of = np.abs(problem.basis).max(axis=(1, 2))
    active = np.flatnonzero(size_of > NULL * size_of.max()) if size_of.size else size_of
    k_all = active.size  # candidates
    depth = min(int(max_segments), k_all)
    greedy, g_value, _ = _greedy(problem, depth, active)
    best = [g_value, greedy]

    def improves(value, size):
        return better(value, size, best[0], len(best[1]))

    singles = np.array([problem.with_segment(int(k)) for k in active])
    order = active[np.argsort(singles, kind="stable")]
    for k, value in zip(active, singles, strict=True):
        if improves(value, 1):
            best[:] = [value, (int(k),)]
    slack = _slack(problem, order, depth)
    state = {"pruned": 0, "out": False}
    stop = problem.evaluations + int(budget)

    def visit(chosen: list[int], start: int, size: int) -> None:
        """Children of the node ``chosen`` (its last candidate position ``start - 1``)."""
        remaining = size - len(chosen)
        for i in range(start, k_all - remaining + 1):
            if problem.evaluations >= stop:
                state["out"] = True
                return
            k = int(order[i])
            if remaining == 1:  # a leaf: evaluated without touching the response
                value = problem.with_segment(k)
                if improves(value, size):
                    best[:] = [value, (*chosen, k)]
                continue
            problem.step(k, 1.0)
            chosen.append(k)
            low = problem.lower(slack[i + 1, remaining - 1])
            if improves(max(low, 0.0), size):
                visit(chosen, i + 1, size)
            else:
                state["pruned"] += 1
            chosen.pop()
            problem.step(k, -1.0)
            if state["out"]:
                return

    complete = min(1, depth)
    for size in range(2, depth + 1):
        if best[0] <= 1.0 and len(best[1]) < size:
            complete = depth  # the incumbent meets: no larger set can beat it
            break
        visit([], 0, size)
        if state["out"]:
            break
        complete = size
    if not state["out"]:
        complete = int(max_segments)  # sets with null segments add size and change nothing
    chosen = best[1]
    value = problem.value(chosen)  # from scratch: no round-off of the in-place updates
    return SearchResult(
        chosen=tuple(int(k) for k in chosen),
        value=value,
        meets=value <= 1.0,
        proven=not state["out"],
        evaluations=problem.evaluations,
        pruned=state["pruned"],
        greedy=tuple(int(k) for k in greedy),
        complete_size=complete,
        candidates=int(k_all),
    )


def brute_force_segments(response, basis, gains, levels, probability, factor, max_segments):
    """Every subset of at most ``max_segments`` evaluated (a reference for small cases):
    (chosen, f) with the smallest key of the module docstring."""
    import itertools

    _check(response, basis, gains, levels, probability, factor, max_segments, 1)
    problem = _Problem(response, basis, gains, levels, probability, factor)
    k_all = problem.basis.shape[0]
    best_value, best = problem.value(()), ()
    for size in range(1, min(max_segments, k_all) + 1):
        for chosen in itertools.combinations(range(k_all), size):
            value = problem.value(chosen)
            if better(value, size, best_value, len(best)):
                best_value, best = value, chosen
    return best, problem.value(best)
