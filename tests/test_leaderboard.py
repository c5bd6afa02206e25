"""The leaderboard: merging reports, refusing mismatched task versions, the Markdown
table, and `make bench` end to end."""

from __future__ import annotations

import itertools
import json
import shutil
import subprocess
from pathlib import Path

import pytest

from glbench.bench.leaderboard import LeaderboardError, build_leaderboard, render_markdown
from glbench.bench.report import load_report
from glbench.bench.runner import run_suite
from glbench.bench.spec import SuiteSpec, load_task
from glbench.cli import main

ROOT = Path(__file__).resolve().parents[1]
TASK = """name = "squeeze-board"
version = {version}
kind = "squeeze"

[params]
theta1_deg = [50.0]
set_force_n = [80.0]
baseline_gap_m = [0.05]
settle_s = 2.0
average_s = 0.3
"""
ENTRIES = ("gl-robot/model/current-limit", "parallel-jaw/current-linear/current-limit")


def _report(tmp_path: Path, version: int, name: str, seed: int = 0) -> Path:
    spec = tmp_path / f"{name}.toml"
    spec.write_text(TASK.format(version=version))
    task = load_task(str(spec))
    suite = SuiteSpec(task.name, (task,), entries=ENTRIES)
    return run_suite(suite, tmp_path / name, seed=seed, workers=1, progress=None)


@pytest.fixture(scope="module")
def reports(tmp_path_factory):
    """Version 1 at seed 0, version 2, version 1 at seed 1 (the same task, other trials)."""
    tmp = tmp_path_factory.mktemp("boards")
    return _report(tmp, 1, "a"), _report(tmp, 2, "b"), _report(tmp, 1, "c", seed=1)


def test_one_row_per_entry_one_column_per_metric(reports, tmp_path, capsys):
    out = tmp_path / "board"
    assert main(["leaderboard", str(reports[0]), "--out", str(out)]) == 0
    board = json.loads((out / "leaderboard.json").read_text())
    assert [r["entry"] for r in board["rows"]] == sorted(ENTRIES)
    labels = [c["label"] for c in board["columns"]]
    assert "squeeze-board: mean |F−F_set| [N]" in labels
    for row in board["rows"]:
        assert row["trials"] == 1
        assert row["values"]["squeeze-board.success_rate"] == 1.0
        assert row["values"]["squeeze-board.mean_abs_dev"] < 10.0
    md = (out / "leaderboard.md").read_text()
    table = [line for line in md.splitlines() if line.startswith("|")]
    assert len(table) == 2 + len(ENTRIES)
    # pipes in the headers are escaped, so every row has the same number of cells
    assert len({line.replace("\\|", "").count("|") for line in table}) == 1
    assert "[N]" in table[0] and "squeeze-board v1" in md


def test_merging_reports_adds_their_trials(reports):
    a, c = load_report(reports[0]), load_report(reports[2])
    board = build_leaderboard([("a", a), ("c", c)])
    assert all(r["trials"] == 2 for r in board["rows"])
    table = [line for line in render_markdown(board).splitlines() if line.startswith("| `")]
    assert table and not any("—" in line for line in table)


def test_reports_of_different_task_versions_are_not_merged(reports, tmp_path, capsys):
    out = tmp_path / "board"
    assert main(["leaderboard", str(reports[0]), str(reports[1]), "--out", str(out)]) == 2
    err = capsys.readouterr().err
    assert "task 'squeeze-board': version differs" in err and len(err.strip().splitlines()) == 1
    assert not out.exists()
    with pytest.raises(LeaderboardError, match="no report"):
        build_leaderboard([])


def test_a_report_given_twice_is_refused_and_no_trial_counts_twice(reports, tmp_path, capsys):
    out = tmp_path / "board"
    assert main(["leaderboard", str(reports[0]), str(reports[0]), "--out", str(out)]) == 2
    err = capsys.readouterr().err
    assert "given twice" in err and len(err.strip().splitlines()) == 1
    assert not out.exists()
    a = load_report(reports[0])
    copy = json.loads(json.dumps(a))
    copy["trials"] = copy["trials"][:1]  # one trial of a in another report (a copied log line)
    with pytest.raises(LeaderboardError, match=a["trials"][0]["trial_id"]):
        build_leaderboard([("a", a), ("copy", copy)])


def test_a_report_whose_trials_disagree_with_its_task_version_is_refused(reports):
    a = json.loads(json.dumps(load_report(reports[0])))
    a["trials"][1]["task_version"] = 7
    with pytest.raises(LeaderboardError, match=r"is of task 'squeeze-board' v7, but the report's task is v1"):
        build_leaderboard([("a", a)])
    a["trials"][1]["task_version"], a["trials"][1]["task"] = 1, "elsewhere"
    with pytest.raises(LeaderboardError, match="absent"):
        build_leaderboard([("a", a)])


def test_an_unreadable_report_exits_2(tmp_path, capsys):
    bad = tmp_path / "report.json"
    bad.write_text("{")
    assert main(["leaderboard", str(bad), str(tmp_path / "missing.json")]) == 2
    err = capsys.readouterr().err
    assert "not JSON" in err
    assert not (tmp_path / "leaderboard.json").exists()


