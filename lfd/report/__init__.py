"""Reports from run outputs: tables (mean +- std beside the paper's numbers), figures, and the Markdown report."""

from lfd._lazy import lazy_exports

# pandas and matplotlib load with the report on first use
__getattr__, __dir__, __all__ = lazy_exports(__name__, {
    "lfd.report.markdown": ["write_report"],
    "lfd.report.runs": ["read_runs"],
})
