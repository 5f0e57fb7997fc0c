#!/usr/bin/python3
"""Figures of what the robot and the planner did, as PNG and SVG, from the records hmpc writes.

    scripts/plot.py [--out DIR] [--hmpc PATH] FILE...

Each FILE is one of
  - a trace (`hmpc run --trace FILE.csv`): the torso's height and the feet's contacts over time
    (STEM-torso), and the centre of mass against the support feet, forward and sideways (STEM-balance);
  - a run's report (`hmpc run --json > FILE.json`): the seed's Fig. 2, a histogram of the policy lag
    (STEM-lag), the planned cost over time on bands of the active cost (STEM-cost), and the iteration time
    with its phases (STEM-iteration);
  - an LCM log (`hmpc up --log FILE`): the same three from the planner's status messages, and the torso's
    height from the robot's states (STEM-torso); the log is decoded by `hmpc spy echo` (--hmpc names the
    program; by default build/bin/hmpc beside this script, else hmpc on the PATH).
A file that is none of these, or is malformed, stops the script with a message naming the file (and the line,
for a CSV) and exit status 1. Figures go to DIR (default: the current folder), named STEM-FIGURE.png and .svg.
"""

import argparse
import csv
import json
import os
import shutil
import subprocess
import sys

# Debian's python3-matplotlib, hence /usr/bin/python3 above rather than whichever python3 is first on the PATH.
import matplotlib

matplotlib.use("Agg")  # no display: files only
import matplotlib.pyplot as plt  # noqa: E402

LCM_LOG_MAGIC = b"\xed\xa1\xda\x01"  # the sync word that starts every event of an LCM log
PHASES = ["rollout_ms", "derivatives_ms", "backward_ms", "line_search_ms"]
PHASE_LABELS = ["rollout", "derivatives", "backward pass", "line search"]


class InputError(Exception):
    """A malformed input: the message names the file and what was expected."""


def fail(message):
    print(f"plot.py: error: {message}", file=sys.stderr)
    sys.exit(1)


def number(text, where):
    try:
        return float(text)
    except ValueError:
        raise InputError(f"{where}: expected a number, got '{text}'") from None


# --- reading ---------------------------------------------------------------------------------------------

TRACE_COLUMNS = ["time", "cost", "torso_z", "com_x", "com_y", "right_foot_x", "right_foot_y", "left_foot_x",
                 "left_foot_y", "right_foot_contact", "left_foot_contact"]


def read_trace(path):
    """The trace's columns by name: numbers, except `cost` (the active cost's name)."""
    with open(path, newline="") as f:
        rows = list(csv.reader(f))
    if not rows:
        raise InputError(f"{path}: empty; a trace starts with a header line (hmpc run --trace)")
    header = rows[0]
    missing = [c for c in TRACE_COLUMNS if c not in header]
    if missing:
        raise InputError(f"{path}:1: not a trace of hmpc run --trace: no column {', '.join(missing)}")
    columns = {name: [] for name in header}
    for line, row in enumerate(rows[1:], start=2):
        if len(row) != len(header):
            raise InputError(f"{path}:{line}: expected {len(header)} fields as in the header, got {len(row)}")
        for name, value in zip(header, row):
            columns[name].append(value if name == "cost" else number(value, f"{path}:{line}: column {name}"))
    if not columns["time"]:
        raise InputError(f"{path}: a header and no rows")
    return columns


def read_report(path):
    """The planner's timeline from a run's JSON report: times, active costs, costs, phases, lags."""
    with open(path) as f:
        try:
            report = json.load(f)
        except json.JSONDecodeError as e:
            raise InputError(f"{path}:{e.lineno}: not JSON ({e.msg})") from None
    iterations = report.get("iterations") if isinstance(report, dict) else None
    if not isinstance(iterations, dict) or "policy_lags_ms" not in report:
        raise InputError(f"{path}: not a report of hmpc run --json (no 'iterations' or 'policy_lags_ms')")
    timeline = {"time": iterations.get("plan_time_s"), "active_cost": iterations.get("active_cost"),
                "cost": iterations.get("cost"), "iteration_ms": iterations.get("iteration_ms")}
    for phase in PHASES:
        timeline[phase] = iterations.get(phase)
    lengths = {k: len(v) for k, v in timeline.items() if isinstance(v, list)}
    if len(lengths) != len(timeline) or len(set(lengths.values())) != 1:
        raise InputError(f"{path}: 'iterations' needs the columns plan_time_s, active_cost, cost, iteration_ms, "
                         f"{', '.join(PHASES)} as lists of one length")
    timeline["policy_lag_ms"] = report["policy_lags_ms"]
    return timeline


