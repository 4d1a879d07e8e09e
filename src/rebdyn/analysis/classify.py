"""Classification of a steady response: period-n, quasi-periodic or chaotic.

The rule (stated so results can be checked):

1. Take the Poincaré points ``P_k`` (displacements and velocities) once per
   forcing period, each coordinate divided by a scale of the motion (given,
   or the larger of the points' standard deviation and 1e-3 of their largest
   magnitude).
2. **period-n** for the smallest ``n <= n_max`` with every
   ``|P_{k+n} - P_k| <= tol`` in those units (and at least three repeats).
3. Otherwise compute the amplitude spectrum of the first coordinate and the
   fraction of its power that lies within ``±2`` bins of its strongest lines
   (30, or fewer so that the lines cover at most a fifth of the bins: a coarse
   spectrum must not pass by covering itself). **quasi-periodic** if that
   fraction is at least ``line_fraction`` (0.95), else **chaotic** (a
   broadband spectrum).

With the point's forcing frequencies given (``forcing``: ``fs`` with unbalance, the
``fb`` of each rolling bearing) and no common period among them
(:func:`rebdyn.analysis.forcing.common_period`), step 3 first asks whether the power
lies on the lattice of their combinations: **quasi-periodic** (forced, a torus) if at
least ``line_fraction`` of it is within ``±2`` bins of the lines
``m_1 f_1 + ... + m_k f_k`` with ``|m_1| + ... + |m_k| <= 8``
(:func:`rebdyn.analysis.forcing.lattice_fraction`; lower orders where those lines
would cover more than a fifth of the bins); otherwise the strongest-lines test above
decides, so a point is **chaotic** only when neither explains its spectrum. A forced
response on three incommensurate frequencies has more than 30 significant lines, which
the strongest-lines test alone called chaotic. ``rule`` names the test that decided:
``"section"`` (step 2), ``"forcing lattice"`` or ``"strongest lines"``
(docs/periodic.md, "Classification of a sweep point").
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .spectrum import amplitude_spectrum

__all__ = ["Classification", "classify_section", "classify_signal"]


@dataclass(frozen=True)
class Classification:
    """The class of a steady response (see the module's rule).

    Attributes
    ----------
    kind : str
        ``"period-n"``, ``"quasi-periodic"``, ``"chaotic"`` or ``"undetermined"``.
    period : int or None
        n of a period-n response.
    line_fraction : float or None
        Fraction of the spectral power in the strongest lines (step 3 of the rule).
    detail : str
        Why, in words.
    rule : str
        The test that decided: ``"section"``, ``"forcing lattice"``, ``"strongest
        lines"`` ("" undetermined).
    lattice_fraction : float or None
        Fraction of the power on the forcing lattice (None: not tested, the forcing
        has a common period or none given).
    """

    kind: str  # "period-n", "quasi-periodic", "chaotic", "undetermined"
    period: int | None
    line_fraction: float | None
    detail: str
    rule: str = ""
    lattice_fraction: float | None = None

    def __str__(self) -> str:
        return self.kind


def classify_section(
    points,
    n_max: int = 16,
    tol: float = 1e-3,
    scale=None,
    min_repeats: int = 3,
) -> Classification:
    """Period-n test on Poincaré points (k, d).

    Coordinates are divided by ``scale`` (per coordinate; default the larger
    of the points' standard deviation and 1e-3 of their largest magnitude), so
    ``tol`` is relative to the size of the motion; the test is
    ``max_k |P_{k+n} - P_k| <= tol`` in those units.
    """
    P = np.asarray(points, dtype=float)
    if P.ndim == 1:
        P = P[:, None]
    if len(P) < 2:
        return Classification("undetermined", None, None, "fewer than 2 Poincaré points")
    if scale is None:
        scale = np.maximum(P.std(axis=0), 1e-3 * np.max(np.abs(P), axis=0))
    scale = np.maximum(np.broadcast_to(np.asarray(scale, dtype=float), (P.shape[1],)), 1e-300)
    Q = P / scale
    for n in range(1, n_max + 1):
        if len(Q) < n * min_repeats + 1:
            break
        d = np.sqrt(np.sum((Q[n:] - Q[:-n]) ** 2, axis=1))
        if np.all(d <= tol):
            return Classification(f"period-{n}", n, None, f"P(k+{n}) = P(k) within {tol:g}",
                                  "section")
    return Classification("undetermined", None, None, f"not periodic up to n = {n_max}")


def classify_signal(
    section_points,
    x,
    dt: float,
    n_max: int = 16,
    tol: float = 1e-3,
    line_fraction: float = 0.95,
    lines: int = 30,
    scale=None,
    forcing=None,
) -> Classification:
    """Full rule: period-n from the section, else quasi-periodic or chaotic from
    the line content of the spectrum of ``x`` (uniform samples, step ``dt``);
    ``forcing``: the forcing frequencies (Hz) for the lattice test (module doc)."""
    from .forcing import common_period, distinct_frequencies, lattice_fraction

    c = classify_section(section_points, n_max=n_max, tol=tol, scale=scale)
    if c.kind != "undetermined":
        return c
    f, A = amplitude_spectrum(x, dt, window="hann")
    power = A[1:] ** 2
    if power.sum() == 0:
        return Classification("period-1", 1, 1.0, "constant signal", "section")
    lat = None
    forced = distinct_frequencies(forcing or ())
    if len(forced) > 1 and common_period(forced) is None:
        lat, order = lattice_fraction(f[1:], power, forced)
        if lat is not None and lat >= line_fraction:
            return Classification("quasi-periodic", None, None,
                                  f"{lat:.3f} of the power on the lattice of "
                                  f"{len(forced)} forcing frequencies (order <= {order})",
                                  "forcing lattice", lat)
    lines = max(1, min(lines, power.size // 25))
    order = np.argsort(power)[::-1]
    mask = np.zeros(power.size, dtype=bool)
    taken = 0
    for i in order:
        if mask[i]:
            continue
        # a line: local maximum of the spectrum
        lo, hi = max(i - 2, 0), min(i + 3, power.size)
        mask[lo:hi] = True
        taken += 1
        if taken >= lines:
            break
    frac = float(power[mask].sum() / power.sum())
    kind = "quasi-periodic" if frac >= line_fraction else "chaotic"
    more = "" if lat is None else f"; {lat:.3f} on the forcing lattice"
    return Classification(kind, None, frac, f"{frac:.3f} of the power in {lines} lines{more}",
                          "strongest lines", lat)
