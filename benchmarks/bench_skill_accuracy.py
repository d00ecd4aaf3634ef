"""Skill accuracy: every barycenter method against the TRUE path, over families of known paths.

Each case is one set of synthetic demonstrations (``make_comanipulation``: random timing laws with pauses and speed
changes, Gaussian sensor noise) of a known path, scaled to a largest coordinate of 0.1 m. The families:

- ``paths21``: ``make_path_sets``' 21 analytic paths (seed k of 3 takes paths k, k + 3, ...: all 21 once a condition);
- ``closed_loops``: a circle, a closed lemniscate, a closed rounded square (start = goal);
- ``sharp_corners``: a square (three sides), an acute zigzag, a triangle;
- ``turn_back``: out and back along a line, an arc and an L (the path stops and returns on itself);

each of the last three families one path per seed (seed k: path k).

The conditions vary one factor at a time around a base of noise 1 mm, D = 6 demos, pause fraction 0.3: noise
0, 1, 3 mm; D = 2, 6, 20; pause fraction 0 and 0.3. Every method sees the same demos: SS methods their spatial
samples at ``--delta`` (2 mm: the default pipeline's 0.02 of LASA's unit box, at this path scale; the
last sample kept, as the default pipeline's ``resample=ss_skill``), TIME and DTW
methods the recordings. Metrics, each barycenter against the true path:

- ``truth_hausdorff``: Hausdorff distance (m), the barycenter as a polyline (linearly densified to 20 points per
  segment, so its point spacing does not count as error) against the true path (2000 points);
- ``truth_dtw``: root-mean DTW cost (m): ``sqrt(dtw_score(b, p) / 150)``, both at 150 points uniform in arc length;
- ``start_error``, ``goal_error``: distance (m) of the barycenter's first and last point to the path's.

The methods (:func:`_methods`): SS/EUC (each demo resampled to 150 points uniform in its own arc length, then the
pointwise mean: "SS + resample to a common arc length + mean"), SS/DBA, SS/sDTW (gamma = delta^2), SS/DTW-GI, GMR
in the paper's settings on arc length and on time, GMR with 15 components, GMR ``auto`` (BIC, the demos' mean start
and goal kept), DTAN in the paper's settings (10 epochs here: its MSE-to-input loss keeps the warps at the identity),
and TIME/EUC.

The ``noise floor`` row is the true path plus the demos' own noise, averaged over the D demos: at 150 points
uniform in true arc length, each demo's noise at its sample nearest that arc length (perfect registration, no
smoothing). Rows (one per case and method) go to ``--rows`` (CSV); the tables, the spread over seeds and the
verdicts are computed from them by :mod:`lfd.report.skill` into ``--out`` (Markdown).

    python benchmarks/bench_skill_accuracy.py [--seeds 3] [--jobs 2] [--rows docs/skill_accuracy.csv]
        [--out docs/skill_accuracy.md]
"""

from __future__ import annotations

import argparse
import logging
import time
from pathlib import Path

import numpy as np
import pandas as pd
from joblib import Parallel, delayed

import lfd
from lfd.align import DBA, DTAN, DTWGI, GMR, Euclidean, SoftDTW
from lfd.align.gmr import PAPER
from lfd.datasets import make_comanipulation
from lfd.datasets.synthetic import SYNTHETIC_PATHS
from lfd.metrics import dtw_score, hausdorff
from lfd.report.skill import FLOOR, render

N_POINTS = 150
BASE = {"noise": 1e-3, "n_demos": 6, "pause_fraction": 0.3}
CONDITIONS = (
    [{**BASE, "noise": noise} for noise in (0.0, 1e-3, 3e-3)]
    + [{**BASE, "n_demos": n} for n in (2, 20)]
    + [{**BASE, "pause_fraction": 0.0}]
)


def _scaled(points: np.ndarray) -> np.ndarray:
    return 0.1 * points / np.abs(points).max()


