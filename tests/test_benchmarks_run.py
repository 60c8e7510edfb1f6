"""The benchmark runner keeps working: ``python -m benchmarks --quick`` runs
every registered benchmark module once at tiny sizes. Only that it runs and
prints its table is checked, never a timing."""

from __future__ import annotations

import pathlib
import subprocess
import sys

ROOT = pathlib.Path(__file__).resolve().parent.parent


def test_quick_benchmark_run_prints_the_table():
    completed = subprocess.run(
        [sys.executable, "-m", "benchmarks", "--quick"],
        cwd=ROOT,
        capture_output=True,
        text=True,
        timeout=300,
    )
    assert completed.returncode == 0, completed.stderr[-3000:]
    lines = completed.stdout.splitlines()
    assert "# splinekit benchmarks" in lines
    header = "| case | splinekit | peer | ratio (peer / splinekit) | target | notes |"
    assert header in lines
    start = lines.index(header)
    assert lines[start + 1].startswith("|---|")
    rows = [line for line in lines[start + 2 :] if line.startswith("| ")]
    assert any("B-spline" in row for row in rows)
    assert all(row.count("|") >= 7 for row in rows)
    assert "quick mode" in completed.stdout
