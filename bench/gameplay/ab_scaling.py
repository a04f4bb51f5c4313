#!/usr/bin/python3
"""One worker against two, side by side: the particle jobs' scaling (issue 22) on a shared machine.

Runs each given particle_bench binary in turn, ROUNDS times, each run with its repetitions
interleaved at random (so a slow second core hurts the 1- and 2-worker cases alike), and prints
per benchmark the median ns per particle (ns per run for BM_TwoCoreCeiling) of 1 and 2
workers and the median of the per-run ratios, with every run's ratio; then the best (least
disturbed: the neighbours' noise only adds time) repetition of 1 and 2 workers over all rounds
and their ratio.

  /usr/bin/python3 bench/gameplay/ab_scaling.py BIN[,BIN...] [ROUNDS [FILTER [MIN_TIME]]]

e.g. a base build against the new one: ab_scaling.py /tmp/base/particle_bench,build/bench/gameplay/particle_bench 5 . 0.2
"""
import collections
import json
import statistics
import subprocess
import sys


def run_once(binary, pattern, min_time):
    out = subprocess.run([binary, "--benchmark_filter=" + pattern, "--benchmark_repetitions=5",
                          "--benchmark_min_time=" + min_time, "--benchmark_enable_random_interleaving=true",
                          "--benchmark_format=json"], capture_output=True, text=True, check=True).stdout
    per = collections.defaultdict(list)
    for b in json.loads(out)["benchmarks"]:
        if b.get("run_type") == "iteration":
            per[b["run_name"]].append(b.get("ns_per_particle", b.get("ns_per_run", b.get("ns_per_chunk"))))
    return {name: statistics.median(v) for name, v in per.items()}, {name: min(v) for name, v in per.items()}


def main():
    binaries = sys.argv[1].split(",")
    rounds = int(sys.argv[2]) if len(sys.argv) > 2 else 5
    pattern = sys.argv[3] if len(sys.argv) > 3 else "."
    min_time = sys.argv[4] if len(sys.argv) > 4 else "0.2"
    results = {b: collections.defaultdict(list) for b in binaries}
    best = {b: {} for b in binaries}  # the least disturbed repetition of all rounds
    for _ in range(rounds):
        for b in binaries:
            medians, mins = run_once(b, pattern, min_time)
            for name, ns in medians.items():
                results[b][name].append(ns)
            for name, ns in mins.items():
                best[b][name] = min(best[b].get(name, ns), ns)
    for b in binaries:
        print(b)
        for name in sorted(results[b]):
            if "threads:1" not in name:
                continue
            one, two = results[b][name], results[b][name.replace("threads:1", "threads:2")]
            ratios = [x / y for x, y in zip(one, two)]
            label = name.split("/threads")[0]
            print(f"  {label:45s} 1w {statistics.median(one):8.2f} 2w {statistics.median(two):8.2f} ns"
                  f"  ratio median {statistics.median(ratios):.2f} (runs {' '.join(f'{r:.2f}' for r in ratios)})")
            b1, b2 = best[b][name], best[b][name.replace("threads:1", "threads:2")]
            print(f"  {'':45s} best 1w {b1:8.2f} 2w {b2:8.2f} ns  ratio of the bests {b1 / b2:.2f}")


if __name__ == "__main__":
    main()
