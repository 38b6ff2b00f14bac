"""Solving in a child process, so that a backend that hangs or crashes can be stopped.

Time limits are passed to the backends that accept one (``settings.yaml``);
the others (quadprog, cvxopt, ecos, piqp, proxqp) could spin forever, and a
segmentation fault in any C extension would end the whole benchmark. A
:class:`SolverWorker` runs :func:`~wbc.qpbench.solve.timed_solve` in a child
process; if no answer comes within ``hard_timeout`` seconds, the child is
killed and restarted, and the solve is reported as a timeout. Runtimes are
still measured inside the child, around the solver call only.
"""

from __future__ import annotations

import multiprocessing as mp
from multiprocessing.connection import Connection
from typing import Any

import numpy as np

from wbc.errors import WbcError
from wbc.qpbench.problem import QPRecord
from wbc.qpbench.solve import SolveOutput, timed_solve


class WorkerTimeout(WbcError):
    """The solve did not return within the hard timeout; the worker was killed."""


class WorkerCrashed(WbcError):
    """The worker process died during a solve (e.g. a segmentation fault in a backend)."""


class BackendError(WbcError):
    """The backend raised in the worker; the message is ``"ExceptionType: text"``."""


def _serve(conn: Connection) -> None:
    while True:
        try:
            job = conn.recv()
        except EOFError:
            return
        if job is None:
            return
        try:
            conn.send(("ok", timed_solve(*job)))
        except Exception as exc:  # reported to the parent as the solve's exception
            conn.send(("error", f"{type(exc).__name__}: {exc}"))


class SolverWorker:
    """A child process running solves one at a time.

    Args:
        hard_timeout: seconds to wait for one solve (all ``repeat`` calls) before killing.
    """

    def __init__(self, hard_timeout: float = 10.0) -> None:
        self.hard_timeout = hard_timeout
        methods = mp.get_all_start_methods()
        self._ctx: Any = mp.get_context("fork" if "fork" in methods else "spawn")
        self._proc: Any = None
        self._conn: Connection | None = None
        self.restarts = 0

    def _start(self) -> None:
        parent, child = self._ctx.Pipe()
        self._proc = self._ctx.Process(target=_serve, args=(child,), daemon=True)
        self._proc.start()
        child.close()
        self._conn = parent

    def _kill(self) -> None:
        if self._proc is not None:
            self._proc.kill()
            self._proc.join(timeout=5.0)
        if self._conn is not None:
            self._conn.close()
        self._proc, self._conn = None, None

    def solve(
        self,
        rec: QPRecord,
        solver: str,
        fmt: str,
        x0: np.ndarray | None,
        options: dict[str, Any],
        repeat: int = 1,
    ) -> SolveOutput:
        """Same as :func:`timed_solve`, in the child process.

        Raises:
            WorkerTimeout: no answer within ``hard_timeout`` (the child is restarted).
            WorkerCrashed: the child died (it is restarted).
            BackendError: the backend raised; the message names the exception.
        """
        if self._proc is None or not self._proc.is_alive():
            self._start()
        assert self._conn is not None
        try:
            self._conn.send((rec, solver, fmt, x0, options, repeat))
            ready = self._conn.poll(self.hard_timeout)
            reply = self._conn.recv() if ready else None
        except (EOFError, BrokenPipeError, ConnectionResetError, OSError):
            code = self._proc.exitcode if self._proc is not None else None
            self._kill()
            self.restarts += 1
            raise WorkerCrashed(f"worker process died (exit code {code})") from None
        if reply is None:
            self._kill()
            self.restarts += 1
            raise WorkerTimeout(f"no answer within {self.hard_timeout:g} s: killed")
        kind, payload = reply
        if kind == "error":
            raise BackendError(payload)
        return payload  # type: ignore[no-any-return]

    def close(self) -> None:
        """Stop the child process."""
        if self._conn is not None and self._proc is not None and self._proc.is_alive():
            try:
                self._conn.send(None)
                self._proc.join(timeout=2.0)
            except (BrokenPipeError, OSError):
                pass
        self._kill()

    def __enter__(self) -> SolverWorker:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()