def find_hmpc(given):
    if given:
        return given
    beside = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "build", "bin", "hmpc")
    if os.access(beside, os.X_OK):
        return beside
    found = shutil.which("hmpc")
    if not found:
        fail("reading an LCM log needs the hmpc program: build it, or name it with --hmpc")
    return found


def decode_channel(hmpc, path, channel):
    """Every message of `channel` in the log, decoded by hmpc spy echo, as the fields' dictionaries."""
    result = subprocess.run([hmpc, "spy", "echo", channel, "--log", path, "--json"], capture_output=True, text=True)
    if result.returncode != 0:
        raise InputError(f"{path}: hmpc spy could not read the log: {result.stderr.strip()}")
    messages = []
    for line in result.stdout.splitlines():
        message = json.loads(line)
        if message.get("decoded"):
            messages.append(message["fields"])
    return messages


def read_log(hmpc, path):
    """The planner's timeline (from HMPC_STATUS) and the torso's height (from HMPC_STATE) of an LCM log."""
    statuses = decode_channel(hmpc, path, "HMPC_STATUS")
    states = decode_channel(hmpc, path, "HMPC_STATE")
    if not statuses:
        raise InputError(f"{path}: an LCM log without planner status messages (record one with hmpc up --log)")
    timeline = {"time": [s["plan_time"] for s in statuses], "active_cost": [s["active_cost"] for s in statuses],
                "cost": [s["cost"] for s in statuses], "iteration_ms": [s["iteration_ms"] for s in statuses],
                "policy_lag_ms": [s["policy_lag_ms"] for s in statuses if s["policy_lag_ms"] > 0]}
    for phase in PHASES:
        timeline[phase] = [s[phase] for s in statuses]
    torso = {"time": [s["time"] for s in states], "torso_z": [s["qpos"][2] for s in states if len(s["qpos"]) > 2]}
    return timeline, torso


def input_kind(path):
    try:
        with open(path, "rb") as f:
            head = f.read(4)
    except OSError as e:
        raise InputError(f"{path}: {e.strerror}") from None
    if head == LCM_LOG_MAGIC:
        return "log"
    if path.endswith(".csv"):
        return "trace"
    if path.endswith(".json"):
        return "report"
    raise InputError(f"{path}: not a trace (.csv), a run's report (.json) or an LCM log")


# --- figures ---------------------------------------------------------------------------------------------

def save(figure, out, stem, name, written):
    for extension in ("png", "svg"):
        path = os.path.join(out, f"{stem}-{name}.{extension}")
        figure.savefig(path, dpi=100)
        written.append(path)
    plt.close(figure)


def cost_bands(axis, times, costs):
    """Shades the time axis by the active cost, one colour per cost, each cost in the legend once."""
    colours = {}
    palette = plt.get_cmap("tab10")
    start = 0
    for i in range(1, len(times) + 1):
        if i < len(times) and costs[i] == costs[start]:
            continue
        name = costs[start]
        first = name not in colours
        if first:
            colours[name] = palette(len(colours) % 10)
        end = times[i] if i < len(times) else times[-1]
        axis.axvspan(times[start], end, color=colours[name], alpha=0.18, lw=0, label=name if first else None)
        start = i


def torso_figure(times, torso_z, contacts, title):
    figure, axis = plt.subplots(figsize=(8, 3.2))
    axis.plot(times, torso_z, color="tab:blue", label="torso height")
    if contacts:
        right, left = contacts
        axis.fill_between(times, 0, [0.05 * c for c in right], color="tab:red", alpha=0.4, step="post",
                          label="right foot on the ground")
        axis.fill_between(times, 0.05, [0.05 + 0.05 * c for c in left], color="tab:green", alpha=0.4, step="post",
                          label="left foot on the ground")
    axis.set_xlabel("time (s)")
    axis.set_ylabel("m")
    axis.set_ylim(bottom=0)
    axis.set_title(title)
    axis.legend(loc="lower right", fontsize=8)
    figure.tight_layout()
    return figure


