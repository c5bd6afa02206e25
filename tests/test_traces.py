"""Trial traces and films (`glbench run --traces --video`): each trial's time series in a
Parquet file, its facts naming the trial, and its GIF, both recorded without changing a
figure; the report's key frames of the films."""

from __future__ import annotations

import imageio.v3 as iio
import numpy as np
import pytest

from glbench.bench.report import VOLATILE_KEYS, load_report
from glbench.bench.runner import TRACES_DIR, RunError, run_suite
from glbench.bench.spec import SuiteSpec
from glbench.columnar import DRIVER_COLUMNS, ColumnarError, read_parquet, write_parquet
from glbench.report import render_report
from glbench.report.html import key_frames
from glbench.trials.trace import TRACE_COLUMNS, TRACE_FORMAT
from tests.conftest import tiny_squeeze

ENTRIES = ("gl-robot/ms-lstm/force-feedback", "robotiq-2f85-like/current-linear/current-limit")


def _stable(report: dict) -> list[dict]:
    return [{k: v for k, v in t.items() if k != "wall_s"} for t in report["trials"]]


@pytest.fixture(scope="module")
def runs(tmp_path_factory):
    tmp = tmp_path_factory.mktemp("traces")
    suite = SuiteSpec("traced", (tiny_squeeze(tmp, "squeeze-traced"),), entries=ENTRIES)
    plain = run_suite(suite, tmp / "plain", workers=1, progress=None)
    traced = run_suite(
        suite, tmp / "traced", workers=2, progress=None, traces=True, video_dir=tmp / "traced" / "videos"
    )
    return suite, load_report(plain), load_report(traced), traced.parent


def test_recording_the_trace_and_filming_change_no_figure(runs):
    _, plain, traced, _ = runs
    assert _stable(plain) == _stable(traced)
    assert {k: v for k, v in plain.items() if k not in (*VOLATILE_KEYS, "trials", "aggregates")} == {
        k: v for k, v in traced.items() if k not in (*VOLATILE_KEYS, "trials", "aggregates")
    }


def test_each_trial_has_its_trace_with_the_driver_the_estimate_and_the_truth(runs):
    _, _, report, out = runs
    files = sorted((out / TRACES_DIR).glob("*.parquet"))
    assert [f.stem for f in files] == sorted(t["trial_id"] for t in report["trials"])
    for trial in report["trials"]:
        columns, facts = read_parquet(out / TRACES_DIR / f"{trial['trial_id']}.parquet")
        assert facts["format"] == TRACE_FORMAT and facts["fidelity"] == "transmission"
        assert {k: facts[k] for k in ("trial_id", "task", "entry", "point", "seed", "outcome")} == {
            k: trial[k] for k in ("trial_id", "task", "entry", "point", "seed", "outcome")
        }
        assert list(columns)[: len(TRACE_COLUMNS)] == list(TRACE_COLUMNS)
        assert set(DRIVER_COLUMNS) <= set(columns)
        for loop in np.unique(columns["loop"]):
            assert np.all(np.diff(columns["t"][columns["loop"] == loop]) > 0)  # one row per tick
        pads = ("r_distal_normal_n", "l_distal_normal_n") if trial["entry"].startswith("gl-robot") else (
            "r_pad_normal_n", "l_pad_normal_n")  # fmt: skip
        squeeze = columns[pads[0]] + columns[pads[1]]
        assert squeeze.max() > 50.0  # the truth saw the 80 N squeeze
        assert np.isfinite(columns["object_z_m"]).all()
        if trial["entry"].endswith("force-feedback"):  # the estimator drove: its estimate is there
            estimate = columns["estimate_force_n"]
            assert np.isfinite(estimate).any() and set(columns["estimate_mode"]) <= {"", "parallel", "enveloping"}
            assert estimate[np.isfinite(estimate)][-1] == pytest.approx(trial["figures"]["estimated_force_n"], rel=0.1)


def test_a_traced_run_is_not_resumed_without_traces(runs):
    suite, _, _, out = runs
    with pytest.raises(RunError, match="different run"):
        run_suite(suite, out, workers=1, progress=None)


def test_a_file_without_glbench_facts_is_refused(tmp_path):
    import pyarrow as pa
    import pyarrow.parquet as pq

    pq.write_table(pa.table({"t": [0.0]}), tmp_path / "plain.parquet")
    with pytest.raises(ColumnarError, match=r"plain\.parquet"):
        read_parquet(tmp_path / "plain.parquet")
    (tmp_path / "text.parquet").write_text("t,current_a\n")
    with pytest.raises(ColumnarError, match=r"text\.parquet"):
        read_parquet(tmp_path / "text.parquet")
    write_parquet(tmp_path / "ok.parquet", {"t": np.arange(3.0)}, {"format": "x"})
    assert read_parquet(tmp_path / "ok.parquet")[1] == {"format": "x"}


def test_a_run_films_its_trials_and_the_report_shows_key_frames(runs):
    _, _, report, out = runs
    for t in report["trials"]:
        frames = iio.imread(out / "videos" / f"{t['trial_id']}.gif", index=None)
        assert len(frames) >= 15  # 1.5 s and more at 10 frames per simulated second
    clips = key_frames(out / "videos", report)
    assert set(clips) == {"gl-robot", "robotiq-2f85-like"} and all(len(f) == 4 for _, f in clips.values())
    page = render_report(report, clips=clips)
    assert 'id="videos"' in page and page.count('id="film-') == 8
