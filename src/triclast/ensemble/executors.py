"""Where an ensemble's tasks run: this process, local processes, or a Dask cluster."""

from __future__ import annotations

import os
import time
from collections.abc import Callable, Iterable, Iterator
from types import TracebackType
from typing import TYPE_CHECKING, Literal, TypeAlias

from triclast.ensemble.tasks import Row, Task
from triclast.errors import SceneError

if TYPE_CHECKING:
    from concurrent.futures import Future, ProcessPoolExecutor

    from distributed import Client, LocalCluster
    from distributed import Future as DaskFuture

__all__ = ["SerialExecutor", "LocalExecutor", "DaskExecutor", "make_executor", "default_jobs", "Executor", "TaskFunction"]

#: a task function: one task in, its row out (:func:`triclast.ensemble.run.run_task` and the like)
TaskFunction: TypeAlias = Callable[[Task], Row]


def default_jobs() -> int:
    """The cores this process may use.

    Returns
    -------
    int
        The CPUs of this process's affinity mask (the machine's count where there is none).

    Examples
    --------
    >>> default_jobs() >= 1
    True
    """
    try:
        return len(os.sched_getaffinity(0))
    except AttributeError:  # pragma: no cover - not Linux
        return os.cpu_count() or 1


class SerialExecutor:
    """Run the tasks one after the other in this process (``--jobs 1``).

    Examples
    --------
    >>> from triclast.ensemble.tasks import make_tasks
    >>> from triclast.scene import Scene
    >>> with SerialExecutor() as ex:
    ...     done = [(t.name, row["seed"]) for t, row in ex.run(vars, make_tasks(Scene(nx=2, ny=2), [3, 4]))]
    >>> done, ex.workers
    ([('seed0003', 3), ('seed0004', 4)], 1)
    """

    #: one worker: this process
    workers = 1

    def __enter__(self) -> SerialExecutor:
        return self

    def __exit__(self, *exc: object) -> Literal[False]:
        return False

    def run(self, fn: TaskFunction, tasks: Iterable[Task]) -> Iterator[tuple[Task, Row | BaseException]]:
        """Yield (task, row) as each finishes, or (task, exception) when the machinery failed.

        Parameters
        ----------
        fn : TaskFunction
            The task function.
        tasks : iterable of Task
            The tasks, run in order.

        Yields
        ------
        (Task, Row)
            Each task with *fn*'s row; an exception of *fn* propagates (here the machinery is this process).

        Examples
        --------
        >>> from triclast.ensemble.tasks import make_tasks
        >>> from triclast.scene import Scene
        >>> runs = SerialExecutor().run(lambda t: {"task": t.name, "n": t.scene().nx}, make_tasks(Scene(nx=3, ny=2), [0]))
        >>> next(runs)[1]
        {'task': 'seed0000', 'n': 3}
        """
        for t in tasks:
            yield t, fn(t)


