"""LeRobot in both directions: export through lerobot's writer, read back with lerobot and with load_lerobot."""

import os

os.environ["HF_HUB_OFFLINE"] = "1"  # before lerobot / huggingface_hub are imported: never go to the network

import json
import shutil
import subprocess
import sys
import textwrap
import threading
from pathlib import Path

import numpy as np
import pytest

import lfd
from lfd.align import Euclidean
from lfd.datasets import load_autolab, load_lasa, make_comanipulation
from lfd.lerobot import barycenter_demo, export_lerobot, load_lerobot
from lfd.lerobot.command import export_main
from lfd.demos import DemoError, DemoSet
from lfd.retime import resample_at_rate, retime_set

LASA_SHAPES = ["Angle", "GShape", "Sine"]


def episodes_of(dataset) -> dict[int, dict[str, np.ndarray]]:
    """Per episode index, the columns as lerobot's reader gives them (numpy)."""
    table = dataset.hf_dataset.with_format("numpy")[:]
    out = {}
    for index in np.unique(table["episode_index"]):
        rows = table["episode_index"] == index
        out[int(index)] = {key: np.asarray(table[key])[rows] for key in table}
    return out


@pytest.fixture(scope="module")
def lasa_timed():
    """Three LASA shapes, spatially sampled (delta 0.02, unit box) and re-timed at 100 Hz with their own laws."""
    return [retime_set(lfd.sample_set(demos, 0.02), 100) for demos in load_lasa(LASA_SHAPES)]


@pytest.fixture(scope="module")
def lasa_export(lasa_timed, tmp_path_factory):
    sampled = [lfd.sample_set(demos, 0.02) for demos in load_lasa(LASA_SHAPES[:1])]
    barycenters = {sampled[0].name: barycenter_demo(sampled[0], Euclidean(), 100)}
    target = tmp_path_factory.mktemp("export") / "lasa"
    return export_lerobot(lasa_timed, target, barycenters=barycenters), barycenters


@pytest.fixture(scope="module")
def autolab_export(tmp_path_factory, autolab_root):
    """AutoLab symbol 17, raw: 6 recordings at 1 kHz, written sample for sample."""
    sets = load_autolab(autolab_root)
    return sets, export_lerobot(sets, tmp_path_factory.mktemp("export") / "autolab", action="velocity")


def test_lasa_round_trip_through_lerobot(lasa_timed, lasa_export):
    from lerobot.datasets.lerobot_dataset import LeRobotDataset

    target, barycenters = lasa_export
    dataset = LeRobotDataset("lfd/lasa", root=target, video_backend="pyav")
    demos = [demo for demos in lasa_timed for demo in demos]
    assert dataset.num_episodes == len(demos) + 1 and dataset.fps == 100
    assert set(dataset.meta.tasks.index) == {*LASA_SHAPES, "Angle/barycenter"}
    episodes = episodes_of(dataset)
    expected = [*lasa_timed[0], barycenters["Angle"], *lasa_timed[1], *lasa_timed[2]]
    for index, demo in enumerate(expected):
        episode = episodes[index]
        np.testing.assert_array_equal(episode["observation.state"], demo.x.astype(np.float32))
        np.testing.assert_array_equal(episode["observation.arc_length"].ravel(), demo.s.astype(np.float32))
        np.testing.assert_allclose(episode["timestamp"], np.arange(demo.n_samples) / 100, atol=1e-5)
        np.testing.assert_array_equal(episode["action"][:-1], demo.x[1:].astype(np.float32))  # next position


def test_lasa_round_trip_through_load_lerobot(lasa_timed, lasa_export):
    target, barycenters = lasa_export
    loaded = {demos.name: demos for demos in load_lerobot(target)}
    assert list(loaded) == ["Angle", "Angle/barycenter", "GShape", "Sine"]
    for original in lasa_timed:
        back = loaded[original.name]
        assert len(back) == len(original) and back.meta["fps"] == 100
        for demo, before in zip(back, original, strict=True):
            np.testing.assert_array_equal(demo.x, before.x.astype(np.float32))
            np.testing.assert_allclose(demo.t, before.t, atol=1e-5)
            np.testing.assert_allclose(demo.s, before.s, rtol=1e-6)
    np.testing.assert_array_equal(loaded["Angle/barycenter"][0].x, barycenters["Angle"].x.astype(np.float32))


