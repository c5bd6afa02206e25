"""Random task specs, suite specs, object specs and command lines: each is taken, or
refused with exit 2 and one line naming the problem — never a traceback.

The specs start from the shipped ones and are mutated (a key dropped, a value replaced
by one of another type, out of range, not finite, or nested), so that most reach the
deep checks of the kinds and the object parser. A command line that passes every check
reaches the work, which these tests stop at its door (the run's backend, the demo's
world, the model's report, the validation, the calibration, the dataset's generation,
the training): what is asserted is that nothing that is refused takes a traceback on
the way.
"""

from __future__ import annotations

import json
import math
import tomllib
from pathlib import Path
from typing import Any

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from glbench.bench.runner import expand
from glbench.bench.spec import TASKS_DIR, SuiteSpec, load_suite, parse_task, task_names
from glbench.cli import main
from glbench.errors import GLBenchError
from glbench.objects.registry import OBJECTS_DIR
from glbench.objects.spec import SPEC_NAME, parse_spec

TASKS = {name: tomllib.loads((TASKS_DIR / f"{name}.toml").read_text()) for name in task_names()}
OBJECT_SPECS = {p.parent.name: tomllib.loads(p.read_text()) for p in sorted(OBJECTS_DIR.glob(f"*/{SPEC_NAME}"))}
SUITES = {p.stem: tomllib.loads(p.read_text()) for p in sorted((TASKS_DIR / "suites").glob("*.toml"))}

RUNS = settings(
    max_examples=100, deadline=None, derandomize=True, suppress_health_check=[HealthCheck.function_scoped_fixture]
)
"""The same 100 draws every run: a CI run cannot fail on a draw no earlier run made. To
explore further, raise ``max_examples`` and drop ``derandomize``."""

text = st.text(st.characters(blacklist_categories=("Cs", "Cc")), max_size=10)
scalars = st.one_of(
    st.booleans(),
    st.integers(-(10**9), 10**9),
    st.floats(allow_nan=True, allow_infinity=True),
    st.sampled_from([0, -1, 1e-12, 1e300, "", "nan", "squeeze-quick", "gl-robot/model/current-limit"]),
    text,
)
values = st.recursive(
    scalars,
    lambda inner: st.one_of(st.lists(inner, max_size=4), st.dictionaries(text, inner, max_size=3)),
    max_leaves=6,
)


class _Reached(BaseException):
    """The work's door: valid input got this far (not an error any handler catches)."""


def _near(value: Any, draw: Any) -> Any:
    """A value of the same shape, pushed somewhere it may not be allowed."""
    if isinstance(value, bool):
        return not value
    if isinstance(value, int | float):
        return draw(st.sampled_from([-value, 0, value * 1e6, value + 0.5, math.nan, math.inf, -1]))
    if isinstance(value, list):
        return draw(st.sampled_from([[], value + value, value[:1], [*value, draw(values)]]))
    if isinstance(value, str):
        return draw(st.sampled_from(["", value.upper(), value + "x", " "]))
    return draw(values)


def _mutate(data: dict[str, Any], draw: Any, rounds: int) -> dict[str, Any]:
    """``data`` with ``rounds`` random changes anywhere in its tables and arrays."""
    data = json.loads(json.dumps(data))  # a deep copy (the specs hold no NaN)
    for _ in range(rounds):
        node: Any = data
        while True:  # walk down the tables and arrays (mostly), and change one entry
            keys = list(node) if isinstance(node, dict) else list(range(len(node)))
            if not keys:
                break
            nested = [k for k in keys if isinstance(node[k], dict | list) and node[k]]
            key = draw(st.sampled_from(nested if nested and draw(st.integers(0, 9)) < 7 else keys))
            child = node[key]
            if isinstance(child, dict | list) and child and draw(st.integers(0, 3)) > 0:
                node = child
                continue
            how = draw(st.sampled_from(["drop", "replace", "near", "add"]))
            if how == "drop":
                del node[key]
            elif how == "replace":
                node[key] = draw(values)
            elif how == "near":
                node[key] = _near(child, draw)
            elif isinstance(node, dict):
                node[draw(text)] = draw(values)
            else:
                node.append(draw(values))
            break
    return data


def _toml_value(v: Any) -> str:
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, int):
        return str(v)
    if isinstance(v, float):
        return "nan" if math.isnan(v) else ("inf" if v > 0 else "-inf") if math.isinf(v) else repr(v)
    if isinstance(v, str):
        return json.dumps(v, ensure_ascii=False)
    if isinstance(v, list):
        return "[" + ", ".join(_toml_value(x) for x in v) + "]"
    return "{" + ", ".join(f"{json.dumps(str(k))} = {_toml_value(x)}" for k, x in v.items()) + "}"


def _toml(data: dict[str, Any]) -> str:
    """``data`` as TOML, every table inline."""
    return "".join(f"{json.dumps(str(k))} = {_toml_value(v)}\n" for k, v in data.items())


def _one_line_refusal(exc: GLBenchError) -> None:
    assert "\n" not in str(exc), str(exc)


def _cli(argv: list[str], capsys: pytest.CaptureFixture[str]) -> None:
    """Run the CLI: it reaches the work, ends 0, or exits 2 with one line of error."""
    try:
        code = main(argv)
    except _Reached:
        capsys.readouterr()
        return
    except SystemExit as exc:  # refused by the argument parser
        assert exc.code == 2, argv
        err = capsys.readouterr().err
        assert err.count("\n") == 1 and err.startswith("glbench") and ": error: " in err, (argv, err)
        return
    err = capsys.readouterr().err
    assert code in (0, 2), (argv, code, err)
    if code == 2:
        assert err.count("\n") == 1 and err.startswith("glbench: error: "), (argv, err)


