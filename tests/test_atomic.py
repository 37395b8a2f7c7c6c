"""Atomic writers: a failed write leaves the target untouched and no temporary file."""

import os
import stat

import pytest

from jointnet._atomic import atomic_open, atomic_path, write_json, write_text


def test_interrupted_write_leaves_old_file_and_no_temp(tmp_path):
    target = tmp_path / "out.csv"
    write_text(target, "old\n")
    with pytest.raises(RuntimeError):
        with atomic_open(target, "w") as fh:
            fh.write("half a row")
            raise RuntimeError("interrupted")
    assert target.read_text() == "old\n"
    assert sorted(p.name for p in tmp_path.iterdir()) == ["out.csv"]


def test_written_file_has_ordinary_permissions(tmp_path):
    # the permissions open() gives a new file in the same folder (umask and any default ACL)
    with open(tmp_path / "plain.txt", "w"):
        pass
    plain = stat.S_IMODE(os.stat(tmp_path / "plain.txt").st_mode)
    target = write_json(tmp_path / "s.json", {"a": 1})
    assert stat.S_IMODE(os.stat(target).st_mode) == plain
    with atomic_path(tmp_path / "m.vtu", suffix=".vtu") as tmp:
        tmp.write_text("x")
    assert stat.S_IMODE(os.stat(tmp_path / "m.vtu").st_mode) == plain


def test_writers_leave_the_process_umask_alone(tmp_path, monkeypatch):
    def no_umask(mask):
        raise AssertionError("os.umask called: it changes process-wide state")

    monkeypatch.setattr(os, "umask", no_umask)
    write_text(tmp_path / "a.txt", "x")
    with atomic_path(tmp_path / "b.txt") as tmp:
        tmp.write_text("y")
    assert (tmp_path / "b.txt").read_text() == "y"


def test_atomic_path_failure_leaves_no_temp(tmp_path):
    with pytest.raises(RuntimeError):
        with atomic_path(tmp_path / "c.txt") as tmp:
            tmp.write_text("half")
            raise RuntimeError("interrupted")
    assert list(tmp_path.iterdir()) == []
