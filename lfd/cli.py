"""Command-line entry points, thin: ``lfd`` (a Hydra app running one pipeline), ``lfd-report``, ``lfd-export``.

``lfd`` composes ``conf/`` (one group per stage kind, ``experiment=`` presets), builds each stage through
:func:`lfd.pipeline.instantiate`, runs :class:`lfd.pipeline.Pipeline` and writes everything into Hydra's output
folder. ``lfd -m experiment=t2`` runs a comparison as a sweep; ``lfd-report PATH`` turns a run or a sweep into a
Markdown report.

All three print a user error (a bad value, a missing file) as one line naming the command-line key or flag, with no
traceback unless ``LFD_DEBUG=1``, and exit with one of these codes:

==== =======================================================================================================
0    every group of every job succeeded (``lfd-report``, ``lfd-export``: the report or dataset was written)
1    the run finished but some groups or jobs failed (their errors are in ``metrics.csv`` and the report), or
     stopped after some groups because a file could not be written (a full disk: the file is named); for
     ``lfd-report``: the report is partial (runs incomplete or missing, or files left out: named on stderr)
2    the configuration or the input is wrong (a bad override or value, a missing or empty dataset, a folder
     that already holds a run or is in use, a resume with other overrides); nothing was run
3    an unexpected error (a bug: ``LFD_DEBUG=1`` shows the traceback)
130  interrupted by SIGINT (Ctrl-C); 143: by SIGTERM. Every worker is stopped, the folder can be resumed.
==== =======================================================================================================
"""

from __future__ import annotations

import copy
import difflib
import hashlib
import os
import shlex
import signal
import sys
import traceback
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path

from lfd._progress import say

__all__ = [
    "EXIT_FAILED",
    "EXIT_INTERNAL",
    "EXIT_OK",
    "EXIT_USAGE",
    "RunGuard",
    "build_pipeline",
    "conf_dir",
    "export_main",
    "main",
    "report_main",
    "run",
    "run_command",
]

EXIT_OK, EXIT_FAILED, EXIT_USAGE, EXIT_INTERNAL = 0, 1, 2, 3
#: Errors that are the user's to fix (a value, a path, a folder): one line, exit code 2.
USER_ERRORS = (ValueError, OSError, KeyError, LookupError)


def _debug() -> bool:
    return os.environ.get("LFD_DEBUG", "") not in ("", "0")


def _message(error: BaseException) -> str:
    text = str(error.args[0]) if isinstance(error, KeyError) and error.args else str(error)
    return " ".join(text.split()) or type(error).__name__


def _report_error(program: str, error: BaseException) -> int:
    """Print ``error`` as a user sees it; the exit code it calls for."""
    if _debug():
        traceback.print_exception(error)
    if isinstance(error, USER_ERRORS):
        say(f"{program}: {_message(error)}", sys.stderr)
        return EXIT_USAGE
    hint = "" if _debug() else " (LFD_DEBUG=1 shows the traceback)"
    say(f"{program}: internal error: {type(error).__name__}: {_message(error)}{hint}", sys.stderr)
    return EXIT_INTERNAL


def run_command(program: str, function: Callable[[], int | None]) -> None:
    """Run an entry point's body and exit with its code; user errors as one line (see the module's exit codes)."""
    try:
        code = function()
    except SystemExit:
        raise
    except KeyboardInterrupt as interrupt:
        print(f"{program}: interrupted", file=sys.stderr)
        code = 128 + getattr(interrupt, "signal", signal.SIGINT)
    except Exception as error:  # noqa: BLE001 - every error reaches the user as a line, never as a traceback
        code = _report_error(program, error)
    sys.exit(code or EXIT_OK)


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


@dataclass
class _Session:
    """What the main process of ``lfd`` knows about the run in progress (for the exit code and interruptions)."""

    mode: str = ""  # "run" or "multirun" once Hydra starts it
    folder: Path | None = None
    resume: str = ""  # the command that finishes the run
    jobs: int | None = None  # a sweep's expected jobs
    outcome: int | None = None  # a single run's exit code, set by its task
    lock: Path | None = None  # the folder's lock, held by the main process until it exits
    created: bool = False  # the main process created the folder (removed again when left empty)


