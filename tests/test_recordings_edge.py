"""Recordings whose reading used to go wrong without a clear error: epoch-nanosecond clocks, a header without rows,
a header with spaces. Oracles: the integers written, and the message text."""

from __future__ import annotations

import numpy as np
import pytest

from lfd.datasets import load_recordings
from lfd.demos import DemoError


def test_epoch_nanoseconds_keep_their_digits(tmp_path):
    folder = tmp_path / "ns"
    folder.mkdir()
    rng = np.random.default_rng(0)
    stamps = 1_734_480_000_123_456_789 + np.cumsum(rng.integers(9_000_000, 11_000_001, 200))  # epoch ns, jittered
    x = np.cumsum(rng.normal(0, 1e-3, (200, 3)), axis=0)
    lines = ["t,x,y,z"] + [f"{s},{a!r},{b!r},{c!r}" for s, (a, b, c) in zip(stamps, x.tolist(), strict=True)]
    (folder / "a.csv").write_text("\n".join(lines) + "\n")
    demo = load_recordings(folder, time_unit="ns")[0][0]
    expected = (stamps - stamps[0]).astype(np.float64) * 1e-9  # integer difference first: exact to the last digit
    np.testing.assert_array_equal(demo.t, expected)
    assert np.abs(demo.t - expected).max() == 0.0  # the float-first order loses up to ~3e-7 s on these stamps


def test_a_header_without_rows_names_the_file(tmp_path):
    (tmp_path / "empty.csv").write_text("t,x,y\n")
    with pytest.raises(DemoError, match=r"recording .*empty\.csv: no rows \(only the column names x, y, t\)"):
        load_recordings(tmp_path)


def test_a_header_with_spaces_is_read_by_its_names(tmp_path):
    x = np.array([[0.0, 1.0, 2.0], [0.5, 1.5, 2.5], [1.0, 2.0, 3.0]])
    (tmp_path / "spaced.csv").write_text("t, x, y, z\n" + "\n".join(
        f"{i * 0.1}, {a}, {b}, {c}" for i, (a, b, c) in enumerate(x.tolist())) + "\n")
    demo = load_recordings(tmp_path, columns=["x", "y", "z"])[0][0]
    np.testing.assert_array_equal(demo.x, x)
    np.testing.assert_allclose(demo.t, [0.0, 0.1, 0.2], rtol=0, atol=1e-15)
    with pytest.raises(DemoError, match=r"spaced\.csv: no column\(s\) \['w'\]; its columns: t, x, y, z$"):
        load_recordings(tmp_path, columns=["w"])


def test_lfd_export_names_the_empty_file_and_exits_2(tmp_path, capsys):
    from lfd.cli import export_main

    folder = tmp_path / "skill"
    folder.mkdir()
    (folder / "empty.csv").write_text("t,x,y\n")
    with pytest.raises(SystemExit) as exit_:
        export_main(["recordings", str(folder), str(tmp_path / "out")])
    err = capsys.readouterr().err
    assert exit_.value.code == 2 and err.count("\n") == 1
    assert err.startswith(f"lfd-export: recording {folder / 'empty.csv'}: no rows")
    assert not (tmp_path / "out").exists()
