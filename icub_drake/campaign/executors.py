"""Running episodes in parallel: one spawned process per episode (`LocalProcesses`) or Ray tasks (`RayTasks`).

Both run `episode.run_episode` and hand back rows in the parent, which alone writes the CSV. `run_jobs`
keeps at most ``capacity`` episodes in flight, so an episode's clock starts about when it starts running
and `episode_timeout` is measured per episode. An episode that raises, hangs past the timeout (killed) or
whose process dies (Drake aborts the process on some internal failures) becomes a ``failed`` row; the
campaign goes on.

Why own processes rather than ``multiprocessing.Pool(maxtasksperchild=1)``: a Pool worker that dies loses
its task silently (the result never arrives, only a timeout notices), and a hung task cannot be killed
without killing the pool. Here each episode is a spawned process of its own (fresh Drake and torch, no
state carried between episodes), its death is seen at once through its sentinel, and a hung one is
killed alone. Workers ignore SIGINT: on Ctrl-C the parent kills them, so no half-finished episode is
written.
"""

from __future__ import annotations

import multiprocessing as mp
import signal
import time
from collections import deque
from collections.abc import Callable, Iterable
from dataclasses import dataclass
from multiprocessing.connection import wait as wait_for_any
from typing import Any, Protocol

from .episode import EpisodeJob, run_episode
from .results import failed_row

DEFAULT_EPISODE_TIMEOUT = 900.0  # s; a default-timing 3-pass episode takes about a minute on one core


class Executor(Protocol):
    capacity: int

    def submit(self, job: EpisodeJob) -> None: ...
    def wait(self, timeout: float) -> list[tuple[EpisodeJob, dict]]: ...
    def running(self) -> dict[tuple, tuple[EpisodeJob, float]]: ...
    def cancel(self, job: EpisodeJob) -> None: ...
    def close(self) -> None: ...


def _child(target: Callable[[EpisodeJob], dict], job: EpisodeJob, conn) -> None:
    signal.signal(signal.SIGINT, signal.SIG_IGN)  # the parent decides what Ctrl-C stops
    conn.send(target(job))
    conn.close()


@dataclass
class _InFlight:
    job: EpisodeJob
    started: float
    handle: Any  # a Process for LocalProcesses, an ObjectRef for RayTasks
    conn: Any = None


class LocalProcesses:
    """Each episode in a freshly spawned process; at most `workers` at once. target: what the process
    runs (`run_episode`; tests give others, importable by module name as spawn requires)."""

    def __init__(self, workers: int, target: Callable[[EpisodeJob], dict] = run_episode):
        if workers < 1:
            raise ValueError(f"workers = {workers}; expected at least 1")
        self.capacity, self._target = workers, target
        self._ctx = mp.get_context("spawn")
        self._flight: dict[tuple, _InFlight] = {}

    def submit(self, job: EpisodeJob) -> None:
        recv, send = self._ctx.Pipe(duplex=False)
        process = self._ctx.Process(target=_child, args=(self._target, job, send), daemon=True,
                                    name=f"episode-{job.task}-{job.condition}-{job.seed}")
        process.start()
        send.close()  # the child holds the only write end: its death reads as EOF
        self._flight[job.key] = _InFlight(job, time.monotonic(), process, recv)

    def running(self) -> dict[tuple, tuple[EpisodeJob, float]]:
        return {k: (f.job, f.started) for k, f in self._flight.items()}

    def wait(self, timeout: float) -> list[tuple[EpisodeJob, dict]]:
        if not self._flight:
            return []
        wait_for_any([f.conn for f in self._flight.values()], timeout)
        done = []
        for k, f in list(self._flight.items()):
            if not f.conn.poll():
                continue
            try:
                row = f.conn.recv()
            except (EOFError, OSError):
                f.handle.join(5)
                row = failed_row(*k, f"the episode's process died (exit code {f.handle.exitcode}) without a result",
                                 round(time.monotonic() - f.started, 3))
            f.handle.join(30)
            if f.handle.is_alive():
                f.handle.kill()
            f.conn.close()
            del self._flight[k]
            done.append((f.job, row))
        return done

    def cancel(self, job: EpisodeJob) -> None:
        f = self._flight.pop(job.key)
        f.handle.kill()
        f.handle.join(10)
        f.conn.close()

    def close(self) -> None:
        for f in list(self._flight.values()):
            self.cancel(f.job)


