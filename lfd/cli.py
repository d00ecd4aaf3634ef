"""Command-line entry points, thin: ``lfd`` (a Hydra app running one pipeline), ``lfd-report``, ``lfd-export``.

``lfd`` composes ``conf/`` (one group per stage kind, ``experiment=`` presets), builds each stage through
:func:`lfd.pipeline.instantiate`, runs :class:`lfd.pipeline.Pipeline` and writes everything into Hydra's output
folder. ``lfd -m experiment=t2`` runs a comparison as a sweep; ``lfd-report PATH`` turns a run or a sweep into a
Markdown report.
"""

from __future__ import annotations

import difflib
import os
import sys
from pathlib import Path

from hydra.experimental.callback import Callback

__all__ = ["RefuseExistingOutput", "build_pipeline", "conf_dir", "export_main", "main", "report_main"]


def conf_dir() -> Path:
    """The ``conf/`` folder: ``$LFD_CONF_DIR`` when set, else the one beside the package (editable install)."""
    candidates = [os.environ.get("LFD_CONF_DIR"), Path(__file__).resolve().parent.parent / "conf"]
    for candidate in candidates:
        if candidate and (Path(candidate) / "config.yaml").is_file():
            return Path(candidate).resolve()
    raise FileNotFoundError(
        "lfd: cannot find the config folder conf/ (looked beside the package); install lfd editable from its "
        "repository (pip install -e .) or point LFD_CONF_DIR at a copy of conf/"
    )


class RefuseExistingOutput(Callback):
    """Stop a run, before Hydra writes anything, when its output folder already holds a run.

    Hydra turns exceptions raised in callbacks into warnings, so this one exits (``SystemExit`` with the message).
    """

    @staticmethod
    def _refuse(folder, markers) -> None:
        from lfd.pipeline import OutputExists, refuse_existing_run

        try:
            refuse_existing_run(folder, markers=markers)
        except OutputExists as error:
            raise SystemExit(f"lfd: {error}") from None

    def on_run_start(self, config, **kwargs) -> None:
        self._refuse(config.hydra.run.dir, ("metrics.csv", ".hydra"))

    def on_multirun_start(self, config, **kwargs) -> None:
        self._refuse(config.hydra.sweep.dir, ("metrics.csv", "multirun.yaml", ".hydra"))


def _flat_params(config, prefix: str) -> dict:
    """Scalar parameters of a stage node as columns ``<prefix>.<key>`` (targets left out)."""
    from omegaconf import OmegaConf

    values = OmegaConf.to_container(config, resolve=True) if config is not None else {}
    columns = {}
    for key, value in (values or {}).items():
        if key.startswith("_"):
            continue
        if isinstance(value, str | int | float | bool) or value is None:
            columns[f"{prefix}.{key}"] = value
        elif isinstance(value, list):
            columns[f"{prefix}.{key}"] = str(value)
    return columns


def build_pipeline(config, tags: dict | None = None, method: str | None = None):
    """The :class:`~lfd.pipeline.Pipeline` a composed config describes; every object goes through ``instantiate``."""
    from lfd.pipeline import Pipeline, instantiate

    prefixes = list(config.get("allowed_targets") or [])

    def build(node):
        return None if node is None else instantiate(node, prefixes=prefixes)

    metrics = config.get("metrics") or {}
    columns = {
        "experiment": config.get("experiment_id"),
        "dataset": config.dataset.get("_target_", "").rsplit(".", 1)[-1] if config.get("dataset") else None,
        **_flat_params(config.get("dataset"), "dataset"),
        **_flat_params(config.get("resample"), "resample"),
        **_flat_params(config.get("align"), "align"),
        **dict(tags or {}),
    }
    return Pipeline(
        load=build(config.dataset),
        resample=build(config.get("resample")),
        align=build(config.get("align")),
        metrics=[build(node) for node in metrics.values()],
        label=config.get("label"),
        method=method,
        tags=columns,
        n_jobs=config.runner.n_jobs,
        threads=config.runner.threads,
        progress=config.runner.progress,
    )


def _task(config) -> None:
    from hydra.core.hydra_config import HydraConfig

    runtime = HydraConfig.get()
    overrides = " ".join(runtime.overrides.task)
    pipeline = build_pipeline(config, tags={"overrides": overrides}, method=runtime.runtime.choices.get("align"))
    results = pipeline.run(runtime.runtime.output_dir)
    failed = [result.row for result in results if result.row["error"]]
    print(f"lfd: {len(results)} group(s), {len(failed)} failed; outputs in {runtime.runtime.output_dir}")
    for row in failed:
        print(f"  group '{row['group']}': {row['error']}", file=sys.stderr)


def _explain_overrides(arguments: list[str]) -> None:
    """After Hydra refused an override, list the keys or choices that exist near the misspelt one."""
    from hydra import compose, initialize_config_dir
    from omegaconf import OmegaConf

    choices = [argument for argument in arguments if "=" in argument and "." not in argument.split("=")[0]]
    keys = [argument.split("=")[0].lstrip("+~") for argument in arguments if "=" in argument]
    try:
        with initialize_config_dir(config_dir=str(conf_dir()), version_base="1.3"):
            config = compose("config", overrides=[c for c in choices if not c.startswith("hydra")])
    except Exception:  # noqa: BLE001 - a bad group choice: Hydra already listed the options
        return
    for key in keys:
        if "." not in key or key.startswith("hydra."):
            continue
        parent, leaf = key.rsplit(".", 1)
        node = OmegaConf.select(config, parent)
        if node is not None and OmegaConf.is_dict(node) and leaf not in node:
            known = [name for name in node if not str(name).startswith("_")]
            close = difflib.get_close_matches(leaf, known, n=1)
            hint = f" Did you mean '{parent}.{close[0]}'?" if close else ""
            print(f"lfd: '{parent}' has no key '{leaf}'; its keys are: {', '.join(known)}.{hint}", file=sys.stderr)


def main() -> None:
    """``lfd [overrides]``: run one pipeline; ``lfd -m experiment=<id>`` runs a comparison as a sweep."""
    import hydra

    app = hydra.main(config_path=str(conf_dir()), config_name="config", version_base="1.3")(_task)
    try:
        app()
    except SystemExit as exit_:
        if exit_.code not in (0, None):
            _explain_overrides([argument for argument in sys.argv[1:] if not argument.startswith("-")])
        raise


def report_main(argv: list[str] | None = None) -> None:
    """``lfd-report PATH [--out FOLDER]``: a Markdown report of a run or multirun folder."""
    import argparse

    from lfd.report import write_report

    parser = argparse.ArgumentParser(prog="lfd-report", description=report_main.__doc__)
    parser.add_argument("path", help="a run folder (with metrics.csv) or a multirun folder, searched recursively")
    parser.add_argument("--out", help="where to write report.md and figures/ (default: PATH)")
    parser.add_argument("--title", default="lfd report")
    arguments = parser.parse_args(argv)
    try:
        report = write_report(arguments.path, out=arguments.out, title=arguments.title)
    except (FileNotFoundError, ValueError) as error:
        parser.exit(1, f"lfd-report: {error}\n")
    print(f"lfd-report: wrote {report}")


def export_main(argv: list[str] | None = None) -> None:
    """``lfd-export``: write demonstrations as a LeRobot dataset (see :mod:`lfd.datasets.lerobot_export`)."""
    from lfd.datasets.lerobot_export import export_main as run

    return run(argv) if argv is not None else run()
