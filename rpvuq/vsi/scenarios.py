"""Wheel–rail contact scenarios of the RPV+shuttle on the launcher: which wheels carry load, how.

The source study could not tell which of the 12 shuttle wheels actually carry load during the
launch, so it ran several contact scenarios and took the peak response as the maximum over them.
A :class:`ContactScenario` names a set of carrying wheels and whether their contacts are
bilateral (linear springs that also pull: a wheel pair with enough installation preload) or
unilateral (compression only, with lift-off and re-contact); the up-stop wheels among them can
be given their own law (below):

======================  ==========================================================  ==========
name                    carrying wheels                                              contact
======================  ==========================================================  ==========
``running_only``        the 4 running wheels on the top rails                        bilateral
``running_and_upstop``  running + up-stop wheels (top and bottom rails, 8)           bilateral
``all_wheels``          all 12 (top, bottom, side)                                   bilateral
``unilateral``          all 12, compression only (lift-off and re-contact)           unilateral
user list               the wheels named (e.g. ``["port_top_front", ...]``)          bilateral
======================  ==========================================================  ==========

(The contact column holds for the running and guide wheels; the up-stop wheels follow an
:class:`UpstopLaw` where one is given, which the launch study always gives for spring contact.)

In ``running_only`` the vehicle has no lateral (y) or yaw support; those rigid-body modes are
neither loaded by the vertical contacts nor seen by the z sensors, and are kept as ω = 0 modes.

Up-stops. An up-stop wheel (bottom rail) is a roller under the rail head: it can only push, and
it is mounted either with a clearance ``c`` (it touches only once the shuttle has lifted ``c``
off the geometry in which every wheel just touches its rail) or spring-loaded with a preload
``P`` (pressed against the rail with ``P`` there). An :class:`UpstopLaw` gives the scenario's
up-stop wheels the compression-only law

    f = max(0, P + k_u (δ − c)),        δ = n (r − u)  (the closure, :mod:`.launch_coupling`),

whatever the scenario says of its other wheels (so ``running_and_upstop`` becomes running wheels
on bilateral springs and up-stops that catch a lift-off). Without one (``upstop=None``) the
up-stop wheels follow the scenario: bilateral springs, or compression-only at zero clearance
in ``unilateral``. A preloaded up-stop that never opens is linear: it gives the bilateral
response plus the static response to its preload.
"""

import math
from dataclasses import dataclass

from rpvuq.constants import SCENARIOS, UPSTOP_CLEARANCE_RANGE, UPSTOP_PRELOAD_RANGE
from rpvuq.errors import ConfigError
from rpvuq.models.body import WHEELS

__all__ = ["SCENARIOS", "ContactScenario", "UpstopLaw", "is_upstop", "scenario", "upstop_law"]


@dataclass(frozen=True)
class ContactScenario:
    """Which wheels carry load and whether their contact is compression-only.

    Attributes
    ----------
    name : str
        Scenario name (one of :data:`SCENARIOS`, or ``"custom"`` for a user list).
    wheels : tuple of str
        Carrying wheels, in :data:`rpvuq.models.body.WHEELS` order.
    unilateral : bool
        Compression-only contacts (lift-off allowed).
    """

    name: str
    wheels: tuple[str, ...]
    unilateral: bool = False


