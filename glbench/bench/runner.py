"""The trial runner: a suite expanded into trials, run on a backend (a pool of local
processes or Ray tasks: :mod:`glbench.bench.backends`), logged one JSON line per
finished trial, resumable, and summarised in a report.

Identity and seeds. A trial is (task, task version, entry, parameter point, repeat);
its id is a hash of that identity, and its seed is derived from the suite seed and the
id — never from its position in a list — so adding a task or a worker changes no
other trial's numbers.

The log. ``OUT/trials.jsonl`` gets one line per finished trial, flushed and synced as
it is written; ``OUT/run.json`` records what the run is (suite, seed, fidelity, task
specs). Restarting with the same output folder skips the trials already in the log
(a torn last line, from a killed run, is dropped) and runs the rest; a folder holding
a different run is refused. The report is rebuilt from the log alone, trials in id
order, so a resumed run reports exactly what an uninterrupted one does.
"""

from __future__ import annotations

import hashlib
import json
import os
import sys
import time
from collections.abc import Sequence
from pathlib import Path
from typing import Any, TextIO

from glbench.bench.backends import Backend, BackendOptions, backend
from glbench.bench.entries import parse_entry
from glbench.bench.kinds import KINDS
from glbench.bench.spec import SuiteSpec
from glbench.bench.trial import COST, MAX_FORCE_N, TRACE_KEY, VIDEO_KEY, Trial, run_trial, trial_cost, unphysical
from glbench.errors import GLBenchError, ParameterError
from glbench.io import dumps_json, write_atomic

__all__ = [
    "COST",
    "LOG_NAME",
    "RUN_NAME",
    "TRACES_DIR",
    "VIDEOS_DIR",
    "RunInterrupted",
    "Trial",
    "expand",
    "run_suite",
    "run_trial",
    "trial_cost",
    "trial_line",
    "trial_seed",
]

LOG_NAME = "trials.jsonl"
RUN_NAME = "run.json"
TRACES_DIR = "traces"
VIDEOS_DIR = "videos"
"""Where ``--video`` films a run's trials unless told otherwise (in its output folder)."""


class RunError(GLBenchError):
    """An output folder that holds another run, or an unreadable log."""


class RunInterrupted(Exception):
    """A run stopped by an interrupt (Ctrl-C): its finished trials are kept in its log.

    Attributes:
        kept: the trials finished and logged.
        total: the run's trials.
        log_path: the log that holds them.
    """

    def __init__(self, kept: int, total: int, log_path: Path) -> None:
        super().__init__(f"interrupted: {kept} of {total} trials are kept in {log_path}")
        self.kept, self.total, self.log_path = kept, total, log_path


def _canonical(obj: Any) -> str:
    return json.dumps(obj, sort_keys=True, separators=(",", ":"))


def _hash16(obj: Any) -> str:
    return hashlib.sha256(_canonical(obj).encode()).hexdigest()[:16]


def trial_seed(suite_seed: int, what_id: str) -> int:
    """The trial's seed: a hash of the suite seed and the id of what the trial is (task,
    version, entry, point, repeat; 31 bits). The fidelity is not in it: the two
    fidelities of a trial draw the same noise, so that they compare like for like.
    """
    digest = hashlib.sha256(f"{suite_seed}:{what_id}".encode()).digest()
    return int.from_bytes(digest[:4], "big") & 0x7FFFFFFF


def expand(suite: SuiteSpec, seed: int, fidelity: str = "transmission") -> list[Trial]:
    """The suite's trials (task × entry × point × repeat), in a stable order. A trial's
    id hashes what it is, its seed and the fidelity: the same trial of another run (seed
    or fidelity) has another id.
    """
    trials = []
    for task in suite.tasks:
        for entry_name in task.runs_for(suite.entry_names):
            entry = parse_entry(entry_name)
            for point in KINDS[task.kind].points(task.params, entry):
                for repeat in range(task.repeats):
                    identity = {
                        "task": task.name,
                        "version": task.version,
                        "entry": entry_name,
                        "point": point,
                        "repeat": repeat,
                    }
                    trial_seed_ = trial_seed(seed, _hash16(identity))
                    tid = _hash16({**identity, "seed": trial_seed_, "fidelity": fidelity})
                    trials.append(Trial(task, entry_name, point, repeat, tid, trial_seed_))
    return trials