_SESSION = _Session()

#: The configs of the jobs of the sweep that this process last checked (:func:`_check_jobs`), as the launcher
#: composes them (``ConfigLoader.load_sweep_config``): overrides (a tuple) -> config. A launcher that runs the jobs
#: in this process's pool may hand them on instead of composing each job again (scripts/reproduce.py does).
SWEEP_CONFIGS: dict = {}


def _is_resume(override: str) -> bool:
    return override.lstrip("+~").split("=", 1)[0] == "resume"


def _resume_command(config, multirun: bool, folder: Path) -> str:
    task = [item for item in config.hydra.overrides.task if not _is_resume(item)]
    dir_key = "hydra.sweep.dir" if multirun else "hydra.run.dir"
    folders = ("hydra.run.dir", "hydra.sweep.dir", "hydra.mode")
    hydra = [item for item in config.hydra.overrides.hydra if not item.startswith(folders)]
    words = ["lfd", *(["-m"] if multirun else []), *task, *hydra, f"{dir_key}={folder}", "resume=true"]
    return " ".join(shlex.quote(str(word)) for word in words)


def _holds_run(folder: Path) -> bool:
    from lfd.pipeline import OutputExists, refuse_existing_run

    try:
        refuse_existing_run(folder)
    except OutputExists:
        return True
    return False


def _refuse(message: str) -> None:
    print(f"lfd: {message}", file=sys.stderr)
    raise SystemExit(EXIT_USAGE)


def _take_lock(folder: Path) -> None:
    """Hold ``FOLDER/.lfd-lock`` until this process exits: a second ``lfd`` in the folder is refused."""
    from lfd.lock import Locked, acquire

    _SESSION.created = not folder.exists()
    folder.mkdir(parents=True, exist_ok=True)
    lock = folder / ".lfd-lock"
    try:
        acquire(lock, f"another lfd (PID {{pid}}) is running in {folder}; wait until it ends (its lock is {lock})")
    except Locked as error:
        _refuse(str(error))
    _SESSION.lock = lock


def _let_go() -> None:
    """Release the folder's lock; remove the folder if this process created it and left it empty."""
    from lfd.lock import release

    if _SESSION.lock is None:
        return
    release(_SESSION.lock)
    if _SESSION.created:
        try:
            _SESSION.lock.parent.rmdir()
        except OSError:
            pass
    _SESSION.lock = None


def _what(overrides) -> list[str]:
    """The overrides that say what a run computes (no ``resume``, no ``runner.*``), sorted."""
    from lfd.report.runs import job_key

    return list(job_key([str(item) for item in overrides]))


def _task_config(config):
    """The job's config without its ``hydra`` node (what the task function gets)."""
    from omegaconf import OmegaConf

    return OmegaConf.masked_copy(config, [key for key in config if key != "hydra"])


def _check_single_resume(config, folder: Path) -> None:
    """Refuse a resume whose overrides or configuration differ from the run in ``folder`` (before Hydra writes)."""
    from omegaconf import OmegaConf

    from lfd.pipeline.runner import read_state

    state = read_state(folder)
    if state is None or state.get("state") == "refused":
        return
    record = folder / ".hydra" / "overrides.yaml"
    old = _what(OmegaConf.load(record)) if record.is_file() else None
    new = _what(config.hydra.overrides.task)
    if old is not None and old != new:
        _refuse(f"{folder} holds a run of other overrides ({' '.join(old) or 'none'}); resume it with those, not "
                f"{' '.join(new) or 'none'}; nothing was changed")
    if state.get("signature") not in (None, _signature(_task_config(config))):
        _refuse(f"{folder} holds a run of another configuration (conf/ changed since?); resume it with the config "
                "it was started with; nothing was changed")


