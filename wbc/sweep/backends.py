"""Where the runs of a sweep execute: local processes, or a Dask cluster.

Both backends call :func:`wbc.sweep.task.execute` on each task and hand every
result to ``on_result`` as soon as it is known, in completion order.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from concurrent.futures import ThreadPoolExecutor, as_completed

from wbc.errors import WbcError
from wbc.sweep.task import RunResult, RunTask, execute

BACKENDS = ("local", "dask")

OnResult = Callable[[RunResult], None]


def _failed(task: RunTask, exc: BaseException) -> RunResult:
    return RunResult(
        task.index, task.run_id, "crashed", None, 0.0, {}, f"{type(exc).__name__}: {exc}"
    )


def run_local(tasks: Sequence[RunTask], jobs: int, on_result: OnResult) -> None:
    """Run the tasks on this machine, ``jobs`` subprocesses at a time.

    Threads only wait on the ``wbc run`` subprocesses, so the parallelism is in
    the processes; a crashing run returns a result and never stops the pool.
    """
    pool = ThreadPoolExecutor(max_workers=max(1, jobs))
    futures = {pool.submit(execute, task): task for task in tasks}
    try:
        for future in as_completed(futures):
            exc = future.exception()
            on_result(_failed(futures[future], exc) if exc else future.result())
    except KeyboardInterrupt:
        # Ctrl-C: queued runs are dropped; the running ones got the same SIGINT.
        pool.shutdown(wait=False, cancel_futures=True)
        raise
    pool.shutdown()


def run_dask(
    tasks: Sequence[RunTask], jobs: int, on_result: OnResult, scheduler: str | None = None
) -> None:
    """Run the tasks on a Dask cluster.

    Args:
        tasks: the runs; their ``out_dir`` must be visible to the workers
            (a shared file system when the cluster spans machines).
        jobs: workers of the local cluster started when ``scheduler`` is None.
        on_result: called with each result on this (client) side.
        scheduler: address of an existing scheduler, e.g. ``tcp://10.0.0.5:8786``;
            None starts a ``LocalCluster`` listening on loopback only.

    Raises:
        WbcError: dask.distributed is not installed, or the scheduler cannot be reached.
    """
    try:
        from dask.distributed import Client, LocalCluster
        from dask.distributed import as_completed as dask_completed
    except ImportError:
        raise WbcError(
            "--backend dask needs dask.distributed; install it with: pip install 'wbc[sweep]'"
        ) from None
    cluster = None
    try:
        if scheduler:
            try:
                client = Client(scheduler, timeout="20s")
            except (OSError, TimeoutError) as exc:
                raise WbcError(f"cannot reach the Dask scheduler at {scheduler}: {exc}") from None
        else:
            cluster = LocalCluster(
                n_workers=max(1, jobs),
                threads_per_worker=1,
                processes=True,
                host="127.0.0.1",
                dashboard_address=None,
            )
            client = Client(cluster)
        with client:
            # pure=False: a rerun must execute again (resume is decided by metrics.json).
            futures = [
                client.submit(execute, task, key=f"wbc-run-{task.run_id}", pure=False)
                for task in tasks
            ]
            by_key = {future.key: task for future, task in zip(futures, tasks, strict=True)}
            for future in dask_completed(futures):
                task = by_key[future.key]
                if future.status == "finished":
                    on_result(future.result())
                else:
                    on_result(_failed(task, future.exception() or RuntimeError(future.status)))
    finally:
        if cluster is not None:
            cluster.close()
