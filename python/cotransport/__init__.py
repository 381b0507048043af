"""cotransport from Python: the engine the command line runs (docs/python.md).

Scenarios load and run in process; a run's frames come back as numpy arrays
and its summary as a dict; a control law may be written in Python; campaigns
run on the command line's engine and read back as pandas frames.
"""

import json
import os
import warnings

from ._engine import (
    ControllerError,
    Run,
    Scenario,
    ScenarioError,
    Sensing,
    __version__,
)
from . import _engine

__all__ = [
    "ControllerError",
    "Run",
    "RunWarning",
    "Scenario",
    "ScenarioError",
    "Sensing",
    "__version__",
    "campaign",
    "load_scenario",
    "read_results",
    "read_summary",
    "read_trajectory",
    "scenario_from_dict",
    "simulate",
]


class RunWarning(UserWarning):
    """A warning of a run's summary (summary.warnings); `code` is its stable
    code (summary.warning_codes, the codes of results.csv's warnings column:
    degenerate_team, slow_to_settle, thrust_limit_binding)."""

    def __init__(self, message, code):
        super().__init__(message)
        self.code = code


def load_scenario(file):
    """The scenario file, read and checked as `cotransport run` reads it.
    Raises ScenarioError naming the file, the key path and the value."""
    return _engine.load_scenario(os.fspath(file))


def scenario_from_dict(document, source="<dict>"):
    """A scenario from a dict in the scenario file's format. `source` names it
    in errors, and relative mesh paths start from its folder (the working
    folder for the default)."""
    return _engine.scenario_from_dict(document, os.fspath(source))


def simulate(scenario, controller=None):
    """Runs the scenario in process (the GIL is released while the engine
    steps) and returns its Run. `controller`: a class whose instances (one per
    robot, made from the scenario's controller parameters) compute each
    update's (force, torque) from a Sensing. The run's warnings are issued as
    RunWarning."""
    run = _engine.simulate(scenario, controller)
    summary = run.summary
    for text, code in zip(summary["warnings"], summary.get("warning_codes", [])):
        warnings.warn(RunWarning(f"{run.name}: {text}", code), stacklevel=2)
    return run


def _write(run, out, standalone=False):
    """Writes what `cotransport run --no-video` writes of the run into the
    folder `out`: <name>.trajectory.json and the folder's viewer site (with
    <name>.html too when `standalone`). Returns the trajectory file's path."""
    file, skipped = run._write(os.fspath(out), standalone)
    for message in skipped:
        warnings.warn(f"site: {message}", stacklevel=2)
    return file


Run.write = _write


def read_trajectory(file):
    """The run a trajectory file holds, as a Run (the same arrays and dicts as
    the run that wrote it, to the file's written precision)."""
    return _engine.read_trajectory(os.fspath(file))


def campaign(plan, out, jobs=None, shard=None):
    """Runs the campaign plan into the folder `out` on the command line's
    engine (`cotransport campaign PLAN --out OUT --jobs JOBS`, every core when
    `jobs` is None), then merges it, except with `shard="K/M"` (one shard
    only, as on a cluster). Returns the folder's path."""
    return _engine.campaign(os.fspath(plan), os.fspath(out), jobs, shard)


# results.csv's columns that hold text, not numbers (docs/campaign-format.md);
# `failure` is a trial's failure, where the campaign engine writes one.
_TEXT_COLUMNS = ("outcome", "failure")


def read_results(folder):
    """A campaign folder's results.csv as a pandas DataFrame: one row per
    trial; cell, trial, N and settled as integers, the figures as floats (NaN
    where empty), grid and drawn keys as the CSV holds them, `warnings` as a
    list of codes per row, and the text columns (outcome, failure) as strings
    ("" where empty)."""
    import pandas

    text = [c for c in _TEXT_COLUMNS]
    frame = pandas.read_csv(
        os.path.join(os.fspath(folder), "results.csv"),
        dtype={c: str for c in text + ["warnings"]},
        keep_default_na=False,
        na_values={},
    )
    for column in frame.columns:
        if column in text:
            continue
        if column == "warnings":
            frame[column] = [value.split(";") if value else [] for value in frame[column]]
            continue
        converted = pandas.to_numeric(frame[column].replace("", float("nan")), errors="coerce")
        # A column of numbers (empty fields as NaN) becomes numeric; text stays.
        if converted.notna().sum() == (frame[column] != "").sum():
            frame[column] = converted
    return frame


def read_summary(folder):
    """A campaign folder's summary.json as a dict."""
    with open(os.path.join(os.fspath(folder), "summary.json"), encoding="utf-8") as f:
        return json.load(f)