def _check_stages(config) -> None:
    """Build every stage node of a job's config as :func:`lfd.pipeline.instantiate` does, for its checks: a value no
    stage could use, or an argument its class refuses (``resample.delta=-1: must be > 0``), raises
    :class:`~lfd.pipeline.instantiate.ConfigError`. Other refusals (a missing file) are the job's to report."""
    from lfd._arguments import ArgumentError
    from lfd.pipeline.instantiate import ConfigError, instantiate

    prefixes = list(config.get("allowed_targets") or [])
    nodes = [(key, config.get(key)) for key in ("dataset", "resample", "align")]
    nodes += [(f"metrics.{name}", node) for name, node in (config.get("metrics") or {}).items()]
    for key, node in nodes:
        if node is None:
            continue
        try:
            instantiate(node, prefixes=prefixes, key=key)
        except ConfigError as error:
            if error.__cause__ is None or isinstance(error.__cause__, ArgumentError):
                raise
        except ValueError:  # a target outside the allow-list: the job reports it
            pass


def _check_jobs(config, jobs: list[list[str]] | None, folder: Path, resume: bool) -> None:
    """Before any job runs: refuse a sweep whose ``jobs`` (:func:`lfd.report.runs.sweep_jobs` of ``config``) differ
    from the sweep it resumes, or any job whose config is bad (an override Hydra cannot apply, a value every group
    would fail with), or a job folder of another configuration."""
    from hydra.core.global_hydra import GlobalHydra
    from omegaconf import OmegaConf, open_dict

    from lfd.pipeline.instantiate import check_runner
    from lfd.pipeline.runner import read_state
    from lfd.report.runs import sweep_jobs

    SWEEP_CONFIGS.clear()
    if jobs is None:  # another sweeper: its jobs are its own
        return
    loader = GlobalHydra.instance().config_loader()
    record = folder / "multirun.yaml"
    if resume and record.is_file():
        try:
            old = sweep_jobs(OmegaConf.load(record))
        except Exception as error:  # noqa: BLE001 - a record that cannot be read cannot be resumed
            _refuse(f"{record} cannot be read ({type(error).__name__}); this sweep cannot be resumed")
        if old is not None and [_what(job) for job in old] != [_what(job) for job in jobs]:
            different = next((number for number, (a, b) in enumerate(zip(old, jobs)) if _what(a) != _what(b)),
                             min(len(old), len(jobs)))
            was = " ".join(_what(old[different])) if different < len(old) else "no job"
            now = " ".join(_what(jobs[different])) if different < len(jobs) else "no job"
            _refuse(f"{folder} holds a sweep of {len(old)} jobs of other overrides (job {different} was: {was}; now: "
                    f"{now}); resume it with the overrides it was started with; nothing was changed")
    numbered = str(OmegaConf.to_container(config.hydra.sweep, resolve=False).get("subdir")) == "${hydra.job.num}"
    for number, job in enumerate(jobs):
        where = f"job {number} ({' '.join(_what(job)) or 'no overrides'})"
        try:  # as the launcher composes the job (hydra_joblib_launcher's execute_job), so the config can be reused
            composed = loader.load_sweep_config(master_config=config, sweep_overrides=list(job))
        except Exception as error:  # noqa: BLE001 - Hydra's refusal of an override, told as one line
            lines = _explain_overrides(list(job)) or [_first_line(str(error))]
            _refuse(f"{where}: {lines[0]}; nothing was run")
        SWEEP_CONFIGS[tuple(job)] = composed
        task = copy.deepcopy(composed)  # the task's config: without the hydra node, as Hydra's run_job hands it
        with open_dict(task):
            del task["hydra"]
        try:
            check_runner(task.get("runner"))
            _check_stages(task)
        except ValueError as error:
            _refuse(f"{where}: {_message(error)}; nothing was run")
        if resume and numbered:
            try:
                state = read_state(folder / str(number))
            except ValueError as error:
                _refuse(f"{error}; nothing was run")
            if state is not None and state.get("signature") not in (None, _signature(task)):
                _refuse(f"{folder / str(number)} holds a run of another configuration than {where}; resume it with "
                        "the config it was started with; nothing was changed")


