"""The [study] table, the planner and the store (no Dask: ``workers=0``)."""

from __future__ import annotations

import heapq
import json

import numpy as np
import pytest
import xarray as xr
from hypothesis import given, settings
from hypothesis import strategies as st

from rebdyn.cases import read_case
from rebdyn.errors import InputError
from rebdyn.study import StudyStore, plan_study, run_study, study_hash
from rebdyn.study.planner import guided_ranges, task_groups
from tests.hypothesis_profiles import examples
from tests.paper import paper_toml

CASE = paper_toml("tiny-study", sweep={"speeds": "10000:12000:3", "direction": "both",
                                       "duration": "0.01 s", "transient": "0.005 s"})

STUDY = """
[study]
grid = { "loads.fy" = ["2 kN", "3 kN"], "unbalance.eccentricity" = ["0 um", "5 um"] }
batch = 2
"""


def write(tmp_path, study=STUDY, case=CASE, name="case.toml"):
    p = tmp_path / name
    p.write_text(case + study, encoding="utf-8")
    return str(p)


def test_grid_units_have_stable_ids(tmp_path):
    c, base = read_case(write(tmp_path))
    plan = plan_study(c, base)
    assert plan.mode == "points"
    assert len(plan.points) == 4 and len(plan.speeds) == 3 and len(plan.units) == 12
    assert plan.units[0].id == "p000000-s0000" and plan.units[-1].id == "p000003-s0002"
    assert plan.coords["loads.fy"] == [2000.0, 2000.0, 3000.0, 3000.0]
    again = plan_study(*read_case(write(tmp_path)))
    assert [u.id for u in again.units] == [u.id for u in plan.units]
    assert again.hash == plan.hash


def test_branch_units(tmp_path):
    c, base = read_case(write(tmp_path, STUDY + 'sweep = "speed"\n'))
    plan = plan_study(c, base)
    assert plan.mode == "branches" and plan.directions == ["up", "down"]
    assert [u.id for u in plan.units[:2]] == ["p000000-up", "p000000-down"]
    assert all(len(u.speeds) == 3 for u in plan.units)


def test_points_list(tmp_path):
    study = '[study]\npoints = [{ "loads.fy" = "1 kN" }, { "loads.fy" = "4 kN" }]\n'
    plan = plan_study(*read_case(write(tmp_path, study)))
    assert len(plan.points) == 2 and plan.coords["loads.fy"] == [1000.0, 4000.0]


@pytest.mark.parametrize("study, fragment", [
    ('[study]\ngrid = { "loads.fq" = ["1 kN"] }\n', "unknown key 'loads.fq'"),
    ('[study]\ngrid = { "loads.fy" = ["3 kg"] }\n', "loads.fy"),
    ('[study]\ngrid = { "rotor.mass" = ["-1 kg"] }\n', "rotor.mass"),
    ('[study]\ngrid = { "loads.fy" = [] }\n', "at least one value"),
    ('[study]\ngrid = { "sweep.speeds" = ["1:2:3"] }\n', "defines the units"),
    ('[study]\ngrid = { "speed.shaft" = ["1 rpm"] }\n', "speeds come from"),
    ('[study]\ngrid = { "speed.end" = ["1 rpm"] }\n', "every study point runs at constant"),
    ('[study]\ngrid = { "loads.fy" = ["1 kN"] }\nfoo = 1\n', "unknown key 'study.foo'"),
    ('[study]\ngrid = { "loads.fy" = ["1 kN"] }\npoints = [{ "loads.fy" = "1 kN" }]\n',
     "not both"),
])
def test_bad_study_refused_in_one_line(tmp_path, study, fragment):
    with pytest.raises(InputError) as err:
        read_case(write(tmp_path, study))
    msg = str(err.value)
    assert fragment in msg and "\n" not in msg, msg


def test_sweep_needs_sweep_table(tmp_path):
    case = CASE.split("[sweep]")[0]
    with pytest.raises(InputError, match="needs a \\[sweep\\] table"):
        read_case(write(tmp_path, '[study]\nsweep = "speed"\n', case))


