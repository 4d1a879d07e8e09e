"""Derived static results: mean and alternating stiffness, cycle averages,
load–deflection curves and the Stribeck number."""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from . import kernels as kn
from .model import BearingModel
from .quasi_static import no_load_deflection, static_equilibrium

__all__ = [
    "StaticResult",
    "LoadLine",
    "mean_stiffness",
    "load_line_stiffness",
    "unloading_deflection",
    "static_analysis",
    "cycle_average",
    "load_deflection_curve",
    "stribeck_number",
]


def mean_stiffness(W, u, u0) -> np.ndarray:
    """Mean (secant) stiffness, Eq. 7: k_d = W_d / (u_d - u0_d).

    Active only where the deflection exceeds the no-load deflection in that
    direction (``|u_d| > u0_d``, u0 given as magnitudes on the side of u_d);
    elsewhere 0. Returns the diagonal (5,).
    """
    W = np.asarray(W, dtype=float)
    u = np.asarray(u, dtype=float)
    u0 = np.asarray(u0, dtype=float)
    k = np.zeros(5)
    for d in range(5):
        if np.isfinite(u0[d]) and abs(u[d]) > u0[d] and W[d] != 0.0:
            k[d] = W[d] / (u[d] - math.copysign(u0[d], u[d]))
    return k


def _first_contact(model: BearingModel, e, phi) -> float:
    return float(kn.first_contact(model.kind, model.ipar, model.fpar,
                                  np.ascontiguousarray(e, dtype=np.float64), float(phi),
                                  model.elements))


def unloading_deflection(model: BearingModel, e, phi: float = 0.0) -> float:
    """Preloaded bearing: the displacement ``t`` along the unit direction ``e``
    (5,) at which the first element leaves contact, m (rad for a tilt).

    Under preload (negative clearance) every element is loaded at ``u = 0``;
    moving the shaft by ``t e`` unloads the elements on the far side one by
    one, and up to the first of them the stiffness is nearly constant. Found
    by bisection on the number of loaded elements to adjacent doubles. NaN
    when not every element is loaded at ``u = 0`` (a bearing with clearance),
    ``inf`` when none leaves contact by 1 m.
    """
    e = np.asarray(e, dtype=float)
    Z = model.elements
    if model.loaded_elements(np.zeros(5), phi) < Z:
        return math.nan

    def all_loaded(t):
        return model.loaded_elements(t * e, phi) == Z

    lo, hi = 0.0, 1e-9
    while all_loaded(hi):
        lo, hi = hi, 2.0 * hi
        if hi > 1.0:
            return math.inf
    for _ in range(200):
        mid = 0.5 * (lo + hi)
        if mid in (lo, hi):
            break
        if all_loaded(mid):
            lo = mid
        else:
            hi = mid
    return hi


@dataclass(frozen=True)
class LoadLine:
    """The secant (mean) stiffness along the load line, Eq. 7 generalised.

    For the force part ``F = (Wx, Wy, Wz)`` of the load, with ``e = F / |F|``:
    ``deflection = u . e`` (the displacement projected on the load line),
    ``no_load_deflection`` the displacement along ``e`` at which the first
    element touches (Eq. 8 along ``e``; 0 under preload) and
    ``stiffness = |F| / (deflection - no_load_deflection)``. The same for the
    moment part ``M = (Mx, My)`` and the tilt ``(thx, thy)``; under a force
    and a moment together the moment's secant runs from the tilt under the
    force alone (``no_load_tilt`` is then that tilt). NaN where that part of
    the load is zero; ``unloading`` (preload only) is the displacement
    along ``e`` at which the first element leaves contact.
    """

    force: float
    direction: np.ndarray
    deflection: float
    no_load_deflection: float
    stiffness: float
    unloading: float
    moment: float
    tilt_direction: np.ndarray
    tilt: float
    no_load_tilt: float
    tilt_stiffness: float

    def to_dict(self) -> dict:
        def f(x):
            x = float(x)
            return x if math.isfinite(x) else None

        return {
            "force": f(self.force),
            "direction": [float(x) for x in self.direction],
            "deflection": f(self.deflection),
            "no_load_deflection": f(self.no_load_deflection),
            "stiffness": f(self.stiffness),
            "unloading_deflection": f(self.unloading),
            "moment": f(self.moment),
            "tilt_direction": [float(x) for x in self.tilt_direction],
            "tilt": f(self.tilt),
            "no_load_tilt": f(self.no_load_tilt),
            "tilt_stiffness": f(self.tilt_stiffness),
        }


