"""The paper's GMM fit: scikit-learn's ``BayesianGaussianMixture.fit`` against lfd's compiled EM, CPU time.

    python benchmarks/bench_gmr_fit.py [--repeats 3] [--out table.md]

The rows are the ones GMR fits in the reproduction (``GMR(**PAPER)``: 5 components, prior 0.01, max_iter 150):
DTW/GMR and TIME/GMR on AutoLab symbol 17 (6 recordings of about 10k samples, rows ``[phase, x, y, z]``) and
SS/GMR on LASA Angle after SS at delta 0.02 resampled to 1000 points in arc length (T2's input). Each fit is timed
``--repeats`` times in this process (CPU, ``time.process_time``, all threads), after one untimed call of lfd's fit
that loads its compiled kernels. scikit-learn's fit runs as GMR ran it before lfd's EM: BLAS limited to one thread,
KMeans' OpenMP threads left as they are. The table gives the median and, in brackets, the range; "max rel. diff"
is the largest relative difference of the fitted means and covariances (against the largest entry of each array).
"""

from __future__ import annotations

import argparse
import statistics
import time
import warnings

import numpy as np
from sklearn.exceptions import ConvergenceWarning
from sklearn.mixture import BayesianGaussianMixture
from threadpoolctl import threadpool_limits

from lfd.align._mixture import fit_mixture
from lfd.align.gmr import GMR, PAPER
from lfd.datasets import load_autolab, load_lasa
from lfd.pipeline import SpatialResample

#: The paper's mixture (lfd.align.gmr.PAPER) as both fits take it.
N_COMPONENTS = PAPER["n_components"]
SETTINGS = {key: PAPER[key] for key in ("weight_concentration_prior", "max_iter", "covariance_type", "init_params",
                                        "random_state")}


def workloads() -> list[tuple[str, np.ndarray]]:
    """(label, rows (n_rows, 1 + d)) of the three GMR pipelines, built as GMR builds them."""
    autolab = load_autolab(symbols=[17])[0]
    lasa = SpatialResample(delta=0.02, n_points=1000)(load_lasa(["Angle"])[0])
    cases = [("DTW/GMR, AutoLab 17", autolab, "dtw"), ("TIME/GMR, AutoLab 17", autolab, "time"),
             ("SS/GMR, LASA Angle at 1000 points", lasa, "arc_length")]
    out = []
    for label, demos, phase in cases:
        _, phases, positions, _ = GMR(**{**PAPER, "phase": phase})._phases(demos)
        out.append((label, np.concatenate([np.column_stack([p, x]) for p, x in zip(phases, positions, strict=True)])))
    return out


def _cpu(fit) -> tuple[float, object]:
    began = time.process_time()
    result = fit()
    return time.process_time() - began, result


def _sklearn(rows):
    with threadpool_limits(limits=1, user_api="blas"):
        return BayesianGaussianMixture(n_components=N_COMPONENTS, **SETTINGS).fit(rows)


def _lfd(rows):
    return fit_mixture(rows, N_COMPONENTS, bayesian=True, **SETTINGS)


def _spread(values: list[float]) -> str:
    return f"{statistics.median(values):.3f} [{min(values):.3f}, {max(values):.3f}]"


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeats", type=int, default=3)
    parser.add_argument("--out", help="also write the table to this file")
    arguments = parser.parse_args()
    warnings.simplefilter("ignore", ConvergenceWarning)
    lines = ["| workload | rows | EM iterations | scikit-learn CPU s | lfd CPU s | speed-up | max rel. diff |",
             "|---|---|---|---|---|---|---|"]
    for label, rows in workloads():
        _lfd(rows[:2000])  # loads the compiled kernels (cached on disk after set-up)
        theirs, ours, diff = [], [], 0.0
        for _ in range(arguments.repeats):
            seconds, oracle = _cpu(lambda rows=rows: _sklearn(rows))
            theirs.append(seconds)
            seconds, own = _cpu(lambda rows=rows: _lfd(rows))
            ours.append(seconds)
            assert own.n_iter_ == oracle.n_iter_ and own.converged_ == oracle.converged_
            for mine, reference in ((own.means_, oracle.means_), (own.covariances_, oracle.covariances_)):
                diff = max(diff, float(np.max(np.abs(mine - reference)) / np.max(np.abs(reference))))
        speedup = statistics.median(theirs) / statistics.median(ours)
        lines.append(f"| {label} | {len(rows)} x {rows.shape[1]} | {own.n_iter_} | {_spread(theirs)} | "
                     f"{_spread(ours)} | {speedup:.1f}x | {diff:.1e} |")
        print(lines[-1], flush=True)
    table = "\n".join(lines)
    print()
    print(table)
    if arguments.out:
        with open(arguments.out, "w") as handle:
            handle.write(table + "\n")


if __name__ == "__main__":
    main()