class RunGuard:
    """Check the output folder before Hydra writes anything; note what the main process needs on an interrupt.

    A folder that holds a run is refused (``resume=true`` finishes it instead); a folder left by a start that failed
    before any work is not. A single run is refused in (or inside) a sweep folder, a sweep in a single run's folder.
    Hydra turns exceptions raised in callbacks into warnings, so this one exits (``SystemExit``, code 2). A Hydra
    callback by its methods (not a subclass of ``hydra.experimental.callback.Callback``: ``lfd.cli`` imports no
    Hydra before ``main`` has installed its signal handlers).
    """

    def on_run_end(self, config, **kwargs) -> None:
        pass

    def on_multirun_end(self, config, **kwargs) -> None:
        pass

    def on_job_start(self, config, **kwargs) -> None:
        pass

    def on_job_end(self, config, **kwargs) -> None:
        pass

    def on_run_start(self, config, **kwargs) -> None:
        _STDERR.release()
        folder = Path(config.hydra.run.dir).absolute()
        for sweep in (folder, folder.parent):
            if (sweep / "multirun.yaml").exists():
                _refuse(f"{sweep} is a sweep folder (multirun.yaml); a single run cannot go into it: choose another "
                        "hydra.run.dir")
        _take_lock(folder)
        if not config.get("resume") and _holds_run(folder):
            _refuse(f"output folder {folder} already holds a run; runs are never overwritten: finish it with "
                    f"resume=true, or choose another hydra.run.dir")
        from lfd.pipeline.instantiate import check_runner

        try:
            if config.get("resume"):
                _check_single_resume(config, folder)
            check_runner(config.get("runner"))
        except ValueError as error:
            _refuse(_message(error))
        _SESSION.mode, _SESSION.folder = "run", folder
        _SESSION.resume = _resume_command(config, False, folder)

    def on_multirun_start(self, config, **kwargs) -> None:
        from lfd.report.runs import sweep_jobs

        _STDERR.release()
        folder = Path(config.hydra.sweep.dir).absolute()
        if (folder / "metrics.csv").exists() or (folder / "run.json").exists() or (folder / ".hydra").is_dir():
            _refuse(f"{folder} holds a single run; a sweep cannot go into it: choose another hydra.sweep.dir")
        _take_lock(folder)
        if not config.get("resume") and folder.is_dir():
            if any(_holds_run(job) for job in folder.iterdir() if job.is_dir()):
                _refuse(f"sweep folder {folder} already holds a sweep; runs are never overwritten: finish it with "
                        "resume=true, or choose another hydra.sweep.dir")
        launcher_jobs = (config.hydra.get("launcher") or {}).get("n_jobs")
        if launcher_jobs is not None and (isinstance(launcher_jobs, bool) or not isinstance(launcher_jobs, int)
                                          or launcher_jobs == 0):
            _refuse(f"hydra.launcher.n_jobs={launcher_jobs}: must be an integer >= 1 (or negative: all cores but "
                    "|n_jobs| - 1); nothing was run")
        jobs = sweep_jobs(config)
        _check_jobs(config, jobs, folder, bool(config.get("resume")))
        _SESSION.mode, _SESSION.folder, _SESSION.jobs = "multirun", folder, None if jobs is None else len(jobs)
        _SESSION.resume = _resume_command(config, True, folder)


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
    """The :class:`~lfd.pipeline.Pipeline` a composed config describes; every object goes through ``instantiate``.

    Raises
    ------
    lfd.pipeline.instantiate.ConfigError
        A parameter no group could run with, or a stage that refused its parameters; the message names the key.
    """
    from lfd.pipeline import Pipeline, instantiate
    from lfd.pipeline.instantiate import check_runner

    check_runner(config.get("runner"))
    prefixes = list(config.get("allowed_targets") or [])

    def build(node, key):
        return None if node is None else instantiate(node, prefixes=prefixes, key=key)

    metrics = config.get("metrics") or {}
    columns = {
        "experiment": config.get("experiment_id"),
        "dataset": config.dataset.get("_target_", "").rsplit(".", 1)[-1] if config.get("dataset") else None,
        **_flat_params(config.get("dataset"), "dataset"),
        **_flat_params(config.get("resample"), "resample"),
        **_flat_params(config.get("align"), "align"),
        **dict(tags or {}),
    }
    resample, align = config.get("resample"), config.get("align")
    return Pipeline(
        load=build(config.dataset, "dataset"),
        resample=build(resample, "resample"),
        align=build(align, "align"),
        metrics=[build(node, f"metrics.{name}") for name, node in metrics.items()],
        label=config.get("label"),
        method=method,
        tags=columns,
        n_jobs=config.runner.n_jobs,
        threads=config.runner.threads,
        progress=config.runner.progress,
        figures=config.runner.get("figures", True),
    )


