"""lfd's own lines and its runs' log lines stay whole on a terminal that a sweep's progress bars share.

The terminal is a real pseudo-terminal, 80 columns wide, and what it shows is read by pyte's VT100 emulator. A
sweep's workers write to the same terminal, so the bytes of one worker's bar and another's line interleave: here in
that order, from one process (bytes are bytes), so that the case is the same at every run.
"""

from __future__ import annotations

import fcntl
import logging
import os
import pty
import select
import struct
import termios

import pyte

from lfd._progress import LineHandler, bar, say

WIDTH = 80
LINE = "lfd: 30 group(s), 0 failed; outputs in /tmp/sweep/2"


def _beside_a_bar(write) -> list[str]:
    """What an 80-column pseudo-terminal shows after a 30-step bar is drawn 5 steps (its line not ended), then
    ``write(terminal)`` runs, then the bar goes on (each update a carriage return and the bar) to its last state and
    a newline. The lines are read by pyte's emulator while the writing end is open (reading a pseudo-terminal whose
    every writer has closed fails)."""
    reader, writer = pty.openpty()
    fcntl.ioctl(writer, termios.TIOCSWINSZ, struct.pack("HHHH", 40, WIDTH, 0, 0))
    try:
        with os.fdopen(writer, "w") as terminal:
            steps = iter(bar(range(30), total=30, desc="SS/DBA", file=terminal, mininterval=0, unit="group"))
            for _ in range(5):
                next(steps)
            write(terminal)
            for _ in steps:
                pass
            terminal.flush()
            data = b""
            while select.select([reader], [], [], 0.2)[0]:
                chunk = os.read(reader, 65536)
                if not chunk:
                    break
                data += chunk
    finally:
        os.close(reader)
    screen = pyte.Screen(WIDTH, 40)
    pyte.ByteStream(screen).feed(data)
    return [line.rstrip() for line in screen.display]


def test_a_line_written_while_another_workers_bar_is_drawn_is_shown_whole_and_the_bar_goes_on():
    shown = _beside_a_bar(lambda terminal: say(LINE, terminal))  # the bar is another worker's
    assert LINE in shown, shown
    after = shown[shown.index(LINE) + 1]
    assert after.startswith("SS/DBA: 100%") and "30/30" in after, shown


def test_a_log_record_written_while_a_bar_is_drawn_is_shown_whole():
    logger = logging.getLogger("lfd.test_terminal_lines")
    logger.propagate = False

    def log(terminal) -> None:  # the bar is this process's own (a run's)
        handler = LineHandler(terminal)
        handler.setFormatter(logging.Formatter("[%(name)s][%(levelname)s] - %(message)s"))
        logger.addHandler(handler)
        try:
            logger.warning("dba did not converge within 30 iterations")
        finally:
            logger.removeHandler(handler)

    shown = _beside_a_bar(log)
    record = "[lfd.test_terminal_lines][WARNING] - dba did not converge within 30 iterations"
    assert record in shown, shown
    assert shown[shown.index(record) + 1].startswith("SS/DBA: 100%"), shown


def test_the_line_and_the_record_written_to_a_file_are_the_text_alone(tmp_path):
    path = tmp_path / "out.txt"
    with path.open("w") as file:
        say(LINE, file)
        handler = LineHandler(file)
        handler.emit(logging.LogRecord("lfd", logging.WARNING, __file__, 1, "a record", None, None))
        handler.flush()
    assert path.read_bytes() == (LINE + "\na record\n").encode()


def test_a_run_logs_to_the_console_through_the_line_handler_and_to_its_file():
    from hydra import compose, initialize_config_dir

    from lfd.cli import conf_dir

    with initialize_config_dir(config_dir=str(conf_dir()), version_base=None):
        config = compose("config", return_hydra_config=True)
    handlers = config.hydra.job_logging.handlers
    assert handlers.console["class"] == "lfd._progress.LineHandler"
    assert handlers.file["class"] == "logging.FileHandler"
    assert list(config.hydra.job_logging.root.handlers) == ["console", "file"]
