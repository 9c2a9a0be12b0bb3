"""Progress of a long command: a tqdm bar on a terminal, plain lines otherwise.

Every long command (``tfs sweep``, ``tfs posture``, the gain search, ``tfs fit``, ``tfs optimize``)
reports through one ``Progress``: items done of the total, the time left and, where the command
has one, the best figure so far (the widest stable range, the best score). The bar is drawn on
stderr when stderr is a terminal; otherwise (a log file, a pipe, a test) each finished item is
one plain line on stderr, so a 10-minute sweep in CI still shows that it moves. A command's own
output (result lines, JSON) stays on stdout, unchanged.
"""

from __future__ import annotations

import sys
import time
from typing import IO, Any

# Plain-line mode writes at most one line per this many seconds (and always the last item), so a
# batch of thousands of short items does not flood a log.
PLAIN_MIN_INTERVAL_S = 2.0


def _is_terminal(stream: IO[str]) -> bool:
    try:
        return stream.isatty()
    except (AttributeError, ValueError):  # closed or replaced streams
        return False


def format_duration(seconds: float) -> str:
    """``1h02m``, ``3m05s`` or ``12s``, as a person reads a time left."""
    s = max(0, round(seconds))
    if s >= 3600:
        return f"{s // 3600}h{s % 3600 // 60:02d}m"
    if s >= 60:
        return f"{s // 60}m{s % 60:02d}s"
    return f"{s}s"


class Progress:
    """``total`` items of a stage called ``desc``; ``update()`` once per finished item.

    ``best`` is a short text (e.g. ``"stable [0.5, 1.2]"``) shown after the counts; set it with
    ``set_best`` whenever the figure changes. ``write`` prints a line to stdout above the bar (the
    command's own per-item lines), so bar and lines do not garble each other.
    """

    def __init__(self, total: int, desc: str, unit: str = "episode", stream: IO[str] | None = None,
                 terminal: bool | None = None) -> None:
        self.total = total
        self.desc = desc
        self.unit = unit
        self.stream = stream if stream is not None else sys.stderr
        self.terminal = _is_terminal(self.stream) if terminal is None else terminal
        self.done = 0
        self.best = ""
        self._start = time.monotonic()
        self._last_line = -1e9
        self._bar: Any = None
        if self.terminal:
            from tqdm import tqdm

            self._bar = tqdm(total=total, desc=desc, unit=unit, file=self.stream, dynamic_ncols=True,
                             mininterval=0.5, leave=True)

    def set_best(self, text: str) -> None:
        self.best = text
        if self._bar is not None:
            self._bar.set_postfix_str(text, refresh=False)

    def update(self, n: int = 1) -> None:
        self.done += n
        if self._bar is not None:
            self._bar.update(n)
            return
        now = time.monotonic()
        if self.done < self.total and now - self._last_line < PLAIN_MIN_INTERVAL_S:
            return
        self._last_line = now
        print(self.line(now - self._start), file=self.stream, flush=True)

    def line(self, elapsed_s: float) -> str:
        """The plain line: ``desc: 3/15 episodes, 40s elapsed, 2m40s left; best``."""
        text = f"{self.desc}: {self.done}/{self.total} {self.unit}s, {format_duration(elapsed_s)} elapsed"
        if 0 < self.done < self.total:
            text += f", {format_duration(elapsed_s / self.done * (self.total - self.done))} left"
        return text + (f"; {self.best}" if self.best else "")

    def write(self, text: str) -> None:
        """One line of the command's own output (stdout), printed above the bar."""
        if self._bar is not None:
            self._bar.write(text, file=sys.stdout)
        else:
            print(text, flush=True)

    def close(self) -> None:
        if self._bar is not None:
            self._bar.close()
            self._bar = None

    def __enter__(self) -> Progress:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()
