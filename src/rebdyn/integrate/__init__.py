"""Time integrators of Eq. 1, all over the same compiled right-hand side.

=================  ==========================================  ==========================
solver             method                                      force models
=================  ==========================================  ==========================
:class:`RK4`       fixed-step classical RK4 (Eqs. 22-23),      all, including the
                   whole loop compiled                         Wang-Zhu ``step`` reading
:class:`Adaptive`  ``dopri5``: Dormand-Prince 5(4) (default),  all but the ``step``
                   ``dop853``: Hairer's DOP853, order 8 (5,3)  reading (refused)
                   (``method=``); compiled, error control,
                   dense output at the save times
:class:`ScipyIVP`  SciPy ``solve_ivp`` (DOP853 by default)     all but the ``step``
                   over the compiled right-hand side           reading (refused)
=================  ==========================================  ==========================

The Wang-Zhu ``step`` reading is defined per accepted step of a fixed-step
method (``u(s-1)`` is the previous step's displacement); an adaptive method
would make the force depend on its own step-size choices, so it is refused.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from ..errors import InputError

__all__ = ["RK4", "Adaptive", "ScipyIVP", "SaveAt", "RK4_STABILITY", "ADAPTIVE_METHODS",
           "solver_from", "refuse_unsupported", "step_reading_refusal"]

#: Largest dt x |lambda| accepted for RK4 (the imaginary-axis limit is 2 sqrt 2).
RK4_STABILITY = 2.8


def _check_int(name, v, lo):
    if isinstance(v, bool) or not isinstance(v, int) or v < lo:
        raise InputError(f"{name} = {v!r} is invalid: it must be an integer >= {lo}")


def _check_pos(name, v):
    if isinstance(v, bool) or not isinstance(v, int | float) or not (math.isfinite(v) and v > 0):
        raise InputError(f"{name} = {v!r} is invalid: it must be a finite number > 0")


@dataclass(frozen=True)
class RK4:
    """Classical fixed-step RK4 (Eqs. 22-23), compiled.

    Parameters
    ----------
    steps_per_rev : int
        Steps per shaft revolution at the highest speed: ``dt = 2 pi / (ws N)``.
    check_stability : bool
        Refuse a step above the estimated stability limit before the run.
    """

    steps_per_rev: int = 256
    check_stability: bool = True
    name = "rk4"

    def __post_init__(self) -> None:
        _check_int("steps_per_rev", self.steps_per_rev, 1)

    def describe(self) -> dict:
        return {"integrator": self.name, "steps_per_rev": self.steps_per_rev,
                "check_stability": int(self.check_stability)}


#: Methods of :class:`Adaptive`.
ADAPTIVE_METHODS = ("dopri5", "dop853")


@dataclass(frozen=True)
class Adaptive:
    """Compiled adaptive Runge-Kutta with error control and dense output.

    ``method="dopri5"`` (default): Dormand-Prince 5(4), classical step control (SciPy's), 4th
    order dense output (7 stages, FSAL: 6 evaluations a step;
    :mod:`rebdyn.integrate.adaptive`). ``method="dop853"``: Hairer's DOP853,
    order 8 with the 5th/3rd-order error estimate, 7th-order dense output
    (12 evaluations a step, 3 more for a step holding a save time;
    :mod:`rebdyn.integrate.dop853`); both after Hairer, Norsett & Wanner,
    *Solving ODEs I*, sections II.4-II.10.

    ``atol`` None: ``rtol`` times a scale per component (half the clearance
    for translations, the matching tilt, and these times the shaft speed for
    the velocities).
    """

    rtol: float = 1e-8
    atol: float | None = None
    max_steps: int = 50_000_000
    method: str = "dopri5"

    def __post_init__(self) -> None:
        _check_pos("rtol", self.rtol)
        if self.atol is not None:
            _check_pos("atol", self.atol)
        _check_int("max_steps", self.max_steps, 1)
        if not (isinstance(self.method, str) and self.method in ADAPTIVE_METHODS):
            raise InputError(f"method = {self.method!r} is invalid: Adaptive's method must be "
                             f"one of {', '.join(ADAPTIVE_METHODS)}")

    @property
    def name(self) -> str:
        """The method used: ``dopri5`` or ``dop853``."""
        return self.method

    def describe(self) -> dict:
        return {"integrator": self.name, "rtol": self.rtol,
                "atol": "auto" if self.atol is None else self.atol, "max_steps": self.max_steps}


@dataclass(frozen=True)
class ScipyIVP:
    """``scipy.integrate.solve_ivp`` over the compiled right-hand side (a check)."""

    method: str = "DOP853"
    rtol: float = 1e-8
    atol: float | None = None
    name = "scipy"

    def __post_init__(self) -> None:
        _check_pos("rtol", self.rtol)
        if self.atol is not None:
            _check_pos("atol", self.atol)

    def describe(self) -> dict:
        return {"integrator": f"scipy-{self.method}", "rtol": self.rtol,
                "atol": "auto" if self.atol is None else self.atol}


@dataclass(frozen=True)
class SaveAt:
    """What to keep: drop ``transient`` seconds, then keep every ``every``-th
    RK4 step; the adaptive solvers save at the spacing ``dt`` (default:
    ``every`` x one revolution / 256)."""

    transient: float = 0.0
    every: int = 1
    dt: float | None = None

    def __post_init__(self) -> None:
        if not (isinstance(self.transient, int | float) and math.isfinite(self.transient)
                and self.transient >= 0):
            raise InputError(f"transient = {self.transient!r} is invalid: it must be >= 0 s")
        _check_int("every", self.every, 1)
        if self.dt is not None:
            _check_pos("save dt", self.dt)

    def describe(self) -> dict:
        return {"save_transient": float(self.transient), "save_every": self.every,
                "save_dt": "auto" if self.dt is None else float(self.dt)}


def solver_from(solver) -> RK4 | Adaptive | ScipyIVP:
    """A solver object from itself or a name (``rk4``, ``dopri5``, ``dop853``,
    ``scipy``)."""
    if isinstance(solver, RK4 | Adaptive | ScipyIVP):
        return solver
    names = {"rk4": RK4, "dopri5": Adaptive, "adaptive": Adaptive,
             "dop853": lambda: Adaptive(method="dop853"), "scipy": ScipyIVP}
    if isinstance(solver, str) and solver.lower() in names:
        return names[solver.lower()]()
    raise InputError(f"solver {solver!r} is unknown: use RK4(), Adaptive(), ScipyIVP() or "
                     f"one of {', '.join(names)}")


#: The integrator names of a case (``integrator.method``) and of ``--integrator``,
#: as the step-reading refusal names them.
_SOLVER_TEXT = {"adaptive": "adaptive Dormand-Prince", "dopri5": "adaptive Dormand-Prince",
                "dop853": "adaptive DOP853", "scipy": "SciPy DOP853"}


def step_reading_refusal(solver_name: str) -> InputError:
    """The refusal of the Wang-Zhu ``step`` reading by a solver without fixed steps."""
    return InputError(
        f"the wang-zhu 'step' reading is defined per accepted fixed step and is not "
        f"supported by the {solver_name} integrator: use RK4, or reading='equilibrium'"
    )


def refuse_unsupported(force: str, reading: str | None, method: str) -> None:
    """Refuse, from the names alone, a force model the integrator does not support
    (the Wang-Zhu ``step`` reading with anything but RK4).

    Pure Python and called by ``rebdyn run`` before the case is built, so the
    refusal comes before any compilation (building the bearing model compiles
    its kernels on a cold cache); the integrators repeat the check on the
    built system (:func:`rebdyn.integrate._common.refuse_step_reading`)."""
    if force == "wang-zhu" and (reading or "step") == "step" and method != "rk4":
        raise step_reading_refusal(_SOLVER_TEXT.get(method, method))
