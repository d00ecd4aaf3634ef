"""The default skill: the accuracy table's verdicts, the default pipeline it chose, and noisy circles through lfd."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pandas as pd
import pytest
from hydra import compose, initialize_config_dir
from omegaconf import OmegaConf
from scipy.spatial.distance import directed_hausdorff

from lfd.cli import conf_dir
from lfd.pipeline import instantiate
from lfd.report.skill import FLOOR, choose_default, family_table, render, verdicts

DOCS = Path(__file__).resolve().parents[1] / "docs"
RADIUS = 0.1

#: The benchmark's method labels -> the config that runs them (benchmarks/bench_skill_accuracy.py, _methods).
CONFIGS = {"SS/sDTW": {"resample": "ss_skill", "align": "softdtw_skill"},
           "SS/DBA": {"resample": "ss_skill", "align": "dba"}, "SS/EUC": {"resample": "ss_skill", "align": "euclidean"},
           "SS/GMR (auto)": {"resample": "ss_skill", "align": "gmr"}}


def _compose(overrides: list[str]):
    with initialize_config_dir(config_dir=str(conf_dir()), version_base="1.3"):
        return compose("config", overrides=overrides, return_hydra_config=True)


def _rows(values: dict[str, dict[str, list[float]]]) -> pd.DataFrame:
    """Rows of two seeds per family: values[family][method] = [d_H seed 0, d_H seed 1]."""
    rows = []
    for family, methods in values.items():
        for method, per_seed in methods.items():
            for seed, value in enumerate(per_seed):
                rows.append({"family": family, "path": "p", "seed": seed, "noise": 1e-3, "n_demos": 6,
                             "pause_fraction": 0.3, "method": method, "truth_hausdorff": value, "truth_dtw": value,
                             "start_error": 0.0, "goal_error": 0.0, "seconds": 0.0})
    return pd.DataFrame(rows)


def test_the_default_is_the_method_that_holds_across_families_and_the_verdicts_are_its_ratios():
    """A is best on one family and 3x off on the other; B is 1.1x and 1.25x off: B holds across them (by hand)."""
    rows = _rows({
        "one": {FLOOR: [1.0, 1.0], "A": [2.0, 2.0], "B": [2.2, 2.2], "C": [9.0, 9.0]},
        "two": {FLOOR: [1.0, 1.0], "A": [6.0, 6.0], "B": [2.5, 2.5], "C": [2.0, 2.0]},
    })
    table = family_table(rows)
    assert choose_default(table) == "B"
    checks = verdicts(table, "B").set_index("family")
    assert checks.loc["one", "best"] == "A" and checks.loc["two", "best"] == "C"
    assert checks.loc["one", "default_to_best"] == pytest.approx(1.1)
    assert checks.loc["two", "default_to_best"] == pytest.approx(1.25)
    assert checks["within_best"].tolist() == [True, False]
    assert checks["within_floor"].tolist() == [False, False]  # 2.2 and 2.5 times the floor
    assert checks["any_near_floor"].tolist() == [True, True]  # A (2.0) and C (2.0): exactly 2x
    page = render(rows)
    assert "**B**" in page and "| two | C | 2000.00 | 2500.00 | 1.25 |" in page


def test_the_spread_is_over_seeds():
    rows = _rows({"one": {FLOOR: [1.0, 1.0], "A": [1.0, 3.0]}})
    row = family_table(rows).set_index("method").loc["A"]
    assert row["truth_hausdorff"] == pytest.approx(2.0) and row["truth_hausdorff_std"] == pytest.approx(1.0)


def test_lfd_with_no_arguments_runs_the_method_the_table_chose():
    rows = pd.read_csv(DOCS / "skill_accuracy.csv")
    chosen = choose_default(family_table(rows))
    config = _compose([])
    choices = config.hydra.runtime.choices
    assert {"resample": choices["resample"], "align": choices["align"]} == CONFIGS[chosen]
    # as the benchmark ran it: the last sample kept; soft-DTW on 150 points with gamma = delta^2
    assert config.resample.include_end is True
    if chosen == "SS/sDTW":
        assert config.align.n_points == 150 and config.align.gamma == pytest.approx(config.resample.delta**2)
    assert f"**{chosen}**" in (DOCS / "skill_accuracy.md").read_text()


def _circles(folder: Path, centre: tuple[float, float], seed: int) -> None:
    """3 circles of radius 0.1 m at 100 Hz, each with 2-4 pauses, 1 mm of noise, starting at angle 0, as CSV."""
    rng = np.random.default_rng(seed)
    folder.mkdir()
    for k in range(3):
        speed = np.concatenate([np.full(rng.integers(40, 80), 0.0), np.full(300 + 30 * k, 1.0)])
        for _ in range(rng.integers(2, 5)):
            at = rng.integers(50, len(speed))
            speed = np.concatenate([speed[:at], np.zeros(rng.integers(30, 60)), speed[at:]])
        speed = np.concatenate([speed, np.zeros(50)])
        angle = 2.0 * np.pi * np.cumsum(speed) / speed.sum()
        x = np.column_stack([centre[0] + RADIUS * np.cos(angle), centre[1] + RADIUS * np.sin(angle)])
        x += 1e-3 * rng.standard_normal(x.shape)
        pd.DataFrame({"t": 0.01 * np.arange(len(x)), "x": x[:, 0], "y": x[:, 1]}).to_csv(folder / f"{k}.csv",
                                                                                      index=False)


def _circle_error(curve: np.ndarray, centre: tuple[float, float]) -> float:
    """Hausdorff distance (m) between a polyline (densified) and the circle (closed form one way, dense the other)."""
    w = np.linspace(0.0, 1.0, 50, endpoint=False)[None, :, None]
    dense = np.concatenate([(curve[:-1, None] * (1 - w) + curve[1:, None] * w).reshape(-1, 2), curve[-1:]])
    off = np.abs(np.linalg.norm(dense - np.asarray(centre), axis=1) - RADIUS).max()
    angle = np.linspace(0.0, 2.0 * np.pi, 20000)
    truth = np.asarray(centre) + RADIUS * np.column_stack([np.cos(angle), np.sin(angle)])
    return float(max(off, directed_hausdorff(truth, dense)[0]))


def test_default_barycenter_of_noisy_circles_with_pauses_is_within_3_mm(tmp_path):
    """2 groups x 3 noisy circles with pauses through `lfd dataset=recordings`: the default's d_H <= 3 mm."""
    centres = {"a": (0.0, 0.0), "b": (0.5, 0.2)}
    for seed, (name, centre) in enumerate(centres.items()):
        _circles(tmp_path / name, centre, seed)
    config = _compose(["dataset=recordings", f"dataset.folder={tmp_path}"])
    load = instantiate(config.dataset, key="dataset")
    resample, align = instantiate(config.resample, key="resample"), instantiate(config.align, key="align")
    groups = load()
    assert sorted(group.name for group in groups) == ["a", "b"]
    for group in groups:
        barycenter = align.fit(resample(group)).barycenter
        assert _circle_error(barycenter, centres[group.name]) <= 3e-3, group.name
    assert OmegaConf.select(config, "align._target_") is not None


def test_lfd_export_barycenter_alone_is_the_default_skill():
    from lfd.align import SoftDTW
    from lfd.lerobot.command import DEFAULT_BARYCENTER, _aligner, _parser

    parser = _parser()
    args = parser.parse_args(["lasa", "out", "--ss", "0.005", "--barycenter"])
    aligner = _aligner(args.barycenter, parser, args.ss)
    assert args.barycenter == DEFAULT_BARYCENTER and isinstance(aligner, SoftDTW)
    assert (aligner.gamma, aligner.n_points) == (pytest.approx(0.005**2), 150)
    with pytest.raises(SystemExit):
        _aligner(DEFAULT_BARYCENTER, parser, None)  # no SS step: refused, naming --ss


def test_docs_table_is_the_report_of_its_rows():
    """docs/skill_accuracy.md below its header line is lfd.report.skill.render of docs/skill_accuracy.csv."""
    page = render(pd.read_csv(DOCS / "skill_accuracy.csv"))
    written = (DOCS / "skill_accuracy.md").read_text()
    assert written[written.index("## The default"):] == page[page.index("## The default"):]
