"""Linearised steady unbalance response, critical speeds from it and API 684 margins
(``docs/supports.md``, "Unbalance response").

About the static equilibrium the linearised model (Eq. S5 for a rigid rotor, Eq. F5 for a
flexible one) under the unbalance's synchronous forcing ``Re(F(w) e^{i w t})`` has the steady
solution ``Re(Q e^{i w t})`` with::

    (K - w^2 M + i w (C + G(w))) Q = F(w)

``G(w)`` is the gyroscopic matrix at shaft speed ``w`` (the flexible model's ``w G``). At a
station (a support, the centre of mass, a disk or a named node) ``x = Re(X e^{i w t})``,
``y = Re(Y e^{i w t})``: amplitude ``|X|``, phase ``arg X`` (``x = |X| cos(w t + phase)``,
``w t`` the shaft angle; the lag is ``-phase``). The orbit is the sum of a forward circle of
radius ``r+ = |X + i Y| / 2`` and a backward one ``r- = |X - i Y| / 2``: semi-axes
``r+ + r-`` (major) and ``|r+ - r-|`` (minor), whirl ``forward`` when ``r+ > r-``,
``backward`` when ``r- > r+``, ``planar`` when the minor axis is below 1e-9 of the major.

Peaks of the major semi-axis over the speeds are the critical speeds it shows; the
amplification factor is the half-power one, ``AF = Nc / (N2 - N1)`` with ``N1 < Nc < N2``
where the amplitude falls to ``peak / sqrt 2`` (linear interpolation between speeds), as
API 684 (SP6.8.2.1) defines it. :func:`required_margin` and :func:`verdict` hold API 684's
separation-margin rule (SP6.8.2.10, API 617 6.8.2.5; as ROSS's ``ross/report.py``):
no margin for ``AF < 2.5``; else, for a critical speed below the operating range,
``min(16, 17 (1 - 1 / (AF - 1.5)))`` % of the minimum operating speed, above it,
``min(26, 10 + 17 (1 - 1 / (AF - 1.5)))`` % of the maximum.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ..errors import InputError
from .modes import log_decrement

__all__ = ["ResponseModel", "Response", "rigid_model", "flexible_model", "steady_response",
           "ellipse", "peaks", "required_margin", "verdict", "log_decrement"]

#: the minor over the major semi-axis below which an orbit is a straight line
PLANAR = 1e-9


@dataclass(frozen=True, eq=False)
class ResponseModel:
    """What :func:`steady_response` solves: ``dynamic(w)`` the matrix ``K - w^2 M + i w (C +
    G(w))``, ``forcing(w)`` the complex forcing ``F(w)``, ``stations`` name -> (2, n) rows
    giving ``(X, Y)`` from ``Q``."""

    dynamic: object
    forcing: object
    stations: dict
    kind: str

    def has_unbalance(self) -> bool:
        return bool(np.any(self.forcing(1.0) != 0))


def rigid_model(lin, forcing=None, negative_stiffness: float = 0.0) -> ResponseModel:
    """The model of a rigid rotor on supports (:func:`rebdyn.analysis.modes.linearise`).
    ``forcing(w)``: the forcing (5,) on the rotor DOFs at the centre of mass (default: the
    system's unbalance planes, :meth:`rebdyn.supports.UnbalancePlane.forcing`);
    ``negative_stiffness``: a mass ``m`` whose ``-m w^2`` joins the translational stiffness
    (the single-bearing ``paper`` unbalance's dynamic eccentricity, ``docs/dynamics.md``).
    Stations: each support's shaft (absolute, at its ``z``), its housing (``NAME/housing``)
    and the centre of mass (``com``)."""
    from ..supports import location_matrix

    layout = lin.layout
    P = layout.P
    if forcing is None:
        planes = lin.system.unbalance

        def forcing(w):
            return sum((p.forcing(w) for p in planes), np.zeros(5, dtype=complex))

    N = np.zeros((layout.n, layout.n))
    for i, d in enumerate(layout.rotor_index):
        if d in (0, 1):
            N[i, i] = float(negative_stiffness)

    def dynamic(w):
        return (lin.stiffness - w * w * (lin.mass + N)
                + 1j * w * (lin.damping + lin.gyroscopic(w)))

    stations = {}
    for s, off in zip(lin.system.supports, layout.housing_offset, strict=True):
        stations[s.name] = (location_matrix(s.z) @ P)[:2]
        if off >= 0:
            R = np.zeros((2, layout.n))
            R[0, off] = R[1, off + 1] = 1.0
            stations[f"{s.name}/housing"] = R
    stations["com"] = P[:2]
    return ResponseModel(dynamic, lambda w: P.T @ forcing(w), stations, "rigid")


def flexible_model(flin) -> ResponseModel:
    """The reduced model of a flexible rotor (:func:`rebdyn.flexible.modes.linearise`), the
    forcing of :meth:`rebdyn.flexible.system.FlexibleSystem.unbalance_response`. Stations:
    every named node (supports, disks, probes) and the centre of mass (``com``: the rigid
    translation of the shaft's mass-weighted motion)."""
    system = flin.system
    K = system.tangent(flin.kbar)
    M, C, G = system.M, system.C, system.G

    def dynamic(w):
        return K - w * w * M + 1j * w * (C + w * G)

    def forcing(w):
        F = np.zeros(M.shape[0], dtype=complex)
        for u in system.unbalance:
            a = u.amount * w * w * np.exp(1j * u.angle)
            B = system.node_rows(u.node)
            F += B[0] * a + B[1] * (-1j * a)
        return F

    stations = {name: system.node_rows(node) for name, node in system.probes.items()}
    rotor = system.rotor
    R = rotor.rigid_modes(rotor.centre_of_mass)
    Mr = rotor.M
    A = np.linalg.solve(R.T @ Mr @ R, R.T @ Mr)  # rigid coordinates from the rotor DOFs
    stations["com"] = A[:2] @ system.T
    return ResponseModel(dynamic, forcing, stations, "flexible")


def ellipse(X, Y):
    """``(major, minor, whirl)`` of the orbit ``(Re X e^{i t}, Re Y e^{i t})`` (module doc);
    arrays broadcast, ``whirl`` an array of ``forward`` / ``backward`` / ``planar``."""
    X, Y = np.asarray(X, dtype=complex), np.asarray(Y, dtype=complex)
    rp, rm = 0.5 * np.abs(X + 1j * Y), 0.5 * np.abs(X - 1j * Y)
    major, minor = rp + rm, np.abs(rp - rm)
    whirl = np.where(minor <= PLANAR * np.maximum(major, 1e-300), "planar",
                     np.where(rp > rm, "forward", "backward"))
    return major, minor, whirl


@dataclass(frozen=True)
class Response:
    """The steady response at ``speeds`` (rad/s): ``X[station]`` (speeds, 2) complex x, y
    amplitudes, m."""

    speeds: np.ndarray
    X: dict

    def orbit(self, station: str):
        """``(major, minor, whirl)`` over the speeds (:func:`ellipse`)."""
        Z = self.X[station]
        return ellipse(Z[:, 0], Z[:, 1])

    def to_dict(self) -> dict:
        out = {}
        for name, Z in self.X.items():
            major, minor, whirl = self.orbit(name)
            out[name] = {
                "x": {"amplitude": np.abs(Z[:, 0]).tolist(),
                      "phase": np.degrees(np.angle(Z[:, 0])).tolist()},
                "y": {"amplitude": np.abs(Z[:, 1]).tolist(),
                      "phase": np.degrees(np.angle(Z[:, 1])).tolist()},
                "major": major.tolist(), "minor": minor.tolist(), "whirl": whirl.tolist()}
        return out


def steady_response(model: ResponseModel, speeds, stations=None) -> Response:
    """Solve the model at each speed (rad/s) and keep ``stations`` (names; default all)."""
    names = list(model.stations) if stations is None else list(stations)
    unknown = [n for n in names if n not in model.stations]
    if unknown:
        raise InputError(f"--stations {','.join(unknown)!r} is unknown: the stations of this "
                         f"case are {', '.join(model.stations)}")
    w = np.asarray(speeds, dtype=float).ravel()
    rows = np.array([model.stations[n] for n in names])  # (k, 2, n)
    out = np.empty((len(w), len(names), 2), dtype=complex)
    for i, s in enumerate(w):
        Q = np.linalg.solve(model.dynamic(s), model.forcing(s))
        out[i] = rows @ Q
    return Response(w, {n: out[:, j] for j, n in enumerate(names)})


def _crossing(w, a, i, level, step):
    """The speed where ``a`` falls to ``level`` walking from ``i`` by ``step`` (+1 / -1),
    by linear interpolation; None if it does not before the end of the range or before the
    amplitude rises again (another peak)."""
    j = i
    while 0 <= j + step < len(a):
        k = j + step
        if a[k] < level:
            return float(w[j] + (level - a[j]) * (w[k] - w[j]) / (a[k] - a[j]))
        if a[k] > a[j]:
            return None
        j = k
    return None


def peaks(speeds, amplitude) -> list[dict]:
    """The interior local maxima of ``amplitude`` over ``speeds`` (rad/s): ``{"speed",
    "amplitude", "n1", "n2", "af"}``, the peak speed refined by the parabola through its
    three points, ``n1``, ``n2`` the half-power speeds (None where the range does not reach
    them: ``af`` None too)."""
    w = np.asarray(speeds, dtype=float)
    a = np.asarray(amplitude, dtype=float)
    out = []
    for i in range(1, len(a) - 1):
        if not (a[i] > a[i - 1] and a[i] >= a[i + 1]):
            continue
        x0, x1, x2 = w[i - 1:i + 2]
        y0, y1, y2 = a[i - 1:i + 2]
        den = (x0 - x1) * (x0 - x2) * (x1 - x2)
        A = (x2 * (y1 - y0) + x1 * (y0 - y2) + x0 * (y2 - y1)) / den
        B = (x2 * x2 * (y0 - y1) + x1 * x1 * (y2 - y0) + x0 * x0 * (y1 - y2)) / den
        c = float(-B / (2 * A)) if A < 0 else float(x1)
        c = min(max(c, x0), x2)
        level = a[i] / math.sqrt(2.0)
        n1, n2 = _crossing(w, a, i, level, -1), _crossing(w, a, i, level, +1)
        af = c / (n2 - n1) if n1 is not None and n2 is not None else None
        out.append({"speed": c, "amplitude": float(a[i]), "n1": n1, "n2": n2, "af": af})
    return out


#: API 684's amplification factor below which a critical speed needs no separation margin
AF_CRITICALLY_DAMPED = 2.5


def required_margin(af: float, position: str) -> float:
    """API 684's required separation margin, %, of a critical speed of amplification factor
    ``af`` below (``position="below"``) or above (``"above"``) the operating range
    (module doc): 0 for ``af < 2.5``."""
    if af < AF_CRITICALLY_DAMPED:
        return 0.0
    base = 17.0 * (1.0 - 1.0 / (af - 1.5))
    if position == "below":
        return min(16.0, base)
    if position == "above":
        return min(26.0, 10.0 + base)
    raise InputError(f"position = {position!r} is unknown: use 'below' or 'above'")


def verdict(peak: dict, operating: tuple[float, float] | None) -> dict:
    """The API 684 check of one peak against the operating range ``(min, max)`` (rad/s):
    ``{"position", "margin", "required", "verdict"}`` with margins in % (the actual one of the
    minimum operating speed below the range, of the maximum above it); ``verdict`` ``pass``,
    ``fail`` or ``undetermined`` (no half-power points in the speed range)."""
    af = peak["af"]
    if operating is None:
        return {"position": None, "margin": None, "required": None, "verdict": None}
    lo, hi = operating
    nc = peak["speed"]
    if nc < lo:
        position, margin = "below", 100.0 * (lo - nc) / lo
    elif nc > hi:
        position, margin = "above", 100.0 * (nc - hi) / hi
    else:
        position, margin = "inside", -100.0 * min(nc - lo, hi - nc) / hi
    if af is None:
        return {"position": position, "margin": margin, "required": None,
                "verdict": "undetermined"}
    if af < AF_CRITICALLY_DAMPED:
        return {"position": position, "margin": margin, "required": 0.0, "verdict": "pass"}
    if position == "inside":
        return {"position": position, "margin": margin, "required": None, "verdict": "fail"}
    req = required_margin(af, position)
    return {"position": position, "margin": margin, "required": req,
            "verdict": "pass" if margin >= req else "fail"}