def _polyline(vertices: list[tuple[float, float]], n: int = 4001) -> np.ndarray:
    vertices = np.asarray(vertices, dtype=np.float64)
    s = np.concatenate([[0.0], np.cumsum(np.linalg.norm(np.diff(vertices, axis=0), axis=1))])
    grid = np.linspace(0.0, s[-1], n)
    return np.column_stack([np.interp(grid, s, vertices[:, k]) for k in range(2)])


def _families() -> dict[str, dict[str, str | np.ndarray]]:
    u = np.linspace(0.0, 1.0, 4001)
    turn = 2.0 * np.pi * u
    arc = np.column_stack([np.cos(np.pi * u), np.sin(np.pi * u)])
    return {
        "paths21": {name: name for name in SYNTHETIC_PATHS},
        "closed_loops": {
            "circle": _scaled(np.column_stack([np.cos(turn), np.sin(turn)])),
            "lemniscate": _scaled(np.column_stack([np.cos(turn), 0.5 * np.sin(2.0 * turn)])),
            "rounded_square": _scaled(np.column_stack([np.sign(np.cos(turn)) * np.abs(np.cos(turn)) ** 0.3,
                                                       np.sign(np.sin(turn)) * np.abs(np.sin(turn)) ** 0.3])),
        },
        "sharp_corners": {
            "square": _scaled(_polyline([(-1, 1), (-1, -1), (1, -1), (1, 1)])),
            "acute_zigzag": _scaled(_polyline([(-1.0 + 0.5 * k, 1.0 if k % 2 else -1.0) for k in range(5)])),
            "triangle": _scaled(_polyline([(-1, -0.8), (1, -0.8), (0, 1), (-1, -0.8)])),
        },
        "turn_back": {
            "line_back": _scaled(_polyline([(-1, -0.5), (1, 0.5), (-1, -0.5)])),
            "arc_back": _scaled(np.concatenate([arc, arc[::-1][1:]])),
            "l_back": _scaled(_polyline([(-1, 1), (-1, -1), (1, -1), (-1, -1), (-1, 1)])),
        },
    }


def _methods(delta: float) -> dict[str, tuple[str, object]]:
    """Label -> (input: "ss" or "raw", aligner); the labels are the pipelines' (``lfd`` config in brackets)."""
    return {
        "SS/EUC": ("ss", Euclidean(n_points=N_POINTS)),                             # align=euclidean
        "SS/DBA": ("ss", DBA(n_points=N_POINTS)),                                   # align=dba
        "SS/sDTW": ("ss", SoftDTW(gamma=delta**2, n_points=N_POINTS)),              # align=softdtw_skill
        "SS/DTW-GI": ("ss", DTWGI(n_points=N_POINTS)),                              # align=dtwgi
        "SS/GMR (paper)": ("ss", GMR(phase="arc_length", **PAPER)),                 # pipeline=ss_gmr's align
        "SS/GMR (K=15)": ("ss", GMR(phase="arc_length", n_components=15, keep_endpoints=False)),
        "SS/GMR (auto)": ("ss", GMR(phase="arc_length")),                           # align=gmr: BIC, endpoints
        "SS/DTAN (paper, 10 epochs)": ("ss", DTAN(n_points=N_POINTS, n_cells=6, epochs=10, loss="mse_input",
                                                  smoothness_prior=False, bernstein_prep=True)),
        "TIME/GMR (paper)": ("raw", GMR(phase="time", **PAPER)),                    # pipeline=time_gmr
        "TIME/EUC": ("raw", Euclidean(n_points=N_POINTS)),                          # resample=none align=euclidean
    }


def _densify(curve: np.ndarray, per_segment: int = 20) -> np.ndarray:
    """A polyline (n, d) with ``per_segment`` points on each segment: its points as a curve, for d_H."""
    w = np.linspace(0.0, 1.0, per_segment, endpoint=False)[None, :, None]
    inner = (curve[:-1, None] * (1.0 - w) + curve[1:, None] * w).reshape(-1, curve.shape[1])
    return np.concatenate([inner, curve[-1:]])


