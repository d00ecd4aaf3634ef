"""Mutation score of the test suite: plant a fixed set of small bugs, one at a time, and see which tests catch them.

Each mutant is a one-place source edit (``old`` -> ``new``, the text must occur exactly once) in a temporary copy of
the project; the tests that should catch it run against the copy (PYTHONPATH, this interpreter, ``pytest -x``) and
the mutant is *killed* when they fail. A scripted set rather than mutmut / cosmic-ray: those rewrite modules at
import or by AST, which numba's compiled kernels (``cache=True``, keyed on the source file) and the 8 s tslearn
compilation make slow and unreliable; here every mutant gets its own numba cache folder. Not run in CI (slow: about
1 minute per mutant on a loaded 2-core machine, less on a quiet one).

    python benchmarks/mutation_score.py                          # all mutants
    python benchmarks/mutation_score.py -k gmr                   # mutants whose id contains "gmr"
    python benchmarks/mutation_score.py --only atomic-write-in-place,f7b-dtw-lower-counts   # just these ids
    python benchmarks/mutation_score.py --list                   # the ids, and which are stale

A mutant whose text no longer occurs exactly once in its file (the code moved on) is reported *stale*, left out of
the score and listed at the end: update its text. Prints one line per mutant, then the score, the stale mutants and
the survivors with the reason each is harmless.
"""

from __future__ import annotations

import argparse
import os
import shutil
import subprocess
import sys
import tempfile
import time
from dataclasses import dataclass
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent


@dataclass(frozen=True)
class Mutant:
    id: str
    file: str
    old: str
    new: str
    tests: tuple[str, ...]
    harmless: str = ""  # why a survivor cannot matter (only filled for mutants expected to survive)


# per-mutant selections, the quickest killer first (pytest -x stops at the first failure)
O = "tests/test_oracles.py::"
SS = (f"{O}test_golden_counts_come_from_the_transcription_of_algorithm_1",
      f"{O}test_spatial_sampling_reaches_the_end_and_equals_the_transcription",
      f"{O}test_spatial_sampling_reaches_the_end_of_a_straight_path_with_pauses",
      "tests/test_spatial_sampling.py::test_autolab_symbol_17_at_one_millimetre",
      "tests/test_spatial_sampling.py::test_points_are_delta_apart")
DELTA = (f"{O}test_optimal_delta_against_a_scan_of_the_progression_and_of_the_bisection_interval",
         "tests/test_sampling_extras.py::test_optimal_delta_is_the_largest_admissible_step_on_the_progression")
GRID = (f"{O}test_common_grid_of_equal_length_unevenly_timed_demos_is_interpolated_in_time",
        f"{O}test_common_grid_on_arc_length_is_interpolated_along_the_path",
        "tests/test_sampling_extras.py::test_resample_time_is_uniform_in_time",
        "tests/test_align_methods.py::test_euclidean_equals_tslearn")
METRICS = (f"{O}test_hausdorff_is_symmetric_on_asymmetric_sets", f"{O}test_a_pair_with_one_constant_side_is_left_out",
           "tests/test_metrics.py::test_metrics_equal_direct_multisyncpy_calls",
           "tests/test_metrics.py::test_l2_is_the_sum_of_euclidean_norms",
           "tests/test_metrics.py::test_synchrony_averages_demos_against_the_barycenter",
           "tests/test_metrics.py::test_dtw_score_equals_tslearn_squared")
GMR = (f"{O}test_gmr_with_five_components_equals_the_conditioning_formula_on_sklearns_mixture",
       "tests/test_align_methods.py::test_regress_one_gaussian_is_the_conditional_gaussian")
DTWGI = (f"{O}test_dtw_gi_pairwise_recovers_a_large_rotation_started_from_the_identity",
         f"{O}test_dtwgi_barycenter_recovers_known_rotations_far_from_its_start",
         "tests/test_align_methods.py::test_dtw_gi_finds_a_mirror_only_when_allowed")
ALIGN = ("tests/test_align_methods.py::test_euclidean_equals_tslearn",)
CPAB = ("tests/test_dtan_cpab.py::test_transform_passes_gradcheck",
        "tests/test_dtan_cpab.py::test_gradcheck_where_points_cross_whole_cells",
        "tests/test_dtan_cpab.py::test_basis_spans_continuous_fields",
        "tests/test_dtan_cpab.py::test_warps_are_monotone_and_keep_the_end_points",
        "tests/test_dtan_flow_kernel.py")
EXPORT = ("tests/test_lerobot_frames.py",)
FRAMES = "test_every_frame_of_the_export_is_what_was_written"
RUNNER = ("tests/test_stage_failures.py::test_a_failing_stage_is_recorded_in_its_row_and_the_run_goes_on[align-1]",
          "tests/test_stage_failures.py")

POSE_SS = ("tests/test_pose_sampling.py::test_points_are_delta_apart_in_the_pose_distance",
           "tests/test_pose_sampling.py::test_one_geodesic_segment_gives_the_closed_form",
           "tests/test_pose_sampling.py::test_a_sample_within_the_tolerance_of_delta_is_emitted_as_recorded",
           "tests/test_pose_sampling.py")

