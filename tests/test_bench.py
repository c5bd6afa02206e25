"""The benchmark runner: tasks as data, seeds from identity, determinism across worker
counts, resuming a killed run, reports against their schema, and bad input."""

from __future__ import annotations

import io
import json
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest

from glbench.bench.kinds import KINDS
from glbench.bench.report import VOLATILE_KEYS, ReportError, load_report
from glbench.bench.runner import LOG_NAME, RunError, expand, run_suite
from glbench.bench.spec import SuiteSpec, load_suite, load_task, parse_task, suite_names, task_names
from glbench.cli import main
from glbench.errors import TaskSpecError

SQUEEZE = """name = "squeeze-test"
version = 1
kind = "squeeze"
repeats = {repeats}

[params]
theta1_deg = [50.0]
set_force_n = {forces}
settle_s = 2.0
average_s = 0.3
"""


GL = ("gl-robot/model/current-limit",)
"""One entry keeps the runner's tests short; the entries' own tests are in test_entries."""


def _task_file(tmp_path: Path, forces: str = "[60.0, 120.0]", repeats: int = 1) -> Path:
    path = tmp_path / "squeeze-test.toml"
    path.write_text(SQUEEZE.format(forces=forces, repeats=repeats))
    return path


def _stable(report: dict) -> dict:
    out = {k: v for k, v in report.items() if k not in VOLATILE_KEYS}
    out["trials"] = [{k: v for k, v in t.items() if k != "wall_s"} for t in report["trials"]]
    return out


def test_every_committed_task_and_suite_loads():
    assert {"quick", "paper", "full"} <= set(suite_names())
    for name in task_names():
        assert load_task(name).name == name
    for name in suite_names():
        assert load_suite(name).tasks


def test_the_quick_suite_has_every_implemented_kind():
    assert {t.kind for t in load_suite("quick").tasks} == set(KINDS)


def test_the_paper_squeeze_task_is_table_iii():
    t = load_task("squeeze-parallel")
    assert t.params["theta1_deg"] == [40.0, 50.0, 60.0]
    assert t.params["set_force_n"] == [50.0 + 25.0 * i for i in range(7)]
    assert t.repeats == 30
    assert len(expand(SuiteSpec("s", (t,), entries=GL), 0)) == 3 * 7 * 30


def test_seeds_come_from_identity_not_position():
    a, b = load_task("squeeze-quick"), load_task("pick-lift-quick")
    both = {t.trial_id: t.seed for t in expand(SuiteSpec("s", (a, b)), 7)}
    alone = {t.trial_id: t.seed for t in expand(SuiteSpec("s", (b,)), 7)}
    assert alone.items() <= both.items()
    assert len(set(both)) == len(both)
    # the identity holds the seed and the fidelity; the fidelity does not change the seeds
    other_seed = {t.trial_id: t.seed for t in expand(SuiteSpec("s", (b,)), 8)}
    assert not other_seed.keys() & alone.keys() and set(other_seed.values()) != set(alone.values())
    linkage = expand(SuiteSpec("s", (b,)), 7, "linkage")
    assert not {t.trial_id for t in linkage} & alone.keys()
    assert sorted(t.seed for t in linkage) == sorted(alone.values())
    # an entry added to the suite changes no other entry's trials
    one = {t.trial_id: t.seed for t in expand(SuiteSpec("s", (a,), entries=GL), 7)}
    assert one.items() <= both.items()


def test_each_kind_runs_the_entries_it_supports():
    trials = expand(load_suite("quick"), 0)
    by_entry: dict[str, set[str]] = {}
    for t in trials:
        by_entry.setdefault(t.entry, set()).add(t.task.kind)
    assert by_entry["gl-robot/model/current-limit"] == set(KINDS)  # GL-Robot's reference entry
    assert by_entry["gl-robot/current-linear/current-limit"] == set(KINDS) - {"max-force", "pick-lift", "mode-switch"}
    assert by_entry["parallel-jaw/current-linear/current-limit"] == set(KINDS) - {"pick-lift", "mode-switch"}
    assert {e.split("/")[0] for e in by_entry} == {"gl-robot", "parallel-jaw", "robotiq-2f85-like"}