def import_ray():
    """The ray module, or ImportError saying how to install it."""
    try:
        import ray
    except ImportError as exc:
        raise ImportError("--ray needs the optional Ray package: pip install 'icub-drake[ray]' "
                          "(or pip install 'ray>=2.9,<3')") from exc
    return ray


class RayTasks:
    """Each episode a Ray task (``max_calls=1``: a fresh worker process per episode, as `LocalProcesses`).

    address: a cluster address for ``ray.init`` (e.g. ``auto``, ``ray://host:10001``), or ``local`` to
    start a local instance with `workers` CPUs. At most `workers` tasks are in flight. The cluster's
    workers must be able to import this package (same version) and read the model files' paths."""

    def __init__(self, address: str, workers: int):
        if workers < 1:
            raise ValueError(f"workers = {workers}; expected at least 1")
        ray = self._ray = import_ray()
        self.capacity = workers
        options = {"num_cpus": workers, "include_dashboard": False} if address == "local" else {}
        ray.init(address=address, log_to_driver=False, **options)
        env = {"env_vars": {"OPENBLAS_NUM_THREADS": "1"}}
        self._remote = ray.remote(num_cpus=1, max_calls=1, max_retries=0, runtime_env=env)(run_episode)
        self._flight: dict[tuple, _InFlight] = {}

    def submit(self, job: EpisodeJob) -> None:
        self._flight[job.key] = _InFlight(job, time.monotonic(), self._remote.remote(job))

    def running(self) -> dict[tuple, tuple[EpisodeJob, float]]:
        return {k: (f.job, f.started) for k, f in self._flight.items()}

    def wait(self, timeout: float) -> list[tuple[EpisodeJob, dict]]:
        if not self._flight:
            return []
        refs = {f.handle: k for k, f in self._flight.items()}
        ready, _ = self._ray.wait(list(refs), num_returns=1, timeout=timeout)
        if ready:  # collect every other finished one too
            ready, _ = self._ray.wait(list(refs), num_returns=len(refs), timeout=0)
        done = []
        for ref in ready:
            f = self._flight.pop(refs[ref])
            try:
                row = self._ray.get(ref)
            except Exception as exc:  # noqa: BLE001 - a lost worker or task error is a failed row
                row = failed_row(*f.job.key, f"Ray task failed: {type(exc).__name__}: {exc}",
                                 round(time.monotonic() - f.started, 3))
            done.append((f.job, row))
        return done

    def cancel(self, job: EpisodeJob) -> None:
        self._ray.cancel(self._flight.pop(job.key).handle, force=True)

    def close(self) -> None:
        try:
            for f in list(self._flight.values()):
                self.cancel(f.job)
        except Exception:  # noqa: BLE001 - after Ctrl-C the local cluster may already be gone
            pass
        finally:
            self._ray.shutdown()


def run_jobs(jobs: Iterable[EpisodeJob], executor: Executor, on_row: Callable[[EpisodeJob, dict], None],
             episode_timeout: float = DEFAULT_EPISODE_TIMEOUT, poll_s: float = 1.0) -> None:
    """Run `jobs` on `executor`, calling ``on_row(job, row)`` in this process as each finishes (in
    completion order). An episode running longer than `episode_timeout` s is killed and gets a failed
    row. The executor is closed at the end, also on KeyboardInterrupt (re-raised: nothing in flight is
    reported)."""
    pending = deque(jobs)
    try:
        while pending or executor.running():
            while pending and len(executor.running()) < executor.capacity:
                executor.submit(pending.popleft())
            for job, row in executor.wait(poll_s):
                on_row(job, row)
            now = time.monotonic()
            for job, started in list(executor.running().values()):
                if now - started > episode_timeout:
                    executor.cancel(job)
                    on_row(job, failed_row(*job.key, f"timed out after {episode_timeout:g} s and was killed",
                                           round(now - started, 3)))
    finally:
        executor.close()