SPATIAL, DELTA_PY, RESAMPLE = "lfd/sampling/spatial.py", "lfd/sampling/delta.py", "lfd/sampling/resample.py"
POSE_PY, SS_KERNEL = "lfd/sampling/pose.py", "lfd/sampling/_kernel.py"
GRID_PY, GEOMETRY, SYNCHRONY = "lfd/align/_grid.py", "lfd/metrics/geometry.py", "lfd/metrics/synchrony.py"
METRICS_KERNEL, SPECTRAL, MIXTURE = "lfd/metrics/_kernel.py", "lfd/metrics/_spectral.py", "lfd/align/_mixture.py"
DTW_PY, DTW_PATH = "lfd/metrics/dtw.py", ("tests/test_dtw_kernels.py",)
GMR_PY, DTWGI_PY, CPAB_PY = "lfd/align/gmr.py", "lfd/align/dtwgi.py", "lfd/align/dtan/cpab.py"
FLOW_PY = "lfd/align/dtan/_flow_kernel.py"
POOL_PY, RESAMPLE_PY = "lfd/align/dtan/_pool_kernel.py", "lfd/align/dtan/_resample_kernel.py"
DTAN_POOL, DTAN_RESAMPLE = ("tests/test_dtan_pool.py",), ("tests/test_dtan_resample_kernel.py",)
EXPORT_PY, RUNNER_PY = "lfd/lerobot/frames.py", "lfd/pipeline/runner.py"
PROGRESS_PY, TABLE = "lfd/_progress.py", ("tests/test_metrics_table.py",)
MARKDOWN_PY, PARALLEL_REPORT = "lfd/report/markdown.py", ("tests/test_report_parallel.py",)

