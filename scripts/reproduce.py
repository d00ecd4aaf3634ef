"""Run every experiment of the paper (SPEC §6) with the joblib launcher and build the report: one command.

    .venv/bin/python scripts/reproduce.py [OUT] [--docs docs]

Every experiment is an ``lfd -m experiment=<id>`` sweep into ``OUT/<id>`` (default ``multirun/reproduction-<time>``,
git-ignored), composed in this process; the jobs of all of them run in one pool of the launcher's 2 worker processes,
longest first (:func:`run`), so no core waits for a short sweep to end and each worker imports lfd and loads its
compiled kernels once; T1, which times methods against each other, runs after them, alone. Then ``lfd-report OUT`` writes ``report.md`` and ``figures/`` into ``--docs`` (default: OUT),
with the total wall time and each experiment's job times (``--docs docs`` writes ``docs/reproduction.md``).
"""

from __future__ import annotations

import argparse
import json
import os
import sys
import time
from pathlib import Path

EXPERIMENTS = ["t1", "t2", "t3", "t3_synthetic", "f6a", "f6b", "f7b", "f1b", "pose"]

#: Experiments that time methods against each other: each runs alone, after the pooled ones, with no job beside it.
ALONE = ("t1",)

#: DTAN with its own objective trains this many epochs here (conf/align/dtan_variance.yaml: 500; the T3 pipeline
#: conf/pipeline/ss_dtan_variance.yaml sets the same 150): its loss is flat after ~150 (LASA Angle: 0.0173 at 150
#: epochs, 0.0175 at 500), and 500 would take half of the reproduction's 10 minutes alone.
DTAN_OWN_EPOCHS = 150

