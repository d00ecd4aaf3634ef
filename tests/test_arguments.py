"""Each stage and aligner refuses a bad argument when built (issue 24), and the command line refuses the same value
in the same words, prefixed by the config key that holds it: ``lfd: resample.delta=-1: must be > 0``.

The expected messages are the rules as the issue states them (``delta > 0``, ``n_components`` an integer >= 1 or
``'auto'``, ``epochs`` an integer >= 1); the command line's one line and exit code come from the real ``lfd``
process, a single run and a sweep (whose jobs are checked before any runs).
"""

from __future__ import annotations

import pytest
from hydra import compose, initialize_config_dir
from test_reliability_cli import _lfd

from lfd._arguments import ArgumentError, count, non_negative, positive
from lfd.align import DTAN, GMR
from lfd.cli import build_pipeline, conf_dir
from lfd.pipeline import SpatialResample
from lfd.pipeline.instantiate import ConfigError

CASES = {
    "ss-delta": (lambda: SpatialResample(-1), ["resample.delta=-1"], "resample", "delta=-1: must be > 0"),
    "gmr-components": (lambda: GMR(n_components=0), ["align=gmr", "align.n_components=0"], "align",
                       "n_components=0: must be an integer >= 1 or 'auto'"),
    "dtan-epochs": (lambda: DTAN(epochs=0), ["align=dtan", "align.epochs=0"], "align",
                    "epochs=0: must be an integer >= 1"),
    "gmr-phase": (lambda: GMR(phase="space"), ["align=gmr", "align.phase=space"], "align",
                  "phase=space: must be one of ('auto', 'time', 'arc_length', 'dtw', 'dtw_average')"),
    "dtan-loss": (lambda: DTAN(loss="l1"), ["align=dtan", "align.loss=l1"], "align",
                  "loss=l1: must be one of ('variance', 'mse_input')"),
}


@pytest.mark.parametrize("case", CASES)
def test_a_bad_argument_is_refused_when_the_object_is_built(case):
    build, _, _, message = CASES[case]
    with pytest.raises(ArgumentError) as refused:
        build()
    assert str(refused.value) == message and isinstance(refused.value, ValueError)


@pytest.mark.parametrize("case", CASES)
def test_the_config_refuses_it_in_the_same_words_naming_its_key(case):
    """What ``lfd`` builds from its config (:func:`lfd.cli.build_pipeline`) refuses with ``<key>.<message>``."""
    _, overrides, key, message = CASES[case]
    with initialize_config_dir(config_dir=str(conf_dir()), version_base="1.3"):
        config = compose("config", overrides=[*overrides, "dataset.shapes=[Angle]"])
    with pytest.raises(ConfigError) as refused:
        build_pipeline(config)
    assert str(refused.value) == f"{key}.{message}"


def test_the_command_prints_the_refusal_as_its_one_line_and_exits_2(tmp_path):
    run = tmp_path / "run"
    done = _lfd("resample.delta=-1", "dataset.shapes=[Angle]", "runner.progress=false", f"hydra.run.dir={run}",
                cwd=tmp_path)
    assert done.returncode == 2 and done.stderr.strip().splitlines() == ["lfd: resample.delta=-1: must be > 0"], \
        done.stderr[-2000:]
    assert not (run / "metrics.csv").exists()


def test_a_sweep_refuses_a_bad_constructor_argument_before_any_job_runs(tmp_path):
    sweep = tmp_path / "sweep"
    done = _lfd("-m", "align=gmr", "align.n_components=1,0", "dataset.shapes=[Angle]", "runner.progress=false",
                f"hydra.sweep.dir={sweep}", cwd=tmp_path)
    lines = done.stderr.strip().splitlines()
    assert done.returncode == 2 and len(lines) == 1, done.stderr[-2000:]
    assert lines[0].startswith("lfd: job 1 (") and lines[0].endswith(
        "): align.n_components=0: must be an integer >= 1 or 'auto'; nothing was run"), lines
    assert not any(sweep.rglob("metrics.csv"))


@pytest.mark.parametrize("value, message", [
    (0, "x=0: must be > 0"), (-1.5, "x=-1.5: must be > 0"), (float("nan"), "x=nan: must be a finite number"),
    ("abc", "x=abc: must be a number > 0, not str"), (True, "x=True: must be a number > 0, not bool"),
])
def test_positive_refuses_zero_negative_non_finite_and_non_numbers(value, message):
    with pytest.raises(ArgumentError, match=f"^{message}$") as refused:
        positive("x", value)
    assert refused.value.argument == "x"


def test_count_takes_whole_numbers_from_its_least_and_its_words():
    assert count("n", 2, 2) == 2 and count("n", 3.0, 2) == 3 and count("n", "auto", 1, words=("auto",)) == "auto"
    for value in (1, 2.5, True, "many", None):
        with pytest.raises(ArgumentError, match=r"^n=.*: must be an integer >= 2$"):
            count("n", value, 2)
    assert non_negative("lam", 0) == 0.0
    with pytest.raises(ArgumentError, match=r"^lam=-0.1: must be >= 0$"):
        non_negative("lam", -0.1)
