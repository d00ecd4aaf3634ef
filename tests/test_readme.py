"""The README's examples run as written: every ```python block in a fresh interpreter, in an empty folder holding
the files it names (bags and recordings written here with rosbags' own writer), and the numbers the README states
about them are checked against what the code gives. Every ``lfd-export`` command line parses, and every ``lfd``
line's overrides compose with Hydra. Oracles: the README's own text."""

from __future__ import annotations

import json
import os
import re
import shlex
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from test_rosbag import _header, _messages, _recording, _store, write_bag

ROOT = Path(__file__).resolve().parents[1]
README = (ROOT / "README.md").read_text()
BLOCKS = re.findall(r"```(\w+)\n(.*?)```", README, flags=re.S)
#: Python blocks that are sketches around a user's own robot or policy (``robot``, ``policy``), not runnable alone;
#: every other block runs here.
SKETCHES = ("PhasePolicy(policy", "for t, x in robot:")
PYTHON = [code for kind, code in BLOCKS if kind == "python" and not any(marker in code for marker in SKETCHES)]


def _block(marker: str) -> str:
    (code,) = [code for code in PYTHON if marker in code]
    return code


def _run(code: str, cwd: Path, report: str) -> dict:
    """The block then ``report`` (code printing a JSON line) in a fresh interpreter; the JSON it printed."""
    env = {**os.environ, "PYTHONPATH": str(ROOT), "HF_HUB_OFFLINE": "1", "MPLBACKEND": "Agg"}
    done = subprocess.run([sys.executable, "-c", code + "\nimport json\n" + report], cwd=cwd, env=env,
                          capture_output=True, text=True, timeout=600)
    assert done.returncode == 0, done.stderr[-3000:]
    return json.loads(done.stdout.strip().splitlines()[-1])


def test_every_python_block_is_tested():
    assert len(PYTHON) == 3
    for marker in ("optimal_delta", "export_lerobot", "load_rosbag"):
        _block(marker)


def test_the_notebook_example_and_its_numbers(tmp_path):
    got = _run(_block("optimal_delta"), tmp_path, "print(json.dumps({'n': len(angle), 'shape': angle[0].x.shape, "
               "'barycenter': alignment.barycenter.shape, 'best': [best.delta, best.hausdorff, best.converged], "
               "'metrics': sorted(alignment_metrics(alignment, sampled))}))")
    n, samples, dims = (int(v) for v in re.search(r"# (\d+) demos x (\d+) x (\d+)", README).groups())
    assert [got["n"], *got["shape"]] == [n, samples, dims]
    rows, columns = (int(v) for v in re.search(r"# \((\d+), (\d+)\): the skill", README).groups())
    assert got["barycenter"] == [rows, columns]
    delta, hausdorff, converged = re.search(r"best\.converged +# ([\d.]+), ([\d.]+), (True|False)", README).groups()
    assert got["best"][0] == pytest.approx(float(delta), abs=5e-4)
    assert got["best"][1] == pytest.approx(float(hausdorff), abs=5e-5)
    assert got["best"][2] == (converged == "True")
    assert {"rho", "entropy", "sncsd", "l2"} <= set(got["metrics"])


def test_the_lerobot_example(tmp_path):
    got = _run(_block("export_lerobot"), tmp_path, "print(json.dumps({'tasks': [g.name for g in groups], "
               "'demos': [len(g) for g in groups], 'arc': all(d.s is not None for g in groups for d in g)}))")
    assert got["tasks"] == ["Angle", "Sshape"] and got["arc"]  # the two shapes asked for, with their arc length
    assert got["demos"] == [7, 7]
    assert (tmp_path / "datasets" / "lasa_lerobot" / "meta" / "info.json").is_file()


def _tf_bag(path: Path, x: np.ndarray, stamps: np.ndarray, received: np.ndarray) -> Path:
    """A ROS 2 bag whose /tf moves tool0 in world (the README's frames)."""
    store = _store(2)
    types = store.types
    transforms = [(i, types["tf2_msgs/msg/TFMessage"](transforms=[types["geometry_msgs/msg/TransformStamped"](
        header=_header(store, stamps[i], "world", i), child_frame_id="tool0",
        transform=types["geometry_msgs/msg/Transform"](translation=types["geometry_msgs/msg/Vector3"](*x[i]),
                                                       rotation=types["geometry_msgs/msg/Quaternion"](0, 0, 0, 1)))]))
        for i in range(len(x))]
    return write_bag(path, {"/tf": ("tf2_msgs/msg/TFMessage", transforms)}, received)


def test_the_own_demonstrations_example(tmp_path):
    x, stamps, received, motions = _recording()
    write_bag(tmp_path / "my_demos.bag", _messages(_store(1), x, stamps), received, ros=1)
    _tf_bag(tmp_path / "run_2026_12_16", x, stamps, received)
    (tmp_path / "bags").mkdir()
    for name in ("a", "b"):
        write_bag(tmp_path / "bags" / name, {"/joint_states": _messages(_store(2), x, stamps)["/joint_states"]},
                  received)
    for skill in ("pour", "wipe"):
        (tmp_path / "my_skills" / skill).mkdir(parents=True)
        for demo in range(2):
            lines = ["t,x,y,z"] + [f"{i / 100},{a},{b},{c}" for i, (a, b, c) in enumerate(x[:300].tolist())]
            (tmp_path / "my_skills" / skill / f"demo{demo}.csv").write_text("\n".join(lines) + "\n")
    got = _run(_block("load_rosbag"), tmp_path, "print(json.dumps({'groups': [g.name for g in groups], "
               "'joints': len(demos), 'dims': demos.n_dims}))")
    assert got == {"groups": ["pour", "wipe"], "joints": 2, "dims": 3}  # the last demos: 2 bags of j1, j2, j3


def _command_lines(program: str) -> list[str]:
    lines = []
    for kind, code in BLOCKS:
        if kind == "bash":
            for line in code.replace("\\\n", " ").splitlines():
                if line.startswith(program + " "):
                    lines.append(line.split("  #")[0].strip())
    return lines


def test_every_lfd_export_line_parses():
    from lfd.lerobot.command import _parser

    lines = _command_lines("lfd-export")
    assert len(lines) >= 3
    for line in lines:
        _parser().parse_args(shlex.split(line)[1:])  # a wrong flag exits 2 here


def test_every_lfd_line_composes():
    from hydra import compose, initialize_config_dir

    from lfd.cli import conf_dir

    lines = [line for line in _command_lines("lfd") if not line.startswith("lfd-")]
    assert len(lines) >= 3
    with initialize_config_dir(config_dir=str(conf_dir()), version_base=None):
        for line in lines:
            overrides = [word for word in shlex.split(line)[1:] if word != "-m"]
            compose(config_name="config", overrides=overrides)
