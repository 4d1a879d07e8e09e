"""Messages about built-in cases and case kinds (issue 28, "Messages that send the user
the wrong way"): every list of built-in cases is complete, and a ``[[supports]]`` or
flexible case given to a command that takes single-bearing cases says so, and which
commands take it (``rebdyn continue`` takes every kind: tests/integration/
test_cli_continue.py)."""

from __future__ import annotations

import re
from pathlib import Path

import pytest

from rebdyn.cases.builtins import builtin_kinds

from .cli_helpers import assert_one_line_error, rebdyn_here

DOCS = Path(__file__).resolve().parents[2] / "docs"


def test_builtin_kinds_are_every_case_file():
    kinds = builtin_kinds()
    assert kinds["wang-zhu-2019"] == "single-bearing"
    assert kinds["two-bearing-rotor"] == "[[supports]]"
    assert kinds["flexible-rotor"] == "flexible"
    assert len(kinds) >= 14


def test_case_list_and_case_show_name_every_case():
    res = rebdyn_here("case", "list")
    assert res.returncode == 0
    assert res.stdout.split() == list(builtin_kinds())
    res = rebdyn_here("case", "show", "nope")
    assert_one_line_error(res, "case 'nope' is not built in")
    for name in builtin_kinds():
        assert name in res.stderr
    res = rebdyn_here("case", "show", "flexible-rotor")
    assert res.returncode == 0 and "[[supports]]" in res.stdout and "[reduction]" in res.stdout


@pytest.mark.parametrize("command", [["study", "--out", "st"]])
@pytest.mark.parametrize("case, kind", [("flexible-rotor", "flexible")])
def test_a_case_of_another_kind_says_which_commands_take_it(command, case, kind, tmp_path,
                                                            monkeypatch):
    monkeypatch.chdir(tmp_path)
    res = rebdyn_here(command[0], case, *command[1:])
    assert_one_line_error(res, f"case '{case}' is a {kind} case")
    assert "single-bearing" in res.stderr and "wang-zhu-2019" in res.stderr
    assert "rebdyn run" in res.stderr or "rebdyn flexible" in res.stderr
    assert "required key" not in res.stderr


@pytest.mark.parametrize("command", [["sweep", "--out", "s.nc"], ["continue", "--range",
                                                                   "1000:2000"]])
@pytest.mark.parametrize("case", ["two-bearing-rotor", "flexible-rotor"])
def test_sweep_and_continue_take_every_kind(command, case, tmp_path, monkeypatch):
    """rebdyn sweep and continue read a [[supports]] and a flexible case: a bad key is the
    case schema's one-line refusal, not the case kind's."""
    monkeypatch.chdir(tmp_path)
    res = rebdyn_here(command[0], case, "--set", "sweep.bogus=1", *command[1:])
    assert_one_line_error(res, f"case '{case}': unknown key 'sweep.bogus'")
    assert "single-bearing" not in res.stderr


def test_an_unknown_case_names_every_builtin():
    res = rebdyn_here("continue", "nope", "--range", "1000:2000")
    assert_one_line_error(res, "neither a built-in case")
    for name in builtin_kinds():
        assert name in res.stderr


def test_the_user_guide_names_every_builtin_case():
    text = (DOCS / "user-guide.md").read_text(encoding="utf-8")
    para = text[text.index("`case list` prints"):]
    para = para[:para.index("\n\n")]
    named = set(re.findall(r"`([a-z0-9-]+)`", para))
    assert set(builtin_kinds()) <= named