def _signature(config) -> str:
    """A digest of the task config without ``resume`` and ``runner`` (how, not what): a resume continues the same."""
    from omegaconf import OmegaConf

    values = OmegaConf.to_container(config, resolve=True)
    values.pop("resume", None)
    values.pop("runner", None)
    return hashlib.sha256(OmegaConf.to_yaml(OmegaConf.create(values)).encode()).hexdigest()[:16]


def _task(config) -> int:
    """One Hydra job: build, run, save; every error becomes a line and an exit code (recorded for the main)."""
    import logging

    from hydra.core.hydra_config import HydraConfig

    from lfd.pipeline import OutputExists, ResumeMismatch
    from lfd.pipeline.runner import WriteError, die_with_parent, read_state, write_state

    main_pid = os.environ.get("LFD_MAIN_PID", "")
    if main_pid.isdigit() and os.getpid() != int(main_pid) and os.getppid() == int(main_pid):
        die_with_parent(int(main_pid))  # a launcher's worker (joblib): it ends with lfd's main process, even killed
    if _debug():
        logging.getLogger("lfd").setLevel(logging.DEBUG)
    runtime = HydraConfig.get()
    out = Path(runtime.runtime.output_dir)
    kept = set(_what(runtime.overrides.task))  # what the run computes: no resume, no runner.*
    overrides = " ".join(item for item in runtime.overrides.task if item in kept)
    try:
        choice = runtime.runtime.choices.get("align")  # the paper's settings of a method (gmr_paper) go by its name
        method = choice.removesuffix("_paper") if choice else choice
        pipeline = build_pipeline(config, tags={"overrides": overrides}, method=method)
        results = pipeline.run(out, resume=bool(config.get("resume")), signature=_signature(config))
    except Exception as error:  # noqa: BLE001 - the user sees one line; the folder says why it stopped
        code = _report_error("lfd", error)
        if not isinstance(error, OutputExists | ResumeMismatch):
            try:
                state = read_state(out)
                if state is None:  # a start that failed before any work: it does not block a rerun
                    write_state(out, state="refused", error=_message(error), overrides=overrides)
                elif isinstance(error, WriteError) and state.get("done"):
                    code = EXIT_FAILED  # some groups are saved: free space and resume
            except (OSError, ValueError):
                pass
        _SESSION.outcome = code
        return code
    failed = [result.row for result in results if result.row["error"]]
    say(f"lfd: {len(results)} group(s), {len(failed)} failed; outputs in {out}")
    for row in failed:
        say(f"  group '{row['group']}': {row['error']}", sys.stderr)
    _SESSION.outcome = EXIT_FAILED if failed else EXIT_OK
    return _SESSION.outcome


def _sweep_outcome(folder: Path) -> int:
    """The exit code of a finished sweep, from what its job folders hold."""
    from lfd.report.runs import completeness

    status = completeness(folder)
    if status.count("refused"):
        return EXIT_USAGE
    if not status.complete or status.failed_groups:
        return EXIT_FAILED
    return EXIT_OK


