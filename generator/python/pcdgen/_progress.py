"""A one-line progress bar on standard error, drawn only on a terminal (never into a log file)."""

import sys
import time


class ProgressBar:
    def __init__(self, total, label, enabled=True, stream=None):
        self.stream = stream or sys.stderr
        self.total = max(1, total)
        self.label = label
        self.done = 0
        self.start = time.monotonic()
        self.enabled = enabled and hasattr(self.stream, "isatty") and self.stream.isatty()
        self._last = -1.0
        self._draw(force=True)

    def advance(self, count=1):
        self.done += count
        self._draw(force=self.done >= self.total)

    def _draw(self, force=False):
        if not self.enabled:
            return
        now = time.monotonic()
        if not force and now - self._last < 0.2:
            return
        self._last = now
        fraction = min(1.0, self.done / self.total)
        width = 30
        filled = int(round(width * fraction))
        elapsed = now - self.start
        eta = elapsed * (1 - fraction) / fraction if fraction > 0 else 0
        self.stream.write("\r%s [%s%s] %d/%d runs, %.0f s, ~%.0f s left " % (
            self.label, "#" * filled, "." * (width - filled), self.done, self.total, elapsed, eta))
        self.stream.flush()

    def close(self):
        if self.enabled:
            if self.done < self.total:  # stopped early: show where (a finished bar is drawn already)
                self._draw(force=True)
            self.stream.write("\n")
            self.stream.flush()