def test_hash_ignores_batch_but_not_the_case(tmp_path):
    c1, b = read_case(write(tmp_path))
    c2, _ = read_case(write(tmp_path, STUDY.replace("batch = 2", "batch = 5")))
    c3, _ = read_case(write(tmp_path), ["loads.fx='1 N'"])
    assert study_hash(c1, b) == study_hash(c2, b) != study_hash(c3, b)


def test_task_groups_fixed_size(tmp_path):
    plan = plan_study(*read_case(write(tmp_path)))  # 4 grid points x 3 speeds
    groups = task_groups(plan, plan.units, 2, 3)
    assert sorted(groups) == [(0, 3), (3, 6), (6, 9), (9, 12)]
    assert task_groups(plan, plan.units, 2, 100) == [(0, 12)]


def test_task_order_keeps_the_study_order_and_ends_on_the_cheapest_tasks(tmp_path):
    plan = plan_study(*read_case(write(tmp_path)))  # 4 grid points x 3 speeds
    cost = [plan.unit_seconds(u) for u in plan.units]
    assert cost[2] > cost[0]  # cost grows with speed
    groups = task_groups(plan, plan.units, 2, 1)
    ids = [a for a, _ in groups]
    assert sorted(ids) == list(range(12))  # every unit once
    tail = ids[-4:]  # 2 x n_workers
    assert sorted(cost[i] for i in tail) == sorted(cost)[:4]
    assert [cost[i] for i in tail] == sorted((cost[i] for i in tail), reverse=True)
    head = ids[:-4]
    assert head == sorted(head)  # the study's order


def test_auto_tasks_are_half_a_second_and_shrink_towards_the_end(tmp_path):
    plan = plan_study(*read_case(write(tmp_path)))
    units = plan.units * 2000  # 24,000 units of a few ms
    cost = np.array([plan.unit_seconds(u) for u in units])
    for workers in (1, 2, 8):
        groups = task_groups(plan, units, workers, "auto")
        task = np.array([cost[a:b].sum() for a, b in groups])
        assert [a for a, _ in groups] == [0] + [b for _, b in groups[:-1]]  # consecutive
        assert groups[-1][1] == len(units)
        assert task.max() <= 0.5 and task[:10].min() > 0.5 - cost.max()  # the bulk: 0.5 s
        if workers == 1:  # no shrinking: every task but the last is full
            assert task[:-1].min() > 0.5 - cost.max()
        else:  # the tail shrinks to the floor of 0.05 s
            assert 0.05 - cost.max() < task[-2] <= 0.05


def _list_schedule(tasks, workers, depth=1):
    """Finish times of the workers when each holds up to ``depth`` tasks (one
    running, the others waiting; Dask gives a one-thread worker two) and
    takes the next task of the list whenever one of its places frees up."""
    held = [[] for _ in range(workers)]
    nxt = 0
    for _ in range(depth):
        for w in range(workers):
            if nxt < len(tasks):
                held[w].append(nxt)
                nxt += 1
    finish = [0.0] * workers
    events = [(tasks[held[w][0]], w) for w in range(workers) if held[w]]
    heapq.heapify(events)
    while events:
        t, w = heapq.heappop(events)
        held[w].pop(0)
        finish[w] = t
        if nxt < len(tasks):
            held[w].append(nxt)
            nxt += 1
        if held[w]:
            heapq.heappush(events, (t + tasks[held[w][0]], w))
    return finish


@settings(max_examples=examples(300), deadline=None)
@given(costs=st.lists(st.floats(1e-4, 0.2), min_size=1, max_size=400),
       workers=st.integers(1, 16), floor=st.floats(0.0, 0.1))
