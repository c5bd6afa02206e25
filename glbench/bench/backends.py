"""Where a suite's trials run: the local process pool or a Ray cluster.

A backend opens a session for a run; the session takes the trials still to run (longest
first) and yields each trial's log record as it finishes, in any order:
the runner writes the log, shows progress and builds the report, the same for every
backend, so a report does not depend on where its trials ran (only its wall times do),
and a run started on one backend resumes on another from the same log.

- ``local``: a pool of fresh interpreters (``spawn``) on this machine.
- ``ray``: Ray tasks, one CPU each, on an existing cluster (``address="HOST:PORT"``,
  or ``"auto"`` on a node of it) or on a Ray instance started here for the run. Every
  node needs glbench (and any plugin) installed, as ``pip install .`` puts it: the
  object set, the assets and the model file ship in the package.
"""

from __future__ import annotations

import multiprocessing as mp
import signal
from collections.abc import Callable, Iterator
from contextlib import AbstractContextManager, contextmanager
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any, Protocol

from glbench.errors import ParameterError

if TYPE_CHECKING:  # the registry is read by the command line, which loads no simulator
    from glbench.bench.trial import Trial

__all__ = ["BACKENDS", "Backend", "BackendOptions", "Session", "backend", "local_pool", "ray_cluster"]

Record = dict[str, Any]


@dataclass(frozen=True)
class BackendOptions:
    """What a run tells its backend.

    Attributes:
        fidelity: GL-Robot's physics for every trial.
        workers: trials in flight at most (the pool's processes; Ray: ``None`` lets
            the cluster's CPUs decide).
        address: the Ray cluster to join (``HOST:PORT`` or ``auto``); ``None`` starts
            one here for the run.
        plugins: the plugin modules the runner's process imported; each worker imports
            them before its first trial.
        model: the MS-LSTM model file the ``ms-lstm`` entries load (``None``: the
            shipped one); each worker uses it.
        traces: whether each trial records its trace (a record then carries it, as
            Parquet bytes under :data:`~glbench.bench.trial.TRACE_KEY`, back to the
            runner, which writes it where the run's report goes).
        video: whether each trial is filmed (its GIF travels back the same way, under
            :data:`~glbench.bench.trial.VIDEO_KEY`).
    """

    fidelity: str
    workers: int | None
    address: str | None
    plugins: tuple[str, ...]
    model: str | None = None
    traces: bool = False
    video: bool = False


class Session(Protocol):
    """A backend ready to run trials (for the length of a ``with`` block).

    Attributes:
        slots: trials it runs at once (a run's report records it as ``workers``).
    """

    slots: int

    def map(self, trials: list[Trial]) -> Iterator[Record]:
        """Run ``trials`` (submitted in the order given); their records as they finish."""
        ...


Backend = Callable[[BackendOptions], AbstractContextManager["Session"]]
"""Opens a session on the backend (and closes it: a pool ends, a Ray instance started
for the run shuts down)."""


def _run(trial: Trial, options: BackendOptions) -> Record:
    from glbench.bench.trial import run_trial
    from glbench.plugins import load_plugins

    load_plugins(options.plugins)  # once per worker: already imported modules are skipped
    if options.model is not None:
        from glbench.sensing.ms_lstm import use_model

        use_model(options.model)  # read once per worker (cached), then only looked up
    return run_trial(trial, options.fidelity, traces=options.traces, video=options.video)


def _leave_interrupts_to_the_runner() -> None:
    # Ctrl-C reaches the whole process group: the runner's process ends the pool (its
    # workers are terminated); a worker that took the interrupt too would print a
    # traceback of its own
    signal.signal(signal.SIGINT, signal.SIG_IGN)


def _run_job(job: tuple[Trial, BackendOptions]) -> Record:
    return _run(*job)


@dataclass
class _LocalSession:
    options: BackendOptions
    slots: int

    def map(self, trials: list[Trial]) -> Iterator[Record]:
        jobs = [(t, self.options) for t in trials]
        if self.slots == 1 or len(jobs) <= 1:
            yield from map(_run_job, jobs)
            return
        ctx = mp.get_context("spawn")  # fresh interpreters: no simulator state crosses a fork
        with ctx.Pool(min(self.slots, len(jobs)), initializer=_leave_interrupts_to_the_runner) as pool:
            yield from pool.imap_unordered(_run_job, jobs, chunksize=1)


@contextmanager
def local_pool(options: BackendOptions) -> Iterator[Session]:
    """This machine: the trials in this process for one worker, else in a pool of
    ``options.workers`` (default: all cores) fresh interpreters.
    """
    yield _LocalSession(options, options.workers or mp.cpu_count())


@dataclass
class _RaySession:
    options: BackendOptions
    slots: int

    def map(self, trials: list[Trial]) -> Iterator[Record]:
        import ray

        task = ray.remote(num_cpus=1, max_retries=0)(_run)
        todo = iter(trials)
        pending: list[Any] = []

        def submit() -> None:
            for trial in todo:
                pending.append(task.remote(trial, self.options))
                if len(pending) >= self.slots:
                    return

        submit()
        try:
            while pending:
                done, rest = ray.wait(pending, num_returns=1)
                pending[:] = rest
                yield ray.get(done[0])
                submit()
        finally:
            for ref in pending:  # an interrupt, or a consumer that stopped early
                ray.cancel(ref, force=True)


@contextmanager
def ray_cluster(options: BackendOptions) -> Iterator[Session]:
    """Ray tasks of one CPU each on the cluster at ``options.address``, or on a Ray
    instance started here with ``options.workers`` CPUs (default: all cores); at most
    ``options.workers`` in flight (default: the cluster's CPUs). Interrupted, the tasks
    in flight are cancelled.

    Raises:
        ParameterError: naming ``backend`` if Ray is not installed, ``address`` if the
            cluster cannot be joined.
    """
    try:
        import ray
    except ImportError:
        raise ParameterError("backend", "ray is not installed: pip install 'glbench[cluster]'") from None
    started = not ray.is_initialized()
    if started:
        quiet: dict[str, Any] = {"logging_level": "ERROR", "log_to_driver": False}
        try:
            if options.address is None:
                ray.init(num_cpus=options.workers or mp.cpu_count(), include_dashboard=False, **quiet)
            else:
                ray.init(address=options.address, **quiet)
        except (ConnectionError, RuntimeError, ValueError) as exc:
            raise ParameterError("address", f"cannot join the Ray cluster at {options.address!r}: {exc}") from None
    try:
        slots = options.workers or max(1, int(ray.cluster_resources().get("CPU", 1)))
        yield _RaySession(options, slots)
    finally:
        if started:
            ray.shutdown()


BACKENDS: dict[str, Backend] = {"local": local_pool, "ray": ray_cluster}
"""The backends by name (``glbench run --backend``)."""


def backend(name: str) -> Backend:
    """The backend ``name``.

    Raises:
        ParameterError: naming ``backend`` and the known ones.
    """
    if name not in BACKENDS:
        raise ParameterError("backend", f"unknown backend {name!r} (known: {', '.join(BACKENDS)})")
    return BACKENDS[name]
