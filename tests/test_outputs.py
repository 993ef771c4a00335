"""One rule for outputs: every output path is checked before any work (one line, exit 2, nothing created),
files are written through a temporary name, and a write that fails (the disk full) leaves nothing behind."""

from __future__ import annotations

import errno
import os
import subprocess
from pathlib import Path

import pytest

from pushlab.cli import main
from pushlab.errors import PushlabError, PushlabFault
from pushlab.outputs import check_output_file, check_output_folder, staged_folder, write_text_atomically

DATA = ["--data", "/nonexistent-data"]  # refused outputs must be refused before the data is even read
LONG = "x" * 300


def _refused(capsys, argv, needle) -> str:
    assert main(argv) == 2
    err = capsys.readouterr().err
    assert needle in err, err
    assert len(err.strip().splitlines()) == 1, err
    return err


@pytest.mark.parametrize("out, needle", [
    ("{tmp}", "is a folder: expected a file path"),
    ("/dev/full", "is a device or special file"),
    ("{tmp}/nodir/obj.json", "does not exist"),
    ("{tmp}/" + LONG + ".json", "a name of 305 bytes is too long (at most 255 bytes)"),
    ("{tmp}/obj.txt", "expected a file name ending in .json"),
])
def test_fit_checks_its_out_before_the_fit(tmp_path, capsys, out, needle):
    _refused(capsys, ["fit", *DATA, "--shape", "rect1", "--out", out.format(tmp=tmp_path)], needle)
    assert not any(p for p in tmp_path.iterdir())


@pytest.mark.parametrize("figure, needle", [
    ("{tmp}/nodir/f.png", "does not exist"),
    ("/dev/full", "is a device or special file"),
    ("{tmp}/f.pdf", "expected a file name ending in .png"),
    ("{tmp}/" + LONG + ".png", "too long"),
])
def test_evaluate_checks_its_figure_before_the_work(tmp_path, capsys, figure, needle):
    _refused(capsys, ["evaluate", *DATA, "--fit", "--figure", figure.format(tmp=tmp_path)], needle)
    assert not Path("/dev/full.png").exists()


@pytest.mark.parametrize("argv, needle", [
    (["--material", "steel"], "unknown material 'steel'"),
    (["--shape", "box:0.1"], "box"),
    (["--goal", "5,5,0"], "workspace"),
    (["--out", "{tmp}/" + LONG], "too long"),
])
def test_a_refused_demo_creates_no_folder(tmp_path, capsys, argv, needle):
    argv = [a.format(tmp=tmp_path) for a in argv]
    out = [] if "--out" in argv else ["--out", str(tmp_path / "demo")]
    _refused(capsys, ["demo", *argv, *out], needle)
    assert not any(tmp_path.iterdir())


@pytest.mark.parametrize("argv, needle", [
    (["demo", "--goal", ""], "--goal is empty"),
    (["demo", "--out="], "--out is empty"),
    (["campaign", "--out", "r.sqlite", "--dask", " "], "--dask is empty"),
    (["predict", "--model", "thesis", "--shape", "", "--pose", "0,0,0", "--from", "0,0", "--to", "0,0"],
     "--shape is empty"),
    (["report", "", "--out", "x"], "argument 2 is empty"),
])
def test_an_empty_string_never_means_the_default(tmp_path, capsys, monkeypatch, argv, needle):
    monkeypatch.chdir(tmp_path)
    _refused(capsys, argv, needle)
    assert not any(tmp_path.iterdir())


def test_an_immutable_file_is_refused(tmp_path):
    path = tmp_path / "obj.json"
    path.write_text("{}")
    if subprocess.run(["chattr", "+i", str(path)], capture_output=True).returncode != 0:
        pytest.skip("chattr +i is not available here (needs root on a file system with attributes)")
    try:
        with pytest.raises(PushlabError, match="is not writable"):
            check_output_file(path)
    finally:
        subprocess.run(["chattr", "-i", str(path)], check=True)


def test_checks_create_nothing(tmp_path):
    assert check_output_folder(tmp_path / "a" / "b") == tmp_path / "a" / "b"
    assert check_output_file(tmp_path / "f.json") == tmp_path / "f.json"
    assert not any(tmp_path.iterdir())


def test_a_failed_atomic_write_leaves_the_old_file(tmp_path, monkeypatch):
    path = tmp_path / "obj.json"
    path.write_text("old")

    def full(self, *args, **kwargs):
        raise OSError(errno.ENOSPC, os.strerror(errno.ENOSPC))

    monkeypatch.setattr(Path, "write_text", full)
    with pytest.raises(PushlabFault, match="No space left on device; nothing of it was left behind"):
        write_text_atomically(path, "new")
    monkeypatch.undo()
    assert path.read_text() == "old" and [p.name for p in tmp_path.iterdir()] == ["obj.json"]


def test_a_staged_folder_that_fails_removes_what_it_made(tmp_path):
    out = tmp_path / "new" / "report"
    with pytest.raises(PushlabFault, match="No space left"), staged_folder(out) as stage:
        (stage / "figures").mkdir()
        (stage / "figures" / "a.png").write_bytes(b"png")
        raise OSError(errno.ENOSPC, os.strerror(errno.ENOSPC))
    assert not any(tmp_path.iterdir())
    kept = tmp_path / "kept"
    kept.mkdir()
    (kept / "mine.txt").write_text("mine")
    with pytest.raises(RuntimeError), staged_folder(kept) as stage:
        (stage / "report.md").write_text("half")
        raise RuntimeError("stop")
    assert [p.name for p in kept.iterdir()] == ["mine.txt"]
