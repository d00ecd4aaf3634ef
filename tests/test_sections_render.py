"""Every report section renders from small real runs, built from the experiment presets as the CLI builds them.

Each preset of ``conf/experiment`` is composed with Hydra (in this process), its sweep cut to the first two values of
each parameter, its data swapped for small synthetic sets, and run through the real stages. The report is written
in strict mode (``LFD_REPORT_STRICT``, set for the whole suite in conftest.py): a section that raises fails the test.
Outside strict mode the same error is shown in the report, and the other sections are kept.
"""

from __future__ import annotations

import itertools

import pandas as pd
import pytest
from hydra import compose, initialize_config_dir
from omegaconf import open_dict

from lfd.cli import build_pipeline, conf_dir
from lfd.report import write_report
from lfd.report.sections import SECTIONS

SMALL_DATA = ["dataset=synthetic", "dataset.n_sets=1", "dataset.n_demos=3", "dataset.n_samples=400",
              "dataset.path=wave", "runner.progress=false", "runner.n_jobs=1"]
SMALL_POSE_DATA = ["dataset=synthetic_pose", *SMALL_DATA[1:]]
#: the presets with a report section, and a run of no experiment (the generic section)
EXPERIMENTS = [*SECTIONS, None]


def _preset(experiment: str | None) -> list[str]:
    return [] if experiment is None else [f"experiment={experiment}"]


def _runs(experiment: str | None) -> list[list[str]]:
    """The override lists of the preset's sweep, each parameter cut to its first two values (no DTAN training),
    and to one value for the parameters after the first (keeps the suite fast)."""
    with initialize_config_dir(config_dir=str(conf_dir()), version_base="1.3"):
        config = compose("config", overrides=_preset(experiment), return_hydra_config=True)
    params = dict(config.hydra.sweeper.params or {})
    choices = [[f"{key}={value}" for value in str(values).split(",") if "dtan" not in value][: 2 if i == 0 else 1]
               for i, (key, values) in enumerate(params.items())]
    return [list(combination) for combination in itertools.product(*choices)] or [[]]


@pytest.fixture(scope="module")
def runs(tmp_path_factory):
    root = tmp_path_factory.mktemp("multirun")
    number = 0
    for experiment in EXPERIMENTS:
        for overrides in _runs(experiment):
            data = SMALL_POSE_DATA if experiment == "pose" else SMALL_DATA
            with initialize_config_dir(config_dir=str(conf_dir()), version_base="1.3"):
                config = compose("config", overrides=[*_preset(experiment), *data, *overrides])
            with open_dict(config):
                config.dataset.pop("shapes", None)  # T2's reading picks LASA shapes; the data here is synthetic
            if "alignment" in config.metrics:
                config.metrics.alignment.n_points = 200
            if experiment == "t1":
                config.metrics.runtime.min_seconds = 0.0
            build_pipeline(config, tags={"overrides": " ".join(overrides)}).run(root / str(number))
            number += 1
    return root


def test_every_section_renders_from_a_small_real_run(runs, tmp_path):
    text = write_report(runs, out=tmp_path).read_text()
    assert "could not be built" not in text
    for experiment in SECTIONS:
        assert f"## {SECTIONS[experiment][0]}" in text, experiment
    assert "## Runs\n" in text
    table = pd.concat([pd.read_csv(file, keep_default_na=False) for file in runs.glob("*/metrics.csv")])
    assert (table["error"] == "").all(), table.loc[table["error"] != "", "error"].tolist()
    assert any((tmp_path / "figures").glob("*.png"))


def test_a_broken_section_fails_in_strict_mode_and_is_shown_to_a_user(tmp_path, monkeypatch):
    """A T1 table without its ratio columns: strict mode raises; a user's report says so and keeps the rest."""
    rows = pd.DataFrame([{"experiment": "t1", "label": "T1", "group": "17", "error": "", "seconds_dtw": 1.0,
                          "seconds_dtw_std": 0.1},
                         {"experiment": "", "label": "SS/GMR", "group": "17", "error": "", "l2": 1.0}])
    rows.to_csv(tmp_path / "metrics.csv", index=False)
    with pytest.raises(KeyError, match="ratio_dtw"):
        write_report(tmp_path, out=tmp_path / "strict")
    monkeypatch.delenv("LFD_REPORT_STRICT")
    text = write_report(tmp_path, out=tmp_path / "user").read_text()
    assert "(this section could not be built: KeyError: 'ratio_dtw')" in text
    assert "## Runs" in text and "SS/GMR" in text


def test_an_experiment_claimed_by_two_section_modules_is_refused_naming_both():
    from lfd.report.sections import _gather

    with pytest.raises(ValueError, match=r"^experiment 't2' has two report sections: lfd.a and lfd.b$"):
        _gather([("lfd.a", {"t2": ("T2", None)}), ("lfd.b", {"t2": ("T2 again", None)})])


def test_sections_come_in_the_papers_order_then_the_others_in_module_order():
    from lfd.report.paper import PAPER_EXPERIMENTS
    from lfd.report.sections import _gather

    first, second = PAPER_EXPERIMENTS[0], PAPER_EXPERIMENTS[1]
    gathered = _gather([("lfd.a", {"zeta": 1, second: 2}), ("lfd.b", {"alpha": 3, first: 4})])
    assert list(gathered) == [first, second, "zeta", "alpha"]
    assert list(SECTIONS)[: len(PAPER_EXPERIMENTS)] == [name for name in PAPER_EXPERIMENTS if name in SECTIONS]
