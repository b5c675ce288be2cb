"""A live progress line on stderr: done, failed, cached, rate, ETA."""
from __future__ import annotations

import sys
import time


class Progress:
    def __init__(self, label: str, total: int, cached: int, stream=sys.stderr, every_s: float = 0.5):
        self.label, self.total, self.cached = label, total, cached
        self.done = self.failed = 0
        self.stream, self.every_s = stream, every_s
        self.t0 = time.monotonic()
        self._last = 0.0

    def line(self) -> str:
        elapsed = time.monotonic() - self.t0
        rate = self.done / elapsed if elapsed > 0 else 0.0
        left = self.total - self.cached - self.done
        eta = f"{left / rate:.0f} s" if rate > 0 else "?"
        return (f"[{self.label}] {self.cached + self.done}/{self.total} done "
                f"({self.cached} cached), {self.failed} failed, {rate:.2f} trials/s, ETA {eta}")

    def update(self, success: bool) -> None:
        self.done += 1
        self.failed += 0 if success else 1
        now = time.monotonic()
        if now - self._last >= self.every_s or self.cached + self.done == self.total:
            self._last = now
            self.stream.write("\r" + self.line())
            self.stream.flush()

    def close(self) -> None:
        self.stream.write("\r" + self.line() + "\n")
        self.stream.flush()
