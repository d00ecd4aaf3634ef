"""Markdown text of the report: tables, ``mean ± std`` cells, a verdict's line. The floor every section stands on.

Nothing here reads rows or imports the rest of :mod:`lfd.report`; the sections (:mod:`lfd.report.sections`), the
run status (:mod:`lfd.report.runs`) and the summaries (:mod:`lfd.report.tables`) all write their Markdown with it.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

__all__ = ["markdown_table", "mean_std", "verdict_line"]


def mean_std(values, digits: int = 3) -> str:
    """``"mean +- std"`` of the finite values (population std, as over groups), or ``"-"`` when there are none."""
    values = np.asarray(values, dtype=float)
    values = values[np.isfinite(values)]
    if values.size == 0:
        return "-"
    return f"{_fmt(values.mean(), digits)} ± {_fmt(values.std(), digits)}"


def _fmt(value: float, digits: int) -> str:
    if value != 0 and (abs(value) < 10 ** -(digits - 1) or abs(value) >= 1e5):
        return f"{value:.{digits - 1}e}"
    return f"{value:.{digits}f}"


def markdown_table(header: Sequence[str], rows: Sequence[Sequence[object]]) -> str:
    """A GitHub-flavoured Markdown table."""
    lines = ["| " + " | ".join(str(cell) for cell in header) + " |", "|" + "---|" * len(header)]
    lines += ["| " + " | ".join(str(cell) for cell in row) + " |" for row in rows]
    return "\n".join(lines)


def verdict_line(verdict) -> str:
    """One claim's verdict as a line: the claim, the verdict in bold, its numbers and the paper's sentence.

    Parameters
    ----------
    verdict : lfd.report.claims.Verdict
    """
    quote = f' The paper: "{verdict.quote}"' if verdict.quote else ""
    return f"{verdict.claim}: **{verdict.verdict}** ({verdict.numbers}).{quote}"
