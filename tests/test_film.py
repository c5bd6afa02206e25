"""Videos: the demo and a run's trials filmed offscreen (TinyRenderer, no display), the
report's key frames of them, and `--gui` refused clearly where there is no display."""

from __future__ import annotations

import imageio.v3 as iio
import pytest

from glbench.bench.report import load_report
from glbench.bench.runner import run_suite
from glbench.bench.spec import SuiteSpec
from glbench.cli import main
from glbench.report import render_report
from glbench.report.html import key_frames
from tests.conftest import tiny_squeeze

ENTRIES = ("gl-robot/ms-lstm/force-feedback", "parallel-jaw/current-linear/current-limit")


def test_the_demo_films_the_pick_beside_current_and_forces(tmp_path, capsys):
    path = tmp_path / "pick.gif"
    argv = ["demo", "--fidelity", "transmission", "--hold-s", "0.3", "--video", str(path)]
    assert main(argv) == 0
    out = capsys.readouterr().out
    frames = iio.imread(path, index=None)
    assert f"wrote {path} ({len(frames)} frames" in out and "estimated" in out
    assert len(frames) >= 20 and frames.shape[1:] == (300, 800, 3)  # the scene beside the panel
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


def test_a_run_films_its_trials_and_the_report_shows_key_frames(tmp_path):
    suite = SuiteSpec("filmed", (tiny_squeeze(tmp_path, "squeeze-filmed"),), entries=ENTRIES)
    plain = load_report(run_suite(suite, tmp_path / "plain", workers=1, progress=None))
    filmed = load_report(
        run_suite(suite, tmp_path / "run", workers=2, progress=None, video_dir=tmp_path / "run" / "videos")
    )
    assert [t["figures"] for t in plain["trials"]] == [t["figures"] for t in filmed["trials"]]  # filming moves nothing
    for t in filmed["trials"]:
        frames = iio.imread(tmp_path / "run" / "videos" / f"{t['trial_id']}.gif", index=None)
        assert len(frames) >= 15  # 1.5 s and more at 10 frames per simulated second
    clips = key_frames(tmp_path / "run" / "videos", filmed)
    assert set(clips) == {"gl-robot", "parallel-jaw"} and all(len(f) == 4 for _, f in clips.values())
    page = render_report(filmed, clips=clips)
    assert 'id="videos"' in page and page.count('id="film-') == 8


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