def test_same_seed_same_report_with_one_worker_and_with_two(tmp_path):
    task = load_task(str(_task_file(tmp_path)))
    suite = SuiteSpec(task.name, (task,), entries=GL)
    r1 = load_report(run_suite(suite, tmp_path / "w1", seed=3, workers=1, progress=None))
    r2 = load_report(run_suite(suite, tmp_path / "w2", seed=3, workers=2, progress=None))
    assert _stable(r1) == _stable(r2)
    assert [t["outcome"] for t in r1["trials"]] == ["success", "success"]
    # the current-limit close lands near the set force (the model's current for it)
    for t in r1["trials"]:
        assert abs(t["figures"]["deviation_rate"]) < 0.25, t
    r3 = load_report(run_suite(suite, tmp_path / "w3", seed=4, workers=1, progress=None))
    assert [t["seed"] for t in r3["trials"]] != [t["seed"] for t in r1["trials"]]
    # each finished trial gets a terminal line with its outcome and headline figures
    lines = io.StringIO()
    run_suite(suite, tmp_path / "w3", seed=4, workers=1, progress=lines)  # resumed: nothing to run, no line
    assert "[" not in lines.getvalue()
    r4 = load_report(run_suite(suite, tmp_path / "w4", seed=4, workers=1, progress=lines))
    for t in r4["trials"]:
        force = f"measured_force {t['figures']['measured_force_n']:.4g} N"
        assert f"{t['task']} {t['entry']} [" in lines.getvalue() and f"]: success; {force}" in lines.getvalue()
    assert lines.getvalue().count("\n") == len(r4["trials"]) + 1  # a line per trial over the bar, which ends


def test_baselines_and_the_oracle_are_deterministic_across_worker_counts(tmp_path):
    task = load_task(str(_task_file(tmp_path, forces="[60.0]")))
    entries = ("parallel-jaw/current-linear/current-limit", "robotiq-2f85-like/current-linear/current-limit")
    suite = SuiteSpec(task.name, (task,), entries=(*entries, "gl-robot/oracle/force-feedback"))
    r1 = load_report(run_suite(suite, tmp_path / "w1", seed=3, workers=1, progress=None))
    r2 = load_report(run_suite(suite, tmp_path / "w2", seed=3, workers=2, progress=None))
    assert _stable(r1) == _stable(r2)
    assert len(r1["trials"]) == 5 and {t["outcome"] for t in r1["trials"]} == {"success"}


