"""Atomic writes end as a plain write would; destinations checked before work."""

from __future__ import annotations

import contextlib
import os
import stat
import tempfile
from pathlib import Path

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from rebdyn.atomic import (
    OutputError,
    atomic_path,
    atomic_write_text,
    check_destination,
    write_or_keep,
)
from rebdyn.errors import InputError
from tests.hypothesis_profiles import examples


@contextlib.contextmanager
def umask(mask: int):
    old = os.umask(mask)
    try:
        yield
    finally:
        os.umask(old)


def mode(path) -> int:
    return stat.S_IMODE(os.stat(path).st_mode)


@settings(max_examples=examples(40), deadline=None)
@given(st.integers(0, 0o777))
def test_new_file_mode_follows_the_umask(mask):
    """open(..., "w") creates 0o666 & ~umask; so must an atomic write (it
    was 0o600 whatever the umask)."""
    with tempfile.TemporaryDirectory() as d, umask(mask):
        atomic_write_text(Path(d) / "new.txt", "x")
        with open(Path(d) / "plain.txt", "w") as fh:
            fh.write("x")
        assert mode(Path(d) / "new.txt") == mode(Path(d) / "plain.txt") == 0o666 & ~mask


@pytest.mark.parametrize("old_mode", [0o664, 0o640, 0o600, 0o444, 0o755])
def test_replaced_file_keeps_its_mode(tmp_path, old_mode):
    f = tmp_path / "r.nc"
    f.write_text("old")
    os.chmod(f, old_mode)
    with umask(0o077):
        atomic_write_text(f, "new")
    assert f.read_text() == "new" and mode(f) == old_mode


def test_symlink_is_written_through(tmp_path):
    """``--out link.nc`` writes the link's target (atomically there) and keeps
    the link, as a plain write would; it used to replace the link by a file."""
    (tmp_path / "data").mkdir()
    target = tmp_path / "data" / "real.nc"
    target.write_text("old")
    os.chmod(target, 0o644)
    link = tmp_path / "link.nc"
    link.symlink_to(Path("data") / "real.nc")  # relative, from the link's folder
    atomic_write_text(link, "new")
    assert link.is_symlink() and os.readlink(link) == str(Path("data") / "real.nc")
    assert target.read_text() == "new" and mode(target) == 0o644
    assert sorted(p.name for p in (tmp_path / "data").iterdir()) == ["real.nc"]  # no leftovers
    dangling = tmp_path / "dangling.nc"
    dangling.symlink_to(tmp_path / "data" / "later.nc")
    atomic_write_text(dangling, "made")
    assert dangling.is_symlink() and (tmp_path / "data" / "later.nc").read_text() == "made"


def test_failed_block_leaves_nothing_and_keeps_the_old_file(tmp_path):
    f = tmp_path / "r.txt"
    f.write_text("old")
    with pytest.raises(RuntimeError), atomic_path(f) as tmp:
        Path(tmp).write_text("half")
        raise RuntimeError("stop")
    assert f.read_text() == "old" and [p.name for p in tmp_path.iterdir()] == ["r.txt"]


def test_output_error_is_both_an_input_error_and_an_os_error(tmp_path):
    (tmp_path / "file").write_text("x")
    with pytest.raises(OutputError) as info:
        atomic_write_text(tmp_path / "file" / "r.txt", "x")
    assert isinstance(info.value, InputError) and isinstance(info.value, OSError)
    assert "could not write" in str(info.value) and "file" in str(info.value)


@pytest.mark.parametrize(
    "dest,folder,fragment",
    [
        ("/proc/r.nc", False, "no file can be created in '/proc'"),
        ("FILE/r.nc", False, "is a file, not a folder"),
        ("FILE/deeper/r.nc", False, "is a file, not a folder"),
        ("DIR", False, "is a folder: give a file name"),
        ("FILE", True, "is a file, not a folder"),
        ("/proc/study", True, "no file can be created in '/proc'"),
        ("a" * 250 + ".nc", False, "File name too long"),
        ("", False, "is empty"),
    ],
)
def test_bad_destination_refused_naming_flag_path_and_why(tmp_path, monkeypatch, dest, folder,
                                                          fragment):
    monkeypatch.chdir(tmp_path)
    (tmp_path / "FILE").write_text("x")
    (tmp_path / "DIR").mkdir()
    with pytest.raises(OutputError) as info:
        check_destination(dest, "--out", folder=folder)
    msg = str(info.value)
    assert msg.startswith(f"--out '{dest}'") and fragment in msg and "\n" not in msg
    assert sorted(p.name for p in tmp_path.iterdir()) == ["DIR", "FILE"]  # nothing left


@pytest.mark.parametrize(
    "dest,folder",
    [("r.nc", False), ("new/sub/r.nc", False), ("DIR/r.nc", False), ("FILE", False),
     ("DIR", True), ("new/store", True)],
)
def test_good_destination_accepted_and_nothing_made(tmp_path, monkeypatch, dest, folder):
    monkeypatch.chdir(tmp_path)
    (tmp_path / "FILE").write_text("x")
    (tmp_path / "DIR").mkdir()
    check_destination(dest, "--out", folder=folder)
    assert sorted(p.name for p in tmp_path.iterdir()) == ["DIR", "FILE"]
    assert not any((tmp_path / "DIR").iterdir())


def test_write_or_keep_keeps_the_results_in_the_current_folder(tmp_path, monkeypatch):
    """A write that fails after the computation (the check passed) keeps the
    results in a file of the current folder and says where, in one line."""
    monkeypatch.chdir(tmp_path)
    wanted = tmp_path / "out" / "r.csv"

    def write(p: Path):
        if p == wanted:
            raise OSError(28, "No space left on device")
        atomic_write_text(p, "results")

    with pytest.raises(OutputError) as info:
        write_or_keep(write, wanted, "--csv")
    msg = str(info.value)
    kept = [p for p in tmp_path.iterdir() if p.name.startswith("rebdyn-unsaved-")]
    assert len(kept) == 1 and kept[0].name.endswith("-r.csv")
    assert kept[0].read_text() == "results"
    assert msg.startswith("--csv: could not write") and str(wanted) in msg
    assert "No space left on device" in msg and str(kept[0]) in msg and "\n" not in msg
    assert write_or_keep(write, tmp_path / "fine.csv", "--csv") == tmp_path / "fine.csv"
