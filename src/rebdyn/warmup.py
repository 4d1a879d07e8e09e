"""Prime Numba's disk cache: compile, once, what the built-in cases run.

``rebdyn warmup`` (and ``make install``, which calls it) runs every built-in
case (``rebdyn case list``) briefly, through the same code as ``rebdyn run``
(case, bearing model, static solution, integrator, summary), with every force
model and every integrator that supports it, so that every compiled kernel and
time-loop entry those runs use (one version per model id, ``docs/core.md``) is
compiled and written to Numba's cache
(:data:`rebdyn.numba_cache_dir`, keyed by a hash of rebdyn's sources). A later
first run then loads the machine code instead of compiling it. The flexible
rotor's loops are primed too, on a synthetic system that needs no ROSS
(:mod:`rebdyn.flexible.warm`). What it costs
and what it saves: docs/dynamics.md, "Start-up and compile time".

Each run is a few milliseconds of simulated time: the machine code does not
depend on the duration, only on the argument types, which are those of a
full run. Runs are spread over ``jobs``
processes (:func:`prime`); a run whose code is in the cache already costs its
load only, so the warm-up is idempotent and cheap when repeated.
"""

from __future__ import annotations

import os
import time
from dataclasses import dataclass

__all__ = ["Task", "SupportsTask", "tasks", "supports_tasks", "run_task", "prime", "DONE_FILE",
           "compiled_functions", "listing"]

#: Force models (``model.force``, ``model.reading``) primed for every case.
MODELS = (
    ("restoring", None),
    ("wang-zhu", "step"),
    ("wang-zhu", "equilibrium"),
    ("time-varying-stiffness", None),
)
#: The integrators of ``rebdyn run --integrator``.
INTEGRATORS = ("rk4", "adaptive", "dop853", "scipy")


@dataclass(frozen=True)
class Task:
    """One short run: a built-in case with a force model, an integrator and
    the degrees of freedom (``auto`` as ``rebdyn run``; ``all`` for the
    five-coordinate entries); ``batch`` runs it through
    :func:`rebdyn.integrate.batch.simulate_batch` (the study entries)."""

    case: str
    force: str
    reading: str | None
    integrator: str
    dofs: str = "auto"
    batch: bool = False

    def label(self) -> str:
        model = self.force + (f" ({self.reading})" if self.reading else "")
        extra = (" dofs=all" if self.dofs == "all" else "") + (" batch" if self.batch else "")
        return f"{self.case}: {model}, {self.integrator}{extra}"

    def overrides(self, fy: str | None) -> list[str]:
        o = [f'model.force="{self.force}"', f'integrator.method="{self.integrator}"',
             'run.duration="2 ms"', 'run.transient="0 s"', f'run.dofs="{self.dofs}"']
        if self.reading:
            o.append(f'model.reading="{self.reading}"')
        if self.force == "time-varying-stiffness":
            o.append(f'model.reference_load="{fy or "1 kN"}"')
        return o


def _own_model(case: str) -> tuple[str, str | None]:
    from .cases import read_case

    m = read_case(case)[0].model
    return m.force, (m.reading if m.force == "wang-zhu" else None)


def tasks(full: bool = False) -> list[Task]:
    """The runs of the warm-up: every built-in case with its own force model
    and with ``restoring``, each with every integrator that supports it (the
    Wang-Zhu ``step`` reading: RK4 only), planar as ``rebdyn run`` chooses for
    these cases. ``full`` adds the other force models (:data:`MODELS`), the
    five-coordinate entries and the batched RK4 entries of studies."""
    from .cases import builtin_names
    from .errors import InputError
    from .integrate import refuse_unsupported

    out = []
    if not full:  # the batched RK4 loop of studies: one loop for every model (docs/core.md)
        out.append(Task("wang-zhu-2019", "restoring", None, "rk4", batch=True))
    for case in builtin_names():
        models = MODELS if full else list(dict.fromkeys([_own_model(case), MODELS[0]]))
        for force, reading in models:
            for integrator in INTEGRATORS:
                try:
                    refuse_unsupported(force, reading, integrator)
                except InputError:
                    continue
                out.append(Task(case, force, reading, integrator))
                if full and integrator != "scipy":
                    out.append(Task(case, force, reading, integrator, dofs="all"))
                if full and integrator == "rk4":
                    out.append(Task(case, force, reading, integrator, batch=True))
                    out.append(Task(case, force, reading, integrator, dofs="all", batch=True))
    return out + supports_tasks(full)


