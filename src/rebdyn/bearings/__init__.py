"""Bearing definitions, the catalogue and the quasi-static bearing model."""

from . import catalogue
from .ball_geometry import AngularContactBallBearing, DeepGrooveBallBearing
from .contact import ball_contact_stiffness, compare_methods
from .geometry import STEEL, Crowning, CylindricalRollerBearing, Material
from .model import DOF_NAMES, BearingModel, build_model
from .quasi_static import no_load_deflection, static_equilibrium
from .stiffness import (
    cycle_average,
    load_deflection_curve,
    load_line_stiffness,
    mean_stiffness,
    static_analysis,
    stribeck_number,
    unloading_deflection,
)
from .tables import load_table

__all__ = [
    "catalogue",
    "STEEL",
    "Crowning",
    "CylindricalRollerBearing",
    "DeepGrooveBallBearing",
    "AngularContactBallBearing",
    "ball_contact_stiffness",
    "compare_methods",
    "Material",
    "DOF_NAMES",
    "BearingModel",
    "build_model",
    "no_load_deflection",
    "static_equilibrium",
    "cycle_average",
    "load_deflection_curve",
    "mean_stiffness",
    "load_line_stiffness",
    "unloading_deflection",
    "static_analysis",
    "stribeck_number",
    "load_table",
]
