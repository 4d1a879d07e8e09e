"""Standard periodic fields for the known-answer tests (see docs/periodic.md).

- damped linear oscillator ``x'' + 2 zeta w x' + w^2 x = F cos(W t)``, p = [zeta, w, F, W];
- Mathieu equation in the canonical form ``x'' + (a - 2 q cos 2t) x = 0`` (period pi),
  p = [a, q] (Abramowitz & Stegun, *Handbook*, 1964, Ch. 20);
- forced Duffing oscillator ``x'' + c x' + k x + alpha x^3 = F cos(W t)``,
  p = [c, k, alpha, F, W];
- the driven damped pendulum (below);
- the Lorenz system (autonomous, no period: a :class:`~.lyapunov.VectorField` with its
  RK4 step), p = [sigma, rho, beta].
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

from .field import Field
from .lyapunov import VectorField

__all__ = ["linear_oscillator", "mathieu", "duffing", "pendulum", "lorenz"]


@njit(cache=True)
def _lin_f(t, x, p, dx):
    dx[0] = x[1]
    dx[1] = p[2] * math.cos(p[3] * t) - 2.0 * p[0] * p[1] * x[1] - p[1] * p[1] * x[0]


@njit(cache=True)
def _lin_j(t, x, p, J):
    J[0, 0] = 0.0
    J[0, 1] = 1.0
    J[1, 0] = -p[1] * p[1]
    J[1, 1] = -2.0 * p[0] * p[1]


@njit(cache=True)
def _mat_f(t, x, p, dx):
    dx[0] = x[1]
    dx[1] = -(p[0] - 2.0 * p[1] * math.cos(2.0 * t)) * x[0]


@njit(cache=True)
def _mat_j(t, x, p, J):
    J[0, 0] = 0.0
    J[0, 1] = 1.0
    J[1, 0] = -(p[0] - 2.0 * p[1] * math.cos(2.0 * t))
    J[1, 1] = 0.0


@njit(cache=True)
def _duf_f(t, x, p, dx):
    dx[0] = x[1]
    dx[1] = p[3] * math.cos(p[4] * t) - p[0] * x[1] - p[1] * x[0] - p[2] * x[0] ** 3


@njit(cache=True)
def _duf_j(t, x, p, J):
    J[0, 0] = 0.0
    J[0, 1] = 1.0
    J[1, 0] = -p[1] - 3.0 * p[2] * x[0] * x[0]
    J[1, 1] = -p[0]


def linear_oscillator(zeta, w, F, W, steps=400):
    """The damped linear oscillator, forcing period 2 pi / W."""
    return Field(_lin_f, _lin_j, np.array([zeta, w, F, W], dtype=float), 2, 2 * math.pi / W,
                 steps)


def mathieu(a, q, steps=400):
    """The Mathieu equation, period pi."""
    return Field(_mat_f, _mat_j, np.array([a, q], dtype=float), 2, math.pi, steps)


def duffing(c, k, alpha, F, W, steps=400):
    """The forced Duffing oscillator, forcing period 2 pi / W."""
    return Field(_duf_f, _duf_j, np.array([c, k, alpha, F, W], dtype=float), 2,
                 2 * math.pi / W, steps)


@njit(cache=True)
def _pen_f(t, x, p, dx):
    dx[0] = x[1]
    dx[1] = p[2] * p[1] * p[1] * math.cos(p[3] * t) - 2.0 * p[0] * x[1] \
        - p[1] * p[1] * math.sin(x[0])


@njit(cache=True)
def _pen_j(t, x, p, J):
    J[0, 0] = 0.0
    J[0, 1] = 1.0
    J[1, 0] = -p[1] * p[1] * math.cos(x[0])
    J[1, 1] = -2.0 * p[0]


def pendulum(gamma, beta=0.75 * math.pi, w0=3 * math.pi, w=2 * math.pi, steps=400):
    """The driven damped pendulum ``phi'' + 2 beta phi' + w0^2 sin phi = gamma w0^2 cos(w t)``
    (Taylor, *Classical Mechanics*, 2005, Sec. 12.5: w = 2 pi, w0 = 1.5 w, beta = w0 / 4),
    p = [beta, w0, gamma, w]."""
    return Field(_pen_f, _pen_j, np.array([beta, w0, gamma, w], dtype=float), 2,
                 2 * math.pi / w, steps)


@njit(cache=True)
def _lorenz_f(t, x, p, dx):
    dx[0] = p[0] * (x[1] - x[0])
    dx[1] = x[0] * (p[1] - x[2]) - x[1]
    dx[2] = x[0] * x[1] - p[2] * x[2]


@njit(cache=True)
def _lorenz_j(t, x, p, J):
    J[0, 0] = -p[0]
    J[0, 1] = p[0]
    J[0, 2] = 0.0
    J[1, 0] = p[1] - x[2]
    J[1, 1] = -1.0
    J[1, 2] = -x[0]
    J[2, 0] = x[1]
    J[2, 1] = x[0]
    J[2, 2] = -p[2]


def lorenz(sigma=10.0, rho=28.0, beta=8.0 / 3.0, dt=0.01) -> VectorField:
    """The Lorenz system ``x' = sigma (y - x), y' = x (rho - z) - y, z' = x y - beta z``
    (autonomous; trace of the Jacobian ``-(sigma + 1 + beta)``)."""
    return VectorField(_lorenz_f, _lorenz_j, np.array([sigma, rho, beta], dtype=float), 3,
                       float(dt), "autonomous")