@pytest.mark.long
def test_make_bench_writes_a_valid_report_and_a_leaderboard_of_all_three_grippers(tmp_path):
    if shutil.which("make") is None:
        pytest.skip("make is not installed")
    out = tmp_path / "results"
    subprocess.run(["make", "bench", f"OUT={out}"], cwd=ROOT, check=True, capture_output=True, timeout=600)
    report = load_report(out / "bench" / "report.json")  # validated against the schema
    assert report["suite"] == "quick"
    assert not [t for t in report["trials"] if t["outcome"] in ("error", "invalid_simulation")]
    board = json.loads((out / "bench" / "leaderboard.json").read_text())
    assert {r["entry"].split("/")[0] for r in board["rows"]} == {"gl-robot", "robotiq-2f85-like", "parallel-jaw"}
    assert (out / "bench" / "leaderboard.md").read_text().count("\n|") >= 3
    assert (out / "mechanism.json").is_file()
    page = (out / "bench" / "report.html").read_text()  # the HTML report, beside report.json
    assert all(f'id="{key}"' in page for key in ("paper", "fig6", "fig9", "fig11", "fig12", "fig15", "fig16", "pick"))
    assert 'id="absent"' not in page  # the quick suite runs every built-in kind


def _synthetic_report(trials: list[dict]) -> dict:
    """A report of an enveloping pull-out task (baselines get no trials of it) and the
    given trials: enough for the leaderboard, which reads only these keys."""
    task = {
        "name": "pull-env",
        "version": 1,
        "kind": "pullout",
        "params": {
            "grasp": "enveloping",
            "direction": ["radial"],
            "theta1_deg": [40.0],
            "set_force_n": [150.0],
            "baseline_gap_m": [0.05],
            "cap_n": 300.0,
        },
        "repeats": 1,
        "description": "",
    }
    entries = [
        "gl-robot/model/current-limit",
        "gl-robot/ms/force-feedback",
        "gl-robot/oracle/force-feedback",
        "gl-robot/ms-lstm/force-feedback",
        "parallel-jaw/current-linear/current-limit",
    ]
    return {
        "suite": "s",
        "seed": 0,
        "fidelity": "transmission",
        "git_commit": None,
        "glbench_version": "test",
        "tasks": [task],
        "entries": entries,
        "trials": trials,
    }


def _trial(entry: str, outcome: str, figures: dict) -> dict:
    point = {"grasp": "enveloping", "theta1_deg": 40.0, "set_force_n": 150.0, "direction": "radial"}
    trial_id = f"{next(_IDS):016x}"
    return {
        "trial_id": trial_id, "task": "pull-env", "task_version": 1, "entry": entry, "point": point,
        "outcome": outcome, "figures": figures,
    }  # fmt: skip


_IDS = itertools.count(1)


def test_cells_tell_not_run_not_applicable_invalid_and_undefined_apart():
    held = {"payload_n": 300.0, "payload_ratio": 2.0}
    trials = [
        _trial("gl-robot/model/current-limit", "success", held),
        _trial("gl-robot/model/current-limit", "invalid_simulation", {"detail": "x"}),
        _trial("gl-robot/ms/force-feedback", "invalid_simulation", {"detail": "x"}),
        _trial("gl-robot/oracle/force-feedback", "not_held", {}),
    ]  # ms-lstm: applicable but absent; the parallel jaw cannot envelop
    board = build_leaderboard([("r", _synthetic_report(trials))])
    status = {r["entry"]: r["status"]["pull-env.mean_payload"] for r in board["rows"]}
    assert status == {
        "gl-robot/model/current-limit": "value",
        "gl-robot/ms/force-feedback": "invalid",
        "gl-robot/oracle/force-feedback": "undefined",
        "gl-robot/ms-lstm/force-feedback": "not_run",
        "parallel-jaw/current-linear/current-limit": "not_applicable",
    }
    md = render_markdown(board)
    row = {line.split("|")[1].strip(" `"): line for line in md.splitlines() if line.startswith("| `")}
    assert "300.0 †" in row["gl-robot/model/current-limit"]
    assert "invalid" in row["gl-robot/ms/force-feedback"]
    assert "not run" in row["gl-robot/ms-lstm/force-feedback"]
    assert "n/a" in row["parallel-jaw/current-linear/current-limit"]
    assert "—" in row["gl-robot/oracle/force-feedback"]
    assert "mean payload [N]: the dynamometer's largest reading" in md  # each column defined


def test_the_readme_defines_every_headline_metric():
    from glbench.bench.leaderboard import CELL_STATES, HEADLINES

    readme = (ROOT / "README.md").read_text()
    for kind, metrics in HEADLINES.items():
        for m in metrics:
            assert m.definition in readme, (kind, m.key)
    for key, (mark, meaning) in CELL_STATES.items():
        if key != "value":
            assert f"`{mark}`: {meaning}" in readme, key