def test_guided_ranges_end_the_workers_together(costs, workers, floor):
    groups = guided_ranges(costs, workers, 0.5, floor)
    assert [a for a, _ in groups] == [0] + [b for _, b in groups[:-1]]
    assert groups[-1][1] == len(costs) and all(b > a for a, b in groups)
    total = sum(costs)
    cap = min(0.5, total / (4 * workers))
    remaining = total
    for a, b in groups:  # each task as long as its goal allows, no longer
        task = sum(costs[a:b])
        goal = cap if workers == 1 else min(cap, max(floor, remaining / (2 * workers)))
        assert b - a == 1 or task <= goal * (1 + 1e-12)
        if b < len(costs):
            assert task + costs[b] > goal * (1 - 1e-12)
        remaining -= task
    if workers > 1:  # with exact estimates the last worker ends within one unit (or the floor)
        tasks = [sum(costs[a:b]) for a, b in groups]
        bound = max(floor, max(costs)) * (1 + 1e-9)
        assert max(_list_schedule(tasks, workers)) - total / workers <= bound
        # with a second task waiting on each worker, as Dask hands them out: twice that
        assert max(_list_schedule(tasks, workers, depth=2)) - total / workers <= 2 * bound


def test_guided_ranges_refuse_costs_that_are_not_finite_and_positive():
    for bad in (float("nan"), float("inf"), -1e-3):
        with pytest.raises(InputError, match="costs must be finite and >= 0"):
            guided_ranges([0.01, bad, 0.02], 2)
    assert guided_ranges([0.0, 0.0, 0.0], 2) == [(0, 3)]  # no work: one task


def test_inline_run_resume_and_recovery(tmp_path):
    case = write(tmp_path)
    store = tmp_path / "store"
    r1 = run_study(case, store, workers=0)
    assert r1.computed == 12 and r1.skipped == 0 and not r1.failed_units
    ds = r1.dataset
    assert ds.pp_uy.dims == ("point", "speed") and np.all(np.isfinite(ds.pp_uy))
    assert set(ds.status.values.ravel()) == {"ok"}
    r2 = run_study(case, store, workers=0)
    assert r2.computed == 0 and r2.skipped == 12
    xr.testing.assert_identical(ds, r2.dataset)
    # a record line cut by a kill, and a part whose line was lost: found by the scan
    lines = (store / "record.jsonl").read_text().splitlines()
    (store / "record.jsonl").write_text("\n".join(lines[:-2]) + "\n" + lines[-2][:20])
    r3 = run_study(case, store, workers=0)
    assert r3.computed == 0 and r3.skipped == 12
    xr.testing.assert_identical(ds, r3.dataset)
    # a lost part is computed again, to the same numbers
    part = json.loads(lines[0])["part"]
    (store / "parts" / part).unlink()
    r4 = run_study(case, store, workers=0)
    assert r4.computed == 2 and r4.skipped == 10
    xr.testing.assert_identical(ds, r4.dataset)
    xr.testing.assert_identical(ds, xr.load_dataset(store / "study.nc"))


def test_store_of_another_study_refused(tmp_path):
    case = write(tmp_path)
    store = tmp_path / "store"
    c, b = read_case(case)
    StudyStore(store, plan_study(c, b))
    with pytest.raises(InputError, match="different study"):
        run_study(case, store, overrides=["loads.fx='10 N'"], workers=0)
    (tmp_path / "other").mkdir()
    (tmp_path / "other" / "x.txt").write_text("x")
    with pytest.raises(InputError, match="not a study store"):
        run_study(case, tmp_path / "other", workers=0)


def test_failed_unit_recorded_and_study_goes_on(tmp_path):
    # wang-zhu with 32 steps per revolution diverges (a ComputationError)
    study = ('[study]\ngrid = { "integrator.steps_per_revolution" = [256, 32] }\n')
    case = write(tmp_path, study, CASE + '[model]\nforce = "wang-zhu"\n')
    r = run_study(case, tmp_path / "store", workers=0)
    assert r.computed == 6
    failed = dict(r.failed_units)
    assert set(failed) == {"p000001-s0000", "p000001-s0001", "p000001-s0002"}
    assert any("integration stopped" in e for e in failed.values())  # diverged
    ds = r.dataset
    assert list(ds.status.values[0]) == ["ok"] * 3
    assert list(ds.kind.values[1]) == ["failed"] * 3 and np.all(np.isnan(ds.pp_uy.values[1]))
    assert ds.attrs["units_failed"] == 3