@pytest.fixture
def doors(monkeypatch: pytest.MonkeyPatch, tmp_path: Path) -> None:
    """Stop valid command lines where the work begins, in a folder of their own (a
    relative ``--out`` writes there)."""
    monkeypatch.chdir(tmp_path)

    def reached(*args: object, **kwargs: object) -> Any:
        raise _Reached

    monkeypatch.setattr("glbench.bench.runner.backend", lambda name: reached)
    monkeypatch.setattr("glbench.demo._pick", reached)
    monkeypatch.setattr("glbench.mechanism.envelope.design_report", reached)
    monkeypatch.setattr("glbench.sim.agreement.validation_report", reached)
    monkeypatch.setattr("glbench.bench.calibration.calibrate_all", reached)
    monkeypatch.setattr("glbench.bench.dataset.generate", reached)
    monkeypatch.setattr("glbench.sensing.train.train", reached)


@RUNS
@given(st.data())
def test_a_mutated_task_spec_is_taken_or_refused_in_one_line(tmp_path, capsys, doors, data):
    base = data.draw(st.sampled_from(sorted(TASKS)))
    spec = _mutate(TASKS[base], data.draw, data.draw(st.integers(1, 3)))
    try:
        task = parse_task(spec, "fuzz")
        expand(SuiteSpec(task.name, (task,)), 0)  # its trials, as a run would lay them out
    except GLBenchError as exc:
        _one_line_refusal(exc)
    path = tmp_path / "fuzz.toml"
    path.write_text(_toml(spec))
    _cli(["describe", str(path)], capsys)
    _cli(["run", str(path), "--out", str(tmp_path / "out")], capsys)


@RUNS
@given(st.data())
def test_a_mutated_suite_spec_is_taken_or_refused_in_one_line(tmp_path_factory, data):
    tasks = tmp_path_factory.mktemp("tasks")
    (tasks / "suites").mkdir()
    for name in TASKS:
        (tasks / f"{name}.toml").symlink_to(TASKS_DIR / f"{name}.toml")
    base = data.draw(st.sampled_from(sorted(SUITES)))
    spec = _mutate(SUITES[base], data.draw, data.draw(st.integers(1, 3)))
    (tasks / "suites" / f"{base}.toml").write_text(_toml(spec))
    try:
        suite = load_suite(base, tasks)
        expand(suite, 0)
    except GLBenchError as exc:
        _one_line_refusal(exc)


@RUNS
@given(st.data())
def test_a_mutated_object_spec_is_taken_or_refused_in_one_line(data):
    base = data.draw(st.sampled_from(sorted(OBJECT_SPECS)))
    spec = _mutate(OBJECT_SPECS[base], data.draw, data.draw(st.integers(1, 3)))
    try:
        parse_spec(base, spec, OBJECTS_DIR / base)
    except GLBenchError as exc:
        _one_line_refusal(exc)


WORDS = [
    "", "0", "-1", "1", "2", "1.5", "nan", "inf", "1e9", "abc", ",", "squeeze-quick", "quick", "ring-quick",
    "gl-robot/model/current-limit", "gl-robot/nobody/force-feedback", "a/b/c", "local", "ray", "linkage",
    "transmission", "127.0.0.1:1", "ur5", "scara", "/nonexistent/x", "{file}", "{file}/x", "{dir}", "{dir}/r.json",
    "--out", "--seed", "--workers", "--entries", "--fidelity", "--backend", "--address", "--model", "--traces",
    "--video", "--plugin", "--json", "--speed-rpm", "--current-limit-a", "--hold-s", "--close-limit-s", "--arm",
    "--quick", "--no-convergence", "--per-object", "--speeds-rpm", "--epochs", "--lstm-set", "--compensation-set",
    "a.parquet", "{file}.parquet",
]  # fmt: skip
COMMANDS = [
    ["run"], ["bench"], ["demo"], ["describe"], ["list"], ["leaderboard"], ["report"], ["mechanism"], ["validate"],
    ["calibrate"], ["sensing", "dataset"], ["sensing", "train"],
]  # fmt: skip
"""Every command but the two that regenerate the repository's own files (``assets``,
``objects``)."""


@RUNS
@given(st.sampled_from(COMMANDS), st.lists(st.sampled_from(WORDS), max_size=6))
def test_a_random_command_line_is_taken_or_refused_in_one_line(tmp_path, capsys, doors, command, words):
    blocker = tmp_path / "file"
    blocker.write_text("x")
    argv = [*command, *(w.format(file=blocker, dir=tmp_path) for w in words)]
    _cli(argv, capsys)
    assert blocker.read_text() == "x"


def test_the_mutations_reach_deep_checks():
    """Not vacuous: a spec with a kind's parameter out of range is refused by the kind,
    naming the parameter, and the shipped specs parse."""
    spec = json.loads(json.dumps(TASKS["squeeze-quick"]))
    spec["params"]["theta1_deg"] = [500.0]
    with pytest.raises(GLBenchError, match="theta1_deg"):
        parse_task(spec, "fuzz")
    for name, data in TASKS.items():
        assert parse_task(data, name).name == name
    for name, data in OBJECT_SPECS.items():
        assert parse_spec(name, data, Path(OBJECTS_DIR / name)).name == name