def _read_log(path: Path) -> list[tuple[int, Any]]:
    """The finished trials of a log, as (line number, parsed JSON); a torn last line (a
    killed run) is dropped and cut.

    Raises:
        RunError: naming the file and line of a line that is not JSON (but the last).
    """
    if not path.exists():
        return []
    raw = path.read_bytes()
    lines = raw.split(b"\n")
    records = []
    good = 0
    for i, line in enumerate(lines):
        if not line.strip():
            good += len(line) + 1
            continue
        try:
            records.append((i + 1, json.loads(line)))
        except ValueError:  # not JSON, or not UTF-8
            if i >= len(lines) - 2:  # the last line, torn by a kill
                break
            raise RunError(f"{path}: line {i + 1} is not JSON; the log is corrupt") from None
        good += len(line) + 1
    if good < len(raw):
        with open(path, "r+b") as fh:
            fh.truncate(min(good, len(raw)))
    return records


def _checked_log(path: Path, trials: list[Trial]) -> dict[str, dict[str, Any]]:
    """The log's records by trial id, each checked to be a finished trial of this run:
    a trial record (the report schema's), one of ``trials`` (its id and identity), once,
    its figures finite and its forces within :data:`~glbench.bench.trial.MAX_FORCE_N`.

    Raises:
        RunError: naming the file and line of the first record that is not.
    """
    from glbench.bench.report import validate_trial_record

    expected = {t.trial_id: t for t in trials}
    finished: dict[str, dict[str, Any]] = {}
    lines: dict[str, int] = {}
    for line, record in _read_log(path):
        where = f"{path}: line {line}"
        problem = validate_trial_record(record)
        if problem is not None:
            raise RunError(f"{where}: not a trial record ({problem}); the log is corrupt or not glbench's")
        tid = record["trial_id"]
        trial = expected.get(tid)
        if trial is None:
            raise RunError(
                f"{where}: trial {tid} is not a trial of this run (another seed, fidelity, task version or "
                "entry set); use another --out"
            )
        identity = trial.identity()
        wrong = [k for k in identity if record[k] != identity[k]]
        if wrong:
            raise RunError(f"{where}: trial {tid}'s {', '.join(wrong)} differ from the run's trial of that id")
        if tid in finished:
            raise RunError(f"{where}: trial {tid} is already logged at line {lines[tid]}")
        bad = unphysical(record["figures"])
        if bad:
            value = record["figures"][bad[0]]
            raise RunError(f"{where}: trial {tid}'s figure {bad[0]} = {value} is not finite or past {MAX_FORCE_N:g} N")
        finished[tid], lines[tid] = record, line
    return finished


UNITS: tuple[tuple[str, str, float], ...] = (
    ("_n", "N", 1.0),
    ("_m", "mm", 1e3),
    ("_deg", "°", 1.0),
    ("_a", "A", 1.0),
    ("_s", "s", 1.0),
    ("_rad", "rad", 1.0),
)
"""How a trial line shows a figure: by its name's unit suffix, the unit and the scale."""


