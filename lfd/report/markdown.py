"""The Markdown report of a run or multirun folder: the paper's tables rebuilt beside its numbers, and the figures.

``write_report(path)`` reads every ``metrics.csv`` under ``path`` and writes ``report.md`` and ``figures/`` (into
``path`` unless ``out`` says elsewhere). A report holding any of the paper's experiments opens with the fidelity
summary (each claim's verdict, from :mod:`lfd.report.claims`; how many table cells fall within tolerance of the
paper, each miss named), writes ``t2_paper_comparison.csv`` and ``t3_paper_comparison.csv`` beside itself, and ends
with the deviations from the paper that remain (:mod:`lfd.report.paper`). Each experiment found (the ``experiment``
column: t1, t2, t3, ...) gets its section (:mod:`lfd.report.sections`); rows of runs without an experiment get a
generic summary (:mod:`lfd.report.generic`). Failed groups are listed with their errors. This module decides
nothing and holds no section: it puts them in order.
"""

from __future__ import annotations

import os
import re
from pathlib import Path

from lfd.report import generic, paper
from lfd.report.format import markdown_table
from lfd.report.rows import expected_groups
from lfd.report.runs import read_runs, status_section
from lfd.report.sections import SECTIONS
from lfd.report.tables import demo_values

__all__ = ["write_report"]


class _Figures:
    """Saves figures under ``out/figures`` and hands back their Markdown links."""

    def __init__(self, out: Path) -> None:
        self.folder = out / "figures"
        self.folder.mkdir(parents=True, exist_ok=True)
        self.saved: set[str] = set()

    def save(self, figure, name: str, caption: str) -> str:
        from lfd.figures import png

        name = base = re.sub(r"[^A-Za-z0-9_.-]+", "_", name)
        copy = 1
        while name in self.saved:  # two figures of one name in a report: neither overwrites the other
            copy += 1
            name = f"{base}_{copy}"
        self.saved.add(name)
        (self.folder / f"{name}.png").write_bytes(png(figure, dpi=150))
        return f"![{caption}](figures/{name}.png)\n\n*{caption}*\n"


def write_report(
    path: str | Path, out: str | Path | None = None, title: str = "lfd report", preamble: str = "",
    filename: str = "report.md",
) -> Path:
    """Write ``report.md`` and ``figures/`` for the runs under ``path``.

    Parameters
    ----------
    path : str or Path
        A run folder (holding ``metrics.csv``) or a multirun folder (searched recursively).
    out : str or Path, optional
        Folder for ``report.md`` and ``figures/``; ``path`` when omitted.
    title : str
        The report's heading.
    preamble : str
        Markdown put under the heading (e.g. how the runs were made and how long they took).
    filename : str
        Name of the Markdown file in ``out``.

    Returns
    -------
    Path
        The report file.
    """
    root = Path(path)
    table = read_runs(root)
    status = table.attrs["completeness"]
    out = Path(out) if out is not None else root
    out.mkdir(parents=True, exist_ok=True)
    saver = _Figures(out)
    failed = table[table["error"] != ""]
    values = demo_values(table)
    of_paper = bool(set(table["experiment"].dropna().astype(str)) & set(paper.PAPER_EXPERIMENTS))
    lines = [f"# {title}", ""]
    if of_paper:
        t2_groups = expected_groups(table, "t2") if "t2" in set(table["experiment"].dropna().astype(str)) else None
        lines += ["## Fidelity to the paper", "", paper.fidelity(values, t2_groups), ""]
        paper.write_comparisons(values, out, t2_groups)
    lines += [preamble, "" if preamble else "",
              f"Source: `{root}`: {table['run'].nunique()} run(s), {len(table)} group rows, {len(failed)} failed.", "",
              "## Run status", "", status_section(status), ""]
    if len(failed):
        lines += ["## Failed groups", "",
                  markdown_table(["experiment", "pipeline", "group", "error"],
                                 [[row["experiment"], row["label"], row["group"], str(row["error"]).replace("|", "/")[:300]]
                                  for _, row in failed.iterrows()]), ""]
    experiments = table["experiment"].fillna("").astype(str)
    found = list(dict.fromkeys(experiments))
    for experiment in [name for name in SECTIONS if name in found] + [name for name in found if name not in SECTIONS]:
        part = table[experiments == experiment]
        heading, section = SECTIONS.get(experiment, (f"Runs{' of ' + experiment if experiment else ''}", None))
        lines += [f"## {heading}", ""]
        try:
            lines.append(section(part, saver, root) if section else generic.section(part, saver, root, experiment or "run"))
        except Exception as error:  # noqa: BLE001 - one broken section must not lose the others
            if os.environ.get("LFD_REPORT_STRICT"):  # the test suite: a broken section fails it
                raise
            lines.append(f"(this section could not be built: {type(error).__name__}: {error})")
        lines.append("")
    if of_paper:
        lines += ["## Deviations from the paper that remain, and why", "", paper.deviations(table, values)]
    report = out / filename
    report.write_text("\n".join(lines))
    return report
