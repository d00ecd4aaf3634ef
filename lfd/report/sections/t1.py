"""T1 of the paper (Table I): run time per trajectory of DTW, cDTW, FastDTW and spatial sampling, beside the paper's."""

from __future__ import annotations

from lfd.report.format import markdown_table, mean_std
from lfd.report.rows import setting
from lfd.report.tables import PAPER_T1

__all__ = ["SECTIONS"]


def _t1_paper(name: str) -> tuple[float, float] | None:
    """The paper's Table I entry for a timed method (its SS was Python: ``ss_python_<delta>`` and ``ss_<delta>``)."""
    return PAPER_T1.get(name.replace("ss_python_", "ss_"))


def _t1(part, saver, root) -> str:
    names = [column[len("seconds_"):] for column in part.columns
             if column.startswith("seconds_") and not column.endswith("_std")
             and column not in ("seconds_resample", "seconds_align", "seconds_metrics")]
    rows = []
    for name in names:
        quoted = _t1_paper(name)
        rows.append(
            [
                name,
                f"{part[f'seconds_{name}'].mean():.4g} ± {part[f'seconds_{name}_std'].mean():.2g}",  # std over demos
                f"{part[f'ratio_{name}'].mean():.4f}",
                f"{quoted[0]} ± {quoted[1]}" if quoted else "-",
                f"{quoted[0] / PAPER_T1['dtw'][0]:.4f}" if quoted else "-",
            ]
        )
    samples = mean_std(part["samples_mean"], 0) if "samples_mean" in part else "-"
    compiled = setting(part, "fastdtw_compiled", "?")
    fastdtw = {"1": "compiled (its C extension)", "0": "its pure-Python path (no C extension here)"}.get(compiled, "?")
    return (
        "Run time per trajectory, measured side by side in one process (each demo warped against the next one by "
        f"the DTW variants; mean samples per recording: {samples}; signals of {setting(part, 'signal_dims')} "
        "dimension(s), every method on the same ones). DTW and cDTW (Sakoe-Chiba band of "
        f"{setting(part, 'cdtw_band')} of the longer series) are dtaidistance's compiled C; FastDTW is {fastdtw}; "
        "`ss_<delta>` is lfd's compiled spatial sampling, `ss_python_<delta>` Algorithm 1 in plain Python (the form "
        "the paper timed). Absolute times belong to the machine; the ratios to full DTW are what compares.\n\n"
        + markdown_table(["method", "seconds ± std over demos (this machine)", "ratio to DTW", "paper [s]",
                          "paper ratio"], rows)
        + "\n"
    )


SECTIONS = {"t1": ("T1: run times (paper Table I)", _t1)}
