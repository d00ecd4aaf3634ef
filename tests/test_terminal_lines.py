"""lfd's own lines stay whole on a terminal that a sweep's progress bars share.

The terminal is a real pseudo-terminal, 80 columns wide, and what it shows is read by pyte's VT100 emulator. A
sweep's workers write to the same terminal, so the bytes of one worker's bar and another's line interleave: here in
that order, from one process (bytes are bytes), so that the case is the same at every run.
"""

from __future__ import annotations

import fcntl
import os
import pty
import select
import struct
import termios

import pyte

from lfd._progress import bar
from lfd.cli import _say

WIDTH = 80
LINE = "lfd: 30 group(s), 0 failed; outputs in /tmp/sweep/2"


def _terminal():
    """An 80-column pseudo-terminal: (the file that writes to it, the descriptor that reads what it shows)."""
    reader, writer = pty.openpty()
    fcntl.ioctl(writer, termios.TIOCSWINSZ, struct.pack("HHHH", 40, WIDTH, 0, 0))
    return os.fdopen(writer, "w"), reader


def _shown(reader: int) -> list[str]:
    """The terminal's lines, as the emulator shows them after every byte written so far (read while the writing end
    is open: reading a pseudo-terminal whose every writer has closed fails)."""
    data = b""
    while select.select([reader], [], [], 0.2)[0]:
        chunk = os.read(reader, 65536)
        if not chunk:
            break
        data += chunk
    screen = pyte.Screen(WIDTH, 40)
    pyte.ByteStream(screen).feed(data)
    return [line.rstrip() for line in screen.display]


def test_a_line_written_while_another_workers_bar_is_drawn_is_shown_whole_and_the_bar_goes_on():
    terminal, reader = _terminal()
    with terminal:
        steps = iter(bar(range(30), total=30, desc="SS/DBA", file=terminal, mininterval=0, unit="group"))
        for _ in range(5):  # the other worker's bar, drawn across the terminal, its line not ended
            next(steps)
        _say(LINE, terminal)
        for _ in steps:  # its next updates, each a carriage return and the bar, then its last state and a newline
            pass
        terminal.flush()
        shown = _shown(reader)
    os.close(reader)
    assert LINE in shown, shown
    after = shown[shown.index(LINE) + 1]
    assert after.startswith("SS/DBA: 100%") and "30/30" in after, shown


def test_the_line_written_to_a_file_or_pipe_is_the_text_alone(tmp_path):
    path = tmp_path / "out.txt"
    with path.open("w") as file:
        _say(LINE, file)
    assert path.read_bytes() == (LINE + "\n").encode()
