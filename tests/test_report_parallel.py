"""``write_report(parallel=True)``: the sections built in two spawned processes give the serial report to the byte,
its text and every figure; where two sections name a figure alike (the serial order numbers the second), the
report is built again in order. The oracle is ``write_report`` itself, serial, on the same runs."""

from __future__ import annotations

import numpy as np

from lfd.align import Euclidean
from lfd.demos import DemoSet
from lfd.pipeline import Pipeline
from lfd.report import write_report
from lfd.report.markdown import _PREPARED, prepare_parallel


def _runs(root, runs: list[tuple[str, str]]) -> None:
    """One run folder per (experiment, label): two groups of noisy circles, their Euclidean mean."""
    rng = np.random.default_rng(0)
    groups = []
    for name, radius in (("small", 0.5), ("large", 1.0)):
        angle = np.linspace(0.0, np.pi, 60)
        xs = [np.column_stack([radius * np.cos(angle), radius * np.sin(angle)]) + 0.01 * rng.normal(size=(60, 2))
              for _ in range(3)]
        groups.append(DemoSet.from_arrays(xs, name=name))
    for number, (experiment, label) in enumerate(runs):
        Pipeline(load=lambda: groups, align=Euclidean(n_points=30), label=label, tags={"experiment": experiment},
                 progress=False).run(root / str(number))


def _written(root, out, parallel: bool) -> dict[str, bytes]:
    report = write_report(root, out=out, parallel=parallel)
    files = {"report": report.read_text().replace(str(out), "OUT").encode()}
    files.update({path.name: path.read_bytes() for path in sorted((out / "figures").iterdir())})
    return files


def test_a_parallel_report_is_the_serial_report_to_the_byte(tmp_path):
    _runs(tmp_path / "runs", [("a", "A/ONE"), ("b", "B/TWO"), ("c", "C/THREE")])
    serial = _written(tmp_path / "runs", tmp_path / "serial", parallel=False)
    prepare_parallel()  # the helpers started ahead, as scripts/reproduce.py starts them; the report uses them up
    parallel = _written(tmp_path / "runs", tmp_path / "parallel", parallel=True)
    assert not _PREPARED
    assert sorted(serial) == sorted(parallel) and len(serial) == 4  # the text and one figure a section
    assert all(serial[name] == parallel[name] for name in serial)
    assert not (tmp_path / "parallel" / "figures" / ".helper").exists()


def test_two_sections_that_name_a_figure_alike_are_numbered_as_in_the_serial_order(tmp_path):
    # experiment "x" with label "y_z" and experiment "x_y" with label "z": both name "x_y_z_barycenters"
    _runs(tmp_path / "runs", [("x", "y_z"), ("x_y", "z")])
    serial = _written(tmp_path / "runs", tmp_path / "serial", parallel=False)
    parallel = _written(tmp_path / "runs", tmp_path / "parallel", parallel=True)
    assert sorted(serial) == ["report", "x_y_z_barycenters.png", "x_y_z_barycenters_2.png"]
    assert sorted(parallel) == sorted(serial) and all(serial[name] == parallel[name] for name in serial)
    assert not (tmp_path / "parallel" / "figures" / ".helper").exists()