def test_autolab_round_trip(autolab_export):
    from lerobot.datasets.lerobot_dataset import LeRobotDataset

    sets, target = autolab_export
    dataset = LeRobotDataset("lfd/autolab", root=target, video_backend="pyav")
    assert dataset.fps == 1000 and dataset.num_episodes == 6
    assert list(dataset.meta.tasks.index) == ["17"]
    assert "observation.arc_length" not in dataset.features  # raw data: arc length unknown
    assert dataset.features["observation.state"]["info"] == {"unit": "m"}  # load_autolab's meta["unit"]
    assert dataset.features["action"]["info"] == {"unit": "m/s", "mode": "velocity"}
    episodes = episodes_of(dataset)
    for index, demo in enumerate(sets[0]):
        np.testing.assert_array_equal(episodes[index]["observation.state"], demo.x.astype(np.float32))
        velocity = np.gradient(demo.x, demo.t, axis=0).astype(np.float32)
        np.testing.assert_allclose(episodes[index]["action"], velocity, rtol=1e-6, atol=1e-7)
    (back,) = load_lerobot(target)
    assert back.name == "17" and back.lengths == sets[0].lengths
    for demo, before in zip(back, sets[0], strict=True):
        np.testing.assert_array_equal(demo.x, before.x.astype(np.float32))
        np.testing.assert_allclose(demo.t, np.arange(before.n_samples) / 1000, atol=1e-5)
        assert demo.s is None


def test_load_lerobot_selects_episodes_and_runs_the_pipeline(autolab_export):
    _, target = autolab_export
    (subset,) = load_lerobot(target, episodes=[4, 1])
    assert subset.meta["episode_index"] == [1, 4]
    sampled = lfd.sample_set(subset, 0.005)  # a pipeline stage on LeRobot data
    assert all(demo.n_samples > 10 and demo.s is not None for demo in sampled)
    with pytest.raises(ValueError, match=r"episodes \[6\] are not among its 6"):
        load_lerobot(target, episodes=[0, 6])
    (single,) = load_lerobot(target, group_by=None)
    assert single.name == "autolab" and len(single) == 6


@pytest.mark.parametrize("fps", [0, -5, 2.5, float("nan")])
def test_bad_fps_is_refused_before_writing(tmp_path, fps):
    with pytest.raises(ValueError, match="fps"):
        export_lerobot(make_comanipulation(n_demos=1, n_samples=50), tmp_path / "data", fps=fps)
    assert list(tmp_path.iterdir()) == []


def test_uneven_or_mismatched_rate_names_the_demo(tmp_path):
    lasa = load_lasa("Angle")  # each demo has its own, non-integer rate
    with pytest.raises(DemoError, match=r"demo \d of 'Angle' \('Angle/\d'\): sampled at .* Hz.*re-time"):
        export_lerobot(lasa, tmp_path / "lasa")
    synthetic = make_comanipulation(n_demos=2, n_samples=50)  # 1 kHz
    with pytest.raises(DemoError, match="demo 0 of .*fps=250"):
        export_lerobot(synthetic, tmp_path / "synthetic", fps=250)
    assert list(tmp_path.iterdir()) == []


def test_unwritable_target_is_a_clear_error(tmp_path):
    blocker = tmp_path / "file"
    blocker.write_text("not a folder")
    with pytest.raises(OSError, match="cannot write to"):
        export_lerobot(make_comanipulation(n_demos=1, n_samples=50), blocker / "data")
    assert sorted(path.name for path in tmp_path.iterdir()) == ["file"]


def test_missing_state_key_lists_the_keys(autolab_export):
    _, target = autolab_export
    with pytest.raises(DemoError, match=r"no feature 'observation.position'.*'action'.*'observation.state'"):
        load_lerobot(target, state_key="observation.position")


def test_state_feature_of_wrong_shape_is_refused(tmp_path):
    from lerobot.datasets.lerobot_dataset import LeRobotDataset

    features = {"observation.pose": {"dtype": "float32", "shape": (2, 3), "names": None}}
    dataset = LeRobotDataset.create("test/pose", 10, features, root=tmp_path / "pose", use_videos=False)
    for _ in range(3):
        dataset.add_frame({"observation.pose": np.zeros((2, 3), np.float32), "task": "t"})
    dataset.save_episode()
    dataset.finalize()
    with pytest.raises(DemoError, match=r"'observation.pose' has dtype 'float32' and shape \(2, 3\)"):
        load_lerobot(tmp_path / "pose", state_key="observation.pose")