def _arc_resample(curve: np.ndarray, n: int) -> np.ndarray:
    s = np.concatenate([[0.0], np.cumsum(np.linalg.norm(np.diff(curve, axis=0), axis=1))])
    grid = np.linspace(0.0, s[-1], n) if s[-1] > 0 else np.zeros(n)
    return np.column_stack([np.interp(grid, s, column) for column in curve.T])


def _errors(barycenter: np.ndarray, truth: np.ndarray) -> dict[str, float]:
    even = _arc_resample(barycenter, N_POINTS)
    return {
        "truth_hausdorff": hausdorff(_densify(barycenter), truth),
        "truth_dtw": float(np.sqrt(dtw_score(even, _arc_resample(truth, N_POINTS)) / N_POINTS)),
        "start_error": float(np.linalg.norm(barycenter[0] - truth[0])),
        "goal_error": float(np.linalg.norm(barycenter[-1] - truth[-1])),
    }


def _floor(demos) -> np.ndarray:
    """The true path plus the demos' noise averaged over the demos, at N_POINTS true arc lengths (N_POINTS, d)."""
    truth, grid = demos.truth, np.linspace(0.0, 1.0, N_POINTS)
    s_truth = np.linspace(0.0, 1.0, len(truth))
    noise = []
    for demo, phase in zip(demos, demos.meta["phase"], strict=True):
        clean = np.column_stack([np.interp(phase, s_truth, column) for column in truth.T])
        nearest = np.clip(np.searchsorted(phase, grid), 0, len(phase) - 1)
        noise.append((demo.x - clean)[nearest])
    return np.column_stack([np.interp(grid, s_truth, column) for column in truth.T]) + np.mean(noise, axis=0)


def run_case(family: str, index: int, path_name: str, path, condition: dict, seed: int, delta: float) -> list[dict]:
    """Every method's errors on one set of demonstrations of ``path`` (rows)."""
    logging.getLogger("lfd").setLevel(logging.ERROR)
    demos = make_comanipulation(path=path, n_samples=300, n_truth=2000, seed=1000 * seed + 10 * index,
                                **condition)
    sampled = lfd.sample_set(demos, delta, include_end=True)
    base = {"family": family, "path": path_name, "seed": seed, **condition}
    rows = [{**base, "method": FLOOR, **_errors(_floor(demos), demos.truth), "seconds": 0.0}]
    for label, (source, aligner) in _methods(delta).items():
        start = time.process_time()
        barycenter = aligner.fit(sampled if source == "ss" else demos).barycenter
        rows.append({**base, "method": label, **_errors(barycenter, demos.truth),
                     "seconds": time.process_time() - start})
    return rows


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--seeds", type=int, default=3)
    parser.add_argument("--delta", type=float, default=0.002, help="SS step in metres")
    parser.add_argument("--jobs", type=int, default=2)
    parser.add_argument("--rows", type=Path, default=Path("docs/skill_accuracy.csv"))
    parser.add_argument("--out", type=Path, default=Path("docs/skill_accuracy.md"))
    args = parser.parse_args()
    cases = []
    for family, paths in _families().items():
        names = list(paths)
        for seed in range(args.seeds):
            chosen = names[seed % 3::3] if family == "paths21" else names[seed % len(names):][:1]
            cases += [(family, names.index(name), name, paths[name], condition, seed)
                      for name in chosen for condition in CONDITIONS]
    start = time.perf_counter()
    results = Parallel(n_jobs=args.jobs, verbose=5)(delayed(run_case)(*case, args.delta) for case in cases)
    wall = time.perf_counter() - start
    rows = pd.DataFrame([row for result in results for row in result])
    args.rows.parent.mkdir(parents=True, exist_ok=True)
    rows.to_csv(args.rows, index=False)
    command = f"python benchmarks/bench_skill_accuracy.py --seeds {args.seeds} --delta {args.delta} --jobs {args.jobs}"
    args.out.write_text(render(rows, command=command, wall_seconds=wall))
    print(f"{len(cases)} cases in {wall:.0f} s; rows: {args.rows}, table: {args.out}")


if __name__ == "__main__":
    main()
