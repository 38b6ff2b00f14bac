"""A progress bar on stderr: one redrawn line on a terminal, one line per run otherwise."""

from __future__ import annotations

import sys
import time
from collections import Counter
from typing import TextIO

from wbc.sweep.task import RunResult


def _duration(seconds: float) -> str:
    seconds = max(0.0, seconds)
    if seconds < 60:
        return f"{seconds:.0f}s"
    minutes, sec = divmod(int(seconds), 60)
    if minutes < 60:
        return f"{minutes}m{sec:02d}s"
    hours, minutes = divmod(minutes, 60)
    return f"{hours}h{minutes:02d}m"


class Progress:
    """Counts finished runs by status and draws ``[#####....] 7/30 ...`` with an ETA.

    Args:
        total: number of runs in the sweep.
        stream: where to draw (stderr by default).
        enabled: False draws nothing (``--quiet``).
    """

    def __init__(self, total: int, stream: TextIO | None = None, enabled: bool = True) -> None:
        self.total = total
        self.stream = stream if stream is not None else sys.stderr
        self.enabled = enabled
        self.counts: Counter[str] = Counter()
        self.done = 0
        self.resumed = 0
        self._start = time.monotonic()
        self._tty = bool(getattr(self.stream, "isatty", lambda: False)())

    def update(self, result: RunResult) -> None:
        """Record one finished run and redraw."""
        self.done += 1
        self.counts[result.status] += 1
        self.resumed += int(result.resumed)
        if not self.enabled:
            return
        line = self.line()
        if self._tty:
            self.stream.write("\r" + line.ljust(100)[:160])
        else:
            note = " (already done)" if result.resumed else ""
            detail = f": {result.message[:160]}" if result.message else ""
            self.stream.write(f"{line} | {result.run_id} {result.status}{note}{detail}\n")
        self.stream.flush()

    def line(self) -> str:
        width = 24
        filled = round(width * self.done / self.total) if self.total else width
        elapsed = time.monotonic() - self._start
        ran = self.done - self.resumed
        remaining = self.total - self.done
        eta = elapsed / ran * remaining if ran else float("nan")
        eta_text = _duration(eta) if ran else "?"
        counts = " ".join(f"{k}={v}" for k, v in sorted(self.counts.items()))
        return (
            f"[{'#' * filled}{'.' * (width - filled)}] {self.done}/{self.total} "
            f"{counts} elapsed {_duration(elapsed)} eta {eta_text}"
        )

    def close(self) -> None:
        if self.enabled and self._tty:
            self.stream.write("\n")
            self.stream.flush()