def test_not_a_dataset_folder(tmp_path):
    with pytest.raises(FileNotFoundError, match="meta/info.json"):
        load_lerobot(tmp_path)


def test_export_command_writes_spatially_sampled_synthetic_data(tmp_path):
    target = tmp_path / "cli"
    args = ["synthetic", str(target), "--n-demos", "3", "--n-samples", "400", "--ss", "0.005",
            "--timing", "trapezoidal", "--speed", "0.1", "--max-acceleration", "0.5", "--fps", "50",
            "--barycenter", "euclidean"]
    assert export_main(args) == 0
    loaded = {demos.name: demos for demos in load_lerobot(target)}
    (name,) = [name for name in loaded if not name.endswith("/barycenter")]
    assert len(loaded[name]) == 3 and len(loaded[f"{name}/barycenter"]) == 1
    for demo in loaded[name]:
        speed = np.linalg.norm(np.diff(demo.x, axis=0), axis=1) * 50
        assert speed.max() <= 0.1 * (1 + 1e-3)  # float32 positions
        assert demo.s is not None and np.allclose(np.diff(demo.t), 0.02, atol=1e-5)
    with pytest.raises(FileExistsError, match="--overwrite"):
        export_main(args)


def test_export_command_resamples_raw_lasa_in_time(tmp_path):
    target = tmp_path / "lasa"
    assert export_main(["lasa", str(target), "--shapes", "Angle", "--fps", "100"]) == 0
    (back,) = load_lerobot(target)
    original = load_lasa("Angle")[0]
    assert back.name == "Angle" and len(back) == 7 and back.meta["fps"] == 100
    for demo, before in zip(back, original, strict=True):
        assert abs(demo.duration - before.duration) < 0.01
        np.testing.assert_allclose(demo.x[0], before.x[0], atol=1e-6)


def test_sets_of_different_dimensions_are_refused(tmp_path):
    flat = DemoSet.from_arrays([np.zeros((10, 2)) + np.arange(10)[:, None]], ts=[np.arange(10) / 10], name="flat")
    tall = DemoSet.from_arrays([np.zeros((10, 3)) + np.arange(10)[:, None]], ts=[np.arange(10) / 10], name="tall")
    with pytest.raises(DemoError, match="one state shape"):
        export_lerobot([flat, tall], tmp_path / "data")


def lerobot_dataset(root: Path, features: dict, episodes: list[list[dict]], fps: int = 10, **options) -> Path:
    """A dataset written by lerobot itself (create, add_frame, save_episode, finalize); episodes of frame dicts."""
    from lerobot.datasets.lerobot_dataset import LeRobotDataset

    dataset = LeRobotDataset.create(f"test/{root.name}", fps, features, root=root, video_backend="pyav",
                                    **{"use_videos": False, **options})
    for frames in episodes:
        for frame in frames:
            dataset.add_frame(frame)
        dataset.save_episode()
    dataset.finalize()
    return root


@pytest.fixture(scope="module")
def lasa_30_export(tmp_path_factory):
    """All 30 LASA shapes, raw, resampled in time at 10 Hz: 210 episodes of different shapes."""
    sets = [demos.map(lambda demo: resample_at_rate(demo, 10)) for demos in load_lasa()]
    return sets, export_lerobot(sets, tmp_path_factory.mktemp("export") / "lasa30")


def test_stats_are_exact_over_all_frames(lasa_30_export):
    """Oracle: numpy over every frame as lerobot's own reader returns it (quantiles: numpy's linear definition)."""
    from lerobot.datasets.compute_stats import DEFAULT_QUANTILES
    from lerobot.datasets.lerobot_dataset import LeRobotDataset

    sets, target = lasa_30_export
    dataset = LeRobotDataset("lfd/lasa30", root=target, video_backend="pyav")
    assert len(sets) == 30 and dataset.num_episodes == 210
    table = dataset.hf_dataset.with_format("numpy")[:]
    for key in ("observation.state", "action", "timestamp", "frame_index", "index", "episode_index"):
        values = np.asarray(table[key], dtype=np.float64).reshape(dataset.num_frames, -1)
        stats = dataset.meta.stats[key]
        assert stats["count"].tolist() == [dataset.num_frames]
        for name, expected in [("min", values.min(0)), ("max", values.max(0)), ("mean", values.mean(0)),
                               ("std", values.std(0))]:
            np.testing.assert_allclose(stats[name], expected, rtol=1e-12, err_msg=f"{key} {name}")
        for q in DEFAULT_QUANTILES:
            np.testing.assert_allclose(stats[f"q{round(q * 100):02d}"], np.quantile(values, q, axis=0), rtol=1e-12,
                                       err_msg=f"{key} q{q}")
    state = np.asarray(table["observation.state"], dtype=np.float64)
    stats = dataset.meta.stats["observation.state"]
    outside = np.mean((state < stats["q01"]) | (state > stats["q99"]), axis=0)
    assert np.all(outside <= 0.021)  # 1 % below q01 and 1 % above q99, per dimension


