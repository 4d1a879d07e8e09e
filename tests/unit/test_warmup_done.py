"""``rebdyn warmup`` runs only what is missing from the cache folder it primes: the runs
it finished are listed there (``warmup-done.json``), an interrupted warm-up keeps them,
and ``--force`` runs everything again."""

import json

import pytest

import rebdyn
from rebdyn import warmup
from rebdyn.warmup import DONE_FILE, FLEXIBLE, Task


@pytest.fixture
def folder(tmp_path, monkeypatch):
    """A cache folder of its own and two cheap stand-in runs in place of the real ones."""
    monkeypatch.setattr(rebdyn, "numba_cache_dir", str(tmp_path))
    runs = [Task("a", "restoring", None, "rk4"), Task("b", "restoring", None, "rk4")]
    monkeypatch.setattr(warmup, "tasks", lambda full=False: list(runs))
    ran = []

    def run_task(t):
        ran.append(t.label())
        if t.case == "b" and getattr(run_task, "fail", False):
            raise KeyboardInterrupt
        return 0.0

    monkeypatch.setattr(warmup, "run_task", run_task)
    monkeypatch.setattr(warmup, "_prime_flexible", lambda: ran.append(FLEXIBLE) or 0.0)
    return tmp_path, runs, ran, run_task


def test_a_primed_folder_runs_nothing_again(folder):
    path, runs, ran, _ = folder
    lines = []
    warmup.prime(jobs=1, report=lines.append)
    assert ran == [r.label() for r in runs] + [FLEXIBLE]
    assert set(json.loads((path / DONE_FILE).read_text())) == set(ran)
    ran.clear()
    lines.clear()
    warmup.prime(jobs=1, report=lines.append)
    assert ran == [] and len(lines) == 1 and "primed already" in lines[0]
    warmup.prime(jobs=1, report=lines.append, force=True)
    assert ran == [r.label() for r in runs] + [FLEXIBLE]


def test_an_interrupted_warmup_keeps_what_it_finished(folder):
    path, runs, ran, run_task = folder
    run_task.fail = True
    with pytest.raises(KeyboardInterrupt):
        warmup.prime(jobs=1, report=lambda line: None)
    assert json.loads((path / DONE_FILE).read_text()) == [runs[0].label()]
    run_task.fail = False
    ran.clear()
    warmup.prime(jobs=1, report=lambda line: None)
    assert ran == [runs[1].label(), FLEXIBLE]  # the first run is not repeated


def test_the_list_counts_the_runs_and_the_compiled_functions(folder):
    path, runs, ran, _ = folder
    mod = path / "rebdyn_0123"
    mod.mkdir()
    for k in (1, 2):
        (mod / f"rk4.rk4_entry-199.py311.{k}.nbc").write_bytes(b"")
    (mod / "rk4.rk4_entry-199.py311.nbi").write_bytes(b"")
    (mod / "link.hook_rhs-46.py311.1.nbc").write_bytes(b"")
    lines = warmup.listing()
    assert lines[:3] == [f"to run  {r.label()}" for r in runs] + [f"to run  {FLEXIBLE}"]
    assert "  2  rk4.rk4_entry" in lines and "  1  link.hook_rhs" in lines
    assert lines[-1].startswith("3 warm-up runs (0 primed); 3 compiled versions of 2 functions")
    warmup.prime(jobs=1, report=lambda line: None)
    assert warmup.listing()[-1].startswith("3 warm-up runs (3 primed)")
    assert ran  # the list itself ran nothing: prime did
