"""Videos: the demo filmed offscreen (TinyRenderer, no display), MP4 encoding, and
`--gui` refused clearly where there is no display (a run's films: tests/test_traces.py)."""

from __future__ import annotations

import imageio.v3 as iio
import pytest

from glbench.cli import main
from glbench.demo import run_demo


def test_the_demo_picks_at_transmission_and_films_it_beside_current_and_forces(tmp_path):
    r = run_demo(hold_s=0.5, fidelity="transmission", video=tmp_path / "pick.gif")
    assert r.object_stayed and r.lifted_m == pytest.approx(0.15, abs=0.01) and r.close_stop == "stalled"
    assert r.current_free_mean_a < 1.0 < r.current_hold_mean_a
    assert r.video == tmp_path / "pick.gif" and r.estimated_force_n > 0.0 and r.true_grip_n > 0.0
    frames = iio.imread(r.video, index=None)
    assert len(frames) == r.frames >= 20 and frames.shape[1:] == (300, 800, 3)  # the scene beside the panel
    scene, panel = frames[-1][:, :400], frames[-1][:, 400:]
    assert scene.std() > 10 and panel.std() > 10  # both drawn, not blank


def test_bad_video_and_gui_options_exit_2(tmp_path, capsys, monkeypatch):
    assert main(["demo", "--video", str(tmp_path / "pick.avi")]) == 2
    assert "--video" in capsys.readouterr().err
    monkeypatch.delenv("DISPLAY", raising=False)
    monkeypatch.delenv("WAYLAND_DISPLAY", raising=False)
    assert main(["demo", "--gui"]) == 2
    err = capsys.readouterr().err
    assert "--gui" in err and "no display" in err and err.count("\n") == 1


def test_an_mp4_needs_the_video_extra_or_encodes(tmp_path):
    pytest.importorskip("imageio_ffmpeg")  # the dev extra has it
    from glbench.trials.film import Film

    film = Film()
    film.frames = [iio.imread(iio.imwrite("<bytes>", _checker(i), extension=".png")) for i in range(6)]
    data = film.encode(".mp4")
    assert data[4:8] == b"ftyp" and len(iio.imread(data, index=None, extension=".mp4")) == 6


def _checker(i: int):
    import numpy as np

    img = np.zeros((48, 64, 3), dtype=np.uint8)
    img[:, (i * 8) % 64 :] = 200
    return img