def test_environment_state_is_phase_and_distance_to_goal(lasa_timed, tmp_path):
    """Oracle: the definitions, from each demo's own arrays: (s - s_0) / (s_N - s_0) and ||x_N - x||."""
    from lerobot.datasets.lerobot_dataset import LeRobotDataset

    target = export_lerobot(lasa_timed[:1], tmp_path / "env", environment_state="arc_length", robot_type="pen",
                            names={"observation.state": ["u", "v"], "action": ["next_u", "next_v"]})
    dataset = LeRobotDataset("lfd/env", root=target, video_backend="pyav")
    features = dataset.meta.features
    assert features["observation.environment_state"]["names"] == ["arc_length_phase", "distance_to_goal"]
    assert features["observation.state"]["names"] == ["u", "v"] and features["action"]["names"] == ["next_u", "next_v"]
    assert features["observation.state"]["info"] == {"unit": "unit box"} and dataset.meta.robot_type == "pen"
    for index, demo in episodes_of(dataset).items():
        before = lasa_timed[0][index]
        phase = (before.s - before.s[0]) / (before.s[-1] - before.s[0])
        np.testing.assert_allclose(demo["observation.environment_state"][:, 0], phase, rtol=1e-6, atol=1e-7)
        np.testing.assert_allclose(demo["observation.environment_state"][:, 1],
                                   np.linalg.norm(before.x - before.x[-1], axis=1), rtol=1e-6, atol=1e-6)


def test_names_and_robot_type_survive_import_export_and_merge(tmp_path):
    from lerobot.datasets.dataset_tools import merge_datasets
    from lerobot.datasets.lerobot_dataset import LeRobotDataset

    joints = [f"panda_joint{i}" for i in range(1, 8)]
    features = {"observation.state": {"dtype": "float32", "shape": (7,), "names": joints},
                "action": {"dtype": "float32", "shape": (7,), "names": [f"{joint}.target" for joint in joints]}}
    rng = np.random.default_rng(0)
    paths = [np.cumsum(rng.normal(size=(30, 7)), axis=0).astype(np.float32) for _ in range(2)]
    original = lerobot_dataset(tmp_path / "panda", features,
                               [[{"observation.state": row, "action": row, "task": "wipe"} for row in path]
                                for path in paths], robot_type="panda")
    (imported,) = load_lerobot(original)
    assert imported.meta["robot_type"] == "panda" and imported.meta["names"]["observation.state"] == joints
    assert lfd.sample_set(imported, 0.5).meta["robot_type"] == "panda"  # carried through a pipeline stage
    again = export_lerobot(imported, tmp_path / "again")
    # (its action, the commanded target, is not lfd's next state: renamed, so it merges with lfd's exports only;
    # tests/test_trust_lerobot.py checks that the original refuses the merge)
    twice = export_lerobot(load_lerobot(again)[0], tmp_path / "twice")
    merged = merge_datasets([LeRobotDataset("lfd/again", root=again), LeRobotDataset("lfd/twice", root=twice)],
                            "test/merged", output_dir=tmp_path / "merged")
    assert merged.num_episodes == 4 and merged.meta.robot_type == "panda"
    assert merged.meta.features["observation.state"]["names"] == joints


GROUPING = textwrap.dedent("""
    import json, os, sys, warnings
    os.environ["HF_HUB_OFFLINE"] = "1"
    from pathlib import Path
    import numpy as np
    from lerobot.datasets.lerobot_dataset import LeRobotDataset
    from lfd.lerobot import load_lerobot

    root = Path(sys.argv[1])
    features = {"observation.state": {"dtype": "float32", "shape": (2,), "names": ["x", "y"]}}
    dataset = LeRobotDataset.create("test/tasks", 10, features, root=root, use_videos=False)
    for tasks in (["reach"] * 5 + ["place"] * 5, ["place"] * 10, ["reach"] * 10):
        for i, task in enumerate(tasks):
            dataset.add_frame({"observation.state": np.array([i, i * i], np.float32), "task": task})
        dataset.save_episode()
    dataset.finalize()
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        sets = load_lerobot(root)
    print(json.dumps({"groups": [[s.name, s.meta["episode_index"]] for s in sets],
                      "warnings": [str(w.message) for w in caught if "several tasks" in str(w.message)]}))
""")