def _progress() -> str:
    """``N of M jobs complete`` (a sweep) or ``N of M groups complete`` (a single run), read from the folder."""
    from lfd.pipeline.runner import read_state

    folder = _SESSION.folder
    if _SESSION.mode == "multirun":
        done = 0
        if folder is not None and folder.is_dir():
            for job in folder.iterdir():
                try:
                    done += job.is_dir() and (read_state(job) or {}).get("state") == "complete"
                except ValueError:
                    pass
        return f"{done} of {_SESSION.jobs if _SESSION.jobs is not None else '?'} jobs complete"
    try:
        state = read_state(folder) if folder is not None else None
    except ValueError:
        state = None
    if not state or state.get("state") == "refused":
        return "0 groups complete"
    return f"{len(state.get('done', []))} of {len(state.get('groups', []))} groups complete"


def _is_resource_tracker(process) -> bool:
    """multiprocessing's or loky's resource tracker: it ignores SIGINT and SIGTERM by design."""
    import psutil

    try:
        return any("resource_tracker" in word for word in process.cmdline())
    except psutil.Error:
        return False


def _stop_workers(timeout: float = 3.0) -> None:
    """Terminate every process this one started (joblib / loky workers and theirs), then kill what is left.

    The resource trackers, which a SIGTERM does not stop, are killed at once: waiting ``timeout`` seconds for them
    was the last 3 s of every sweep."""
    import psutil

    try:
        children = psutil.Process().children(recursive=True)
    except psutil.Error:
        return
    trackers = [child for child in children if _is_resource_tracker(child)]
    workers = [child for child in children if child not in trackers]
    for child in workers:
        try:
            child.terminate()
        except psutil.Error:
            pass
    _, alive = psutil.wait_procs(workers, timeout=timeout)
    for child in [*alive, *trackers]:
        try:
            child.kill()
        except psutil.Error:
            pass
    psutil.wait_procs([*alive, *trackers], timeout=timeout)


def _on_signal(number: int, frame) -> None:
    """SIGINT / SIGTERM: stop every worker, say how far the run got and how to finish it, exit 128 + signal."""
    signal.signal(signal.SIGINT, signal.SIG_IGN)
    signal.signal(signal.SIGTERM, signal.SIG_IGN)
    _stop_workers()
    if _SESSION.folder is not None:
        line = f"interrupted: {_progress()}; resume with: {_SESSION.resume}"
    else:
        line = "interrupted before the run started"
    try:
        _let_go()
        _STDERR.release()
        sys.stdout.flush()
        # at the start of a line: a progress bar (ours or a worker's) may have left the cursor after it
        print(f"\nlfd: {line}" if _SESSION.mode else f"lfd: {line}", file=sys.stderr, flush=True)
    finally:
        os._exit(128 + number)


class _HeldStderr:
    """``sys.stderr`` until a run starts: held back, so that Hydra's refusal of the command line can be told in one
    or two lines instead of its own; written out as soon as the run starts (or the command ends otherwise)."""

    def __init__(self, stream) -> None:
        self.stream, self.held, self.holding = stream, [], False

    def hold(self) -> None:
        self.stream, self.holding = sys.stderr, True
        sys.stderr = self

    def release(self) -> None:
        """Write what was held and pass everything through from now on."""
        if self.holding:
            self.holding = False
            sys.stderr = self.stream
            self.stream.write("".join(self.held))
            self.stream.flush()
        self.held = []

    def drop(self) -> str:
        """Stop holding; the held text (not written)."""
        text = "".join(self.held)
        self.held, self.holding = [], False
        sys.stderr = self.stream
        return text

    def write(self, text: str) -> int:
        if not self.holding:
            return self.stream.write(text)
        self.held.append(text)
        return len(text)

    def flush(self) -> None:
        if not self.holding:
            self.stream.flush()

    def __getattr__(self, name):
        return getattr(self.stream, name)


_STDERR = _HeldStderr(sys.stderr)


def _first_line(text: str) -> str:
    lines = [line.strip() for line in text.splitlines() if line.strip() and not line.startswith("Set the environment")]
    return lines[0] if lines else "the command line was refused"


