"""``--set`` reaches list entries (issue 28): ``supports[1].clearance``,
``unbalance.planes[0].amount``, ``bearing.defects[0].depth``; an index out of range
or on a table is one line naming the path and the entries there."""

from __future__ import annotations

import pytest

from rebdyn.cases import read_case
from rebdyn.cases.overrides import apply_overrides
from rebdyn.cases.supports import build_supported_rotor, read_supports_case
from rebdyn.errors import InputError

DATA = {"loads": {"fy": 1}, "supports": [{"name": "a"}, {"name": "b"}],
        "unbalance": {"planes": [{"amount": "1 g mm"}]}}


def test_indexed_paths_set_the_entry_and_nothing_else():
    out = apply_overrides(DATA, ['supports[1].clearance="20 um"',
                                 'unbalance.planes[0].amount="3 g mm"',
                                 'supports[0]={name="c"}'])
    assert out["supports"] == [{"name": "c"}, {"name": "b", "clearance": "20 um"}]
    assert out["unbalance"]["planes"] == [{"amount": "3 g mm"}]
    assert DATA["supports"][1] == {"name": "b"}  # a deep copy


@pytest.mark.parametrize("item, message", [
    ("supports[2].clearance=1", "index [2] is out of range for supports: its 2 entries are "
                                "[0] to [1]"),
    ("unbalance.planes[1].amount=1", "index [1] is out of range for unbalance.planes: its one "
                                     "entry is [0]"),
    ("unbalance.planes[-1].amount=1", "index [-1] is out of range for unbalance.planes"),
    ("loads[0].fy=1", "loads is a table, not a list; write loads.key"),
    ("supports.clearance=1", "supports is a list, not a table; write supports[0].clearance"),
    ("rotor.disks[0].width=1", "rotor.disks is not in the case, so it has no entry to index"),
    ("supports[1]x.a=1", "'supports[1]x' is not a key or key[index]"),
])
def test_bad_indices_are_one_line(item, message):
    with pytest.raises(InputError) as err:
        apply_overrides(DATA, [item])
    text = str(err.value)
    assert "\n" not in text and text.startswith(f"--set {item!r} is invalid: ")
    assert message in text


def test_single_bearing_case_defect_entry():
    """A list of tables of a single-bearing case: the second --set changes the first
    defect's depth (refused before as an unknown key 'defects[0]')."""
    defect = 'bearing.defects=[{kind="outer", width="1 mm", depth="10 um"}]'
    c, _ = read_case("wang-zhu-2019", [defect, 'bearing.defects[0].depth="25 um"'])
    assert len(c.bearing.defects) == 1
    assert c.bearing.defects[0].si("depth") == pytest.approx(25e-6)
    assert c.bearing.defects[0].si("width") == pytest.approx(1e-3)
    with pytest.raises(InputError, match=r"index \[1\] is out of range for bearing.defects"):
        read_case("wang-zhu-2019", [defect, 'bearing.defects[1].depth="25 um"'])


def test_supports_case_entries():
    """The built-in two-bearing-rotor: the floating support's clearance and the disk's
    unbalance amount reach the built system (explicit units: the supports reader's bare
    numbers are another item of issue 28)."""
    sc0, base = read_supports_case("two-bearing-rotor")
    sc, base = read_supports_case("two-bearing-rotor", [
        'supports[1].clearance="35 um"', 'unbalance.planes[0].amount="40 g mm"'])
    assert sc0.supports[1].clearance == "20 um" and sc.supports[1].clearance == "35 um"
    assert sc.supports[0].clearance == sc0.supports[0].clearance
    assert sc.unbalance.planes[0].amount == "40 g mm"
    s0 = build_supported_rotor(sc0, base, None)
    s1 = build_supported_rotor(sc, base, None)
    c0 = s0.supports[1].bearing.bearing.clearance
    c1 = s1.supports[1].bearing.bearing.clearance
    assert c0 == pytest.approx(20e-6) and c1 == pytest.approx(35e-6)
    assert s1.supports[0].bearing.bearing.clearance == s0.supports[0].bearing.bearing.clearance
    assert s0.unbalance[0].amount == pytest.approx(20e-6)  # 20 g mm in kg m
    assert s1.unbalance[0].amount == pytest.approx(40e-6)
    with pytest.raises(InputError, match=r"index \[2\] is out of range for supports: its 2 "
                                         r"entries are \[0\] to \[1\]"):
        read_supports_case("two-bearing-rotor", ['supports[2].clearance="20 um"'])