MUTANTS = [
    # --- spatial sampling
    Mutant("ss-drops-last-point", SPATIAL,
           "    return SpatialSamples(out_ts[:count], out_x[:count], out_ts[capacity : capacity + count], delta)",
           "    count = count - 1 if count > 2 else count\n    return SpatialSamples(out_ts[:count], out_x[:count], out_ts[capacity : capacity + count], delta)",
           SS),
    Mutant("ss-backward-intersection", SS_KERNEL, "u = (a_dot_seg + math.sqrt(disc)) * inv_seg_sq",
           "u = (a_dot_seg - math.sqrt(disc)) * inv_seg_sq", SS),
    Mutant("ss-one-insertion-a-segment", SPATIAL,
           "            k += 1\n        if lower_sq <= dist_sq <= upper_sq:  # MATCH: the raw sample is the next output",
           "            k += 1\n            break\n        if lower_sq <= dist_sq <= upper_sq:  # MATCH: the raw sample is the next output",
           SS),
    Mutant("ss-time-not-interpolated", SPATIAL,
           "            out_x[k, 0], out_x[k, 1], out_x[k, 2] = c0, c1, c2\n            out_t[k] = t[j] + u * (t[j + 1] - t[j])",
           "            out_x[k, 0], out_x[k, 1], out_x[k, 2] = c0, c1, c2\n            out_t[k] = t[j]", SS),
    Mutant("ss-match-treated-as-deletion", SPATIAL,
           "        if lower_sq <= dist_sq <= upper_sq:  # MATCH: the raw sample is the next output",
           "        if lower_sq <= dist_sq < lower_sq:  # MATCH: the raw sample is the next output", SS),
    Mutant("ss-half-tolerance-band", SPATIAL,
           "    n_samples = x.shape[0]\n    j, k = max(j, 0), max(k, 1)  # provably in range: numba then compiles out the "
           "negative-index wrap-around\n    upper_sq, lower_sq, delta_sq = (delta + tolerance) ** 2, (delta - tolerance) ** 2",
           "    n_samples = x.shape[0]\n    j, k = max(j, 0), max(k, 1)  # provably in range: numba then compiles out the "
           "negative-index wrap-around\n    upper_sq, lower_sq, delta_sq = (delta + tolerance) ** 2, (delta - 0.5 * tolerance) ** 2",
           SS),  # moves points by < gamma
    # the n-D form (any dimension but 3): the same bug in it, caught by comparing it with the 3-D form
    Mutant("ss-nd-time-not-interpolated", SPATIAL,
           "            out_t[k] = t[j] + u * (t[j + 1] - t[j])\n            out_s[k] = k * delta\n            k += 1\n"
           "        if lower_sq <= dist_sq <= upper_sq:  # MATCH\n",
           "            out_t[k] = t[j]\n            out_s[k] = k * delta\n            k += 1\n"
           "        if lower_sq <= dist_sq <= upper_sq:  # MATCH\n",
           ("tests/test_spatial_sampling.py::test_a_constant_extra_coordinate_changes_nothing",)),
    # --- optimal delta
    # --- pose spatial sampling: the arcsine-free deletion test must prove what the exact test finds
    Mutant("pose-deletion-bound-without-the-slope", POSE_PY, "weight = 4.0 * lam * largest / math.sin(largest)",
           "weight = 4.0 * lam", POSE_SS),
    Mutant("pose-deletion-bound-without-slack", POSE_PY, "bound_sq = weight * weight, lower_sq * (1.0 - 1e-12)",
           "bound_sq = weight * weight, upper_sq", POSE_SS),
    Mutant("delta-never-refines", DELTA_PY, "    for _ in range(max_bisections):", "    for _ in range(0):", DELTA),
    Mutant("delta-progression-by-4", DELTA_PY, "candidate = good * 2.0", "candidate = good * 4.0", DELTA),
    Mutant("delta-bisection-keeps-bad-side", DELTA_PY, "            good, good_error = middle, value\n        else:\n            bad = middle",
           "            bad = middle\n        else:\n            good, good_error = middle, value", DELTA),
    # --- resampling and the common grid
    Mutant("resample-time-from-zero", RESAMPLE, "grid = np.linspace(demo.t[0], demo.t[-1], n_points)",
           "grid = np.linspace(0.0, demo.duration, n_points)", GRID),
    Mutant("grid-equal-length-is-uniform", GRID_PY, "    if _all_uniform(demos, n_points, parameter):",
           "    if all(length == n_points for length in demos.lengths):", GRID),
    Mutant("grid-parameter-not-offset", GRID_PY, "return (values - values[0]) / span", "return values / span",
           (GMR[0], *GRID)),
    Mutant("warp-onto-sums", GRID_PY, "return sums / counts[:, None]", "return sums / counts.max()",
           ("tests/test_align_methods.py::test_dtw_aligned_demos_follow_their_paths",)),
    # --- metrics
    Mutant("hausdorff-one-direction", GEOMETRY,
           "return math.sqrt(max(_directed_hausdorff_squared(a, b), _directed_hausdorff_squared(b, a)))",
           "return math.sqrt(_directed_hausdorff_squared(a, b))", METRICS),
    Mutant("hausdorff-scan-stops-at-the-end-of-b", METRICS_KERNEL, "            if j >= n_b:\n                j -= n_b",
           "            if j >= n_b:\n                break", (f"{O}test_hausdorff_is_scipys_number_to_the_bit",)),
    Mutant("dtw-no-diagonal-step", METRICS_KERNEL, "best = up[q] if up[q] < diag[q] else diag[q]",
           "best = up[q]", METRICS),
    Mutant("dtw-score-no-step-in-b", METRICS_KERNEL, "best = left[q] if left[q] < best else best",
           "best = best", METRICS),
    Mutant("dtw-score-diagonal-start-not-cleared", METRICS_KERNEL, "        current[lo] = np.inf", "        pass",
           METRICS),
    Mutant("dtw-long-diagonal-third-axis-against-the-second", METRICS_KERNEL,
           "a_2[q] - b_2[q]", "a_2[q] - b_1[q]", (*METRICS, *DTW_PATH)),
    Mutant("dtw-score-reads-b-one-sample-late", METRICS_KERNEL, "    first = n_b - 1 - d + lo",
           "    first = max(n_b - 2 - d + lo, 0)", METRICS),
    Mutant("dtw-path-diagonal-start-not-cleared", DTW_PY, "        current[lo] = np.inf", "        pass", DTW_PATH),
    Mutant("dtw-path-tie-prefers-the-step-in-a", DTW_PY, "up_wins = up[q] < diag[q]", "up_wins = up[q] <= diag[q]",
           DTW_PATH),
    Mutant("parallel-report-keeps-figures-named-alike", MARKDOWN_PY,
           "        if len(set(names)) < len(names):", "        if False:",
           PARALLEL_REPORT),
    Mutant("parallel-report-sections-out-of-order", MARKDOWN_PY,
           "zip(self.experiments, done, strict=True)}", "zip(self.experiments, done[::-1], strict=True)}",
           PARALLEL_REPORT),
    Mutant("synchrony-mask-one-side", SYNCHRONY, "(np.ptp(x, axis=2) > 0.0) & (np.ptp(y, axis=2) > 0.0)",
           "(np.ptp(x, axis=2) > 0.0)", METRICS),
    Mutant("l2-squared", SYNCHRONY, "return float(np.linalg.norm(a - b, axis=1).sum())",
           "return float((np.linalg.norm(a - b, axis=1) ** 2).sum())", METRICS),
    Mutant("entropy-log2", SYNCHRONY, "p * np.log(p)", "p * np.log2(p)", METRICS),
    Mutant("sncsd-segment-length", SYNCHRONY, "nperseg = n // 4 if", "nperseg = n // 8 if", METRICS),
    Mutant("synchrony-max-over-demos", SYNCHRONY, "float(np.nanmean(values))", "float(np.nanmax(values))", METRICS),
    # --- aligners
    Mutant("gmr-no-weights", GMR_PY, "log_h = np.log(weights)[None, :] - 0.5", "log_h = 0.0 * np.log(weights)[None, :] - 0.5",
           GMR),
    Mutant("gmr-unnormalized-responsibilities", GMR_PY, "h = np.exp(log_h - logsumexp(log_h, axis=1, keepdims=True))",
           "h = np.exp(log_h)", GMR),
    Mutant("gmr-slope-sign", GMR_PY, "m = means[None, :, 1:] + offset[:, :, None]",
           "m = means[None, :, 1:] - offset[:, :, None]", GMR),
    Mutant("gmr-conditional-covariance-sign", GMR_PY, "c = covariances[:, 1:, 1:] - np.einsum",
           "c = covariances[:, 1:, 1:] + np.einsum", GMR),
    Mutant("dtwgi-no-procrustes-step", DTWGI_PY,
           "        rotation, offset = procrustes(x[path[:, 0]], y[path[:, 1]], reflections)\n        previous = path",
           "        previous = path", DTWGI),
    Mutant("dtwgi-reflections-always", DTWGI_PY, "if not reflections and np.linalg.det(u @ vt) < 0:", "if False:",
           DTWGI),
    Mutant("dtwgi-barycenter-of-unmapped-demos", DTWGI_PY, "mapped = match.apply(x)[match.path[:, 1]]",
           "mapped = x[match.path[:, 1]]", DTWGI),
    Mutant("euclidean-midrange", "lfd/align/euclidean.py", "barycenter=series.mean(axis=0)",
           "barycenter=0.5 * (series.min(axis=0) + series.max(axis=0))", ALIGN),
    # --- the paper's GMM fit, compiled (lfd/align/_mixture.py), against scikit-learn's fitted mixture
    Mutant("bgmm-stick-breaking-shifted", MIXTURE,
           "np.hstack((0, np.cumsum(digamma(b) - digamma_sum)[:-1]))",
           "np.hstack((0, np.cumsum(digamma(b) - digamma_sum)[1:]))", ("tests/test_mixture_parity.py",)),
    Mutant("bgmm-means-without-their-prior", MIXTURE,
           "(self.mean_precision_prior * self.mean_prior + counts[:, np.newaxis] * xk)",
           "(counts[:, np.newaxis] * xk)", ("tests/test_mixture_parity.py",)),
    # --- synchrony's spectra on NumPy's FFT (lfd/metrics/_spectral.py), against scipy.signal
    Mutant("hilbert-positive-half-not-doubled", SPECTRAL, "spectrum[..., 1:positive] = half[..., 1:positive] * 2.0",
           "spectrum[..., 1:positive] = half[..., 1:positive] * 1.0", ("tests/test_spectral.py",)),
    Mutant("csd-segments-not-detrended", SPECTRAL, "segment = segment - np.mean(segment, -1, keepdims=True)",
           "segment = segment", ("tests/test_spectral.py",)),
    # --- CPAB
    Mutant("cpab-offset-gradient-sign", CPAB_PY, "d_offset = rest * _expm1_ratio(z)", "d_offset = -rest * _expm1_ratio(z)",
           CPAB),
    Mutant("cpab-crossing-gradient-sign", CPAB_PY, "return origin * ib + (gap / v) ** 2 * ratio, ib",
           "return origin * ib - (gap / v) ** 2 * ratio, ib", CPAB),
    # the same two gradient terms in the compiled CPU flow (lfd/align/dtan/_flow_kernel.py)
    Mutant("flow-offset-gradient-sign", FLOW_PY, "d_offset = r * _expm1_ratio(z)", "d_offset = -r * _expm1_ratio(z)",
           CPAB),
    Mutant("flow-crossing-gradient-sign", FLOW_PY, "return origin * ib + step * step * ratio, ib",
           "return origin * ib - step * step * ratio, ib", CPAB),
    # the compiled CPU pooling + ReLU and resampling of the DTAN net (lfd/align/dtan/_pool_kernel.py,
    # _resample_kernel.py), against torch's own operations
    Mutant("pool-tie-takes-last-maximum", POOL_PY, "take = (value > top) | (value != value)",
           "take = (value >= top) | (value != value)", DTAN_POOL),
    Mutant("pool-gradient-through-clamped-zero", POOL_PY, "if out[i, j, k] > 0.0 or math.isnan(out[i, j, k]):",
           "if out[i, j, k] >= 0.0 or math.isnan(out[i, j, k]):", DTAN_POOL),
    Mutant("resample-gradient-kept-outside-the-clamp", RESAMPLE_PY,
           "grad[w, p] = weight_grad[w, p] * (n_samples - 1) if inside else 0.0",
           "grad[w, p] = weight_grad[w, p] * (n_samples - 1)", DTAN_RESAMPLE),
    Mutant("cpab-zero-boundary-at-one-wrong", CPAB_PY, "last[-2:] = (1.0, 1.0)", "last[-2:] = (0.0, 1.0)", CPAB),
    # --- LeRobot export
    Mutant("export-last-action-previous", EXPORT_PY, "np.concatenate([state[1:], state[-1:]])",
           "np.concatenate([state[1:], state[-2:-1]])", (f"{EXPORT[0]}::{FRAMES}[position]",)),
    Mutant("export-velocity-second-order-ends", EXPORT_PY, "np.gradient(\n        state, demo.t, axis=0)",
           "np.gradient(\n        state, demo.t, axis=0, edge_order=2)", (f"{EXPORT[0]}::{FRAMES}[velocity]",)),
    Mutant("export-drops-last-frame", EXPORT_PY, "                for i in range(demo.n_samples):",
           "                for i in range(demo.n_samples - 1):", (f"{EXPORT[0]}::{FRAMES}[position]",)),
    # --- runner
    Mutant("runner-narrow-except", RUNNER_PY, "        except Exception as error:  # noqa: BLE001",
           "        except (ValueError, KeyError) as error:  # noqa: BLE001", RUNNER),
    Mutant("runner-error-not-recorded", RUNNER_PY, 'row["error"] = f"{type(error).__name__}: {error}"',
           'row["error"] = ""', RUNNER),
    # the run's tables without pandas (csv_text, against pandas' own to_csv) and the thread-locked progress bars
    Mutant("table-integers-written-as-floats", RUNNER_PY, "        return [str(int(value)) for value in values]",
           "        return [str(float(value)) for value in values]", TABLE),
    Mutant("table-nan-written-as-text", RUNNER_PY, 'return "gap" if value != value else "float"', 'return "float"',
           TABLE),
    Mutant("table-booleans-among-numbers-as-numbers", RUNNER_PY,
           'if present <= {"int", "float", "gap"} and present != {"gap"}:',
           'if present <= {"int", "float", "gap", "bool"} and present != {"gap"}:', TABLE),
    Mutant("progress-bar-with-tqdms-own-lock", PROGRESS_PY,
           'return type("Progress", (tqdm,), {"_lock": threading.RLock()})', "return tqdm",
           ("tests/test_cold_start.py::test_the_bars_of_a_run_and_of_dtan_create_no_multiprocessing_lock",)),
    Mutant("terminal-line-printed-after-another-bar", PROGRESS_PY, 'return "\\r\\033[K" if terminal else ""',
           'return ""', ("tests/test_terminal_lines.py",)),
    Mutant("stream-entries-built-once-for-all", "lfd/online/stream.py", "    if name not in _ENTRIES:\n",
           "    if not _ENTRIES:\n", ("tests/test_online_stream.py",)),
]