#: The sweeps of an experiment when not just ``lfd -m experiment=<id>`` (folder under OUT, overrides). T2 runs all 30
#: shapes once, so that the report has both the paper's table (the 26 single-pattern shapes, filtered from these rows)
#: and the 30-shape table; its DTAN-own-objective column is a sweep of its own with DTAN_OWN_EPOCHS, composed first:
#: its two jobs are the longest of the reproduction.
SWEEPS = {
    "t2": [("t2_dtan_own", ["t2_reading=all_shapes", "align=dtan_variance", f"align.epochs={DTAN_OWN_EPOCHS}"]),
           ("t2", ["t2_reading=all_shapes", "align=gmr_paper,euclidean,dba,softdtw,dtwgi,dtan"])],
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


#: Added to every sweep: how the jobs run, not what they compute. The report draws every figure from the groups'
#: saved arrays, so the jobs draw none of their own (``figures/barycenters.png``: 5 s of CPU over the 69 jobs).
JOB_SETTINGS = ["runner.figures=false"]

#: The report is built in parallel processes (lfd.report.write_report's ``parallel``) from this many experiments on:
#: its two helper processes cost about 3 s of CPU to start, which a report of one or two experiments does not repay.
PARALLEL_REPORT = 3

#: Rough CPU seconds of a job on this 2-core machine (from the timings of a reproduction), used only to start the
#: longest jobs first across all experiments: (sweep folder, an override of the job) -> seconds; the largest match
#: counts, and a job that matches none counts 1 s. Wrong numbers cost wall time, never a result.
JOB_SECONDS = {
    ("t2_dtan_own", ""): 20, ("t2", "align=dba"): 8, ("t2", "align=gmr_paper"): 12, ("t2", "align=dtan"): 8,
    ("t2", "align=softdtw"): 3, ("t2", "align=dtwgi"): 3, ("t2", "align=euclidean"): 2,
    ("t3_synthetic", "pipeline=ss_dtan_variance"): 12, ("t3_synthetic", "pipeline=dtw_gmr"): 10,
    ("t3_synthetic", "pipeline=time_gmr"): 7, ("t3_synthetic", "pipeline=ss_dtan"): 5, ("t3_synthetic", ""): 2,
    ("f6a", ""): 6, ("f6b", "align.n_components=12"): 9, ("f6b", "align.n_components=8"): 6,
    ("f6b", "align.n_components=5"): 3, ("f6b", "pipeline=ss_gmr"): 0.5, ("pose", "pipeline=time_gmr"): 7,
    ("t1", ""): 8, ("t3", "pipeline=dtw_gmr"): 4, ("t3", "pipeline=time_gmr"): 4, ("f1b", "pipeline=time_gmr"): 1.5,
}


def job_seconds(folder: str, overrides: list[str]) -> float:
    """The :data:`JOB_SECONDS` estimate of the job of sweep ``folder`` with ``overrides``."""
    matches = [seconds for (where, override), seconds in JOB_SECONDS.items()
               if where == folder and (override == "" or override in overrides)]
    return max(matches, default=1.0)


def _longest_job(experiment: str) -> float:
    """The largest :data:`JOB_SECONDS` estimate among the sweeps of ``experiment``."""
    folders = [folder for folder, _ in SWEEPS.get(experiment, [(experiment, [])])]
    return max((seconds for (where, _), seconds in JOB_SECONDS.items() if where in folders), default=1.0)


class _Planner:
    """Stands in for ``joblib.Parallel`` in Hydra's joblib launcher while a sweep is composed: it keeps the sweep's
    jobs (the launcher's own ``execute_job`` calls, which compose, write and run each job) and runs none, so that
    the jobs of every experiment go to one pool (:func:`run`). The launcher gets completed placeholders back."""

    def __init__(self, queue: _Queue) -> None:
        self.queue, self.folder, self.options = queue, "", []

    def __call__(self, **options):
        self.options.append(options)
        return self._keep

    def _keep(self, tasks) -> list:
        from hydra.core.utils import JobReturn, JobStatus
        from hydra.types import HydraContext

        from lfd.cli import SWEEP_CONFIGS

        tasks = list(tasks)
        for function, args, kwargs in tasks:  # execute_job(idx, overrides, hydra_context, config, ...)
            composed = SWEEP_CONFIGS.get(tuple(args[1]))
            if composed is not None:  # lfd -m's checks composed this job already: the worker reuses it
                context = args[2]
                loader = _Composed(context.config_loader, composed)
                args = (*args[:2], HydraContext(config_loader=loader, callbacks=context.callbacks), *args[3:])
            self.queue.put(self.folder, (function, args, kwargs))
        return [JobReturn(status=JobStatus.COMPLETED) for _ in tasks]


class _Composed:
    """A job's config loader that hands over the config ``lfd -m``'s checks composed for that job in the main
    process (:data:`lfd.cli.SWEEP_CONFIGS`, composed as the launcher would), instead of composing it once more in
    the worker (0.3 s of CPU a job). Anything else goes to the launcher's loader."""

    def __init__(self, loader, composed) -> None:
        self.loader, self.composed = loader, composed

    def load_sweep_config(self, master_config, sweep_overrides):
        return self.composed

    def __getattr__(self, name: str):
        if name in ("loader", "composed"):  # not set yet (while unpickling)
            raise AttributeError(name)
        return getattr(self.loader, name)


class _Queue:
    """The planned jobs, handed out longest first (:func:`job_seconds`) to the pool as it asks for the next one."""

    def __init__(self) -> None:
        import threading

        self.jobs: list = []
        self.count, self.closed = 0, False
        self.ready = threading.Condition()

    def put(self, folder: str, task) -> None:
        with self.ready:
            overrides = list(task[1][1])  # execute_job(idx, overrides, ...)
            self.jobs.append((-job_seconds(folder, overrides), self.count, folder, task))
            self.count += 1
            self.ready.notify()

    def close(self) -> None:
        with self.ready:
            self.closed = True
            self.ready.notify()

    def __iter__(self):
        import heapq

        from joblib import delayed

        while True:
            with self.ready:
                self.ready.wait_for(lambda: self.jobs or self.closed)
                if not self.jobs:
                    return
                heapq.heapify(self.jobs)
                _, _, folder, (function, args, kwargs) = heapq.heappop(self.jobs)
            yield delayed(_timed)(folder, function, args, kwargs)


def _timed(folder: str, function, args, kwargs) -> tuple[str, int, float, float, object]:
    """Run one job in a worker: its sweep folder and number, wall and CPU seconds, and Hydra's JobReturn."""
    wall, cpu = time.perf_counter(), time.process_time()
    result = function(*args, **kwargs)
    return folder, args[0], time.perf_counter() - wall, time.process_time() - cpu, result  # execute_job(idx, ...)


def _prepare_report() -> None:
    """What the report will load, loaded while the pool runs the jobs (this process only waits for them then): its
    modules (pandas, scipy.stats for the claims' tests, matplotlib) here, and its two helper processes started."""
    import scipy.stats  # noqa: F401 - imported for the report, which imports it on first use

    import lfd.figures
    import lfd.report.markdown

    lfd.figures._pyplot()
    lfd.report.markdown.prepare_parallel()


def run(out: Path, experiments: list[str], command: str, meanwhile=None) -> dict:
    """Run the sweeps of ``experiments`` into ``out`` through one pool; their times (the total wall time; per
    experiment the sum of its jobs' wall and CPU seconds; every job's own).

    Each sweep is composed by ``lfd -m`` in this process (:func:`lfd.cli.run`: its folder checks, ``multirun.yaml``,
    the launcher's log lines), but its jobs go to one pool of the launcher's settings (2 loky workers) for all
    experiments, longest first, started while the later sweeps are still composed (the experiments with the longest
    jobs first): a short sweep no longer leaves a core idle at its end, and every worker imports lfd and loads its
    kernels once. Each job is the launcher's own
    ``execute_job`` call, so every job folder holds what ``lfd -m`` writes. ``meanwhile``, when given, is called in
    this process once every job is queued, while the pool runs them.
    """
    import threading

    from hydra.plugins.sweeper import Sweeper
    from hydra_plugins.hydra_joblib_launcher import _core
    from joblib import Parallel

    from lfd.cli import EXIT_FAILED, EXIT_OK
    from lfd.cli import run as lfd
    from lfd.report.runs import completeness

    if _core.Parallel is not Parallel:
        raise RuntimeError("reproduce: hydra_joblib_launcher no longer calls joblib.Parallel; update run()")
    queue = _Queue()
    planner = _Planner(queue)
    results: list = []
    pool_error: list[BaseException] = []

    def execute() -> None:
        with queue.ready:
            queue.ready.wait_for(lambda: planner.options or queue.closed)
        if not planner.options:
            return
        try:
            results.extend(Parallel(**planner.options[0])(iter(queue)))
        except BaseException as error:  # noqa: BLE001 - re-raised in the main thread
            pool_error.append(error)

    load_start = os.getloadavg()[0]
    start = time.perf_counter()
    pool = threading.Thread(target=execute, name="reproduce-pool")
    pool.start()
    folders: dict[str, str] = {}
    _core.Parallel = planner
    # lfd -m composes every job and builds its stages before any runs (lfd.cli.RunGuard); the sweeper's own check
    # composes each job once more in this process, on the path of every job's start (0.15 s of CPU a job). On the
    # base class: Hydra's plugin scan executes the module of the BasicSweeper again, so that class is a new one
    original_check = Sweeper.validate_batch_is_legal
    Sweeper.validate_batch_is_legal = lambda self, batch: None
    composing = time.process_time()
    try:
        for experiment in sorted(experiments, key=lambda name: -_longest_job(name)):  # the long jobs queued first
            for folder, overrides in SWEEPS.get(experiment, [(experiment, [])]):
                planner.folder = folder
                sys.argv = ["lfd", "-m", f"experiment={experiment}", *overrides, *JOB_SETTINGS,
                            f"hydra.sweep.dir={out / folder}"]
                code = lfd()  # composes the sweep and plans its jobs; their folders are not complete yet
                if code not in (EXIT_OK, EXIT_FAILED):
                    print(f"reproduce: experiment {experiment} ({folder}) stopped: {code}", file=sys.stderr)
                else:
                    folders[folder] = experiment
    finally:
        _core.Parallel = Parallel
        Sweeper.validate_batch_is_legal = original_check
        composing = time.process_time() - composing  # this process's CPU (the pool thread's share is small)
        queue.close()
        if meanwhile is not None and sys.exc_info()[0] is None and not pool_error:
            meanwhile()
        pool.join()
    if pool_error:
        raise pool_error[0]
    if any(options != planner.options[0] for options in planner.options):
        print("reproduce: the sweeps asked for different launcher settings; all ran with the first", file=sys.stderr)
    total = time.perf_counter() - start
    walls = {experiment: 0.0 for experiment in experiments}
    cpus = {experiment: 0.0 for experiment in experiments}
    jobs = []
    for folder, number, wall, cpu, result in results:
        walls[folders[folder]] += wall
        cpus[folders[folder]] += cpu
        jobs.append({"folder": folder, "job": number, "wall": wall, "cpu": cpu})
        if getattr(result, "status", None) is not None and result.status.name != "COMPLETED":
            print(f"reproduce: job {folder}/{number} failed: {result._return_value}", file=sys.stderr)
    for folder, experiment in folders.items():
        status = completeness(out / folder)
        if not status.complete or status.failed_groups or status.count("refused"):
            print(f"reproduce: experiment {experiment} ({folder}) is incomplete or has failed groups",
                  file=sys.stderr)
    for experiment in experiments:
        print(f"reproduce: {experiment}: jobs {walls[experiment]:.0f} s wall, {cpus[experiment]:.0f} s CPU",
              flush=True)
    print(f"reproduce: composing the sweeps took {composing:.0f} s of CPU in this process", flush=True)
    return {"command": command, "walls": walls, "cpus": cpus, "jobs": jobs, "compose_cpu": composing, "total": total,
            "cores": os.cpu_count(), "load_start": load_start, "load_end": os.getloadavg()[0]}


def _then(first: dict | None, second: dict) -> dict:
    """The times of two runs one after the other, as one run's."""
    if first is None:
        return second
    return {**first, "walls": {**first["walls"], **second["walls"]}, "cpus": {**first["cpus"], **second["cpus"]},
            "jobs": first["jobs"] + second["jobs"], "compose_cpu": first["compose_cpu"] + second["compose_cpu"],
            "total": first["total"] + second["total"], "load_end": second["load_end"]}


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
        parallel = len(timing["walls"]) >= PARALLEL_REPORT
    else:
        # T1 times DTW, cDTW, FastDTW and SS against each other: it runs after the pool, alone on the machine
        pooled = [experiment for experiment in arguments.only if experiment not in ALONE]
        parallel = len(arguments.only) >= PARALLEL_REPORT
        timing = run(out, pooled, command, meanwhile=_prepare_report if parallel else None) if pooled else None
        for experiment in [experiment for experiment in arguments.only if experiment in ALONE]:
            timing = _then(timing, run(out, [experiment], command))
        (out / "wall_times.json").write_text(json.dumps(timing, indent=1))
    walls, total, cpus = timing["walls"], timing["total"], timing.get("cpus", {})
    lines = [
        f"Full reproduction: `.venv/bin/python {timing['command']}` ({len(walls)} experiments, their jobs through one "
        f"pool of the joblib launcher's 2 workers, longest first, on {timing['cores']} cores): **{total:.0f} s = "
        f"{total / 60:.1f} minutes** wall time for the experiments (start-up and this report not included). The "
        f"machine is shared: its 1-minute load average was {timing['load_start']:.1f} at the start and "
        f"{timing['load_end']:.1f} at the end. Per experiment, the sum over its jobs (they run side by side with "
        f"other experiments' jobs; {', '.join(ALONE)} alone, after them, as it times methods against each other):",
        "",
        "| experiment | jobs' wall time [s] | jobs' CPU time [s] |",
        "|---|---|---|",
        *[f"| {name} | {seconds:.0f} | {cpus.get(name, float('nan')):.0f} |" for name, seconds in walls.items()],
        "",
        NOTES,
    ]
    report = write_report(out, out=arguments.docs or out, title="lfd: reproduction of the paper's comparisons",
                          preamble="\n".join(lines), filename="reproduction.md" if arguments.docs else "report.md",
                          parallel=parallel)  # the helpers prepared while the jobs ran, when that was decided
    print(f"reproduce: {total:.0f} s in all; report in {report}")


if __name__ == "__main__":
    main()