@dataclass(frozen=True)
class SupportsTask(Task):
    """A short run of a built-in ``[[supports]]`` case (system kind 2, one loop per
    number of supports and coordinates, ``docs/core.md``) as ``rebdyn run`` makes it,
    with its own accelerometer (``[measurement]``) when it has one. ``shape`` names the
    loop's model id (supports, DOF set, housings): :func:`prime` compiles one task per
    shape first and lets the others load it."""

    shape: str = ""

    def label(self) -> str:
        return f"{self.case}: {self.force}, {self.integrator} ({self.shape})"

    def overrides(self, fy: str | None) -> list[str]:
        return [f'integrator.method="{self.integrator}"', 'run.duration="2 ms"',
                'run.transient="0 s"']


def supports_tasks(full: bool = False) -> list[Task]:
    """The ``[[supports]]`` built-ins (the two-bearing rotor, the fault cases) with their
    own integrator; ``full`` adds the other integrators of a supported rotor."""
    from .cases.supports import read_supports_case, supports_builtin_names
    from .supports_run import METHODS

    out = []
    for case in supports_builtin_names():
        sc = read_supports_case(case)[0]
        from .numfmt import plural

        shape = (f"{plural(len(sc.supports), 'support')}, {sc.model.dofs}, "
                 f"{plural(sum(s.housing is not None for s in sc.supports), 'housing')}")
        own = sc.integrator.method
        for integrator in (list(dict.fromkeys([own, *METHODS])) if full else [own]):
            out.append(SupportsTask(case, "restoring", None, integrator, shape=shape))
    return out


def _run_supports_task(task: SupportsTask) -> float:
    from .analysis.supports_summary import supports_summary
    from .cases.supports import read_supports_case
    from .supports_plan import plan_supports
    from .supports_run import simulate_supported

    t0 = time.perf_counter()
    sc, base = read_supports_case(task.case, task.overrides(None))
    system, opts = plan_supports(sc, base)
    supports_summary(simulate_supported(system, opts.pop("duration"), **opts))
    return time.perf_counter() - t0


def run_task(task: Task) -> float:
    """Run one warm-up task as ``rebdyn run`` would; returns its seconds."""
    if isinstance(task, SupportsTask):
        return _run_supports_task(task)
    from .analysis.summary import run_summary
    from .cases import read_case, resolve
    from .cases.loader import builtin_text

    t0 = time.perf_counter()
    import tomllib

    fy = tomllib.loads(builtin_text(task.case)).get("loads", {}).get("fy")
    c, base = read_case(task.case, task.overrides(fy))
    plan = resolve(c, base)
    if task.batch:
        from .integrate.batch import simulate_batch

        (ds,) = simulate_batch([plan.system], plan.duration, plan.solver, plan.save,
                               dofs=plan.dofs)
    else:
        from .simulation import simulate

        ds = simulate(plan.system, plan.duration, plan.solver, plan.save, dofs=plan.dofs)
    run_summary(ds)
    return time.perf_counter() - t0


def _prime_flexible() -> float:
    from .flexible.warm import prime_flexible

    return prime_flexible()


def _worker_init(cache_dir: str) -> None:
    os.environ["NUMBA_CACHE_DIR"] = cache_dir


#: the runs a warm-up finished, in the cache folder it primed (keyed by rebdyn's sources)
DONE_FILE = "warmup-done.json"
FLEXIBLE = "flexible rotor: rk4, central, newmark"


def _done(cache_dir: str) -> set[str]:
    import json

    try:
        with open(os.path.join(cache_dir, DONE_FILE)) as fh:
            return set(json.load(fh))
    except (OSError, ValueError, TypeError):
        return set()


def _mark_done(cache_dir: str, labels) -> None:
    """Add ``labels`` to the finished runs (written atomically: an interrupted warm-up
    keeps what it finished, and the next one starts from there)."""
    import json

    from .atomic import atomic_write_text

    os.makedirs(cache_dir, exist_ok=True)
    atomic_write_text(os.path.join(cache_dir, DONE_FILE),
                      json.dumps(sorted(_done(cache_dir) | set(labels)), indent=0))


def compiled_functions(cache_dir: str) -> dict[str, int]:
    """The compiled functions in a Numba cache folder and their number of versions
    (one ``.nbc`` file each, named ``<module>.<function>-<line>.<python>.<k>.nbc``)."""
    import re
    from pathlib import Path

    out: dict[str, int] = {}
    for f in Path(cache_dir).glob("*/*.nbc"):
        m = re.match(r"(.+)-\d+\.py\d+\.\d+\.nbc$", f.name)
        if m:
            out[m.group(1)] = out.get(m.group(1), 0) + 1
    return dict(sorted(out.items()))