# --- held-out kinds (issues 25 and 27): each killed by its tests/test_heldout_<area>.py; written against regions
# the other edits of that round did not rewrite, so that their text keeps matching
H = "tests/test_heldout_"
H_RUNNER, H_REPORT, H_SAMPLING = f"{H}runner.py::", f"{H}report.py::", f"{H}sampling.py::"
H_METRICS, H_MATH, H_ROSBAG, H_EXPORT = f"{H}metrics.py::", f"{H}math.py::", f"{H}rosbag.py::", f"{H}export.py::"
RUNS_PY, CLAIMS_PY, TABLES_PY = "lfd/report/runs.py", "lfd/report/claims.py", "lfd/report/tables.py"
ROSBAG_PY, ORIENTATION_PY, RETIME_PY = "lfd/datasets/rosbag.py", "lfd/metrics/orientation.py", "lfd/retime.py"
RESAMPLE_STAGE_PY = "lfd/pipeline/resample.py"
SAFE_WRITE_PY, SAFE = "lfd/lerobot/safe_write.py", "tests/test_lerobot_safe_export.py::"

HELD_OUT = [
    # issue 25: atomic writes, resume's "done", completeness, a claim's direction, the environment state, pose end
    Mutant("atomic-write-in-place", RUNNER_PY, '    temporary = path.with_name(f".{path.name}.{os.getpid()}.tmp")',
           "    temporary = path",
           (f"{H_RUNNER}test_a_write_that_raises_after_it_started_leaves_the_old_file",
            f"{H_RUNNER}test_a_writer_killed_at_random_moments_leaves_one_payload_whole")),
    Mutant("atomic-write-leaves-its-temporary", RUNNER_PY, "            temporary.unlink()", "            pass",
           (f"{H_RUNNER}test_a_write_that_raises_after_it_started_leaves_the_old_file",)),
    Mutant("export-interrupt-leaves-its-partial-folder", SAFE_WRITE_PY,
           "            _recover_partials(target, stale=False)\n            raise", "            raise",
           (f"{SAFE}test_an_interrupt_just_after_the_partial_folder_is_made_leaves_nothing",
            f"{SAFE}test_an_interrupt_between_the_two_renames_puts_the_previous_dataset_back")),
    Mutant("export-recovery-drops-the-dataset-moved-aside", SAFE_WRITE_PY,
           'if not os.path.lexists(target) and (previous / "meta" / "info.json").is_file():', "if False:",
           (f"{SAFE}test_kill_between_the_two_renames_puts_the_previous_dataset_back",
            f"{SAFE}test_an_interrupt_between_the_two_renames_puts_the_previous_dataset_back")),
    Mutant("resume-done-on-row-file-alone", RUNNER_PY,
           "            if not all(path.is_file() for path in paths.values()):",
           '            if not paths[f"groups/{file}.json"].is_file():',
           (f"{H_RUNNER}test_a_deleted_group_file_makes_resume_run_that_group_again",)),
    Mutant("resume-trusts-edited-group-files", RUNNER_PY,
           "                changed = [name for name in digest if recorded.get(name) != digest[name]]",
           "                changed = []",
           (f"{H_RUNNER}test_a_group_row_edited_after_the_run_is_run_again_or_named",
            f"{H_RUNNER}test_a_truncated_group_file_is_run_again_or_named")),
    Mutant("run-json-failed-not-recorded", RUNNER_PY,
           '            failed=[row["group"] for row in rows if row.get("error")],', "            failed=[],",
           (f"{H_RUNNER}test_an_interrupted_run_records_running_with_the_groups_done_and_a_failed_one",)),
    Mutant("report-refused-counted-complete", RUNS_PY,
           'return not self.problems and all(run.state in ("complete", "unrecorded") for run in self.runs)',
           'return not self.problems and all(run.state in ("complete", "unrecorded", "refused") for run in self.runs)',
           (f"{H_REPORT}test_a_refused_job_beside_complete_ones_is_not_reported_complete",
            f"{H_REPORT}test_every_state_of_run_json_reads_as_its_report_state")),
    Mutant("report-refused-read-as-complete", RUNS_PY, 'kind = {"complete": "complete", "refused": "refused"}',
           'kind = {"complete": "complete", "refused": "complete"}',
           (f"{H_REPORT}test_a_refused_job_beside_complete_ones_is_not_reported_complete",)),
    Mutant("f7b-dtw-lower-counts", CLAIMS_PY, "holds = after < before if lower else after > before",
           "holds = after < before if lower else after != before",
           (f"{H_REPORT}test_f7b_d_dtw_direction_on_both_sides",)),
    Mutant("t2-sncsd-lower-is-better", TABLES_PY, 'T2_BETTER = {"rho": 1, "entropy": -1, "sncsd": 1, "l2": -1}',
           'T2_BETTER = {"rho": 1, "entropy": -1, "sncsd": -1, "l2": -1}',
           (f"{H_REPORT}test_t2_cell_on_both_sides_of_each_metric",)),
    Mutant("environment-state-time-uses-arc-length", EXPORT_PY,
           'progress = demo.s if environment_state == "arc_length" else demo.t',
           "progress = demo.s if demo.s is not None else demo.t",
           (f"{H_EXPORT}test_environment_state_holds_the_phase_of_its_mode_and_the_distance_to_the_goal",)),
    Mutant("pose-end-keeps-the-recorded-sign", POSE_PY,
           "end_q = q[-1] * (1.0 if q[-1] @ out_q[-1] >= 0.0 else -1.0)", "end_q = q[-1]",
           (f"{H_SAMPLING}test_pose_end_point_keeps_the_hemisphere_of_the_outputs",)),
    # issue 27: options no test turned on, bad time on a deleted sample, quaternion conventions, mathematics
    Mutant("ss-batch-drops-the-end-point", SPATIAL, "        elif count < 2 or include_end:",
           "        elif count < 2:",
           (f"{H_SAMPLING}test_include_end_appends_the_last_sample_in_the_single_the_batch_and_the_set_paths",)),
    Mutant("stage-ss-drops-include-end", RESAMPLE_STAGE_PY,
           "out = sample_set(demos, self.delta, tolerance, self.include_end, lam=self.lam)",
           "out = sample_set(demos, self.delta, tolerance, lam=self.lam)",
           (f"{H_SAMPLING}test_the_pipeline_stages_pass_include_end_on",)),
    Mutant("stage-optimal-drops-include-end", RESAMPLE_STAGE_PY,
           "[sample_demo(demo, result.delta, include_end=self.include_end) for demo",
           "[sample_demo(demo, result.delta) for demo",
           (f"{H_SAMPLING}test_the_pipeline_stages_pass_include_end_on",)),
    Mutant("pose-batch-ignores-include-end", POSE_PY,
           "results.append(_finish(t, x, q, out, count, delta, tolerance, lam, include_end, labels[i], has_positions))",
           "results.append(_finish(t, x, q, out, count, delta, tolerance, lam, False, labels[i], has_positions))",
           (f"{H_SAMPLING}test_pose_end_point_keeps_the_hemisphere_of_the_outputs",
            f"{H_SAMPLING}test_pose_end_point_with_positions_in_the_set_path")),
    Mutant("metrics-1d-read-as-one-point", METRICS_KERNEL, "        values = values[:, None]",
           "        values = values[None, :]",
           (f"{H_METRICS}test_hausdorff_of_1d_series_is_that_of_their_n_by_1_forms",
            f"{H_METRICS}test_dtw_score_of_1d_series_is_that_of_their_n_by_1_forms")),
    Mutant("rosbag-one-unstamped-bag-switches-all", ROSBAG_PY,
           '        clock, header = samples.clock, samples.source == "header"',
           '        clock, header = samples.clock if len(sources_used) == 1 else samples.received, '
           'samples.source == "header"',
           (f"{H_ROSBAG}test_a_folder_where_only_some_bags_are_stamped_keeps_each_bags_own_clock",)),
    Mutant("rosbag-warning-names-the-first-bag", ROSBAG_PY,
           "samples = _choose_clock(_read_poses(reader, topic, kind), stamps, f\"rosbag {bag}, topic '{topic}'\")",
           "samples = _choose_clock(_read_poses(reader, topic, kind), stamps, f\"rosbag {bags[0]}, topic '{topic}'\")",
           (f"{H_ROSBAG}test_a_folder_where_only_some_bags_are_stamped_keeps_each_bags_own_clock",)),
    Mutant("ss-3d-deleted-sample-time-unchecked", SPATIAL,
           "            if not ((a * a + b * b + c * c < lower_sq) & (t[j + 1] >= t[j])):",
           "            if not (a * a + b * b + c * c < lower_sq):",
           (f"{H_SAMPLING}test_a_decreasing_time_on_a_deleted_sample_is_refused_naming_it",)),
    Mutant("ss-nd-deleted-sample-time-unchecked", SPATIAL,
           "        while j < n_samples - 1 and (_distance_sq(x, j + 1, current) < lower_sq) & (t[j + 1] >= t[j]):",
           "        while j < n_samples - 1 and (_distance_sq(x, j + 1, current) < lower_sq):",
           (f"{H_SAMPLING}test_a_decreasing_time_on_a_deleted_sample_is_refused_naming_it",)),
    Mutant("pose-deleted-sample-time-unchecked", POSE_PY,
           "        if not (_sample_ok(t, x, q, j + 1) and t[j + 1] >= t[j]):",
           "        if not _sample_ok(t, x, q, j + 1):",
           (f"{H_SAMPLING}test_a_decreasing_time_on_a_deleted_pose_sample_is_refused_naming_it",)),
    Mutant("pose-first-sign-in-xyzw-order", POSE_PY, "    for m in (3, 0, 1, 2):", "    for m in (0, 1, 2, 3):",
           (f"{H_SAMPLING}test_first_output_has_its_first_nonzero_of_w_x_y_z_positive",)),
    Mutant("worst-angle-signed-dot", ORIENTATION_PY,
           'nearest = np.abs(np.einsum("ij,kj->ik", q[[int(np.argmax(to_truth))]], truth_q))',
           'nearest = np.einsum("ij,kj->ik", q[[int(np.argmax(to_truth))]], truth_q)',
           (f"{H_METRICS}test_worst_angle_location_with_the_truth_on_the_other_sign",)),
    Mutant("gmr-covariance-within-components-only", GMR_PY,
           'return mean, second - np.einsum("ni,nj->nij", mean, mean)',
           'return mean, np.einsum("nk,kij->nij", h, c)',
           (f"{H_MATH}test_regress_covariance_is_the_law_of_total_covariance_over_three_components",
            f"{H_MATH}test_gmr_fit_reports_the_covariance_of_its_own_mixture")),
    Mutant("dtan-prior-in-a-then-b-order", CPAB_PY, "covariance = basis.T @ np.kron(cells, np.eye(2)) @ basis",
           "covariance = basis.T @ np.kron(np.eye(2), cells) @ basis",
           (f"{H_MATH}test_dtan_prior_is_its_written_formula_in_the_a_b_order",)),
    Mutant("dtwgi-procrustes-flips-the-first-axis", DTWGI_PY, "        u[:, -1] = -u[:, -1]",
           "        u[:, 0] = -u[:, 0]",
           (f"{H_MATH}test_procrustes_on_mirrored_2d_data_without_reflections_is_the_best_rotation",
            f"{H_MATH}test_procrustes_on_mirrored_3d_data_without_reflections_is_kabsch")),
    Mutant("retime-demonstrated-speed-unstretched", RETIME_PY, "s_dot = law.derivative()(inside) / stretch",
           "s_dot = law.derivative()(inside)",
           (f"{H_MATH}test_demonstrated_law_at_a_low_rate_has_s_dot_the_derivative_of_s",)),
    Mutant("rosbag-pause-split-starts-one-late", ROSBAG_PY, "            start_sample, start_step = go, pause[1]",
           "            start_sample, start_step = go + 1, pause[1]",
           (f"{H_ROSBAG}test_the_stretch_after_a_pause_starts_at_the_last_sample_within_pause_distance_of_the_rest",)),
]
MUTANTS += HELD_OUT
assert len({mutant.id for mutant in MUTANTS}) == len(MUTANTS), "two mutants share an id"