def trial_line(record: dict[str, Any], shown: Sequence[str] | None) -> str:
    """One finished trial in a line: task, entry, point, outcome and its figures ``shown``
    (a kind's ``line_figures``; without them, its first three numeric figures).
    """
    figures = record["figures"]
    names = list(shown) if shown is not None else [k for k, v in figures.items() if isinstance(v, (int, float))][:3]
    parts = []
    for name in names:
        value = figures.get(name)
        if value is None:
            continue
        if isinstance(value, str) or isinstance(value, bool):
            parts.append(f"{name} {value}")
            continue
        unit, scale, label = "", 1.0, name
        for suffix, u, k in UNITS:
            if name.endswith(suffix):
                unit, scale, label = f" {u}", k, name[: -len(suffix)]
                break
        parts.append(f"{label} {scale * float(value):.4g}{unit}")
    point = ", ".join(f"{k}={v}" for k, v in record["point"].items())
    shown_text = f"; {', '.join(parts)}" if parts else ""
    return f"{record['task']} {record['entry']} [{point}]: {record['outcome']}{shown_text}"


class _Progress:
    """The run's terminal lines on stderr: one line per finished trial with its headline
    figures, under a one-line progress bar (trials done, rate, ETA).
    """

    def __init__(self, total: int, done: int, stream: TextIO, shown: dict[str, Sequence[str] | None]) -> None:
        self.total, self.done, self.stream = total, done, stream
        self.start_done = done
        self.shown = shown
        self.t0 = time.perf_counter()
        self.bar_width = 0

    def step(self, record: dict[str, Any]) -> None:
        self.done += 1
        elapsed = time.perf_counter() - self.t0
        rate = (self.done - self.start_done) / elapsed if elapsed > 0 else 0.0
        eta = (self.total - self.done) / rate if rate > 0 else float("nan")
        width = 30
        filled = round(width * self.done / self.total) if self.total else width
        line = f"  {trial_line(record, self.shown.get(record['task']))}"
        bar = (
            f"[{'#' * filled}{'-' * (width - filled)}] {self.done}/{self.total} trials  {rate:.2f}/s  ETA {eta:5.0f} s"
        )
        self.stream.write(f"\r{line.ljust(self.bar_width)}\n{bar}")
        self.bar_width = len(bar)
        if self.done == self.total:
            self.stream.write("\n")
        self.stream.flush()


def _shown(suite: SuiteSpec) -> dict[str, Sequence[str] | None]:
    """Each task's figures for its trial lines: its kind's ``line_figures``, if it has them."""
    return {t.name: getattr(KINDS.get(t.kind), "line_figures", None) for t in suite.tasks}


def run_suite(
    suite: SuiteSpec,
    out_dir: str | os.PathLike[str],
    *,
    seed: int = 0,
    workers: int | None = None,
    fidelity: str = "transmission",
    progress: TextIO | None = sys.stderr,
    backend_name: str = "local",
    address: str | None = None,
    model: str | os.PathLike[str] | None = None,
    traces: bool = False,
    video_dir: str | os.PathLike[str] | None = None,
) -> Path:
    """Run ``suite`` into ``out_dir`` (resuming what is there) and write its report;
    returns the report's path. The trials run on backend ``backend_name``
    (:data:`glbench.bench.backends.BACKENDS`: ``local``, a process pool of ``workers``
    processes, default all cores; ``ray``, Ray tasks on the cluster at ``address``, or
    on a Ray instance started for the run, ``workers`` in flight at most); the report is
    the same for every backend. ``model`` is the MS-LSTM model file the ``ms-lstm``
    entries load (default: the shipped one); the run records its SHA-256. With
    ``traces``, each trial's trace is written to ``out_dir/traces/<trial_id>.parquet``
    (:mod:`glbench.trials.trace`) before its record is logged; with ``video_dir``, each
    trial run now is filmed into ``video_dir/<trial_id>.gif`` (:mod:`glbench.trials.film`;
    trials a resumed run had logged before are not run again, so not filmed).

    Raises:
        ParameterError: for a bad worker count, fidelity or backend.
        RunError: if ``out_dir`` holds a different run.
    """
    from glbench.plugins import loaded_plugins
    from glbench.sensing.ms_lstm import using_model
    from glbench.sim.settings import settings_for

    settings_for(fidelity)  # validates the name
    if workers is not None and (isinstance(workers, bool) or not isinstance(workers, int) or not 1 <= workers <= 256):
        raise ParameterError("workers", f"must be an integer in [1, 256], got {workers!r}")
    open_backend = backend(backend_name)
    with using_model(model) as model_path:  # read and checked before any work
        plugins = tuple(loaded_plugins())
        options = BackendOptions(
            fidelity, workers, address, plugins, None if model is None else str(model_path), traces=traces,
            video=video_dir is not None,
        )  # fmt: skip
        videos = None if video_dir is None else Path(video_dir)
        return _run(suite, Path(out_dir), seed, open_backend, options, progress, videos)