class LocalExecutor:
    """Local processes (``concurrent.futures.ProcessPoolExecutor``), ``jobs`` at a time.

    Workers are forked from a clean server process that already imported
    triclast (the ``forkserver`` start method on POSIX), so they start fast
    and never inherit this process's threads (the progress bar has one).
    Leaving the ``with`` block on an error or Ctrl-C cancels the queued tasks
    and ends the running workers at once.

    Parameters
    ----------
    jobs : int or None
        The worker processes; None: :func:`default_jobs`.

    Examples
    --------
    The task function must be picklable (a module's function, here the builtin ``vars``):

    >>> from triclast.ensemble.tasks import make_tasks
    >>> from triclast.scene import Scene
    >>> with LocalExecutor(1) as ex:
    ...     done = sorted((t.name, row["seed"]) for t, row in ex.run(vars, make_tasks(Scene(nx=2, ny=2), [3, 4])))
    >>> done, ex.workers
    ([('seed0003', 3), ('seed0004', 4)], 1)
    """

    def __init__(self, jobs: int | None = None) -> None:
        self.workers = jobs or default_jobs()
        #: the process pool the tasks run in, once entered (None before)
        self.pool: ProcessPoolExecutor | None = None

    def __enter__(self) -> LocalExecutor:
        import multiprocessing
        from concurrent.futures import ProcessPoolExecutor

        methods = multiprocessing.get_all_start_methods()
        ctx = multiprocessing.get_context("forkserver" if "forkserver" in methods else "spawn")
        if ctx.get_start_method() == "forkserver":
            # imported once in the server instead of once per worker
            ctx.set_forkserver_preload(["triclast.ensemble", "triclast.effects", "triclast.measures", "matplotlib"])
        self.pool = ProcessPoolExecutor(max_workers=self.workers, mp_context=ctx)
        return self

    def __exit__(self, etype: type[BaseException] | None, exc: BaseException | None,
                 tb: TracebackType | None) -> Literal[False]:
        assert self.pool is not None  # entered
        if etype is None:
            self.pool.shutdown(wait=True)
            return False
        # Ctrl-C, SIGTERM or an error: stop now, not after the queued tasks; the folders
        # of the tasks cut short say "running" and are rerun by the next call.  The pool
        # cancels its queued futures itself (cancelling them here races its manager
        # thread, which then fails on a cancelled future: CPython's InvalidStateError),
        # and only then are the running workers terminated.
        processes = list((getattr(self.pool, "_processes", None) or {}).values())
        self.pool.shutdown(wait=False, cancel_futures=True)
        for p in processes:
            p.terminate()
        for p in processes:
            p.join(timeout=10)
        return False

    def run(self, fn: TaskFunction, tasks: Iterable[Task]) -> Iterator[tuple[Task, Row | BaseException]]:
        """Submit every task to the pool; yield (task, row) as each finishes, (task, exception) when a worker failed.

        Parameters
        ----------
        fn : TaskFunction
            The task function, picklable.
        tasks : iterable of Task
            The tasks.

        Yields
        ------
        (Task, Row or BaseException)
            In the order they finish; the exception of a worker that died
            (``BrokenProcessPool``) or of *fn*.

        Examples
        --------
        >>> from triclast.ensemble.tasks import make_tasks
        >>> from triclast.scene import Scene
        >>> with LocalExecutor(1) as ex:
        ...     (task, res), = ex.run(int, make_tasks(Scene(nx=2, ny=2), [5]))   # int(task) fails in the worker
        >>> task.name, type(res).__name__
        ('seed0005', 'TypeError')
        """
        from concurrent.futures import as_completed

        assert self.pool is not None  # entered
        futures: dict[Future[Row], Task] = {self.pool.submit(fn, t): t for t in tasks}
        for fut in as_completed(futures):
            t = futures[fut]
            try:
                yield t, fut.result()
            except Exception as exc:  # a worker died (BrokenProcessPool) or could not unpickle
                yield t, exc


class DaskExecutor:
    """``dask.distributed``: a scheduler at *address*, or ``"local"`` / ``"local:N"`` for a LocalCluster.

    The workers must import the same triclast; they need not see the
    output folder.  Each task runs in a temporary folder under its
    worker's local directory and its files travel back through the
    scheduler as the task's result (:func:`triclast.ensemble.run.run_task_files`);
    this process writes them into the ensemble folder.  So a cluster of
    machines that share no disk works.

    Parameters
    ----------
    address : str
        The scheduler's address (``tcp://host:port``), or ``"local"`` /
        ``"local:N"``: a LocalCluster of N worker processes (default *jobs*).
    jobs : int or None
        The LocalCluster's workers for ``"local"``; None: :func:`default_jobs`.

    Examples
    --------
    A scheduler of this process (no worker processes to start) at its address:

    >>> from distributed import LocalCluster
    >>> from triclast.ensemble.tasks import make_tasks
    >>> from triclast.scene import Scene
    >>> with LocalCluster(n_workers=1, threads_per_worker=1, processes=False, dashboard_address=None) as cluster:
    ...     with DaskExecutor(cluster.scheduler_address) as ex:
    ...         done = sorted((t.name, row["seed"]) for t, row in ex.run(vars, make_tasks(Scene(nx=2, ny=2), [3, 4])))
    >>> done, ex.workers
    ([('seed0003', 3), ('seed0004', 4)], 1)
    """

    #: tasks send their folders back as bytes (see run_ensemble)
    ships_files = True
    #: the workers' threads, once entered
    workers: int | None

    def __init__(self, address: str, jobs: int | None = None) -> None:
        self.address = address
        self.jobs = jobs
        #: the Dask client the tasks are submitted through, once entered (None before)
        self.client: Client | None = None
        #: the local cluster started for ``local`` or ``local:N``, None with a scheduler's address (or before entering)
        self.cluster: LocalCluster | None = None
        self.workers = None

    def __enter__(self) -> DaskExecutor:
        try:
            from dask.distributed import Client, LocalCluster
        except ImportError:
            raise SceneError("--scheduler needs dask.distributed: pip install 'triclast[dask]'") from None
        addr = str(self.address)
        if addr == "local" or addr.startswith("local:"):
            import logging

            n = int(addr.split(":", 1)[1]) if ":" in addr else (self.jobs or default_jobs())
            self.cluster = LocalCluster(n_workers=n, threads_per_worker=1, processes=True,  # type: ignore[no-untyped-call]  # distributed leaves this unannotated
                                        dashboard_address=None, silence_logs=logging.ERROR)
            self.client = Client(self.cluster)  # type: ignore[no-untyped-call]  # distributed leaves this unannotated
        else:
            try:
                self.client = Client(addr, timeout="20s")  # type: ignore[no-untyped-call]  # distributed leaves this unannotated
            except (OSError, TimeoutError) as exc:
                raise SceneError(f"cannot reach the Dask scheduler at {addr}: {exc}") from None
        info = self.client.scheduler_info()
        self.workers = max(1, sum(w.get("nthreads", 1) for w in info.get("workers", {}).values()))
        return self

    def __exit__(self, *exc: object) -> Literal[False]:
        assert self.client is not None  # entered
        self.client.close()  # type: ignore[no-untyped-call]  # distributed leaves this unannotated
        if self.cluster is not None:
            self.cluster.close()
        return False

    def run(self, fn: TaskFunction, tasks: Iterable[Task]) -> Iterator[tuple[Task, Row | BaseException]]:
        """Submit every task to the cluster (never cached: each submission is new); yield (task, row) as each finishes.

        Parameters
        ----------
        fn : TaskFunction
            The task function (Dask pickles it for the workers).
        tasks : iterable of Task
            The tasks.

        Yields
        ------
        (Task, Row or BaseException)
            In the order they finish; the exception of a task whose worker
            or scheduler was lost, or of *fn*.

        Examples
        --------
        >>> from distributed import LocalCluster
        >>> from triclast.ensemble.tasks import make_tasks
        >>> from triclast.scene import Scene
        >>> with LocalCluster(n_workers=1, threads_per_worker=1, processes=False, dashboard_address=None) as cluster:
        ...     with DaskExecutor(cluster.scheduler_address) as ex:
        ...         (task, res), = ex.run(int, make_tasks(Scene(nx=2, ny=2), [5]))
        >>> task.name, type(res).__name__
        ('seed0005', 'TypeError')
        """
        from dask.distributed import as_completed

        assert self.client is not None  # entered
        futures: dict[DaskFuture[Row], Task] = {}
        for t in tasks:
            futures[self.client.submit(fn, t, pure=False, key=f"triclast-{t.name}-{t.key[:12]}-{time.time_ns()}")] = t
        for fut in as_completed(list(futures)):  # type: ignore[no-untyped-call]  # distributed leaves this unannotated
            t = futures[fut]
            try:
                yield t, fut.result()
            except Exception as exc:  # KilledWorker, lost scheduler, ...
                yield t, exc
            finally:
                fut.release()