def _explain_overrides(arguments: list[str]) -> list[str]:
    """Why Hydra refused ``arguments``, as lines naming the override: a group choice or a key that does not exist,
    with the nearest existing one. Empty when no override is at fault this way."""
    from hydra import compose, initialize_config_dir
    from hydra.core.global_hydra import GlobalHydra
    from omegaconf import OmegaConf

    from hydra.core.override_parser.overrides_parser import OverridesParser

    parser = OverridesParser.create()
    lines = []
    for argument in arguments:
        try:
            parser.parse_override(argument)
        except Exception as error:  # noqa: BLE001 - Hydra's grammar refused it: say which one
            lines.append(f"{argument}: not an override Hydra can read ({_first_line(str(error))})")
    if lines:
        return lines
    root = conf_dir()
    pairs = [argument.lstrip("+~").split("=", 1) for argument in arguments if "=" in argument]
    choices = []
    for key, value in pairs:
        if "." in key or key.startswith("hydra") or "@" in key:
            continue
        if (root / key).is_dir():  # a config group: every value of a sweep must be one of its files
            options = sorted(file.stem for file in (root / key).glob("*.yaml"))
            for option in value.split(","):
                if option not in options and option != "null":
                    close = difflib.get_close_matches(option, options, n=1)
                    hint = f"; did you mean '{key}={close[0]}'?" if close else ""
                    lines.append(f"{key}={option}: no such {key} in conf/{key}/{hint} (options: {', '.join(options)})")
            choices.append(f"{key}={value.split(',')[0]}")
    if lines:
        return lines
    try:
        if GlobalHydra.instance().is_initialized():
            config = compose("config", overrides=choices)
        else:
            with initialize_config_dir(config_dir=str(root), version_base="1.3"):
                config = compose("config", overrides=choices)
    except Exception:  # noqa: BLE001 - no config to compare the keys with
        return lines
    for key, _ in pairs:
        if key.startswith("hydra") or "@" in key:
            continue
        parent, _, leaf = key.rpartition(".")
        node = OmegaConf.select(config, parent) if parent else config
        if node is not None and OmegaConf.is_dict(node) and leaf not in node:
            known = [str(name) for name in node if not str(name).startswith("_")]
            close = difflib.get_close_matches(leaf, known, n=1)
            where = f"'{parent}' has" if parent else "the config has"
            hint = f"; did you mean '{parent + '.' if parent else ''}{close[0]}'?" if close else ""
            lines.append(f"{where} no key '{leaf}'{hint} (its keys: {', '.join(known)})")
    return lines


def _exit(code: int) -> None:
    """End the main process now: flush, stop the workers left idle, and skip the interpreter's seconds-long
    shutdown, during which a signal would find no handler. (:func:`run` has released the lock and stderr.)"""
    import logging

    for stream in (sys.stdout, sys.stderr):
        try:
            stream.flush()
        except (OSError, ValueError):
            pass
    logging.shutdown()
    ray = sys.modules.get("ray")  # the Ray launcher's local instance: Ray's own stop (1.7 s), where its raylet and
    if ray is not None and ray.is_initialized():  # GCS server outlast a SIGTERM (_stop_workers: 3 s, then a kill)
        try:
            ray.shutdown()
        except Exception:  # noqa: BLE001 - the run is over; _stop_workers ends what is left
            pass
    _stop_workers()
    os._exit(code)


def main() -> None:
    """``lfd [overrides]``: run one pipeline; ``lfd -m experiment=<id>`` runs a comparison as a sweep.

    Exits with the module's codes: 0 all groups succeeded, 1 some failed, 2 config or input error, 3 a bug, 130 / 143
    interrupted.
    """
    _exit(run())


def run() -> int:
    """``lfd`` on ``sys.argv`` in this process: the exit code of :func:`main`, without exiting.

    The launcher's worker processes stay for the next call: ``scripts/reproduce.py`` runs every sweep this way, so a
    worker imports lfd and loads its compiled kernels once for all of them (joblib reuses its loky executor while
    ``n_jobs`` and its options stay the same).
    """
    try:
        return _run()
    finally:
        _let_go()
        _STDERR.release()


