"""`pushlab track`: bad input is one line, exit code 2, nothing written; a run writes into a new folder."""

import numpy as np
import pytest

from pushlab.cli import main


@pytest.mark.parametrize("argv, needle", [
    (["--path", "spiral:0.1"], "allowed line:L, circle:R, eight:R (m) or goal:X,Y,DEG"),
    (["--path", "circle:2"], "must be in (0, 1] m"),
    (["--path", "circle:0.02"], "no edge of this outline can follow 'circle:0.02'"),
    (["--path", "line:1.0"], "its path takes the object over the edge"),
    (["--speed", "0.5"], "--speed must be in (0, 0.2]"),
    (["--shove", "1,0.5,0,10"], "|DX|, |DY| <= 0.1 m"),
    (["--seed", "-1"], "--seed must be an integer >= 0"),
])
def test_bad_input_is_one_line_exit_2_and_nothing_written(tmp_path, capsys, argv, needle):
    out = tmp_path / "out"
    base = {"--path": "circle:0.10", "--out": str(out)}
    for flag, value in zip(argv[::2], argv[1::2], strict=True):
        base[flag] = value
    assert main(["track"] + [f"{k}={v}" for k, v in base.items()]) == 2
    err = capsys.readouterr().err
    assert needle in err and len(err.strip().splitlines()) == 1, err
    assert not out.exists()


def test_an_unknown_pusher_is_one_line_exit_2(tmp_path, capsys):
    with pytest.raises(SystemExit) as stop:  # argparse's choices: the parser's one-line error
        main(["track", "--path", "line:0.10", "--pusher", "arm", "--out", str(tmp_path / "out")])
    assert stop.value.code == 2
    err = capsys.readouterr().err
    assert "--pusher: invalid choice: 'arm' (choose from 'tip', 'panda')" in err and len(err.strip().splitlines()) == 1
    assert not (tmp_path / "out").exists()


def test_a_short_line_writes_track_json_and_png_into_a_new_folder(tmp_path, capsys):
    out = tmp_path / "new" / "run"
    assert main(["track", "--path", "line:0.02", "--speed", "0.05", "--out", str(out), "--json"]) == 0
    assert (out / "track.json").is_file() and (out / "track.png").is_file()
    assert "pos_err_mean_mm" in capsys.readouterr().out


def test_a_round_outline_no_contact_can_steer_is_refused_in_one_line(tmp_path, capsys):
    angles = np.linspace(0.0, 2 * np.pi, 96, endpoint=False)  # a disc: every normal passes through its centre
    disc = "polygon:" + ",".join(f"{0.05 * np.cos(a):.5f},{0.05 * np.sin(a):.5f}" for a in angles)
    out = tmp_path / "out"
    assert main(["track", "--path", "goal:0.10,0.10,90", "--shape", disc, "--out", str(out)]) == 2
    err = capsys.readouterr().err
    assert "no face one contact can steer it by" in err and len(err.strip().splitlines()) == 1, err
    assert not out.exists()
