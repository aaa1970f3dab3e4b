"""How the benchmark times a call and measures its memory.

Timed calls use ``time.perf_counter`` with the garbage collector off, after a warm-up
call: at least a given count of calls and, for fast ones, as many more as fill a
minimum time, so that a burst of load on a shared machine moves the median of a
millisecond call no more than that of a second-long one.

What the peak memory of one extra (untimed) call measures:

- ``peak_mb``: how much the resident set grew during the call, native allocations
  included. On Linux the peak is reset through ``/proc/self/clear_refs`` and read as
  ``VmHWM`` from ``/proc/self/status``; elsewhere it is the growth of
  ``resource.getrusage`` ``ru_maxrss``, which misses what fits under an earlier peak.
- ``traced_mb``: the peak of the Python-side allocations (``tracemalloc``; numpy arrays
  included, memory that Rust or C libraries allocate themselves not).
"""

from __future__ import annotations

import contextlib
import ctypes
import gc
import resource
import statistics
import time
import tracemalloc
from collections.abc import Callable
from dataclasses import dataclass
from typing import Any


@dataclass(frozen=True)
class Timing:
    """Seconds of the timed runs, and the memory of one more call."""

    runs: tuple[float, ...]
    peak_mb: float | None = None
    traced_mb: float | None = None

    @property
    def median(self) -> float:
        return statistics.median(self.runs)

    @property
    def min(self) -> float:
        return min(self.runs)

    @property
    def max(self) -> float:
        return max(self.runs)


@dataclass(frozen=True)
class Repeats:
    """How often each planner is timed: at least ``runs`` calls, and more until the
    timed calls add up to ``min_seconds`` (at most ``max_runs`` calls)."""

    runs: int = 5
    min_seconds: float = 0.0
    max_runs: int = 1000

    @classmethod
    def of(cls, runs: int | Repeats) -> Repeats:
        """``runs`` as repeats: a bare count times exactly that many calls."""
        return runs if isinstance(runs, Repeats) else cls(runs=runs)


def time_calls(call: Callable[[], Any], runs: int | Repeats, warmup: int = 1) -> tuple[Any, Timing]:
    """Call ``call`` ``warmup`` times, then time it as ``runs`` says with the garbage
    collector off; returns the last result and the timing (memory not measured).

    Examples
    --------
    >>> result, timing = time_calls(lambda: 6 * 7, Repeats(runs=3))
    >>> result, len(timing.runs), timing.min <= timing.median <= timing.max
    (42, 3, True)
    """
    repeats = Repeats.of(runs)
    result = None
    for _ in range(warmup):
        result = call()
    times: list[float] = []
    timed = 0.0
    collecting = gc.isenabled()
    gc.collect()
    gc.disable()
    try:
        while len(times) < max(1, repeats.runs) or (
            timed < repeats.min_seconds and len(times) < repeats.max_runs
        ):
            clock = time.perf_counter()
            result = call()
            times.append(time.perf_counter() - clock)
            timed += times[-1]
    finally:
        if collecting:
            gc.enable()
    return result, Timing(tuple(times))


def _status_kib(key: str) -> int | None:
    try:
        with open("/proc/self/status", encoding="ascii") as status:
            for line in status:
                if line.startswith(key + ":"):
                    return int(line.split()[1])
    except OSError:
        return None
    return None


def _release_free_memory() -> None:
    """Give freed heap memory back to the system (glibc), so growth is measurable."""
    gc.collect()
    with contextlib.suppress(OSError, AttributeError):
        ctypes.CDLL(None).malloc_trim(0)


def measure_memory(call: Callable[[], Any]) -> tuple[float | None, float | None]:
    """``(peak_mb, traced_mb)`` of one call of ``call`` (see the module docstring)."""
    _release_free_memory()
    resident = _status_kib("VmRSS")
    reset = False
    if resident is not None:
        try:
            with open("/proc/self/clear_refs", "w", encoding="ascii") as refs:
                refs.write("5")
            reset = True
        except OSError:
            reset = False
    before = resident if reset else resource.getrusage(resource.RUSAGE_SELF).ru_maxrss
    tracemalloc.start()
    try:
        result = call()
        _, traced = tracemalloc.get_traced_memory()
    finally:
        tracemalloc.stop()
    after = _status_kib("VmHWM") if reset else resource.getrusage(resource.RUSAGE_SELF).ru_maxrss
    del result
    peak = None if after is None or before is None else max(0, after - before) / 1024
    return peak, traced / 2**20


def time_and_measure(
    call: Callable[[], Any], runs: int | Repeats, memory: bool
) -> tuple[Any, Timing]:
    """:func:`time_calls` with one warm-up call, and the memory of one more call when
    ``memory`` is true."""
    result, timing = time_calls(call, runs)
    if memory:
        peak, traced = measure_memory(call)
        timing = Timing(timing.runs, peak, traced)
    return result, timing


def format_ms(seconds: float | None) -> str:
    """Seconds as milliseconds with two decimals, empty for none.

    Examples
    --------
    >>> format_ms(1.23456), format_ms(None)
    ('1,234.56', '')
    """
    return "" if seconds is None else f"{seconds * 1e3:,.2f}"
