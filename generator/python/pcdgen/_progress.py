"""Progress of a study: a one-line bar on standard error when that is a terminal (never into a log
file), or tqdm's notebook widget when the study runs in a Jupyter kernel (tqdm.auto picks it;
Debian: python3-tqdm), where standard error is not a terminal but a person is watching."""

import sys
import time


def _in_notebook():
    # An IPython kernel is loaded only inside Jupyter (or a console attached to one).
    return "ipykernel" in sys.modules


def progress(total, label, enabled=True, stream=None):
    """The bar for `total` runs: tqdm's in a notebook (if tqdm is installed), else ProgressBar."""
    if enabled and stream is None and _in_notebook():
        try:
            from tqdm.auto import tqdm
        except ImportError:
            pass
        else:
            return _Tqdm(tqdm(total=max(1, total), desc=label, unit="run"))
    return ProgressBar(total, label, enabled, stream)


class _Tqdm:
    def __init__(self, bar):
        self.bar = bar

    def advance(self, count=1):
        self.bar.update(count)

    def close(self):
        self.bar.close()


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
