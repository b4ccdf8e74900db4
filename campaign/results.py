"""The results file: JSON lines, one row per finished run, appended as runs finish.

Each row is written with one `write` of a whole line, flushed and fsynced, so a campaign killed
at any moment leaves complete rows plus at most one torn last line. Opening the file for a
campaign drops a torn last line (truncating the file to its last newline) and returns the rows
already there; the campaign then runs only the runs whose key (scenario, configuration) has no
row, so every run appears exactly once however often the campaign is interrupted.

A row written by another campaign (other campaign seed, run duration, FMU build, or other start
values for the same configuration name) is refused rather than mixed in.
"""

import json
import os
import pathlib

# Fields that identify the campaign a row belongs to.
IDENTITY = ("campaign_seed", "duration_s", "output_interval_s", "fmu_sha256")
# Fields that may differ between two runs of the same task (where and how fast it ran).
TIMING = ("wall_s", "cpu_s", "thread_cpu_s", "worker")


class ResultsError(ValueError):
    """A results file that belongs to another campaign or cannot be read."""


def key(row):
    return (row["scenario"], row["configuration"])


def read(path):
    """The complete rows of `path` (a torn last line is ignored, not repaired)."""
    path = pathlib.Path(path)
    if not path.exists():
        return []
    rows = []
    with path.open("rb") as f:
        data = f.read()
    end = data.rfind(b"\n") + 1
    for n, line in enumerate(data[:end].splitlines(), start=1):
        if not line.strip():
            continue
        try:
            rows.append(json.loads(line))
        except json.JSONDecodeError as e:
            raise ResultsError(f"{path}, line {n}: not a JSON row ({e})") from e
    return rows


def repair(path):
    """Truncates `path` after its last newline (drops a row torn by a kill); returns how many
    bytes were dropped."""
    path = pathlib.Path(path)
    if not path.exists():
        return 0
    size = path.stat().st_size
    with path.open("rb+") as f:
        data = f.read()
        end = data.rfind(b"\n") + 1
        if end < size:
            f.truncate(end)
    return size - end


def check_identity(rows, identity, start_values, path):
    """Refuses rows of another campaign; `start_values` maps configuration name to the resolved
    start values of this campaign."""
    for row in rows:
        for field in IDENTITY:
            if row.get(field) != identity[field]:
                raise ResultsError(
                    f"{path} holds runs of another campaign ({field} = {row.get(field)!r}, "
                    f"this campaign has {identity[field]!r}): give another --out, or --fresh "
                    "to start over"
                )
        name = row.get("configuration")
        if name in start_values and row.get("configuration_values") != start_values[name]:
            raise ResultsError(
                f"{path}: configuration '{name}' ran with start values "
                f"{row.get('configuration_values')}, now defined as {start_values[name]}: "
                "give another --out, or --fresh to start over"
            )


class Appender:
    """Appends rows to the results file, one durable line each."""

    def __init__(self, path):
        self.path = pathlib.Path(path)
        self.path.parent.mkdir(parents=True, exist_ok=True)
        self._f = self.path.open("ab")

    def append(self, row):
        self._f.write((json.dumps(row, sort_keys=True) + "\n").encode())
        self._f.flush()
        os.fsync(self._f.fileno())

    def close(self):
        self._f.close()

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.close()