def test_multi_task_episode_groups_by_its_first_frame_under_any_hash_seed(tmp_path):
    """lerobot stores an episode's tasks as list(set(tasks)): its order follows PYTHONHASHSEED (1 and 2 differ)."""
    runs = {seed: subprocess.Popen([sys.executable, "-c", GROUPING, str(tmp_path / f"seed{seed}")],
                                   env={**os.environ, "PYTHONHASHSEED": seed}, stdout=subprocess.PIPE,
                                   stderr=subprocess.PIPE, text=True) for seed in ("1", "2")}
    results = {}
    for seed, process in runs.items():
        out, err = process.communicate(timeout=300)
        assert process.returncode == 0, err[-2000:]
        results[seed] = json.loads(out.strip().splitlines()[-1])
    for result in results.values():
        assert result["groups"] == [["reach", [0, 2]], ["place", [1]]]
        assert len(result["warnings"]) == 1 and "episodes [0]" in result["warnings"][0]


def test_dataset_without_its_videos_imports(tmp_path):
    features = {"observation.state": {"dtype": "float32", "shape": (2,), "names": ["x", "y"]},
                "observation.images.cam": {"dtype": "video", "shape": (64, 64, 3),
                                           "names": ["height", "width", "channels"]}}
    rng = np.random.default_rng(0)
    paths = [np.cumsum(rng.normal(size=(6, 2)), axis=0).astype(np.float32) for _ in range(2)]
    root = lerobot_dataset(tmp_path / "camera", features,
                           [[{"observation.state": row, "observation.images.cam": rng.integers(0, 256, (64, 64, 3),
                                                                                            dtype=np.uint8),
                              "task": "look"} for row in path] for path in paths], use_videos=True)
    assert list((root / "videos").rglob("*.mp4"))
    shutil.rmtree(root / "videos")
    (back,) = load_lerobot(root)
    assert back.name == "look" and back.meta["episode_index"] == [0, 1]
    for demo, path in zip(back, paths, strict=True):
        np.testing.assert_array_equal(demo.x, path)
        np.testing.assert_allclose(demo.t, np.arange(6) / 10, atol=1e-6)


def test_paths_and_repo_ids(tmp_path, monkeypatch, autolab_export):
    _, target = autolab_export
    missing = tmp_path / "nowhere"
    monkeypatch.chdir(tmp_path)
    for given in (missing, str(missing), "./nowhere", "deeper/than/a-repo-id", "nowhere", "~/nowhere-lfd"):
        with pytest.raises(FileNotFoundError, match=r"^no LeRobot dataset at /"):
            load_lerobot(given)
    (tmp_path / "file.txt").write_text("not a dataset")
    with pytest.raises(FileNotFoundError, match="file.txt: not a folder"):
        load_lerobot("file.txt")
    with pytest.raises(FileNotFoundError, match=r"LeRobot dataset 'someone/absent'.*Hub.*write ./someone/absent"):
        load_lerobot("someone/absent")  # namespace/name, not here: the Hub (offline in tests) is asked
    monkeypatch.chdir(target.parent.parent)
    (relative,) = load_lerobot(f"{target.parent.name}/{target.name}")  # an existing folder shaped like a repo id
    assert len(relative) == 6


@pytest.mark.parametrize(("options", "error", "message"), [
    ({"environment_state": "arc_length"}, DemoError,
     r"environment_state='arc_length' needs every episode's arc length, and demo 0 of .* has none"),
    ({"names": {"observation.state": ["x", "y", "z"]}}, ValueError,
     r"names of 'observation.state': 3 given, but the feature has 2 dimension"),
    ({"names": {"observation.pose": ["x", "y"]}}, ValueError, r"names given for \['observation.pose'\]"),
    ({"robot_type": 7}, TypeError, "robot_type must be a string, got int 7"),
    ({"environment_state": "phase"}, ValueError, "environment_state must be one of"),
])
def test_bad_options_are_refused_before_writing(tmp_path, options, error, message):
    with pytest.raises(error, match=message):
        export_lerobot(make_comanipulation(n_demos=1, n_samples=50), tmp_path / "data", **options)
    assert list(tmp_path.iterdir()) == []


