"""Progress of a batch: a one-line bar with counts and ETA on a terminal, plain lines otherwise."""

from __future__ import annotations

import sys
import time
from typing import TextIO


def _fmt_eta(seconds: float) -> str:
    seconds = max(0, round(seconds))
    m, s = divmod(seconds, 60)
    h, m = divmod(m, 60)
    return f"{h}:{m:02d}:{s:02d}" if h else f"{m}:{s:02d}"


class Progress:
    """Counts done/graded/cached/failed out of ``total``; ``mode`` is "bar", "lines" or "off"."""

    def __init__(self, total: int, *, mode: str, stream: TextIO | None = None) -> None:
        self.total = total
        self.mode = mode
        self.stream = stream or sys.stderr
        self.done = self.graded = self.cached = self.failed = 0
        self.t0 = time.monotonic()
        self._graded_t0: float | None = None
        self._base = 0
        self._last_line = 0.0
        self._last_pct = -1

    @classmethod
    def auto(cls, total: int, progress: bool | None, stream: TextIO | None = None) -> Progress:
        s = stream or sys.stderr
        if progress is False:
            mode = "off"
        elif progress is True or (progress is None and s.isatty()):
            mode = "bar"
        else:
            mode = "lines"
        return cls(total, mode=mode, stream=s)

    def start_grading(self) -> None:
        """From now on results come from the workers: the ETA is based on their rate."""
        self._graded_t0 = time.monotonic()
        self._base = self.done

    def add(self, *, cached: bool = False, failed: bool = False) -> None:
        self.done += 1
        if cached:
            self.cached += 1
        else:
            self.graded += 1
        if failed:
            self.failed += 1
        self._show()

    def eta(self) -> float | None:
        if self._graded_t0 is None or self.done <= self._base:
            return None
        rate = (self.done - self._base) / max(1e-6, time.monotonic() - self._graded_t0)
        return (self.total - self.done) / rate

    def _text(self) -> str:
        eta = self.eta()
        eta_s = _fmt_eta(eta) if eta is not None else "--:--"
        return (
            f"{self.done}/{self.total} done · {self.graded} graded · {self.cached} cached · "
            f"{self.failed} failed · ETA {eta_s}"
        )

    def _show(self, final: bool = False) -> None:
        if self.mode == "off":
            return
        if self.mode == "bar":
            width = 28
            filled = int(width * self.done / self.total) if self.total else width
            bar = "█" * filled + "░" * (width - filled)
            self.stream.write(f"\r{bar} {self._text()}\x1b[K")
            if final:
                self.stream.write("\n")
            self.stream.flush()
            return
        now = time.monotonic()
        pct = int(100 * self.done / self.total) if self.total else 100
        if final or pct // 10 > self._last_pct // 10 or now - self._last_line >= 10:
            self._last_line, self._last_pct = now, pct
            self.stream.write(f"batch: {self._text()}\n")
            self.stream.flush()

    def finish(self) -> None:
        elapsed = time.monotonic() - self.t0
        if self.mode == "bar":
            self._show(final=True)
        elif self.mode == "lines":
            self.stream.write(
                f"batch: {self._text().replace(' · ETA --:--', '')} in {elapsed:.1f} s\n"
            )
            self.stream.flush()
