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
import shutil
from pathlib import Path

from lfd.report import generic, paper
from lfd.report.format import markdown_table
from lfd.report.rows import expected_groups
from lfd.report.runs import read_runs, status_section
from lfd.report.sections import SECTIONS
from lfd.report.tables import demo_values

__all__ = ["prepare_parallel", "write_report"]

#: The helper processes that :func:`prepare_parallel` started and the next parallel report uses.
_PREPARED: list = []


def prepare_parallel() -> None:
    """Start the two processes of the next ``write_report(parallel=True)`` now: they import while the caller does
    other work (``scripts/reproduce.py`` calls it while its pool runs the jobs), and the report finds them ready. That
    report shuts them down; a later one starts its own."""
    if not _PREPARED:
        _PREPARED.append(_Helper())


class _Figures:
    """Saves figures into ``folder`` and hands back their Markdown links (``figures/<name>.png``)."""

    def __init__(self, folder: Path) -> None:
        self.folder = folder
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
    filename: str = "report.md", parallel: bool = False,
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
    parallel : bool
        Build the experiments' sections in two other processes, one section a task, while this one writes the
        fidelity summary and the comparison files (the helpers are spawned: about 1.5 s of CPU each to start, worth
        it for a report of many experiments, such as the reproduction's). The same report and figures, to the
        byte: the sections do not depend on each other, and should two of them name a figure alike (which the
        serial order would number), every section is built again here, in order. As with any spawned process, a
        script that asks for it needs the ``if __name__ == "__main__":`` guard.

    Returns
    -------
    Path
        The report file.
    """
    root = Path(path)
    out = Path(out) if out is not None else root
    helper = (_PREPARED.pop() if _PREPARED else _Helper()) if parallel else None
    try:
        return _write(root, out, title, preamble, filename, helper)
    finally:
        if helper is not None:
            helper.close()


def _write(root: Path, out: Path, title: str, preamble: str, filename: str, helper: _Helper | None) -> Path:
    table = read_runs(root)
    status = table.attrs["completeness"]
    out.mkdir(parents=True, exist_ok=True)
    saver = _Figures(out / "figures")
    failed = table[table["error"] != ""]
    experiments = table["experiment"].fillna("").astype(str)
    found = list(dict.fromkeys(experiments))
    order = [name for name in SECTIONS if name in found] + [name for name in found if name not in SECTIONS]
    parts = {experiment: table[experiments == experiment] for experiment in order}
    elsewhere = helper.start(order, parts, out / "figures" / ".helper", root) if helper else None
    values = demo_values(table)
    of_paper = bool(set(table["experiment"].dropna().astype(str)) & set(paper.PAPER_EXPERIMENTS))
    lines = [f"# {title}", ""]
    if of_paper:
        t2_groups = expected_groups(table, "t2") if "t2" in found else None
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
    texts = elsewhere.merged_into(saver) if elsewhere is not None else None
    if texts is None:  # a serial report, or two sections named a figure alike: every section here, in order
        texts = {experiment: _section(experiment, parts[experiment], saver, root) for experiment in order}
    for experiment in order:
        heading = SECTIONS.get(experiment, (f"Runs{' of ' + experiment if experiment else ''}", None))[0]
        lines += [f"## {heading}", "", texts[experiment], ""]
    if of_paper:
        lines += ["## Deviations from the paper that remain, and why", "", paper.deviations(table, values)]
    report = out / filename
    report.write_text("\n".join(lines))
    return report


def _section(experiment: str, part, saver: _Figures, root: Path) -> str:
    """One experiment's section (:data:`SECTIONS`, else the generic summary); a section that fails says so."""
    section = SECTIONS.get(experiment, (None, None))[1]
    try:
        return section(part, saver, root) if section else generic.section(part, saver, root, experiment or "run")
    except Exception as error:  # noqa: BLE001 - one broken section must not lose the others
        if os.environ.get("LFD_REPORT_STRICT"):  # the test suite: a broken section fails it
            raise
        return f"(this section could not be built: {type(error).__name__}: {error})"


def _section_elsewhere(experiment: str, part, folder: Path, root: Path) -> tuple[str, list[str]]:
    """In a helper process: the section's text and the names of the figures it saved into ``folder``."""
    saver = _Figures(folder)
    return _section(experiment, part, saver, root), sorted(saver.saved)


class _Helper:
    """The two processes of a parallel report, spawned at once so that they import while this one reads the runs."""

    def __init__(self) -> None:
        import importlib
        import multiprocessing
        from concurrent.futures import ProcessPoolExecutor

        self.pool = ProcessPoolExecutor(max_workers=2, mp_context=multiprocessing.get_context("spawn"))
        for _ in range(2):
            self.pool.submit(importlib.import_module, "lfd.report.markdown")

    def start(self, experiments: list[str], parts: dict, folder: Path, root: Path) -> _Elsewhere:
        """Every section of ``experiments`` as a task, each saving its figures in a folder of its own below
        ``folder``."""
        if folder.exists():
            shutil.rmtree(folder)
        folders = [folder / str(number) for number in range(len(experiments))]
        futures = [self.pool.submit(_section_elsewhere, experiment, parts[experiment], where, root)
                   for experiment, where in zip(experiments, folders, strict=True)]
        return _Elsewhere(experiments, folder, folders, futures)

    def close(self) -> None:
        self.pool.shutdown(wait=True, cancel_futures=True)


class _Elsewhere:
    """The sections the helpers build: their texts and figures once :meth:`merged_into` has them."""

    def __init__(self, experiments: list[str], folder: Path, folders: list[Path], futures: list) -> None:
        self.experiments, self.folder, self.folders, self.futures = experiments, folder, folders, futures

    def merged_into(self, saver: _Figures) -> dict[str, str] | None:
        """The sections' texts by experiment, their figures moved into ``saver``'s folder (which holds none yet: the
        sections are the report's only figures); None, nothing moved, when two sections saved a figure of one
        name."""
        done = [future.result() for future in self.futures]
        names = [name for _, taken in done for name in taken]
        if len(set(names)) < len(names):
            shutil.rmtree(self.folder)
            return None
        for where, (_, taken) in zip(self.folders, done, strict=True):
            for name in taken:
                (where / f"{name}.png").replace(saver.folder / f"{name}.png")
                saver.saved.add(name)
        shutil.rmtree(self.folder)
        return {experiment: text for experiment, (text, _) in zip(self.experiments, done, strict=True)}
