"""Compiled kernels of bearings with localized defects (docs/defects.md).

``bearing_eval(KIND_ROLLER_DEFECT | KIND_BALL_DEFECT, ...)`` lands in
:func:`roller_defect_eval` or :func:`ball_defect_eval`, with the signature of
:func:`rebdyn.bearings.kernels.roller_eval`. The arrays are the healthy
bearing's, followed by the defect block of :mod:`rebdyn.bearings.defects`
(slots ``IPD_*`` / ``FPD_*`` of :mod:`rebdyn.bearings.defect_depth`).

Each defect kernel is its healthy kernel's element loop compiled with the
defect hooks of :mod:`rebdyn.bearings.defect_depth` switched on (the approach
lost at each element's contacts, :func:`element_depth`); the healthy kernels
compile the same loop with them switched off. This module gathers them.
"""

from __future__ import annotations

from .ball_kernel import ball_defect_eval
from .defect_depth import element_depth, pit_profile
from .kernels import roller_defect_eval, roller_defect_planar

__all__ = ["element_depth", "pit_profile", "roller_defect_eval", "roller_defect_planar",
           "ball_defect_eval"]
