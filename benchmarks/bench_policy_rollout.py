"""Closed loop: is a skill easier to imitate with arc length as the phase variable than with time?

Usage::

    nice -n 10 .venv/bin/python benchmarks/bench_policy_rollout.py [--seeds 0 1 2 3 4] [--steps 300]
    .venv/bin/python benchmarks/bench_policy_rollout.py --render docs/policy.csv   # docs/policy.md from the rows

The same computation as ``lfd -m experiment=policy`` (conf/experiment/policy.yaml), one process: for each seed, a
synthetic co-manipulation set (6 demos of a known path with pauses, speed changes and 1 mm of noise; seed = the
data's and lerobot's training seed) is spatially sampled, its GMR barycenter computed, and
:class:`lfd.pipeline.policy.PolicyRollout` trains a stock LeRobot ACT policy for each phase variable on the *same
frames* (each demo's own timing; only ``observation.environment_state`` differs: s / S or t / T) and rolls it out
closed loop from every demo's start, the environment state computed at run time (:mod:`lfd.lerobot.environment`).

Reported, per arm: d_H (unit m) of the rollouts to the true path and to the demo each started from, and the success
rate (the rollout ends within ``--tolerance`` of the true goal), as mean and 95 % t interval over seeds; beside them
the baselines: the barycenter itself and the demos (to the truth, and demo to demo). The verdict comes from
:func:`lfd.report.claims.policy_phase_variable`. Writes docs/policy.csv (the rows) and docs/policy.md.
"""

from __future__ import annotations

import argparse
import os
from pathlib import Path

os.environ.setdefault("HF_HUB_OFFLINE", "1")
os.environ.setdefault("WANDB_MODE", "disabled")

DOCS = Path(__file__).resolve().parents[1] / "docs"
#: The data, as conf/experiment/policy.yaml sets it.
DATA = {"n_sets": 1, "n_demos": 6, "path": "letter_s", "n_samples": 2000, "noise": 1e-3}
DELTA = 0.004  # m, the SS step


def run(seeds, steps: int, fps: int, tolerance: float, threads: int, out: Path) -> list[dict]:
    import pandas as pd

    from lfd.align import GMR
    from lfd.pipeline.load import LoadSynthetic
    from lfd.pipeline.policy import PolicyRollout
    from lfd.pipeline.resample import SpatialResample

    rows = []
    for seed in seeds:
        (raw,) = LoadSynthetic(seed=seed, **DATA)()
        demos = SpatialResample(delta=DELTA)(raw)
        alignment = GMR().fit(demos)
        for phase in ("arc_length", "time"):
            stage = PolicyRollout(phase=phase, fps=fps, steps=steps, seed=seed, tolerance=tolerance, threads=threads)
            rows.append(stage(alignment, demos))
            pd.DataFrame(rows).to_csv(out, index=False)  # kept as it grows
            print({key: rows[-1][key] for key in ("policy_seed", "policy_phase", "policy_hausdorff_truth",
                                                   "policy_success")}, flush=True)
    return rows


def _interval(values) -> str:
    import numpy as np
    from scipy.stats import t as student

    values = np.asarray(values, dtype=float)
    if values.size < 2:
        return f"{values.mean():.4f}"
    half = student.ppf(0.975, values.size - 1) * values.std(ddof=1) / np.sqrt(values.size)
    return f"{values.mean():.4f} [{values.mean() - half:.4f}, {values.mean() + half:.4f}]"


def render(table) -> str:
    """docs/policy.md from the rows (a DataFrame): the per-seed table, the summary with intervals, the verdict."""
    from lfd.report.claims import policy_phase_variable

    verdict = policy_phase_variable(table)
    seeds = sorted(table["policy_seed"].unique())
    first = table.iloc[0]
    lines = [
        "# Does the phase variable make a skill easier to imitate?",
        "",
        "Written by `benchmarks/bench_policy_rollout.py` from its rows, `docs/policy.csv` (the same stage as "
        "`lfd -m experiment=policy`). Stock LeRobot ACT trained on synthetic co-manipulation demos (6 demos of a known "
        f"path, `{DATA['path']}`, pauses, speed changes, 1 mm noise; SS at {DELTA} m; {int(first['policy_steps'])} "
        "training steps), the two arms on the same frames (each demo's own timing) and differing only in "
        "`observation.environment_state`: arc-length phase s / S, or time phase t / T. Closed loop from every demo's "
        "start, the state computed at run time (`lfd.lerobot.environment`). d_H in m; success: the rollout ends "
        "within the tolerance of the true goal. Mean and 95 % t interval over "
        f"{len(seeds)} seeds ({', '.join(str(seed) for seed in seeds)}).",
        "",
        f"**Verdict** (`lfd.report.claims.policy_phase_variable`): {verdict.claim}: **{verdict.verdict}**. "
        f"{verdict.numbers}.",
        "",
        "| | d_H to the true path | d_H to its own demo | success rate |",
        "|---|---|---|---|",
    ]
    for phase, label in (("arc_length", "ACT, arc-length phase"), ("time", "ACT, time phase")):
        arm = table[table["policy_phase"] == phase]
        lines.append(f"| {label} | {_interval(arm['policy_hausdorff_truth'])} | "
                     f"{_interval(arm['policy_hausdorff_own_demo'])} | {_interval(arm['policy_success'])} |")
    one = table[table["policy_phase"] == "arc_length"]  # the baselines are per seed, the same for both arms
    lines += [f"| baseline: the GMR barycenter | {_interval(one['barycenter_hausdorff_truth'])} | | "
              f"{_interval(one['barycenter_success'])} |",
              f"| baseline: the demos | {_interval(one['demos_hausdorff_truth'])} | "
              f"{_interval(one['demo_to_demo_hausdorff'])} (demo to demo) | {_interval(one['demos_success'])} |",
              "", "Per seed:", "",
              "| seed | phase | d_H truth | d_H own demo | success | barycenter d_H truth | demo to demo | "
              "train CPU s |", "|---|---|---|---|---|---|---|---|"]
    for _, row in table.sort_values(["policy_seed", "policy_phase"]).iterrows():
        lines.append(f"| {row['policy_seed']} | {row['policy_phase']} | {row['policy_hausdorff_truth']:.4f} | "
                     f"{row['policy_hausdorff_own_demo']:.4f} | {row['policy_success']:.2f} | "
                     f"{row['barycenter_hausdorff_truth']:.4f} | {row['demo_to_demo_hausdorff']:.4f} | "
                     f"{row['policy_train_seconds']:.0f} |")
    return "\n".join(lines) + "\n"


def main() -> None:
    import pandas as pd

    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--seeds", type=int, nargs="+", default=[0, 1, 2, 3, 4])
    parser.add_argument("--steps", type=int, default=300, help="ACT training steps per policy")
    parser.add_argument("--fps", type=int, default=30)
    parser.add_argument("--tolerance", type=float, default=0.01, help="success radius around the goal, m")
    parser.add_argument("--threads", type=int, default=1, help="torch CPU threads (the machine is shared)")
    parser.add_argument("--rows", type=Path, default=DOCS / "policy.csv", help="where the rows go (a CSV)")
    parser.add_argument("--render", type=Path, help="only write docs/policy.md from these rows (a CSV)")
    args = parser.parse_args()
    if args.render is not None:
        table = pd.read_csv(args.render)
    else:
        table = pd.DataFrame(run(args.seeds, args.steps, args.fps, args.tolerance, args.threads, args.rows))
    (DOCS / "policy.md").write_text(render(table))
    print((DOCS / "policy.md").read_text())


if __name__ == "__main__":
    main()
