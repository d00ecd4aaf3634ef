"""Reports that used to mislead: a folder of differently configured runs sharing a label, duplicate headers, a quick
report without legend or non-converged groups, small or cluttered figures. Oracles: numpy on the rows of
metrics.csv, the files on disk, matplotlib's own text extents, and the message text."""

from __future__ import annotations

import re

import numpy as np
import pandas as pd
import pytest

from lfd.align import Euclidean
from lfd.demos import DemoSet
from lfd.pipeline import AlignmentMetrics, Pipeline, SpatialResample
from lfd.report import write_report
from lfd import figures
from lfd.report.tables import METHOD_NAMES


def _arcs():
    rng = np.random.default_rng(1)
    arcs = [np.column_stack([np.cos(a), np.sin(a)]) for a in (np.linspace(0, 1.5, 120) ** rng.uniform(0.5, 2)
                                                              for _ in range(3))]
    return [DemoSet.from_arrays(arcs, name="arc"), DemoSet.from_arrays([arc[::-1] for arc in arcs], name="back")]


@pytest.fixture(scope="module")
def mixed(tmp_path_factory):
    """Three runs of SS/EUCLIDEAN at three steps, in one folder (as a user keeps them)."""
    root = tmp_path_factory.mktemp("mixed")
    groups = _arcs()
    for delta in (0.02, 0.05, 0.1):
        Pipeline(load=lambda: groups, resample=SpatialResample(delta), align=Euclidean(),
                 metrics=[AlignmentMetrics(references=["recordings"])], tags={"resample.delta": delta},
                 progress=False).run(root / f"run_{delta}")
    return root, write_report(root).read_text()


def _table(text: str, first_header: str) -> list[list[str]]:
    lines = [line for line in text.splitlines() if line.startswith("|")]
    start = next(i for i, line in enumerate(lines) if line.startswith(f"| {first_header} |"))
    rows = []
    for line in lines[start:]:
        if not line.startswith("|"):
            break
        rows.append([cell.strip() for cell in line.strip("|").split("|")])
    return rows


def test_a_mixed_folder_has_one_row_per_configuration(mixed):
    root, text = mixed
    rows = _table(text, "label")
    header, body = rows[0], rows[2:]
    assert [row[0] for row in body] == [f"SS/EUCLIDEAN (resample.delta={delta})" for delta in (0.02, 0.05, 0.1)]
    assert len(set(header)) == len(header)  # no two columns of one name (hausdorff vs hausdorff_recordings)
    column = header.index("d_H vs recordings")
    for row, delta in zip(body, (0.02, 0.05, 0.1), strict=True):  # each cell from its own run's rows
        values = pd.read_csv(root / f"run_{delta}" / "metrics.csv")["hausdorff_recordings"].to_numpy()
        mean, std = (float(part) for part in row[column].split(" ± "))
        assert mean == pytest.approx(values.mean(), abs=1e-3) and std == pytest.approx(values.std(), abs=1e-3)
    links = re.findall(r"!\[[^\]]*\]\((figures/[^)]+)\)", text)
    assert len(links) == 3 == len(set(links)) and all((root / link).is_file() for link in links)
    sizes = {(root / link).read_bytes() for link in links}
    assert len(sizes) == 3  # three different figures, none overwritten


def test_the_generic_report_says_what_its_numbers_are(mixed):
    _, text = mixed
    assert "mean ± the standard deviation over those groups of each group's value" in text
    assert "- **d_H vs recordings**: Hausdorff distance from the barycenter to each recording as loaded; the data's " \
           "unit; lower is better." in text
    assert "- **rho**: phase synchrony" in text and "higher is better" in text
    assert "Every aligner converged (6 group(s))." in text


def test_non_converged_groups_are_named(tmp_path):
    rows = [{"run": ".", "experiment": "", "label": "SS/GMR", "group": group, "method": "gmr", "domain": "arc_length",
             "error": "", "converged": converged, "rho": rho}
            for group, converged, rho in (("A", True, 0.9), ("B", False, 0.7), ("C", True, 0.8))]
    pd.DataFrame(rows).to_csv(tmp_path / "metrics.csv", index=False)
    text = write_report(tmp_path).read_text()
    assert "**Not converged: 1 of 3 group(s)** (SS/GMR: B)" in text
    values = np.array([0.9, 0.7, 0.8])
    assert f"| SS/GMR | 3 | {values.mean():.3f} ± {values.std():.3f} |" in text


def test_saved_figures_are_150_dpi(mixed):
    from PIL import Image

    root, _ = mixed
    for png in (root / "figures").glob("*.png"):
        with Image.open(png) as image:
            assert round(image.info["dpi"][0]) == 150


def _overlap(boxes) -> bool:
    return any(a.overlaps(b) for i, a in enumerate(boxes) for b in boxes[i + 1:])


def test_t2_boxes_labels_do_not_overlap_and_the_legend_has_one_entry_per_method():
    methods = list(METHOD_NAMES)
    rng = np.random.default_rng(0)
    table = pd.DataFrame([{"method": method, "domain": domain, "metric": metric, "value": rng.normal()}
                          for method in methods for domain in ("time", "arc_length") for metric in ("rho", "l2")
                          for _ in range(5)])
    figure = figures.boxes_time_vs_arc_length(table, ["rho", "l2"], methods, METHOD_NAMES)
    figure.canvas.draw()
    renderer = figure.canvas.get_renderer()
    for axis in figure.axes:
        assert not _overlap([label.get_window_extent(renderer) for label in axis.get_xticklabels()])

    raw = np.column_stack([np.linspace(0, 1, 50), np.linspace(0, 1, 50) ** 2])
    groups = {f"shape{i}": {"raw_x": np.vstack([raw, raw]), "raw_offsets": np.array([0, 50, 100]),
                            "barycenters": {METHOD_NAMES[m]: raw for m in methods}} for i in range(8)}
    figure = figures.barycenter_overlays(groups)
    (legend,) = figure.legends
    assert [text.get_text() for text in legend.get_texts()] == [METHOD_NAMES[m] for m in methods]
    figure.canvas.draw()
    height = legend.get_window_extent(figure.canvas.get_renderer()).height * 150 / figure.dpi
    assert height >= 15  # pixels at the saved 150 dpi (about 3 before)


def test_table_names_agree_with_the_labels_in_metrics_csv(mixed):
    root, _ = mixed
    label = pd.read_csv(root / "run_0.02" / "metrics.csv")["label"].iloc[0]
    assert label.split("/")[1] == METHOD_NAMES["euclidean"]
