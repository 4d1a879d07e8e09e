"""``rebdyn --help`` lists each command on one line: no summary broken over
two lines by a newline in its docstring."""

from __future__ import annotations

import os
import subprocess
import sys

from rebdyn.cli import app


def test_every_command_summary_is_one_line():
    for cmd in app.registered_commands:
        doc = (cmd.callback.__doc__ or "").strip()
        first = doc.split("\n\n", 1)[0]
        assert "\n" not in first, (cmd.name, first)


def test_help_lists_each_command_on_one_line():
    env = dict(os.environ, COLUMNS="200", TERM="dumb")
    res = subprocess.run([sys.executable, "-m", "rebdyn", "--help"], capture_output=True,
                         text=True, env=env, timeout=120)
    assert res.returncode == 0, res.stderr
    lines = res.stdout.splitlines()
    start = next(i for i, s in enumerate(lines) if "Commands" in s)
    rows = [s.strip("│ ").rstrip() for s in lines[start + 1:] if s.startswith("│")]
    names = [r.split()[0] for r in rows if r]
    expected = [c.name for c in app.registered_commands] + [g.name for g in app.registered_groups]
    assert names == expected  # one row each: no continuation rows
    demo = next(r for r in rows if r.startswith("demo"))
    assert "Fig. 3, then Figs. 5-11" in demo
