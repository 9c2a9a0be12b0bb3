"""``tfs bench [--quick] [--json PATH]``: a benchmark, not a test."""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path


def _run(args: argparse.Namespace) -> int:
    from tfs_controller.bench import format_table, run_bench

    res = run_bench(args.quick, progress=lambda s: print(s, file=sys.stderr, flush=True))
    print(format_table(res))
    if args.json:
        args.json.write_text(json.dumps(res, indent=2))
    return 0


def register(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser("bench", help="measure speed: raw MuJoCo, in-process, graph, recorder, GA, analysis")
    p.add_argument("--quick", action="store_true", help="shorter runs (about 1-2 minutes)")
    p.add_argument("--json", type=Path, help="also write the figures as JSON")
    p.set_defaults(func=_run)