def test_demo_objects_and_fractional_episodes_are_refused(tmp_path, autolab_export):
    with pytest.raises(TypeError, match="pass DemoSet objects"):
        export_lerobot(list(make_comanipulation(n_demos=2, n_samples=50)), tmp_path / "data")
    assert list(tmp_path.iterdir()) == []
    with pytest.raises(ValueError, match=r"episodes must be integer indices, got \[1.5\]"):
        load_lerobot(autolab_export[1], episodes=[1.5])


def test_two_sets_with_one_name_warn(tmp_path):
    sets = [make_comanipulation(n_demos=1, n_samples=50, seed=seed) for seed in (0, 1)]
    with pytest.warns(UserWarning, match="several sets are named"):
        target = export_lerobot(sets, tmp_path / "data")
    (back,) = load_lerobot(target)
    assert len(back) == 2


def test_image_dataset_written_beside_an_export_keeps_its_images(tmp_path):
    """lfd's writer skips lerobot's image embedding on its own object only: another thread's images survive."""
    from lerobot.datasets.lerobot_dataset import LeRobotDataset

    images = np.random.default_rng(0).integers(0, 256, size=(4, 8, 8, 3), dtype=np.uint8)
    features = {"observation.image": {"dtype": "image", "shape": (8, 8, 3), "names": ["height", "width", "channels"]}}
    errors = []

    def write_images() -> None:
        try:
            lerobot_dataset(tmp_path / "images", features, [[{"observation.image": image, "task": "look"}
                                                             for image in images]])
        except Exception as error:  # noqa: BLE001 - reported by the assertion below
            errors.append(error)

    def beside(done, total):
        if done == 1:  # in the middle of the export: lfd's writer is live
            thread = threading.Thread(target=write_images)
            thread.start()
            thread.join()

    export_lerobot(make_comanipulation(n_demos=2, n_samples=50), tmp_path / "export", progress=beside)
    assert errors == []
    assert not list((tmp_path / "images").rglob("*.png"))  # lerobot removed its PNGs: the bytes are in the table
    dataset = LeRobotDataset("test/images", root=tmp_path / "images", video_backend="pyav")
    for index, image in enumerate(images):
        stored = dataset[index]["observation.image"].numpy().transpose(1, 2, 0)
        np.testing.assert_array_equal(np.round(stored * 255).astype(np.uint8), image)


def test_export_command_writes_names_robot_type_and_environment_state(tmp_path):
    target = tmp_path / "cli"
    assert export_main(["synthetic", str(target), "--n-demos", "2", "--n-samples", "100", "--names", "east", "north",
                        "--robot-type", "panda", "--environment-state", "time"]) == 0
    info = json.loads((target / "meta" / "info.json").read_text())
    assert info["robot_type"] == "panda" and info["features"]["observation.state"]["names"] == ["east", "north"]
    assert info["features"]["observation.environment_state"]["names"] == ["time_phase", "distance_to_goal"]


@pytest.mark.parametrize(("args", "message"), [
    (["--fps", "0"], "--fps must be a positive integer"),
    (["--names", "a", "b", "c"], "--names: 3 given, but the positions have 2 dimensions"),
    (["--environment-state", "arc_length"], "--environment-state arc_length needs --ss"),
    (["--ss", "0.005", "--timing", "minimum-jerk"], "--timing minimum-jerk needs --duration"),
    (["--barycenter", "nope"], "--barycenter: unknown method 'nope'"),
])
def test_export_command_refuses_bad_flags(tmp_path, capsys, args, message):
    with pytest.raises(SystemExit) as exit_:
        export_main(["synthetic", str(tmp_path / "data"), "--n-demos", "1", "--n-samples", "50", *args])
    assert exit_.value.code == 2 and message in capsys.readouterr().err
    assert list(tmp_path.iterdir()) == []


def test_export_command_names_the_flags_for_raw_lasa(tmp_path):
    with pytest.raises(DemoError, match=r"demo 0 of 'Angle'.*pass --fps HZ .* or --ss DELTA") as error:
        export_main(["lasa", str(tmp_path / "lasa"), "--shapes", "Angle"])
    assert "lfd.retime" not in str(error.value) and "\n" not in str(error.value)
    assert list(tmp_path.iterdir()) == []