def _copy_project(target: Path) -> None:
    ignore = shutil.ignore_patterns("__pycache__", "*.pyc", ".pytest_cache", ".hypothesis")
    for name in ("lfd", "tests", "conf"):
        shutil.copytree(ROOT / name, target / name, ignore=ignore)
    for name in ("pyproject.toml", "README.md"):
        shutil.copy2(ROOT / name, target / name)


def _pytest(copy: Path, tests: tuple[str, ...], cache: Path, timeout: float) -> tuple[bool, str]:
    """Run ``tests`` against the copy; (passed, last line of output)."""
    env = {**os.environ, "PYTHONPATH": str(copy), "HF_HUB_OFFLINE": "1", "MPLBACKEND": "Agg",
           "NUMBA_CACHE_DIR": str(cache), "PYTHONDONTWRITEBYTECODE": "1"}
    command = [sys.executable, "-m", "pytest", "-q", "-x", "-p", "no:cacheprovider", "-W", "ignore", *tests]
    try:
        done = subprocess.run(command, cwd=copy, env=env, capture_output=True, text=True, timeout=timeout)
    except subprocess.TimeoutExpired:
        return False, f"timed out after {timeout:.0f} s"
    lines = [line for line in done.stdout.splitlines() if line.strip()]
    return done.returncode == 0, lines[-1] if lines else done.stderr.strip()[-200:]


