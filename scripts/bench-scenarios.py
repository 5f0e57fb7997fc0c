#!/usr/bin/env python3
"""Runs every built-in scenario (hmpc run --list) at the given seeds in lockstep and prints the scenario table of
BENCHMARKS.md: each run judged by its scenario file's pass bounds, with the measure, the planner's iteration time
and the run's wall time. Two runs at a time with one planner thread each (lockstep outcomes do not depend on the
thread count). Usage: scripts/bench-scenarios.py [--hmpc build/bin/hmpc] [--jobs 2] [--scenarios A,B]
[--estimate] [SEED...] (default seeds 1 2). --estimate runs each scenario and seed twice, on the true state and on
the estimate (`hmpc run --estimate`), and prints them side by side with the estimate's error.
"""
import argparse
import concurrent.futures
import json
import subprocess
import sys


def machine_class():
    """'2 vCPU, AMD EPYC' from /proc/cpuinfo."""
    model, cpus = "unknown processor", 0
    try:
        with open("/proc/cpuinfo") as f:
            for line in f:
                if line.startswith("model name"):
                    model = line.split(":", 1)[1].strip()
                elif line.startswith("processor"):
                    cpus += 1
    except OSError:
        pass
    return f"{cpus} vCPU, {model}"


def run(hmpc, scenario, seed, state="--true-state"):
    out = subprocess.run([hmpc, "run", scenario, "--seed", str(seed), "--threads", "1", "--json", state],
                         capture_output=True, text=True)
    try:
        report = json.loads(out.stdout.strip().splitlines()[-1])
    except (IndexError, json.JSONDecodeError):
        return scenario, seed, None, out.returncode, out.stderr.strip().splitlines()[-1:]
    return scenario, seed, report, out.returncode, []


def number(v):
    return f"{v:.3g}" if isinstance(v, float) else str(v).lower()


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("seeds", nargs="*", type=int, default=[1, 2])
    parser.add_argument("--hmpc", default="build/bin/hmpc")
    parser.add_argument("--jobs", type=int, default=2)
    parser.add_argument("--scenarios", default="", help="comma-separated names (default: every built-in one)")
    parser.add_argument("--estimate", action="store_true", help="each run on the true state and on the estimate")
    args = parser.parse_args()
    listing = subprocess.run([args.hmpc, "run", "--list"], capture_output=True, text=True, check=True).stdout
    scenarios = [line.split()[0] for line in listing.splitlines() if line.strip()]
    if args.scenarios:
        wanted = args.scenarios.split(",")
        unknown = [w for w in wanted if w not in scenarios]
        if unknown:
            sys.exit(f"bench-scenarios: no built-in scenario {', '.join(unknown)} (valid: {', '.join(scenarios)})")
        scenarios = wanted
    commit = subprocess.run(["git", "rev-parse", "--short", "HEAD"], capture_output=True, text=True).stdout.strip()
    flags = " ".join((["--scenarios " + args.scenarios] if args.scenarios else []) + (["--estimate"] if args.estimate else []))
    print(f"Commit {commit or 'unknown'}, {machine_class()}; `scripts/bench-scenarios.py {flags + ' ' if flags else ''}"
          f"{' '.join(map(str, args.seeds))}` ({args.jobs} runs at a time, one planner thread each).\n")
    if args.estimate:
        return side_by_side(args, scenarios)
    jobs = [(s, seed) for s in scenarios for seed in args.seeds]
    with concurrent.futures.ThreadPoolExecutor(max_workers=args.jobs) as pool:
        results = list(pool.map(lambda job: run(args.hmpc, *job), jobs))
    print("| scenario | seed | passed | fell | measure | iteration median (p90) | wall |")
    print("| --- | --- | --- | --- | --- | --- | --- |")
    failed = 0
    for scenario, seed, report, status, error in results:
        if report is None:
            failed += 1
            print(f"| `{scenario}` | {seed} | error (exit {status}) | | {' '.join(error)} | | |")
            continue
        measure = ", ".join(f"{k} {number(v)}" for k, v in report["measure"].items()) or "-"
        verdict = "yes" if report["passed"] else "no: " + "; ".join(report["missed"])
        it = report["iteration_ms"]
        print(f"| `{scenario}` | {seed} | {verdict} | {'yes' if report['fell'] else 'no'} | {measure} | "
              f"{it['median']:.0f} ms ({it['p90']:.0f}) | {report['wall_seconds']:.0f} s |")
    return 1 if failed else 0


def outcome(report):
    if report is None:
        return "error"
    measure = ", ".join(f"{k} {number(v)}" for k, v in report["measure"].items())
    return ("passed" if report["passed"] else "missed: " + "; ".join(report["missed"])) + (f" ({measure})" if measure else "")


def side_by_side(args, scenarios):
    """The true state's run and the estimate's of each scenario and seed, and how far the estimate was off."""
    jobs = [(s, seed, state) for s in scenarios for seed in args.seeds for state in ("--true-state", "--estimate")]
    with concurrent.futures.ThreadPoolExecutor(max_workers=args.jobs) as pool:
        results = list(pool.map(lambda job: run(args.hmpc, *job), jobs))
    print("| scenario | seed | true state | estimate | estimate: velocity error RMS, drift per 10 s, confident off by |")
    print("| --- | --- | --- | --- | --- |")
    failed = 0
    for i in range(0, len(results), 2):
        (scenario, seed, truth, _, _), (_, _, estimate, _, _) = results[i], results[i + 1]
        failed += truth is None or estimate is None
        e = (estimate or {}).get("estimation")
        error = (f"{e['velocity_rms_m_s']:.3f} m/s, {100 * e['drift_per_10s_m']:.1f} cm, "
                 f"{e['confident_velocity_max_m_s']:.3f} m/s") if e else "-"
        print(f"| `{scenario}` | {seed} | {outcome(truth)} | {outcome(estimate)} | {error} |")
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
