"""Run every benchmark side by side and print a markdown table.

    python -m benchmarks            # full run
    python -m benchmarks --quick    # tiny sizes, one repeat: only checks it runs
    python -m benchmarks --only evaluation

Ratios are peer time / splinekit time: above 1 means splinekit is faster.
"""

from __future__ import annotations

import argparse
import importlib
import sys
import time

if __package__ in (None, ""):
    import pathlib

    sys.path.insert(0, str(pathlib.Path(__file__).resolve().parent.parent))
    __package__ = "benchmarks"

from benchmarks._harness import Case, format_time, machine_summary, median_time  # noqa: E402

MODULES = ["evaluation", "arclength", "widgets"]


def run_cases(cases: list[Case], repeats: int) -> list[str]:
    rows = []
    for case in cases:
        count = case.repeats or repeats
        ours = median_time(case.ours, count) / case.per
        if case.peer is not None:
            peer = median_time(case.peer, count) / (case.peer_per or case.per)
            ratio = f"{peer / ours:.2f}x"
            peer_text = f"{case.peer_name}: {format_time(peer, case.unit)}"
        else:
            ratio, peer_text = "", ""
        rows.append(
            f"| {case.name} | {format_time(ours, case.unit)} | {peer_text} | {ratio} "
            f"| {case.target} | {case.notes} |"
        )
        print(rows[-1], flush=True)
    return rows


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--quick", action="store_true", help="small sizes, one repeat")
    parser.add_argument("--only", action="append", choices=MODULES, help="run one module")
    parser.add_argument("--repeats", type=int, default=7, help="repeats per timing (median)")
    args = parser.parse_args(argv)
    repeats = 1 if args.quick else args.repeats
    print("# splinekit benchmarks\n")
    print(machine_summary())
    print(f"- {'quick mode (not a measurement)' if args.quick else f'median of {repeats} runs'}\n")
    print("| case | splinekit | peer | ratio (peer / splinekit) | target | notes |")
    print("|---|---|---|---|---|---|")
    start = time.perf_counter()
    for name in args.only or MODULES:
        try:
            module = importlib.import_module(f"benchmarks.{name}")
        except ModuleNotFoundError as error:
            if error.name == f"benchmarks.{name}":
                continue
            raise
        run_cases(module.cases(args.quick), repeats)
    print(f"\n_total {time.perf_counter() - start:.1f} s_")
    return 0


if __name__ == "__main__":
    sys.exit(main())