def make_executor(jobs: int | None = None, scheduler: str | None = None) -> Executor:
    """Dask when *scheduler* is given, else local processes (serial for one job).

    Every option is checked here, before any work starts (dask's presence too).

    Parameters
    ----------
    jobs : int or None
        ``--jobs``: worker processes; None: :func:`default_jobs`.
    scheduler : str or None
        ``--scheduler``: a Dask scheduler's address, ``local`` or ``local:N``.

    Returns
    -------
    Executor
        A :class:`DaskExecutor`, a :class:`LocalExecutor`, or a :class:`SerialExecutor` for one job.

    Raises
    ------
    triclast.errors.SceneError
        *jobs* is not a positive integer, *scheduler* is empty or ``local:N`` without N >= 1, or dask is missing.

    Examples
    --------
    >>> [type(make_executor(j)).__name__ for j in (1, 2)], type(make_executor(scheduler="local:2")).__name__
    (['SerialExecutor', 'LocalExecutor'], 'DaskExecutor')
    >>> make_executor(0)
    Traceback (most recent call last):
    ...
    triclast.errors.SceneError: --jobs must be a positive integer, got 0
    """
    if jobs is not None and (isinstance(jobs, bool) or not isinstance(jobs, int) or jobs < 1):
        raise SceneError(f"--jobs must be a positive integer, got {jobs!r}")
    if scheduler is not None:
        addr = str(scheduler).strip()
        if not addr:
            raise SceneError("--scheduler is empty; give tcp://host:port, 'local' or 'local:N'")
        if addr.startswith("local:"):
            n = addr.split(":", 1)[1]
            if not n.isdigit() or int(n) < 1:
                raise SceneError(f"--scheduler local:N needs N >= 1 workers, got {scheduler!r}")
        import importlib.util

        # said now, before a first run (paper's seed A) takes its minutes, not when the executor is entered
        if importlib.util.find_spec("dask") is None or importlib.util.find_spec("distributed") is None:
            raise SceneError("--scheduler needs dask.distributed: pip install 'triclast[dask]'")
        return DaskExecutor(addr, jobs)
    jobs = jobs or default_jobs()
    return SerialExecutor() if jobs == 1 else LocalExecutor(jobs)


#: where an ensemble's tasks run: one of the executors above
Executor: TypeAlias = SerialExecutor | LocalExecutor | DaskExecutor