def _line_part(model, W, u, phi, sl):
    nan = math.nan
    e = np.zeros(5)
    part = np.asarray(W, dtype=float)[sl]
    size = float(np.linalg.norm(part))
    if size == 0.0:
        return size, e[sl].copy(), nan, nan, nan, e
    e[sl] = part / size
    s = float(np.asarray(u, dtype=float) @ e)
    s0 = _first_contact(model, e, phi)
    k = size / (s - s0) if math.isfinite(s0) and s > s0 else nan
    return size, e[sl].copy(), s, s0, k, e


def load_line_stiffness(model: BearingModel, W, u, phi: float = 0.0) -> LoadLine:
    """Secant stiffness along the load line at the equilibrium ``u`` under ``W``
    (see :class:`LoadLine`). For a load along an axis it equals Eq. 7's
    ``k_d = W_d / (u_d - u0_d)``; for a load off the axes it is the same
    quantity along the load, where the per-axis ratios mean nothing."""
    F, e, s, s0, k, e5 = _line_part(model, W, u, phi, slice(0, 3))
    un = unloading_deflection(model, e5, phi) if F > 0 else math.nan
    M, et, t, t0, kt, e5t = _line_part(model, W, u, phi, slice(3, 5))
    if F > 0 and M > 0:
        # the force has closed the clearance already: the secant of the moment
        # runs from the tilt under the force alone, not from the no-load tilt
        Wf = np.array(W, dtype=float)
        Wf[3:] = 0.0
        t0 = float(static_equilibrium(model, Wf, phi) @ e5t)
        kt = M / (t - t0) if t > t0 else math.nan
    return LoadLine(F, e, s, s0, k, un, M, et, t, t0, kt)


def stribeck_number(model: BearingModel, W, u, phi) -> float:
    """Stribeck number ``Z Qmax / Fr`` (Fr the radial load magnitude)."""
    Fr = math.hypot(W[0], W[1])
    if Fr == 0.0:
        return math.nan
    return model.elements * float(np.max(model.element_loads(u, phi))) / Fr


@dataclass(frozen=True)
class StaticResult:
    """Quasi-static results at one load and cage angle (SI).

    ``mean_stiffness`` is Eq. 7 per axis, ``W_d / (u_d - u0_d)``: meaningful
    for a load along one axis, NaN for the force (moment) axes when the force
    (moment) has more than one component; ``load_line`` holds the secant
    stiffness along the load line, valid for any load direction.
    """

    load: np.ndarray
    cage_angle: float
    displacement: np.ndarray
    no_load_deflection: np.ndarray
    mean_stiffness: np.ndarray
    alternating_stiffness: np.ndarray
    element_loads: np.ndarray
    outer_element_loads: np.ndarray
    loaded_elements: int
    stribeck_number: float
    load_line: LoadLine | None = None

    def to_dict(self) -> dict:
        def clean(a):
            a = np.asarray(a, dtype=float)
            return [None if not np.isfinite(x) else float(x) for x in a.ravel()] if a.ndim == 1 \
                else [[float(x) for x in row] for row in a]

        return {
            "load": clean(self.load),
            "cage_angle": float(self.cage_angle),
            "displacement": clean(self.displacement),
            "no_load_deflection": clean(self.no_load_deflection),
            "mean_stiffness": clean(self.mean_stiffness),
            "alternating_stiffness": clean(self.alternating_stiffness),
            "element_loads": clean(self.element_loads),
            "outer_element_loads": clean(self.outer_element_loads),
            "loaded_elements": int(self.loaded_elements),
            "stribeck_number": None if not np.isfinite(self.stribeck_number)
            else float(self.stribeck_number),
            "load_line": None if self.load_line is None else self.load_line.to_dict(),
        }