def balance_figure(trace, title):
    figure, axes = plt.subplots(2, 1, figsize=(8, 5), sharex=True)
    t = trace["time"]
    for axis, coordinate, name in ((axes[0], "x", "forward"), (axes[1], "y", "sideways")):
        axis.plot(t, trace[f"com_{coordinate}"], color="black", label="centre of mass")
        axis.plot(t, trace[f"right_foot_{coordinate}"], color="tab:red", lw=1, label="right foot")
        axis.plot(t, trace[f"left_foot_{coordinate}"], color="tab:green", lw=1, label="left foot")
        # Where a foot touches the ground its line is thick: the support the centre of mass must stay over.
        for side, colour in (("right", "tab:red"), ("left", "tab:green")):
            supported = [p if c > 0.5 else float("nan")
                         for p, c in zip(trace[f"{side}_foot_{coordinate}"], trace[f"{side}_foot_contact"])]
            axis.plot(t, supported, color=colour, lw=4, alpha=0.5)
        axis.set_ylabel(f"{name} {coordinate} (m)")
        axis.legend(loc="upper left", fontsize=8)
    axes[0].set_title(title)
    axes[1].set_xlabel("time (s)")
    figure.tight_layout()
    return figure


def lag_figure(lags, title):
    figure, axis = plt.subplots(figsize=(6, 3.5))
    axis.hist(lags, bins=40, color="tab:blue")
    lags_sorted = sorted(lags)
    median = lags_sorted[len(lags_sorted) // 2] if lags_sorted else 0
    axis.axvline(median, color="black", ls="--", lw=1, label=f"median {median:.1f} ms")
    axis.set_xlabel("policy lag (ms): age of the planned-from state when the policy took over")
    axis.set_ylabel("policies")
    axis.set_title(title)
    axis.legend(fontsize=8)
    figure.tight_layout()
    return figure


def cost_figure(timeline, title):
    figure, axis = plt.subplots(figsize=(8, 3.5))
    cost_bands(axis, timeline["time"], timeline["active_cost"])
    axis.plot(timeline["time"], timeline["cost"], color="black", lw=1, label="planned cost")
    axis.set_yscale("symlog", linthresh=1e-2)
    axis.set_xlabel("time (s)")
    axis.set_ylabel("cost")
    axis.set_title(title)
    axis.legend(loc="upper right", fontsize=8)
    figure.tight_layout()
    return figure


def iteration_figure(timeline, title):
    figure, axis = plt.subplots(figsize=(8, 3.5))
    axis.stackplot(timeline["time"], *[timeline[p] for p in PHASES], labels=PHASE_LABELS, alpha=0.8)
    axis.plot(timeline["time"], timeline["iteration_ms"], color="black", lw=0.8, label="iteration")
    axis.set_xlabel("time (s)")
    axis.set_ylabel("ms")
    axis.set_title(title)
    axis.legend(loc="upper right", fontsize=8, ncol=5)
    figure.tight_layout()
    return figure


def timeline_figures(timeline, out, stem, written):
    if not timeline["time"]:
        raise InputError(f"{stem}: no planning iterations to plot")
    save(lag_figure(timeline["policy_lag_ms"], f"{stem}: policy lag"), out, stem, "lag", written)
    save(cost_figure(timeline, f"{stem}: planned cost and the active cost"), out, stem, "cost", written)
    save(iteration_figure(timeline, f"{stem}: iteration time and its phases"), out, stem, "iteration", written)


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("files", nargs="+", metavar="FILE")
    parser.add_argument("--out", default=".", help="folder for the figures (default: the current one)")
    parser.add_argument("--hmpc", help="the hmpc program, to decode LCM logs")
    args = parser.parse_args()
    if not os.path.isdir(args.out):
        fail(f"--out {args.out}: no such folder")
    written = []
    try:
        for path in args.files:
            kind = input_kind(path)
            stem = os.path.splitext(os.path.basename(path))[0]
            if kind == "trace":
                trace = read_trace(path)
                contacts = (trace["right_foot_contact"], trace["left_foot_contact"])
                save(torso_figure(trace["time"], trace["torso_z"], contacts, f"{stem}: torso height and contacts"),
                     args.out, stem, "torso", written)
                save(balance_figure(trace, f"{stem}: centre of mass and the feet"), args.out, stem, "balance",
                     written)
            elif kind == "report":
                timeline_figures(read_report(path), args.out, stem, written)
            else:
                timeline, torso = read_log(find_hmpc(args.hmpc), path)
                timeline_figures(timeline, args.out, stem, written)
                if torso["torso_z"]:
                    save(torso_figure(torso["time"], torso["torso_z"], None, f"{stem}: torso height"), args.out,
                         stem, "torso", written)
    except InputError as e:
        fail(str(e))
    for path in written:
        print(path)


if __name__ == "__main__":
    main()
