#!/usr/bin/env python3
"""Runs every built-in scenario (hmpc run --list) at the given seeds in lockstep and prints the scenario table of
BENCHMARKS.md: each run judged by its scenario file's pass bounds, with the measure, the planner's iteration time
and the run's wall time. Two runs at a time with one planner thread each (lockstep outcomes do not depend on the
thread count). Usage: scripts/bench-scenarios.py [--hmpc build/bin/hmpc] [--jobs 2] [SEED...] (default seeds 1 2).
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


def run(hmpc, scenario, seed):
    out = subprocess.run([hmpc, "run", scenario, "--seed", str(seed), "--threads", "1", "--json"],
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
    args = parser.parse_args()
    listing = subprocess.run([args.hmpc, "run", "--list"], capture_output=True, text=True, check=True).stdout
    scenarios = [line.split()[0] for line in listing.splitlines() if line.strip()]
    commit = subprocess.run(["git", "rev-parse", "--short", "HEAD"], capture_output=True, text=True).stdout.strip()
    jobs = [(s, seed) for s in scenarios for seed in args.seeds]
    with concurrent.futures.ThreadPoolExecutor(max_workers=args.jobs) as pool:
        results = list(pool.map(lambda job: run(args.hmpc, *job), jobs))
    print(f"Commit {commit or 'unknown'}, {machine_class()}; `scripts/bench-scenarios.py "
          f"{' '.join(map(str, args.seeds))}` ({args.jobs} runs at a time, one planner thread each).\n")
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


if __name__ == "__main__":
    sys.exit(main())
