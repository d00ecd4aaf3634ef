"""The report's sections, one module per experiment or family of experiments: a new experiment adds one file here.

Each module of this package names what it renders in ``SECTIONS``: experiment (the rows' ``experiment`` column) ->
``(heading, render)``, where ``render(part, saver, root) -> str`` gives the section's Markdown from the rows ``part``
of that experiment (``saver.save(figure, name, caption)`` saves a figure and returns its link; ``root`` is the folder
reported on, where each run's ``groups/`` arrays lie). :data:`SECTIONS` gathers them all: the paper's experiments in
the paper's order (:data:`lfd.report.paper.PAPER_EXPERIMENTS`), then the others by module name. Rows of an experiment
without a section get :func:`lfd.report.generic.section`.
"""

from __future__ import annotations

import importlib
import pkgutil

from lfd.report.paper import PAPER_EXPERIMENTS

__all__ = ["SECTIONS"]


def _gather(modules) -> dict[str, tuple]:
    """The ``SECTIONS`` of ``modules`` ((module name, its SECTIONS) pairs, by module name) in report order; an
    experiment claimed by two modules is refused."""
    found: dict[str, tuple] = {}
    owner: dict[str, str] = {}
    for name, sections in modules:
        for experiment, section in sections.items():
            if experiment in found:
                raise ValueError(f"experiment {experiment!r} has two report sections: {owner[experiment]} and {name}")
            found[experiment], owner[experiment] = section, name
    order = {experiment: index for index, experiment in enumerate(PAPER_EXPERIMENTS)}
    return dict(sorted(found.items(), key=lambda item: order.get(item[0], len(order))))


def _modules():
    for module in pkgutil.iter_modules(__path__):
        name = f"{__name__}.{module.name}"
        yield name, importlib.import_module(name).SECTIONS


#: experiment -> (heading, render), in the order the report shows them.
SECTIONS = _gather(_modules())
