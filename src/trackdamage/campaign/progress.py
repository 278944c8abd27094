"""A progress bar over the runs of a campaign, on stderr when it is a terminal (done / failed / remaining, ETA)."""

from __future__ import annotations

import sys
import time
from typing import TextIO


def _fmt_time(s: float) -> str:
    if s != s or s == float("inf"):
        return "--:--"
    s = int(round(s))
    h, rem = divmod(s, 3600)
    m, sec = divmod(rem, 60)
    return f"{h}:{m:02d}:{sec:02d}" if h else f"{m:02d}:{sec:02d}"


class Progress:
    """Counts runs as they finish; draws one line ``[####----] 12/63 done 11 failed 1 left 51 ETA 03:20``.

    The ETA is the mean wall time per finished run (of this session) times the runs left. Silent unless ``stream`` is
    a terminal or ``force`` is set.

    Parameters
    ----------
    total : int
        Number of runs of the campaign.
    already_done : int, optional
        Runs done before this session.
    already_failed : int, optional
        Runs failed before this session.
    stream : TextIO, optional
        Where to draw; default stderr.
    force : bool, optional
        Draw even when ``stream`` is not a terminal.
    width : int, optional
        Width of the bar [characters].
    """

    def __init__(self, total: int, already_done: int = 0, already_failed: int = 0, stream: TextIO | None = None, force: bool = False, width: int = 30):
        self.total = total
        self.already = already_done + already_failed
        self.done = already_done
        self.failed = already_failed
        self.new = 0
        self.stream = stream if stream is not None else sys.stderr
        self.enabled = force or bool(getattr(self.stream, "isatty", lambda: False)())
        self.width = width
        self.t0 = time.perf_counter()

    @property
    def finished(self) -> int:
        return self.done + self.failed

    @property
    def remaining(self) -> int:
        return max(self.total - self.finished, 0)

    def eta_s(self) -> float:
        if self.new == 0:
            return float("nan")
        return (time.perf_counter() - self.t0) / self.new * self.remaining

    def line(self) -> str:
        frac = self.finished / self.total if self.total else 1.0
        n = int(round(frac * self.width))
        bar = "#" * n + "-" * (self.width - n)
        return (
            f"[{bar}] {self.finished}/{self.total}  done {self.done}  failed {self.failed}  "
            f"left {self.remaining}  ETA {_fmt_time(self.eta_s())}"
        )

    def update(self, status: str) -> None:
        """Count one finished run and redraw.

        Parameters
        ----------
        status : str
            ``"done"`` or ``"failed"``.
        """
        self.new += 1
        if status == "done":
            self.done += 1
        else:
            self.failed += 1
        self.draw()

    def draw(self) -> None:
        if self.enabled:
            self.stream.write("\r" + self.line())
            self.stream.flush()

    def close(self) -> None:
        if self.enabled and not getattr(self, "_closed", False):
            self._closed = True
            self.stream.write("\n")
            self.stream.flush()
