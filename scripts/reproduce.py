"""Run every experiment of the paper (SPEC §6) with the joblib launcher and build the report: one command.

    .venv/bin/python scripts/reproduce.py [OUT] [--docs docs]

Every experiment is an ``lfd -m experiment=<id>`` sweep into ``OUT/<id>`` (default ``multirun/reproduction-<time>``,
git-ignored); they run one after the other in this process, so the launcher's worker processes (and what they have
compiled) are reused. Then ``lfd-report OUT`` writes ``report.md`` and ``figures/`` into ``--docs`` (default: OUT),
with the wall time of each experiment (``--docs docs`` writes ``docs/reproduction.md``).
"""

from __future__ import annotations

import argparse
import json
import os
import sys
import time
from pathlib import Path

EXPERIMENTS = ["t1", "t2", "t3", "t3_synthetic", "f6a", "f6b", "f7b", "f1b", "pose"]

#: DTAN with its own objective trains this many epochs here (conf/align/dtan_variance.yaml: 500; the T3 pipeline
#: conf/pipeline/ss_dtan_variance.yaml sets the same 150): its loss is flat after ~150 (LASA Angle: 0.0173 at 150
#: epochs, 0.0175 at 500), and 500 would take half of the reproduction's 10 minutes alone.
DTAN_OWN_EPOCHS = 150

#: The sweeps of an experiment when not just ``lfd -m experiment=<id>`` (folder under OUT, overrides). T2 runs all 30
#: shapes once, so that the report has both the paper's table (the 26 single-pattern shapes, filtered from these rows)
#: and the 30-shape table; its DTAN-own-objective column is a sweep of its own with DTAN_OWN_EPOCHS.
SWEEPS = {
    "t2": [("t2", ["t2_reading=all_shapes", "align=gmr_paper,euclidean,dba,softdtw,dtwgi,dtan"]),
           ("t2_dtan_own", ["t2_reading=all_shapes", "align=dtan_variance", f"align.epochs={DTAN_OWN_EPOCHS}"])],
}

#: How the runs were made (settings, not results): written under the wall times.
NOTES = """How these numbers are computed (settings of `conf/`, not results; the deviations that remain are listed at the
end of this report):

- **Values per demo.** Every metrics row holds each demo's own value (column `per_demo`); the tables give mean +- std
  over all (group, demo) values, as the paper's Table II spreads fit (the std over shape means is ten times larger).
- **T2** (`experiment=t2`, reading `t2_reading=paper`: the 26 single-pattern shapes; this run used
  `t2_reading=all_shapes` so that the 30-shape table comes from the same rows): LASA scaled into the unit box, each
  demonstration on its own normalized parameter (time, or arc length after SS at delta = 0.02) resampled to 1000
  points against the barycenter resampled to 1000 points; rho, H (natural log), snCSD per dimension, averaged over
  dimensions; l2 the sum of the point distances. GMR in the paper's settings (`align=gmr_paper`).
- **T2's inputs, per method** (`t2_inputs=paper`, conf/t2_method_input/paper/): GMR in arc length fits on each SS
  curve resampled to 1000 points uniform in arc length; DBA in time sees the 1000 recorded samples (LASA is uniform
  in time: resampling to 1000 points returns them); GMR in time, EUC, sDTW, DTW-GI and DTAN see 200 points uniform in
  time, or the SS samples (as every method does with `t2_inputs=common`, the earlier reading). No one setting fits
  all methods: 1000 points in s breaks DBA s, 1000 points in t moves DTW-GI t's snCSD out of tolerance.
  DTW-GI starts from the Euclidean mean. DTAN: the authors' script's settings (6 cells, 50 epochs, MSE to the input,
  no prior); DTAN (own objective): within-class variance plus the smoothness prior, 16 cells, trained 150 epochs here
  (the config's 500 cost half of the 10 minutes; the loss is flat after ~150).
- **T3** (`experiment=t3`): AutoLab symbol 17; SS at 5 mm with gamma = delta * 1e-2 (`resample=ss_authors`, the
  authors' scripts); DTW/GMR as the authors' dtw_gmr.py (every DTW path pair a GMM row; `pipeline=dtw_gmr_average`
  is the reference-averaging variant). Two readings (column `reading` of t3_paper_comparison.csv): every pipeline's
  barycenter scored against the same sets (`same reference`: the recordings as loaded, and their SS samples at 5 mm,
  gamma = delta * 1e-2), the fair comparison that carries the verdicts; and the paper's (`paper`, reference `own`):
  each pipeline against its own processed set (the recordings for TIME/GMR, the DTW-aligned set for DTW/GMR, the SS
  samples for SS/GMR, the DTAN-warped demos for SS/DTAN: the black curves of the paper's Fig. 8 in the authors'
  scripts; with their loss these are the 150 smoothed points to ~1e-5 m). d_DTW in root form (tslearn's) and squared.
- **F7b**: d_H against the recordings, d_DTW also against each pipeline's own SS samples; the premise (delta*
  below the fixed 5 mm), the lower d_H and the higher d_DTW are tested one by one, demo by demo.
- **F6b**: the gain of the best G above 5 over G = 5 with a paired t-test over the demos; "minimal" is lfd's
  threshold (10 %, p >= 0.05: `lfd.report.claims.F6B_SMALL_GAIN`, `ALPHA`), the paper gives none.
- **F1b**: synthetic demos with 1 mm of sensor noise (they differ in space, not only in time), D = 1..9, 6 seeds;
  the error to the true path at D = 9 against D = 1 with a paired t-test over the seeds.
- **T3 synthetic**: the same pipelines on synthetic co-manipulation demonstrations of known paths, with the errors to
  the true path.
"""