@pytest.mark.parametrize("damage", ["truncate", "garbage", "empty-npz"])
def test_damaged_part_named_and_computed_again(tmp_path, damage):
    """A part that cannot be read (cut by a copy, overwritten) is named in one
    notice, set aside as *.damaged, and its units are computed again to the
    same numbers; before, a BadZipFile traceback naming no file."""
    case = write(tmp_path)
    store = tmp_path / "store"
    ref = run_study(case, store, workers=0).dataset
    lines = (store / "record.jsonl").read_text().splitlines()
    part = store / "parts" / json.loads(lines[1])["part"]
    n_units = len(json.loads(lines[1])["units"])
    if damage == "truncate":
        part.write_bytes(part.read_bytes()[: part.stat().st_size // 2])
    elif damage == "garbage":
        part.write_bytes(b"not a zip file")
    else:  # a valid .npz that is not a part
        with open(part, "wb") as fh:
            np.savez(fh, x=np.zeros(2))
    notices = []
    r = run_study(case, store, workers=0, notice=notices.append)
    assert len(notices) == 1 and part.name in notices[0] and "damaged" in notices[0]
    assert r.computed == n_units and r.skipped == 12 - n_units
    assert not part.exists() and part.with_name(part.name + ".damaged").is_file()
    xr.testing.assert_identical(ref, r.dataset)
    again = []
    r = run_study(case, store, workers=0, notice=again.append)  # told once, then quiet
    assert r.computed == 0 and not again


def test_damaged_part_without_a_record_line_is_computed_again(tmp_path):
    case = write(tmp_path)
    store = tmp_path / "store"
    ref = run_study(case, store, workers=0).dataset
    lines = (store / "record.jsonl").read_text().splitlines()
    (store / "record.jsonl").write_text("\n".join(lines[:-1]) + "\n")  # the last line lost
    part = store / "parts" / json.loads(lines[-1])["part"]
    part.write_bytes(b"PK\x03\x04 cut")
    notices = []
    r = run_study(case, store, workers=0, notice=notices.append)
    assert len(notices) == 1 and part.name in notices[0]
    assert r.computed == len(json.loads(lines[-1])["units"])
    xr.testing.assert_identical(ref, r.dataset)


def test_study_coordinates_carry_their_si_unit(tmp_path):
    ds = run_study(write(tmp_path), tmp_path / "store", workers=0).dataset
    assert ds["loads.fy"].attrs["units"] == "N"
    assert ds["unbalance.eccentricity"].attrs["units"] == "m"
    np.testing.assert_array_equal(ds["loads.fy"].values, [2000.0, 2000.0, 3000.0, 3000.0])
    assert ds["unbalance.eccentricity"].values[1] == pytest.approx(5e-6, rel=1e-12)


@pytest.mark.parametrize("address", ["foo://bar", "127.0.0.1", "tcp://127.0.0.1", "tcp://:8786",
                                     "tcp://127.0.0.1:port", ""])
def test_scheduler_address_refused_at_once(tmp_path, address):
    from rebdyn.study.runner import check_scheduler_address

    with pytest.raises(InputError, match="tcp://HOST:PORT"):
        check_scheduler_address(address)
    with pytest.raises(InputError, match="tcp://HOST:PORT"):
        run_study(write(tmp_path), tmp_path / "store", scheduler=address)
    assert not (tmp_path / "store").exists()  # refused before the store is made


@pytest.mark.parametrize("address", ["tcp://127.0.0.1:8786", "tls://10.0.0.5:8786",
                                     "127.0.0.1:8786", "ws://[::1]:8786"])
def test_scheduler_address_accepted(address):
    from rebdyn.study.runner import check_scheduler_address

    check_scheduler_address(address)