def _stale(copy: Path, mutant: Mutant) -> str:
    """Why ``mutant`` no longer applies to the copy (its text must occur exactly once), or ``""``."""
    file = copy / mutant.file
    if not file.is_file():
        return f"{mutant.file} does not exist"
    count = file.read_text().count(mutant.old)
    return "" if count == 1 else f"its text occurs {count} times in {mutant.file}"


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("-k", default="", help="only mutants whose id contains this")
    parser.add_argument("--only", default="", help="comma-separated mutant ids: only these")
    parser.add_argument("--list", action="store_true", help="print the mutant ids (stale ones marked) and exit")
    parser.add_argument("--timeout", type=float, default=300.0, help="seconds per mutant (a timeout counts as killed)")
    parser.add_argument("--no-baseline", action="store_true", help="skip the check that the tests pass unmutated")
    args = parser.parse_args(argv)
    mutants = [mutant for mutant in MUTANTS if args.k in mutant.id]
    if args.only:
        wanted = [name.strip() for name in args.only.split(",") if name.strip()]
        unknown = sorted(set(wanted) - {mutant.id for mutant in MUTANTS})
        if unknown:
            raise SystemExit(f"unknown mutant id(s): {', '.join(unknown)} (see --list)")
        mutants = [mutant for mutant in mutants if mutant.id in wanted]
    if args.list:
        for mutant in mutants:
            why = _stale(ROOT, mutant)
            print(f"{mutant.id:42s} {mutant.file}" + (f"  STALE: {why}" if why else ""))
        return 0
    start = time.perf_counter()
    with tempfile.TemporaryDirectory(prefix="lfd-mutants-") as folder:
        copy = Path(folder) / "project"
        _copy_project(copy)
        stale = {mutant.id: why for mutant in mutants if (why := _stale(copy, mutant))}
        for mutant in mutants:  # a stale mutant (the code moved on) is neither killed nor survived: it is reported
            if mutant.id in stale:
                print(f"{'stale':8s} {mutant.id:38s} {stale[mutant.id]}; update it", flush=True)
        mutants = [mutant for mutant in mutants if mutant.id not in stale]
        if mutants and not args.no_baseline:
            tests = tuple(dict.fromkeys(test for mutant in mutants for test in mutant.tests))
            passed, last = _pytest(copy, tests, Path(folder) / "cache-baseline", 3 * args.timeout)
            print(f"baseline (unmutated copy): {'pass' if passed else 'FAIL'}: {last}", flush=True)
            if not passed:
                return 1
        survivors = []
        for number, mutant in enumerate(mutants):
            path = copy / mutant.file
            original = path.read_text()
            path.write_text(original.replace(mutant.old, mutant.new))
            began = time.perf_counter()
            try:
                passed, last = _pytest(copy, mutant.tests, Path(folder) / f"cache-{number}", args.timeout)
            finally:
                path.write_text(original)
            verdict = "SURVIVED" if passed else "killed"
            print(f"{verdict:8s} {mutant.id:38s} {time.perf_counter() - began:5.0f} s  {last}", flush=True)
            if passed:
                survivors.append(mutant)
    killed = len(mutants) - len(survivors)
    score = f"{100 * killed / len(mutants):.1f} %" if mutants else "n/a"
    print(f"\nmutation score: {killed}/{len(mutants)} killed = {score} "
          f"({(time.perf_counter() - start) / 60:.1f} min)" + (f"; {len(stale)} stale, not scored" if stale else ""))
    for name, why in stale.items():
        print(f"  stale {name}: {why}")
    for mutant in survivors:
        print(f"  survivor {mutant.id} ({mutant.file}): {mutant.harmless or 'NOT EXPLAINED: a missing test'}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