def test_a_run_killed_part_way_resumes_to_the_same_report(tmp_path):
    path = _task_file(tmp_path, forces="[60.0, 90.0, 120.0]")
    cmd = [sys.executable, "-m", "glbench", "run", str(path), "--workers", "1", "--seed", "5", "--entries", GL[0]]
    whole = tmp_path / "whole"
    subprocess.run([*cmd, "--out", str(whole)], check=True, capture_output=True, timeout=300)
    killed = tmp_path / "killed"
    proc = subprocess.Popen([*cmd, "--out", str(killed)], stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    log = killed / LOG_NAME
    deadline = time.monotonic() + 240
    while time.monotonic() < deadline and not (log.exists() and log.read_text().count("\n") >= 1):
        time.sleep(0.05)
    os.kill(proc.pid, signal.SIGKILL)
    proc.wait()
    done_before = log.read_text().count("\n")
    assert 1 <= done_before < 3
    assert not (killed / "report.json").exists()
    subprocess.run([*cmd, "--out", str(killed)], check=True, capture_output=True, timeout=300)
    lines = [json.loads(x) for x in log.read_text().splitlines()]
    assert len(lines) == 3 and len({x["trial_id"] for x in lines}) == 3  # no trial ran twice
    assert _stable(load_report(killed / "report.json")) == _stable(load_report(whole / "report.json"))


def test_a_torn_last_log_line_is_dropped(tmp_path):
    task = load_task(str(_task_file(tmp_path, forces="[60.0]")))
    suite = SuiteSpec(task.name, (task,), entries=GL)
    out = tmp_path / "run"
    run_suite(suite, out, workers=1, progress=None)
    log = out / LOG_NAME
    good = log.read_text()
    log.write_text(good + '{"trial_id": "abc", "outc')
    report = load_report(run_suite(suite, out, workers=1, progress=None))
    assert len(report["trials"]) == 1
    assert log.read_text() == good


def test_a_trial_that_raises_is_recorded_and_the_run_goes_on(tmp_path, monkeypatch):
    task = load_task(str(_task_file(tmp_path)))
    real = KINDS["squeeze"].run

    def flaky(params, point, seed, fidelity, entry):
        if point["set_force_n"] == 60.0:
            raise RuntimeError("the fixture fell over")
        return real(params, point, seed, fidelity, entry)

    monkeypatch.setattr(KINDS["squeeze"], "run", flaky)
    report = load_report(run_suite(SuiteSpec(task.name, (task,), entries=GL), tmp_path / "r", workers=1, progress=None))
    by_force = {t["point"]["set_force_n"]: t for t in report["trials"]}
    assert by_force[60.0]["outcome"] == "error"
    assert "the fixture fell over" in by_force[60.0]["error"]
    assert by_force[120.0]["outcome"] == "success"


def test_a_trial_with_a_figure_that_is_not_finite_is_an_invalid_simulation(tmp_path, monkeypatch):
    from glbench.bench.kinds.base import TrialOutcome

    task = load_task(str(_task_file(tmp_path, forces="[60.0, 120.0, 180.0]")))

    def broken(params, point, seed, fidelity, entry):
        figures = {"set_force_n": point["set_force_n"], "measured_force_n": 50.0}
        if point["set_force_n"] == 60.0:
            figures["measured_force_n"], figures["estimated_force_n"] = float("nan"), float("inf")
        if point["set_force_n"] == 120.0:
            figures["estimated_force_n"] = 1.0e12  # a force no hand makes
        return TrialOutcome("success", figures)

    monkeypatch.setattr(KINDS["squeeze"], "run", broken)
    report = load_report(run_suite(SuiteSpec(task.name, (task,), entries=GL), tmp_path / "r", workers=1, progress=None))
    by_force = {t["point"]["set_force_n"]: t for t in report["trials"]}
    bad = by_force[60.0]
    assert bad["outcome"] == "invalid_simulation"
    assert (
        "measured_force_n = nan" in bad["figures"]["detail"] and "estimated_force_n = inf" in bad["figures"]["detail"]
    )
    assert set(bad["figures"]) == {"set_force_n", "detail"}
    forged = by_force[120.0]
    assert (
        forged["outcome"] == "invalid_simulation"
        and "estimated_force_n = 1000000000000.0" in forged["figures"]["detail"]
    )
    assert forged["figures"]["measured_force_n"] == 50.0
    assert by_force[180.0]["outcome"] == "success" and by_force[180.0]["figures"]["measured_force_n"] == 50.0
    assert "NaN" not in (tmp_path / "r" / LOG_NAME).read_text()  # the log stays JSON


def test_a_folder_holding_another_run_is_refused(tmp_path, capsys):
    path = _task_file(tmp_path, forces="[60.0]")
    out = tmp_path / "run"
    assert main(["run", str(path), "--out", str(out), "--workers", "1", "--entries", GL[0]]) == 0
    before = (out / "report.json").read_bytes()
    assert main(["run", str(path), "--out", str(out), "--workers", "1", "--seed", "9", "--entries", GL[0]]) == 2
    assert "holds a different run" in capsys.readouterr().err
    assert (out / "report.json").read_bytes() == before


def test_a_corrupt_report_is_refused(tmp_path):
    bad = tmp_path / "report.json"
    bad.write_text("{not json")
    with pytest.raises(ReportError, match="not JSON"):
        load_report(bad)
    bad.write_text(json.dumps({"schema": "glbench.report/1"}))
    with pytest.raises(ReportError, match="required"):
        load_report(bad)


@pytest.mark.parametrize(
    ("spec", "message"),
    [
        (SQUEEZE.format(forces="[60.0, 500.0]", repeats=1), "params.set_force_n: must be in [5, 300], got 500.0"),
        (SQUEEZE.format(forces="[60.0]", repeats=0), "squeeze-test: repeats: must be an integer in [1, 1000]"),
        (SQUEEZE.format(forces="[60.0]", repeats=1).replace("kind = ", "colour = 1\nkind = "), "colour: unknown key"),
        (SQUEEZE.format(forces="[60.0]", repeats=1).replace('"squeeze"', '"juggle"'), "unknown kind 'juggle'"),
        (SQUEEZE.format(forces="[60.0]", repeats=1) + "speed = 3\n", "params.speed: unknown parameter"),
        (SQUEEZE.format(forces="[60.0", repeats=1), "not valid TOML"),
        (
            'name = "p"\nversion = 1\nkind = "pick-lift"\n[params]\nobjects = ["unicorn"]\n',
            "params.objects: unknown object 'unicorn'",
        ),
    ],
)
def test_bad_task_specs_exit_2_naming_the_field(tmp_path, capsys, spec, message):
    path = tmp_path / "squeeze-test.toml"
    path.write_text(spec)
    out = tmp_path / "out"
    assert main(["run", str(path), "--out", str(out)]) == 2
    err = capsys.readouterr().err
    assert err.startswith("glbench: error: ") and message in err, err
    assert len(err.strip().splitlines()) == 1
    assert not out.exists()


@pytest.mark.parametrize(
    ("entries", "message"),
    [
        ("gl-robot/model", "must be 'gripper/estimator/controller'"),
        ("gl-robot/psychic/current-limit", "unknown estimator 'psychic'"),
        ("barrett/model/current-limit", "unknown gripper 'barrett'"),
        ("parallel-jaw/model/current-limit", "the 'model' estimator is built on gl-robot's model; gl-robot only"),
        ("gl-robot/oracle/current-limit", "the oracle only measures; pair it with force-feedback"),
        ("gl-robot/model/current-limit,gl-robot/model/current-limit", "an entry is listed twice"),
    ],
)
def test_bad_entries_exit_2_naming_them(tmp_path, capsys, entries, message):
    out = tmp_path / "out"
    assert main(["run", str(_task_file(tmp_path)), "--out", str(out), "--entries", entries]) == 2
    err = capsys.readouterr().err
    assert err.startswith("glbench: error: ") and message in err, err
    assert len(err.strip().splitlines()) == 1
    assert not out.exists()


def test_a_suite_naming_a_bad_entry_is_refused(tmp_path):
    suites = tmp_path / "suites"
    suites.mkdir()
    _task_file(tmp_path)
    (suites / "s.toml").write_text('name = "s"\ntasks = [{ task = "squeeze-test" }]\nentries = ["gl-robot/x/y"]\n')
    with pytest.raises(Exception, match=r"s: entries\[0\]: unknown estimator 'x'"):
        load_suite("s", tmp_path)


def test_a_suite_task_may_name_the_only_entries_that_run_it(tmp_path):
    suites = tmp_path / "suites"
    suites.mkdir()
    _task_file(tmp_path)
    gl, jaw = "gl-robot/model/current-limit", "parallel-jaw/current-linear/current-limit"
    (suites / "s.toml").write_text(
        f'name = "s"\ntasks = [{{ task = "squeeze-test", entries = ["{jaw}"] }}]\nentries = ["{gl}", "{jaw}"]\n'
    )
    suite = load_suite("s", tmp_path)
    assert suite.tasks[0].entries == (jaw,) and suite.tasks[0].to_dict()["entries"] == [jaw]
    assert {t.entry for t in expand(suite, 0)} == {jaw}
    # the same trial as an unrestricted run's: its seed and id do not depend on the restriction
    whole = {t.trial_id for t in expand(SuiteSpec("s", (load_task("squeeze-test", tmp_path),), entries=(gl, jaw)), 0)}
    assert {t.trial_id for t in expand(suite, 0)} <= whole
    (suites / "s.toml").write_text('name = "s"\ntasks = [{ task = "squeeze-test", entries = ["gl-robot/x/y"] }]\n')
    with pytest.raises(TaskSpecError, match=r"s: tasks\[0\].entries\[0\]: unknown estimator 'x'"):
        load_suite("s", tmp_path)


def test_an_unknown_task_exits_2(tmp_path, capsys):
    assert main(["run", "no-such-task", "--out", str(tmp_path / "o")]) == 2
    err = capsys.readouterr().err
    assert "no-such-task" in err and "no such task or suite" in err and "squeeze-parallel" in err
    assert not (tmp_path / "o").exists()


def test_a_bad_worker_count_exits_2(tmp_path, capsys):
    with pytest.raises(SystemExit) as exc:
        main(["run", "quick", "--workers", "0", "--out", str(tmp_path / "o")])
    assert exc.value.code == 2
    assert "--workers: must be an integer >= 1, got 0" in capsys.readouterr().err


def test_list_commands(capsys):
    assert main(["list", "tasks"]) == 0
    assert "squeeze-parallel" in capsys.readouterr().out
    assert main(["list", "kinds"]) == 0
    assert "pick-lift" in capsys.readouterr().out
    assert main(["list", "objects"]) == 0
    assert "coin" in capsys.readouterr().out
    assert main(["list", "grippers"]) == 0
    out = capsys.readouterr().out
    assert "robotiq-2f85-like" in out and "parallel-jaw" in out and "gl-robot" in out
    assert main(["list", "estimators"]) == 0
    assert "oracle" in capsys.readouterr().out
    assert main(["list", "entries"]) == 0
    assert "gl-robot/model/current-limit" in capsys.readouterr().out


def test_parse_task_names_the_spec_in_errors():
    with pytest.raises(Exception, match=r"t\.toml: version: missing"):
        parse_task({"name": "x", "kind": "squeeze"}, "t.toml")


# --- declared parameters (glbench describe) -------------------------------------------------


def test_every_kind_declares_its_parameters_once_with_units_and_descriptions():
    from glbench.bench.kinds.base import REQUIRED, Param, check_params

    for name in KINDS:
        kind = KINDS[name]
        declared = kind.PARAMS
        assert declared and all(isinstance(p, Param) and p.description for p in declared), name
        assert len({p.name for p in declared}) == len(declared), name
        for p in declared:
            assert p.unit in ("", "-", "N", "m", "s", "rpm", "m/s", "deg"), (name, p.name)
            if p.type in ("number", "numbers", "integer"):
                assert p.lo is not None and p.hi is not None and p.lo <= p.hi, (name, p.name)
            if p.default is not REQUIRED and p.type not in ("names",):
                try:
                    p.check(name, p.default)  # every default lies in its own range
                except Exception as exc:  # OPTIONAL is no value
                    assert "optional" in repr(p.default), (name, p.name, exc)
        # the declaration is what validates: an unknown key and an out-of-range value fail
        with pytest.raises(TaskSpecError, match=r"params\.not_a_param: unknown parameter"):
            check_params("t", {"not_a_param": 1}, declared)
        p = next(p for p in declared if p.type == "number")
        with pytest.raises(TaskSpecError, match=rf"params\.{p.name}: must be in \["):
            p.check("t", 2.0 * p.hi + 1.0)


def test_a_task_validates_to_its_declared_defaults():
    from glbench.bench.kinds.base import OPTIONAL

    t = load_task("pullout-quick")
    declared = {p.name: p for p in KINDS["pullout"].PARAMS}
    assert set(t.params) == set(declared)
    assert t.params["cap_n"] == declared["cap_n"].default == 300.0  # not in the task file: the default
    assert t.params["rate_m_s"] == 0.02  # in the task file
    mode = {p.name: p for p in KINDS["mode-switch"].PARAMS}
    assert mode["theta1_deg"].default is OPTIONAL


def test_glbench_describe_prints_a_kind_and_a_task(capsys):
    assert main(["describe", "ring"]) == 0
    out = capsys.readouterr().out
    assert "kind ring" in out and "band_rate" in out and "0.01–0.5" in out and "required" in out
    assert main(["describe", "ring-quick"]) == 0
    out = capsys.readouterr().out
    assert "task ring-quick v" in out and "[75]" in out  # the task's value beside the default
    assert main(["describe", "no-such-thing"]) == 2
    assert "neither a task kind" in capsys.readouterr().err


def test_the_report_schema_knows_every_outcome():
    from glbench.bench.kinds.base import OUTCOMES
    from glbench.bench.report import SCHEMA_PATH

    schema = json.loads(SCHEMA_PATH.read_text())
    enum = schema["properties"]["trials"]["items"]["properties"]["outcome"]["enum"]
    assert set(enum) == {*OUTCOMES, "error"}


@pytest.fixture(scope="module")
def logged_run(tmp_path_factory):
    """A finished one-trial run (seed 0) and a record of the same trial at seed 7."""
    tmp = tmp_path_factory.mktemp("logged")
    task = load_task(str(_task_file(tmp, forces="[60.0]")))
    suite = SuiteSpec(task.name, (task,), entries=GL)
    run_suite(suite, tmp / "seed0", workers=1, progress=None)
    run_suite(suite, tmp / "seed7", seed=7, workers=1, progress=None)
    good = (tmp / "seed0" / LOG_NAME).read_text()
    other = (tmp / "seed7" / LOG_NAME).read_text()
    return tmp, good, other


def _forged(good: str, **changes) -> str:
    record = json.loads(good)
    for key, value in changes.items():
        if key == "figure":
            record["figures"][next(iter(record["figures"]))] = value
        elif key == "force":
            record["figures"]["measured_force_n"] = value
        else:
            record[key] = value
    return json.dumps(record, allow_nan=True) + "\n"


@pytest.mark.parametrize(
    ("lines", "message"),
    [
        (lambda good, other: ["42\n", good], "line 1: not a trial record"),
        (lambda good, other: ['{"trial_id": "abc"}\n', good], "line 1: not a trial record"),
        (lambda good, other: ["\x00\xff\xfe garbage\n", good], "line 1 is not JSON"),
        (lambda good, other: [other], "is not a trial of this run"),
        (lambda good, other: [_forged(good, repeat=3)], "repeat differ"),
        (lambda good, other: [_forged(good, task_version=9)], "task_version differ"),
        (lambda good, other: [good, good], "already logged at line 1"),
        (lambda good, other: [_forged(good, figure=float("nan"))], "is not finite"),
        (lambda good, other: [_forged(good, force=1.0e12)], "measured_force_n = 1000000000000.0 is not finite or past"),
    ],
)
def test_a_resumed_log_holds_only_trials_of_this_run(logged_run, tmp_path, capsys, lines, message):
    src, good, other = logged_run
    out = tmp_path / "run"
    out.mkdir()
    (out / "run.json").write_bytes((src / "seed0" / "run.json").read_bytes())
    text = "".join(lines(good, other))
    (out / LOG_NAME).write_bytes(text.encode("latin-1") if "\xff" in text else text.encode())
    task_path = src / "squeeze-test.toml"
    code = main(["run", str(task_path), "--entries", GL[0], "--workers", "1", "--out", str(out)])
    err = capsys.readouterr().err
    assert code == 2
    assert err.count("\n") == 1 and str(out / LOG_NAME) in err and message in err
    assert not (out / "report.json").exists()


def test_a_log_without_its_run_file_is_refused(logged_run, tmp_path, capsys):
    src, _, other = logged_run
    out = tmp_path / "run"
    out.mkdir()
    (out / LOG_NAME).write_text(other)
    assert main(["run", str(src / "squeeze-test.toml"), "--entries", GL[0], "--out", str(out)]) == 2
    err = capsys.readouterr().err
    assert "has no run.json" in err and err.count("\n") == 1
    assert not (out / "run.json").exists() and not (out / "report.json").exists()


def test_a_run_loads_the_model_it_is_given_and_records_it(tmp_path):
    import dataclasses

    from glbench.sensing.ms_lstm import DEFAULT_MODEL_PATH, load_model, model_in_use, save_model

    mine = tmp_path / "mine.pt"  # the shipped weights under other metadata: another file, another digest
    shipped = load_model(DEFAULT_MODEL_PATH)
    save_model(mine, dataclasses.replace(shipped, meta={"note": "mine"}))
    task = load_task(str(_task_file(tmp_path, forces="[60.0]")))
    suite = SuiteSpec(task.name, (task,), entries=("gl-robot/ms-lstm/force-feedback",))
    report = load_report(run_suite(suite, tmp_path / "r", workers=1, progress=None, model=mine))
    assert report["model_sha256"] == load_model(mine).sha256 != shipped.sha256
    assert json.loads((tmp_path / "r" / "run.json").read_text())["model_sha256"] == report["model_sha256"]
    assert report["trials"][0]["outcome"] == "success"
    assert model_in_use() == DEFAULT_MODEL_PATH  # the process's model as it was
    with pytest.raises(RunError, match="different run"):  # the folder is this model's run
        run_suite(suite, tmp_path / "r", workers=1, progress=None)


def _stderr_lines(text: str) -> list[str]:
    return [line for line in text.splitlines() if line.strip() and not line.startswith("pybullet build time")]


def test_ctrl_c_ends_a_run_with_one_line_and_the_same_command_resumes(tmp_path):
    # eight trials: the run must still be going when the interrupt lands, however slowly
    # this test is scheduled on a loaded machine after it sees the first line
    path = _task_file(tmp_path, forces="[60.0, 75.0, 90.0, 105.0, 120.0, 135.0, 150.0, 165.0]")
    out = tmp_path / "run"
    cmd = [sys.executable, "-m", "glbench", "run", str(path), "--workers", "2", "--entries", GL[0], "--out", str(out)]
    # Ctrl-C reaches the terminal's whole process group: the runner and its workers
    proc = subprocess.Popen(cmd, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True, start_new_session=True)
    log = out / LOG_NAME
    deadline = time.monotonic() + 240
    while time.monotonic() < deadline and not (log.exists() and log.read_text().count("\n") >= 1):
        time.sleep(0.05)
    os.killpg(proc.pid, signal.SIGINT)
    _, err = proc.communicate(timeout=120)
    kept = log.read_text().count("\n")
    assert proc.returncode == 130
    lines = _stderr_lines(err.replace("\r", "\n"))
    # the progress bar's lines and the finished trials' lines aside
    message = [line for line in lines if not line.startswith(("[", "  "))]
    assert message == [f"glbench: interrupted: {kept} of 8 trials are kept in {log}; the same command resumes the run"]
    assert "Traceback" not in err and "KeyboardInterrupt" not in err
    assert 1 <= kept < 8 and not (out / "report.json").exists()
    subprocess.run(cmd, check=True, capture_output=True, timeout=300)
    assert len(load_report(out / "report.json")["trials"]) == 8