def listing(full: bool = False) -> list[str]:
    """``rebdyn warmup --list``: the warm-up's runs, whether this cache holds each, and the
    compiled functions the cache holds (with their number of versions), counted."""
    from . import numba_cache_dir

    done = _done(numba_cache_dir)
    runs = [t.label() for t in tasks(full)] + [FLEXIBLE]
    lines = [f"{'primed' if r in done else 'to run'}  {r}" for r in runs]
    funcs = compiled_functions(numba_cache_dir)
    lines += [f"{k:>3}  {name}" for name, k in funcs.items()]
    lines.append(f"{len(runs)} warm-up runs ({sum(r in done for r in runs)} primed); "
                 f"{sum(funcs.values())} compiled versions of {len(funcs)} functions in "
                 f"{numba_cache_dir}")
    return lines


def prime(jobs: int | None = None, full: bool = False, report=print, force: bool = False
          ) -> float:
    """Compile (or load) everything the warm-up tasks use; returns the seconds.

    The SciPy task of each case runs here first: it compiles the bearing
    kernels and the static solution, which all later tasks load from the
    cache; the flexible rotor's loops compile beside it. The others run on
    ``jobs`` processes (default: the CPU count, at most 4); a function two
    tasks share may be compiled by two processes at once, which costs time,
    not correctness. A run finished before in the same cache folder (the
    folder is keyed by rebdyn's sources: an edit starts a new one) is not run
    again unless ``force``: a repeated warm-up of a primed cache costs its
    start-up only."""
    from . import numba_cache_dir

    t0 = time.perf_counter()
    done = set() if force else _done(numba_cache_dir)
    every = tasks(full)
    todo = [t for t in every if t.label() not in done]
    want_flexible = FLEXIBLE not in done
    if not todo and not want_flexible:
        report(f"warm-up done: all {len(every) + 1} runs primed already "
               f"({time.perf_counter() - t0:.1f} s; --force runs them again), "
               f"cache {numba_cache_dir}")
        return time.perf_counter() - t0

    def finished(t, seconds: float) -> None:
        _mark_done(numba_cache_dir, [t.label()])
        report(f"warm-up {t.label()}: {seconds:.1f} s")

    first = {}
    for t in todo:
        if t.integrator == "scipy" and t.force == "restoring" and not t.batch:
            first.setdefault(t.case, t)
    jobs = min(os.cpu_count() or 1, 4) if jobs is None else max(int(jobs), 1)
    flexible = None
    if jobs > 1 and want_flexible:  # the flexible rotor's loops beside the first runs
        import multiprocessing as mp
        from concurrent.futures import ProcessPoolExecutor

        side = ProcessPoolExecutor(1, mp_context=mp.get_context("spawn"),
                                   initializer=_worker_init, initargs=(numba_cache_dir,))
        flexible = side.submit(_prime_flexible)
    for t in first.values():
        finished(t, run_task(t))
    # the longest compilations first, so that the processes end together
    cost = {"dop853": 0, "adaptive": 1, "rk4": 2, "scipy": 3}
    rest = sorted((t for t in todo if t not in first.values()),
                  key=lambda t: (t.dofs == "auto", cost[t.integrator]))
    if jobs == 1 or len(rest) <= 1:
        for t in rest:
            finished(t, run_task(t))
    else:
        import multiprocessing as mp
        from concurrent.futures import ProcessPoolExecutor

        # a task whose entry another case's task compiles (the same argument
        # types: same force model, integrator, coordinates) waits for it
        seen: set = set()
        waves: tuple[list, list] = ([], [])
        for t in rest:
            key = (t.force, t.reading, t.integrator, t.dofs, t.batch, getattr(t, "shape", ""))
            waves[key in seen].append(t)
            seen.add(key)
        ctx = mp.get_context("spawn")  # no fork of a process with Numba threads
        with ProcessPoolExecutor(jobs, mp_context=ctx, initializer=_worker_init,
                                 initargs=(numba_cache_dir,)) as pool:
            for wave in waves:
                for t, s in zip(wave, pool.map(run_task, wave), strict=True):
                    finished(t, s)
    # the flexible rotor's loops (docs/flexible.md): a synthetic system, ROSS not needed
    if want_flexible:
        if flexible is None:
            seconds = _prime_flexible()
        else:
            seconds = flexible.result()
            side.shutdown()
        _mark_done(numba_cache_dir, [FLEXIBLE])
        report(f"warm-up {FLEXIBLE}: {seconds:.1f} s")
    total = time.perf_counter() - t0
    report(f"warm-up done: {len(todo) + want_flexible} runs in {total:.1f} s "
           f"({len(every) + 1 - len(todo) - want_flexible} primed before), "
           f"cache {numba_cache_dir}")
    return total


if __name__ == "__main__":  # pragma: no cover
    import sys

    prime(full="--all" in sys.argv)
