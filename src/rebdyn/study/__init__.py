"""Parameter studies at scale: a grid of case settings, run on Dask, streamed
to a store that a re-run resumes (docs/studies.md).

>>> from rebdyn.study import plan_study          # doctest: +SKIP
>>> result = run_study("my-study.toml", "my-store")  # doctest: +SKIP
"""

from .planner import StudyPlan, Unit, plan_study, study_hash
from .runner import StudyInterrupted, StudyProgress, StudyResult, local_cluster, run_study
from .store import StudyStore

__all__ = ["StudyPlan", "Unit", "plan_study", "study_hash", "StudyProgress", "StudyResult",
           "StudyInterrupted", "local_cluster", "run_study", "StudyStore"]
