"""Run every experiment of the paper (SPEC §6) with the joblib launcher and build the report: one command.

    .venv/bin/python scripts/reproduce.py [OUT] [--docs docs]

Every experiment is an ``lfd -m experiment=<id>`` sweep into ``OUT/<id>`` (default ``multirun/reproduction-<time>``,
git-ignored); they run one after the other in this process, so the launcher's worker processes (and what they have
compiled) are reused. Then ``lfd-report OUT`` writes ``report.md`` and ``figures/`` into ``--docs`` (default: OUT),
with the wall time of each experiment (``--docs docs`` writes ``docs/reproduction.md``).
"""

from __future__ import annotations

import argparse
import os
import sys
import time
from pathlib import Path

EXPERIMENTS = ["t1", "t2", "t3", "t3_synthetic", "f6a", "f6b", "f7b", "f1b"]


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("out", nargs="?", default=time.strftime("multirun/reproduction-%Y%m%d-%H%M%S"))
    parser.add_argument("--docs", help="where to write the report (default: OUT)")
    parser.add_argument("--only", nargs="*", default=EXPERIMENTS, help="a subset of the experiments")
    arguments = parser.parse_args()
    os.environ.setdefault("HF_HUB_OFFLINE", "1")
    os.environ.setdefault("LFD_AUTOLAB_ROOT", str(Path(__file__).resolve().parents[2] / "shared/datasets/autolab"))

    from lfd.cli import main as lfd
    from lfd.report import write_report

    out = Path(arguments.out).resolve()
    walls = {}
    start = time.perf_counter()
    for experiment in arguments.only:
        began = time.perf_counter()
        sys.argv = ["lfd", "-m", f"experiment={experiment}", f"hydra.sweep.dir={out / experiment}"]
        try:
            lfd()
        except SystemExit as exit_:
            if exit_.code not in (0, None):
                print(f"reproduce: experiment {experiment} stopped: {exit_.code}", file=sys.stderr)
        walls[experiment] = time.perf_counter() - began
        print(f"reproduce: {experiment} took {walls[experiment]:.0f} s", flush=True)
    total = time.perf_counter() - start
    lines = [
        f"Full reproduction: `.venv/bin/python scripts/reproduce.py` ({len(walls)} experiments, joblib launcher, "
        f"2 jobs at once, on {os.cpu_count()} cores): **{total / 60:.1f} minutes** wall time in all.",
        "",
        "| experiment | wall time [s] |",
        "|---|---|",
        *[f"| {name} | {seconds:.0f} |" for name, seconds in walls.items()],
    ]
    report = write_report(out, out=arguments.docs or out, title="lfd: reproduction of the paper's comparisons",
                          preamble="\n".join(lines), filename="reproduction.md" if arguments.docs else "report.md")
    print(f"reproduce: {total:.0f} s in all; report in {report}")


if __name__ == "__main__":
    main()