def _run(
    suite: SuiteSpec,
    out: Path,
    seed: int,
    open_backend: Backend,
    options: BackendOptions,
    progress: TextIO | None,
    videos: Path | None = None,
) -> Path:
    """:func:`run_suite` once its inputs are checked and its model is in use."""
    from glbench.bench.report import build_report, write_report
    from glbench.sensing.ms_lstm import load_model

    fidelity = options.fidelity
    out.mkdir(parents=True, exist_ok=True)
    run_info = {
        "suite": suite.name,
        "seed": seed,
        "fidelity": fidelity,
        "entries": list(suite.entry_names),
        "tasks": [t.to_dict() for t in suite.tasks],
        "model_sha256": load_model().sha256,
    }
    if options.traces:
        run_info["traces"] = True  # a run with traces is not resumed without them, nor the reverse
    run_path = out / RUN_NAME
    log_path = out / LOG_NAME
    if not run_path.exists() and log_path.exists() and log_path.stat().st_size > 0:
        raise RunError(f"{log_path} has no {RUN_NAME} beside it: it cannot be told whose run it is; use another --out")
    if run_path.exists():
        try:
            previous = json.loads(run_path.read_text())
        except json.JSONDecodeError:
            raise RunError(f"{run_path}: not JSON; not a glbench run folder") from None
        if previous != run_info:
            raise RunError(
                f"{out} holds a different run (suite, seed, fidelity, task specs or model differ); use another --out"
            )
    else:
        write_atomic(run_path, dumps_json(run_info))
    trials = expand(suite, seed, fidelity)
    finished = _checked_log(log_path, trials)
    todo = [t for t in trials if t.trial_id not in finished]
    bar = _Progress(len(trials), len(finished), progress, _shown(suite)) if progress is not None else None
    start = time.perf_counter()
    # longest first (the order trials finish in changes nothing: the report is in id order)
    todo.sort(key=lambda t: (-trial_cost(t), t.trial_id))
    try:
        with open_backend(options) as session, open(log_path, "a") as log:
            n_workers = session.slots
            for record in session.map(todo):
                film = record.pop(VIDEO_KEY, None)
                if film is not None and videos is not None:
                    write_atomic(videos / f"{record['trial_id']}.gif", film)
                trace = record.pop(TRACE_KEY, None)
                if trace is not None:  # before the log line: a logged trial has its trace
                    write_atomic(out / TRACES_DIR / f"{record['trial_id']}.parquet", trace)
                log.write(_canonical(record) + "\n")
                log.flush()
                os.fsync(log.fileno())
                finished[record["trial_id"]] = record
                if bar is not None:
                    bar.step(record)
    except KeyboardInterrupt:
        if bar is not None:
            bar.stream.write("\n")  # end the progress line
        # what the log holds, read back: the interrupt may fall between a line's write
        # and its count here, and the log is what the same command resumes from
        raise RunInterrupted(len(_checked_log(log_path, trials)), len(trials), log_path) from None
    records = [finished[t.trial_id] for t in sorted(trials, key=lambda t: t.trial_id)]
    report = build_report(run_info, records, wall_s=time.perf_counter() - start, workers=n_workers)
    path = out / "report.json"
    write_report(path, report)
    return path