def run(out: Path, experiments: list[str], command: str) -> dict:
    """Run the sweeps of ``experiments`` into ``out``; their wall times, saved as ``out/wall_times.json``."""
    from lfd.cli import run as lfd  # in this process: the launcher's workers serve every sweep

    walls = {}
    load_start = os.getloadavg()[0]
    start = time.perf_counter()
    for experiment in experiments:
        began = time.perf_counter()
        for folder, overrides in SWEEPS.get(experiment, [(experiment, [])]):
            sys.argv = ["lfd", "-m", f"experiment={experiment}", *overrides, f"hydra.sweep.dir={out / folder}"]
            code = lfd()
            if code:
                print(f"reproduce: experiment {experiment} ({folder}) stopped: {code}", file=sys.stderr)
        walls[experiment] = time.perf_counter() - began
        print(f"reproduce: {experiment} took {walls[experiment]:.0f} s", flush=True)
    timing = {"command": command, "walls": walls, "total": time.perf_counter() - start, "cores": os.cpu_count(),
              "load_start": load_start, "load_end": os.getloadavg()[0]}
    (out / "wall_times.json").write_text(json.dumps(timing, indent=1))
    return timing


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("out", nargs="?", default=time.strftime("multirun/reproduction-%Y%m%d-%H%M%S"))
    parser.add_argument("--docs", help="where to write the report (default: OUT)")
    parser.add_argument("--only", nargs="*", default=EXPERIMENTS, help="a subset of the experiments")
    parser.add_argument("--report-only", action="store_true",
                        help="rebuild the report of the runs already in OUT (their wall_times.json)")
    command = " ".join(["scripts/reproduce.py", *sys.argv[1:]])
    arguments = parser.parse_args()
    os.environ.setdefault("HF_HUB_OFFLINE", "1")

    from lfd.report import write_report

    out = Path(arguments.out).resolve()
    if arguments.report_only:
        timing = json.loads((out / "wall_times.json").read_text())
    else:
        timing = run(out, arguments.only, command)
    walls, total = timing["walls"], timing["total"]
    lines = [
        f"Full reproduction: `.venv/bin/python {timing['command']}` ({len(walls)} experiments, joblib launcher, "
        f"2 jobs at once, on {timing['cores']} cores): **{total:.0f} s = {total / 60:.1f} minutes** wall time for "
        "the experiments (start-up and this report not included). The machine is shared: its 1-minute load average "
        f"was {timing['load_start']:.1f} at the start and {timing['load_end']:.1f} at the end.",
        "",
        "| experiment | wall time [s] |",
        "|---|---|",
        *[f"| {name} | {seconds:.0f} |" for name, seconds in walls.items()],
        "",
        NOTES,
    ]
    report = write_report(out, out=arguments.docs or out, title="lfd: reproduction of the paper's comparisons",
                          preamble="\n".join(lines), filename="reproduction.md" if arguments.docs else "report.md")
    print(f"reproduce: {total:.0f} s in all; report in {report}")


if __name__ == "__main__":
    main()