def static_analysis(model: BearingModel, W, phi: float = 0.0) -> StaticResult:
    """All quasi-static results at load W and cage angle phi."""
    W = np.asarray(W, dtype=float)
    u = static_equilibrium(model, W, phi)
    sign = np.where(u < 0, -1.0, 1.0)
    sign = np.where(u == 0, np.where(W < 0, -1.0, 1.0), sign)
    u0 = no_load_deflection(model, phi, sign)
    _, K = model.reaction_and_jacobian(u, phi)
    k_axes = mean_stiffness(W, u, u0)
    # Eq. 7 per axis has a meaning only for a load along that axis: where the
    # force (or the moment) has more than one component, those entries are NaN
    # and the load-line values replace them
    for sl in (slice(0, 3), slice(3, 5)):
        if np.count_nonzero(W[sl]) > 1:
            k_axes[sl] = np.nan
    if np.any(W[:3]) and np.any(W[3:]):
        k_axes[3:] = np.nan  # the tilt's no-load reference is not the centre then
    return StaticResult(
        load=W,
        cage_angle=float(phi),
        displacement=u,
        no_load_deflection=u0,
        mean_stiffness=k_axes,
        alternating_stiffness=K,
        element_loads=model.element_loads(u, phi),
        outer_element_loads=model.outer_element_loads(u, phi),
        loaded_elements=model.loaded_elements(u, phi),
        stribeck_number=stribeck_number(model, W, u, phi),
        load_line=load_line_stiffness(model, W, u, phi),
    )


@dataclass(frozen=True)
class CycleAverage:
    """Averages over one roller-pass cycle at a fixed load."""

    cage_angles: np.ndarray
    displacement: np.ndarray  # (n, 5) equilibrium path u_e(phi)
    alternating_stiffness: np.ndarray  # (n, 5, 5)
    mean_stiffness: np.ndarray  # (n, 5)

    @property
    def mean_alternating(self) -> np.ndarray:
        return self.alternating_stiffness.mean(axis=0)

    @property
    def mean_mean_stiffness(self) -> np.ndarray:
        return self.mean_stiffness.mean(axis=0)


def cycle_average(model: BearingModel, W, phi0: float = 0.0, points: int = 64) -> CycleAverage:
    """Equilibrium, alternating and mean stiffness at ``points`` cage angles
    spread evenly over one roller-pass cycle ``[phi0, phi0 + 2 pi / Z)``; the
    averages are plain means over those angles (exact for trigonometric
    content below ``points / 2`` harmonics of the cycle)."""
    phis = phi0 + model.cage_period * np.arange(points) / points
    us = np.zeros((points, 5))
    Ks = np.zeros((points, 5, 5))
    ks = np.zeros((points, 5))
    u = None
    for i, phi in enumerate(phis):
        # each angle starts Newton from the previous angle's equilibrium
        u = static_equilibrium(model, W, phi, u_start=u)
        sign = np.where(u < 0, -1.0, 1.0)
        us[i] = u
        Ks[i] = model.jacobian(u, phi)
        ks[i] = mean_stiffness(W, u, no_load_deflection(model, phi, sign))
    return CycleAverage(phis, us, Ks, ks)


def load_deflection_curve(model: BearingModel, direction: int, loads, cage_angles) -> np.ndarray:
    """Equilibrium deflection in one direction under a load in that direction
    alone, for each cage angle and load (the paper's Fig. 3).

    Returns an array (len(cage_angles), len(loads)) in m (rad for tilts).
    At zero load the value is the no-load deflection u0 (Eq. 8), the point
    where the curve leaves the deflection axis.
    """
    loads = np.asarray(loads, dtype=float)
    out = np.zeros((len(cage_angles), len(loads)))
    for i, phi in enumerate(cage_angles):
        u = None
        for k, f in enumerate(loads):
            if f == 0.0:
                out[i, k] = no_load_deflection(model, phi)[direction]
                continue
            W = np.zeros(5)
            W[direction] = f
            u = static_equilibrium(model, W, phi, u_start=u)
            out[i, k] = u[direction]
    return out
