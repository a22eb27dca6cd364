"""Printer: the supervisor's output, `name | line` with the names aligned (coloured when
stdout is a terminal); SUPERVISOR is the name on the supervisor's own lines."""

import os
import sys
from typing import List

SUPERVISOR = "coco-launch"


class Printer:
    """Writes `name | line` with the names aligned; coloured when stdout is a terminal."""
    COLOURS = (36, 33, 32, 35, 34, 91, 92, 93, 94, 95, 96)

    def __init__(self, names: List[str]):
        self.width = max(len(n) for n in names + [SUPERVISOR])
        self.colour = sys.stdout.isatty() and not os.environ.get("NO_COLOR")
        self.codes = {n: self.COLOURS[i % len(self.COLOURS)] for i, n in enumerate(names)}
        self.codes[SUPERVISOR] = 1
        self.broken = False

    def line(self, name: str, text: str, stream=None) -> None:
        if self.broken:
            return
        stream = stream or sys.stdout
        label = name.ljust(self.width)
        if self.colour:
            label = f"\033[{self.codes.get(name, 37)}m{label}\033[0m"
        try:
            stream.write(f"{label} | {text}\n")
            stream.flush()
        except BrokenPipeError:
            self.broken = True  # the reader went away; keep supervising silently

    def say(self, text: str) -> None:
        self.line(SUPERVISOR, text)
