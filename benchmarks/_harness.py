"""Timing harness shared by the benchmark modules.

A benchmark module exposes ``cases(quick: bool) -> list[Case]``. Each case
times one splinekit call and the same work done by a peer library, in the
same process and run, and reports the median of several repeats.
"""

from __future__ import annotations

import gc
import platform
import statistics
import time
from collections.abc import Callable
from dataclasses import dataclass, field


@dataclass
class Case:
    """One row of the comparison table.

    ``ours`` and ``peer`` are zero-argument callables doing the same work;
    ``per`` divides the times (e.g. per point); ``peer_per`` divides the
    peer's time instead when it does a different amount of the same work
    (a slow peer timed on fewer points); ``target`` states the goal as text;
    ``notes`` holds accuracy or other context.
    """

    name: str
    ours: Callable[[], object]
    peer: Callable[[], object] | None = None
    peer_name: str = ""
    target: str = ""
    notes: str = ""
    per: float = 1.0
    unit: str = "ms"
    repeats: int | None = None
    peer_per: float | None = None
    extra: dict = field(default_factory=dict)


def median_time(function: Callable[[], object], repeats: int, warmup: int = 1) -> float:
    """Median wall time of ``function`` in seconds."""
    for _ in range(warmup):
        function()
    times = []
    gc_was_enabled = gc.isenabled()
    gc.disable()
    try:
        for _ in range(repeats):
            start = time.perf_counter()
            function()
            times.append(time.perf_counter() - start)
    finally:
        if gc_was_enabled:
            gc.enable()
    return statistics.median(times)


def machine_summary() -> str:
    import os

    import numpy

    lines = [
        f"- machine: {platform.machine()}, {os.cpu_count()} cores, {platform.processor() or 'cpu'}",
        f"- Python {platform.python_version()}, numpy {numpy.__version__}",
    ]
    versions = []
    for module in ("splinekit", "scipy", "splines", "geomdl", "bezier", "matplotlib"):
        try:
            imported = __import__(module)
            versions.append(f"{module} {getattr(imported, '__version__', '?')}")
        except ImportError:
            versions.append(f"{module} (not installed)")
    lines.append("- " + ", ".join(versions))
    return "\n".join(lines)


def format_time(seconds: float, unit: str) -> str:
    scale = {"s": 1.0, "ms": 1e3, "us": 1e6, "ns": 1e9}[unit]
    value = seconds * scale
    return f"{value:.3g} {unit}"
