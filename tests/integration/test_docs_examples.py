"""Every ```python block of the README and docs/ runs (in a fresh namespace,
from a temporary folder)."""

import re
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
FILES = [ROOT / "README.md", *sorted((ROOT / "docs").glob("*.md"))]
BLOCK = re.compile(r"^```python\n(.*?)^```", re.S | re.M)


def _blocks():
    for f in FILES:
        for k, m in enumerate(BLOCK.finditer(f.read_text(encoding="utf-8"))):
            yield pytest.param(m.group(1), id=f"{f.name}-{k}")


@pytest.mark.parametrize("code", list(_blocks()))
def test_example_runs(code, tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    monkeypatch.setenv("MPLBACKEND", "Agg")
    exec(compile(code, "<docs>", "exec"), {"__name__": "__docs__"})


def test_there_are_examples():
    assert len(list(_blocks())) >= 3


# --- the shell examples: every `rebdyn ...` command line of a code block --------------------

import contextlib  # noqa: E402
import io  # noqa: E402
import shlex  # noqa: E402

FENCE = re.compile(r"^\s*```(\w*)\s*$")
SHELL_LANGS = ("", "sh", "bash", "console", "shell")
#: command lines that are not run, with the reason (a substring of the line)
NOT_RUN = {
    "CASE [": "a synopsis, not an example",
    " [--": "a synopsis, not an example",
    "'C um'": "a template: C stands for each clearance of the table around it",
    "--sweep s60.nc": "needs the sweep that the template above it writes for C = 60",
    "--scheduler": "needs a remote Dask scheduler",
    "study my-study.toml": "needs the study file the text builds (tests/unit/test_study.py runs "
                           "studies)",
    "study 6205-signal-set": "210 records of 1 s: minutes (tests/unit/test_signal_set.py)",
    "reproduce wang-zhu-2019": "minutes (tests/validation covers the reproduction)",
}
#: shorter versions of long examples: (start, [(flag, value), ...]) -- the same command with
#: a tiny workload, so that what follows it (plot, diagnose) runs on a real result; a flag
#: given replaces the example's value, --set is added
SHORTER = [
    ("sweep ", [("--speeds", "8000:9000:3"), ("--set", "sweep.duration='0.02 s'"),
                ("--set", "sweep.transient='0.01 s'")]),
    ("continue ", [("--max-points", "3")]),
    ("lyapunov ", [("--speeds", "10000,10500"), ("--duration", "0.05 s"),
                   ("--transient", "0.01 s")]),
    ("flexible flexible-rotor --out", [("--set", "run.t_end='0.02 s'")]),
]


def shell_commands(text: str) -> list[str]:
    """The `rebdyn ...` lines of the fenced shell blocks and indented code blocks of a
    Markdown text, in order, with continuations joined and a `$ ` prompt removed."""
    out, fence, lang, prev_blank = [], False, "", True
    lines = text.split("\n")
    i = 0
    while i < len(lines):
        line = lines[i]
        m = FENCE.match(line)
        if m:
            fence, lang = (not fence), m.group(1)
            i += 1
            continue
        code = (fence and lang in SHELL_LANGS) or (not fence and line.startswith("    ")
                                                   and prev_blank)
        s = line.strip()
        if code and (s.startswith("rebdyn ") or s.startswith("$ rebdyn ")):
            while s.endswith("\\") and i + 1 < len(lines):
                i += 1
                s = s[:-1].rstrip() + " " + lines[i].strip()
            out.append(s.removeprefix("$ "))
        if not fence:
            prev_blank = (not s) or (prev_blank and line.startswith("    "))
        i += 1
    return out


def _shell_files():
    for f in FILES:
        cmds = shell_commands(f.read_text(encoding="utf-8"))
        if cmds:
            yield pytest.param(cmds, id=f.name)


def _shorter(argv: list[str]) -> list[str]:
    line = " ".join(argv)
    for key, flags in SHORTER:
        if line.startswith(key):
            argv = list(argv)
            for flag, value in flags:
                if flag in argv and flag != "--set":
                    argv[argv.index(flag) + 1] = value
                else:
                    argv += [flag, value]
    return argv


@pytest.mark.parametrize("commands", list(_shell_files()))
def test_shell_examples_run(commands, tmp_path, monkeypatch):
    """Each file's commands in order in one folder (a later one reads what an earlier one
    wrote), `&&` and `> FILE` as a shell does; exit status 0 for each."""
    from rebdyn.cli import main

    monkeypatch.chdir(tmp_path)
    monkeypatch.setenv("MPLBACKEND", "Agg")
    # the docs' commands run from the repository's root: its test data where they name it
    (tmp_path / "tests").symlink_to(ROOT / "tests", target_is_directory=True)
    for cmd in commands:
        reason = next((why for key, why in NOT_RUN.items() if key in cmd), None)
        if reason:
            continue
        for part in cmd.split("&&"):
            argv = shlex.split(part, comments=True)
            target = None
            if ">" in argv:
                k = argv.index(">")
                argv, target = argv[:k], argv[k + 1]
            assert argv[0] == "rebdyn", cmd
            argv = _shorter(argv[1:])
            buf = io.StringIO()
            err = io.StringIO()
            with contextlib.redirect_stdout(buf), contextlib.redirect_stderr(err):
                rc = main(argv)
            assert rc == 0, f"{cmd!r} -> exit {rc}: {err.getvalue().strip()[-400:]}"
            if target:
                (tmp_path / target).write_text(buf.getvalue(), encoding="utf-8")


def test_the_shell_examples_are_found():
    cmds = [c for f in FILES for c in shell_commands(f.read_text(encoding="utf-8"))]
    assert any(c.startswith("rebdyn diagnose") for c in cmds)
    assert any("case show wang-zhu-2019 > my-case.toml" in c for c in cmds)
    assert len(cmds) >= 30
