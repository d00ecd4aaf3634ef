"""lfd-export's messages and rosbag options, as a user meets them (the real command, through lfd.cli, no mocks).
Oracles: the message text, the exit code, the written stamps and receive times."""

from __future__ import annotations

import json

import numpy as np
import pytest

from lfd.cli import export_main
from test_rosbag import _messages, _recording, _store, write_bag


def _run(capsys, *argv):
    with pytest.raises(SystemExit) as exit_:
        export_main(list(argv))
    return exit_.value.code, capsys.readouterr().err


def test_an_existing_target_is_named_once(tmp_path, capsys):
    target = tmp_path / "taken"
    target.mkdir()
    (target / "file").write_text("x")
    code, err = _run(capsys, "synthetic", str(target), "--n-demos", "1", "--n-samples", "50")
    assert code == 2 and err == f"lfd-export: {target} exists; pass --overwrite to replace it\n"


@pytest.mark.parametrize(("flags", "message"), [
    (["--ss", "-0.02"], "lfd-export: --ss must be positive, got -0.02"),
    (["--ss", "0.01", "--timing", "constant"], "lfd-export: --timing constant needs --speed"),
    (["--ss", "0.01", "--timing", "constant", "--speed", "0"], "lfd-export: --speed must be positive, got 0"),
    (["--action", "nope"], "lfd-export: argument --action: invalid choice: 'nope'"),
])
def test_bad_flags_are_refused_in_one_line_naming_the_flag(tmp_path, capsys, flags, message):
    code, err = _run(capsys, "synthetic", str(tmp_path / "out"), "--n-demos", "1", "--n-samples", "50", *flags)
    assert code == 2 and err.startswith(message) and err.count("\n") == 1 and "usage" not in err
    assert not (tmp_path / "out").exists()


@pytest.fixture(scope="module")
def late_bag(tmp_path_factory):
    """The test_rosbag recording with the first 5 header stamps zero (a publisher that filled them late)."""
    x, stamps, received, _ = _recording()
    late = stamps.copy()
    late[:5] = 0
    folder = tmp_path_factory.mktemp("late")
    return write_bag(folder / "late", {"/ee_pose": _messages(_store(2), x, late)["/ee_pose"]}, received), received


def _timestamps(target):
    import pyarrow.parquet as pq

    table = pq.read_table(next((target / "data").rglob("*.parquet")), columns=["episode_index", "timestamp"])
    return table.column("episode_index").to_numpy(), table.column("timestamp").to_numpy()


def test_rosbag_warning_is_one_line_and_windows_cut_the_demos(late_bag, tmp_path, capsys):
    bag, received = late_bag
    target = tmp_path / "windows"
    code, err = _run(capsys, "rosbag", str(bag), str(target), "--topic", "/ee_pose", "--windows", "1:3", "4:6",
                     "--fps", "50")
    assert code == 0
    warning = [line for line in err.splitlines() if "warning:" in line]
    assert warning == [f"lfd-export: warning: rosbag {bag}, topic '/ee_pose': header stamps are zero for 5 of "
                       f"{len(received)} messages (first at message 0); this bag uses the bag's receive times "
                       "(stamps='receive' for every bag)"]
    info = json.loads((target / "meta" / "info.json").read_text())
    assert info["total_episodes"] == 2
    seconds = (received - received[0]) / 1e9  # the receive times the windows are read on
    episodes, timestamps = _timestamps(target)
    for episode, (start, end) in enumerate([(1, 3), (4, 6)]):
        inside = seconds[(seconds >= start) & (seconds <= end)]
        duration = timestamps[episodes == episode].max()
        assert inside[-1] - inside[0] - 1 / 50 <= duration <= inside[-1] - inside[0] + 1e-6


def test_rosbag_stamps_receive_and_pause_options(late_bag, tmp_path, capsys):
    bag, _ = late_bag
    code, err = _run(capsys, "rosbag", str(bag), str(tmp_path / "paused"), "--topic", "/ee_pose", "--stamps",
                     "receive", "--pause-duration", "0.8", "--pause-distance", "0.002", "--fps", "50")
    assert code == 0 and "warning" not in err  # receive times asked for: nothing to fall back from
    assert json.loads((tmp_path / "paused" / "meta" / "info.json").read_text())["total_episodes"] == 3
    code, err = _run(capsys, "rosbag", str(bag), str(tmp_path / "both"), "--windows", "1:3", "--split", "bag")
    assert code == 2 and err.startswith("lfd-export: --windows and --split: give one")
    code, err = _run(capsys, "rosbag", str(bag), str(tmp_path / "bad"), "--windows", "3:1")
    assert code == 2 and err.startswith("lfd-export: argument --windows: '3:1': END must be after START")