def _run() -> int:
    vars(_SESSION).update(vars(_Session()))  # a second run in this process starts afresh
    signal.signal(signal.SIGINT, _on_signal)  # first: a signal during the imports below gets its line and code too
    signal.signal(signal.SIGTERM, _on_signal)
    os.environ["LFD_MAIN_PID"] = str(os.getpid())  # the launcher's workers end with this process (see _task)
    import hydra

    if _debug():
        os.environ.setdefault("HYDRA_FULL_ERROR", "1")
    else:
        _STDERR.hold()
    app = hydra.main(config_path=str(conf_dir()), config_name="config", version_base="1.3")(_task)
    try:
        app()
    except SystemExit as exit_:
        if exit_.code in (0, None):
            pass
        elif exit_.code == 1 and _SESSION.mode == "":  # Hydra refused the command line, before any run started
            held = _STDERR.drop()
            lines = _explain_overrides([argument for argument in sys.argv[1:] if not argument.startswith("-")])
            for line in (lines or [_first_line(held)])[:2]:
                print(f"lfd: {line}", file=sys.stderr)
            return EXIT_USAGE
        elif exit_.code == 1:  # an error Hydra reported after the run started: a job crashed
            return EXIT_INTERNAL
        else:
            return exit_.code if isinstance(exit_.code, int) else EXIT_USAGE
    except Exception:  # noqa: BLE001 - only with LFD_DEBUG (HYDRA_FULL_ERROR): Hydra raised instead of exiting
        traceback.print_exc()
        return EXIT_USAGE if _SESSION.mode == "" else EXIT_INTERNAL
    if _SESSION.mode == "multirun" and _SESSION.folder is not None:
        return _sweep_outcome(_SESSION.folder)
    return _SESSION.outcome or EXIT_OK


def report_main(argv: list[str] | None = None) -> None:
    """``lfd-report PATH [--out FOLDER]``: a Markdown report of a run or multirun folder.

    Exits 0 when the report is written and complete; 1 when it is written but partial (a run incomplete or
    missing, a file left out: each is named on stderr); 2 when ``PATH`` holds no run.
    """
    import argparse

    from lfd.report import write_report

    parser = argparse.ArgumentParser(prog="lfd-report", description=report_main.__doc__.splitlines()[0])
    parser.add_argument("path", help="a run folder (with metrics.csv) or a multirun folder, searched recursively")
    parser.add_argument("--out", help="where to write report.md and figures/ (default: PATH)")
    parser.add_argument("--title", default="lfd report")
    arguments = parser.parse_args(argv)

    def report() -> int:
        from lfd.report.runs import read_runs

        written = write_report(arguments.path, out=arguments.out, title=arguments.title)
        print(f"lfd-report: wrote {written}")
        status = read_runs(arguments.path).attrs["completeness"]  # with the tables' own checks
        if status.complete:
            return EXIT_OK
        counts = ", ".join(f"{status.count(state)} {state}" for state in ("incomplete", "missing", "refused")
                           if status.count(state))
        if counts:
            print(f"lfd-report: partial report: not every run is complete ({counts}); see its Run status",
                  file=sys.stderr)
        for problem in status.problems:
            print(f"lfd-report: partial report: left out {problem}", file=sys.stderr)
        return EXIT_FAILED

    run_command("lfd-report", report)


def export_main(argv: list[str] | None = None) -> None:
    """``lfd-export``: write demonstrations as a LeRobot dataset (see :mod:`lfd.lerobot.command`)."""
    signal.signal(signal.SIGTERM, _raise_interrupt)  # as Ctrl-C: the export removes its lock and partial folder
    from lfd.lerobot.command import export_main as export

    run_command("lfd-export", lambda: export(argv))


class _Interrupted(KeyboardInterrupt):
    """SIGTERM, raised where the program is, so that its clean-up runs as for Ctrl-C."""

    signal = signal.SIGTERM


def _raise_interrupt(number: int, frame) -> None:
    signal.signal(signal.SIGTERM, signal.SIG_IGN)  # one clean-up, not interrupted by a second signal
    signal.signal(signal.SIGINT, signal.SIG_IGN)
    raise _Interrupted