def scenario(spec) -> ContactScenario:
    """The :class:`ContactScenario` of a name or of a list of wheel names.

    Parameters
    ----------
    spec : str or sequence of str or ContactScenario
        A name of :data:`SCENARIOS`, or the carrying wheels (bilateral), non-empty, no repeats.

    Raises
    ------
    ConfigError
        Unknown name or wheel, empty or repeated list.
    """
    if isinstance(spec, ContactScenario):
        return spec
    if isinstance(spec, str):
        if spec == "running_only":
            return ContactScenario(spec, tuple(w for w in WHEELS if "_top_" in w))
        if spec == "running_and_upstop":
            return ContactScenario(spec, tuple(w for w in WHEELS if "_side_" not in w))
        if spec == "all_wheels":
            return ContactScenario(spec, WHEELS)
        if spec == "unilateral":
            return ContactScenario(spec, WHEELS, unilateral=True)
        raise ConfigError(
            f"scenario = {spec!r} is not accepted: expected one of {', '.join(SCENARIOS)} or a "
            "list of wheel names"
        )
    try:
        names = [str(w) for w in spec]
    except TypeError:
        raise ConfigError(
            f"scenario = {spec!r}: expected a scenario name or a list of wheel names"
        ) from None
    if not names:
        raise ConfigError("scenario = []: expected at least one wheel name")
    bad = [w for w in names if w not in WHEELS]
    if bad:
        raise ConfigError(f"scenario wheels {bad} are not accepted; accepted: {WHEELS}")
    if len(set(names)) != len(names):
        raise ConfigError(f"scenario = {names}: a wheel is named twice")
    return ContactScenario("custom", tuple(w for w in WHEELS if w in names))


def is_upstop(wheel: str) -> bool:
    """Whether ``wheel`` is an up-stop wheel (it runs on a bottom rail)."""
    return "_bottom_" in wheel


@dataclass(frozen=True)
class UpstopLaw:
    """The contact law of the up-stop wheels (module docstring); build it with :func:`upstop_law`.

    Attributes
    ----------
    clearance : float
        ``c`` [m], in :data:`rpvuq.constants.UPSTOP_CLEARANCE_RANGE`.
    preload : float
        ``P`` [N], in :data:`rpvuq.constants.UPSTOP_PRELOAD_RANGE` (not with a clearance).
    stiffness : float or None
        ``k_u`` [N/m], > 0; None: the contact stiffness of the other wheels.
    """

    clearance: float = 0.0
    preload: float = 0.0
    stiffness: float | None = None

    def offset(self, stiffness: float) -> float:
        """The force at zero closure, ``P − k_u c`` [N]: ``f = max(0, offset + k_u δ)``."""
        return self.preload - stiffness * self.clearance


def upstop_law(clearance=0.0, preload=0.0, stiffness=None) -> UpstopLaw:
    """A checked :class:`UpstopLaw`.

    Parameters
    ----------
    clearance : float
        [m], in [0, 0.01].
    preload : float
        [N], in [0, 1e5]; a spring-loaded up-stop has no clearance (both > 0 is refused).
    stiffness : float, optional
        [N/m], in (0, 1e12]; default None (the contact stiffness).

    Raises
    ------
    ConfigError
        A value out of range, or a clearance together with a preload.
    """
    c, p = _number(clearance, "clearance"), _number(preload, "preload")
    lo, hi = UPSTOP_CLEARANCE_RANGE
    if not lo <= c <= hi:
        raise ConfigError(
            f"upstop clearance = {clearance!r} is not accepted: expected a number in "
            f"[{lo:g}, {hi:g}] [m]"
        )
    lo, hi = UPSTOP_PRELOAD_RANGE
    if not lo <= p <= hi:
        raise ConfigError(
            f"upstop preload = {preload!r} is not accepted: expected a number in "
            f"[{lo:g}, {hi:g}] [N]"
        )
    if c > 0.0 and p > 0.0:
        raise ConfigError(
            f"upstop clearance = {clearance!r} with upstop preload = {preload!r} is not "
            "accepted: a spring-loaded up-stop is pressed against its rail (clearance 0), a "
            "rigid one has a clearance and no preload; expected one of them 0"
        )
    k = None
    if stiffness is not None:
        k = _number(stiffness, "stiffness")
        if not 0.0 < k <= 1e12:
            raise ConfigError(
                f"upstop stiffness = {stiffness!r} is not accepted: expected a number in "
                "(0, 1e12] [N/m]"
            )
    return UpstopLaw(c, p, k)


def _number(value, name) -> float:
    try:
        out = float(value)
    except (TypeError, ValueError):
        raise ConfigError(f"upstop {name} = {value!r}: expected a number") from None
    if isinstance(value, bool) or not math.isfinite(out):
        raise ConfigError(f"upstop {name} = {value!r}: expected a finite number")
    return out
