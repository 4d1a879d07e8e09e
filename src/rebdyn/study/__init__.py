"""Parameter studies at scale: a grid of case settings, run on Dask, streamed
to a store that a re-run resumes (docs/studies.md).

>>> from rebdyn.study import plan_study          # doctest: +SKIP
>>> result = run_study("my-study.toml", "my-store")  # doctest: +SKIP
"""

from .planner import StudyPlan, Unit, plan_study, study_hash
from .runner import StudyInterrupted, StudyProgress, StudyResult, local_cluster, run_study
from .signal_store import SignalStudyResult, record_dataset, run_signal_study
from .signals import plan_signals
from .store import StudyStore

__all__ = ["StudyPlan", "Unit", "plan_study", "study_hash", "StudyProgress", "StudyResult",
           "StudyInterrupted", "local_cluster", "run_study", "StudyStore", "plan_signals",
           "run_signal_study", "record_dataset", "SignalStudyResult"]
