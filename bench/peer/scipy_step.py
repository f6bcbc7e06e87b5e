#!/usr/bin/env python3
"""Peer comparison: SciPy's signal.step plus stepinfo-style metrics vs ctrlsweep.

For each order-6 problem of bench_step_response (CRA, CDM, Butterworth: ctrlsweep's
zero-order-hold path, BM_StepResponseAndMetrics) and the Butterworth-6 ratio k-scaling
at k = 1, 1.5, 2, 3 (a whole transient sweep point, BM_TransientPoint), the number of
SciPy samples is doubled until its metrics (linear interpolation, as MATLAB's stepinfo
does on data) match ctrlsweep's exact ones within the metric tolerances (0.01
percentage points of overshoot, 0.1 % relative in time) -- "equal accuracy" -- and that
configuration is then timed. The ctrlsweep time comes from the Google Benchmark binary
run on the same machine in the same invocation.

Usage: bench/peer/scipy_step.py BUILD_DIR   (e.g. build/release)
Needs Debian's python3-scipy (installed by scripts/install_deps.sh).
"""
import json
import math
import subprocess
import sys
import timeit

import numpy as np
import scipy.signal as sg


def cra(n, alpha=2.45, tau=1.0):
    ratios = [alpha] + [(math.sin(k * math.pi / n) + math.sin(math.pi / n)) /
                        (2 * math.sin(k * math.pi / n)) * alpha for k in range(2, n)]
    a, beta = [1.0, tau], 1.0 / tau
    for i in range(1, n):
        beta *= ratios[i - 1]
        a.append(a[i] / beta)
    return list(reversed(a))


def cdm(n, tau=1.0):
    gamma = [2.5] + [2.0] * (n - 2)
    a, beta = [1.0, tau], 1.0 / tau
    for i in range(1, n):
        beta *= gamma[i - 1]
        a.append(a[i] / beta)
    return [c / a[-1] for c in reversed(a)]


def butterworth(n):
    poles = [np.exp(1j * math.pi * (2 * k + n + 1) / (2 * n)) for k in range(n)]
    return list(np.real(np.poly(poles)))


BUTTERWORTH6_PAPER = [1, 3.8637, 7.4641, 9.1416, 7.4641, 3.8637, 1]  # highest first


def ratio_scaled(den_highest_first, k):
    """Theorem 2 k-scaling: a'_i = k^(n(n-1)/2 - i(i-1)/2) a_i on the monic form."""
    a = [c / den_highest_first[0] for c in reversed(den_highest_first)]  # lowest first
    n = len(a) - 1
    return list(reversed([a[i] * k ** (n * (n - 1) // 2 - i * (i - 1) // 2) for i in range(n + 1)]))


def scipy_metrics(den, horizon, samples):
    num = [den[-1]]
    t = np.linspace(0.0, horizon, samples)
    t, y = sg.step(sg.lti(num, den), T=t)
    yf = num[0] / den[-1]

    def crossing(level):
        k = int(np.argmax(y >= level))
        return t[k - 1] + (level - y[k - 1]) / (y[k] - y[k - 1]) * (t[k] - t[k - 1])

    out = np.nonzero(np.abs(y - yf) > 0.02 * abs(yf))[0]
    k = out[-1]
    level = yf + (0.02 if y[k] > yf else -0.02) * abs(yf)
    settling = t[k] + (level - y[k]) / (y[k + 1] - y[k]) * (t[k + 1] - t[k])
    return {"rise_time": crossing(0.9 * yf) - crossing(0.1 * yf),
            "settling_time": settling,
            "overshoot_pct": max(0.0, 100.0 * (y.max() / yf - 1.0))}


def within_tolerance(reference, candidate):
    return (abs(candidate["overshoot_pct"] - reference["overshoot_pct"]) <= 0.01 and
            all(abs(candidate[k] - reference[k]) <= 1e-3 * abs(reference[k])
                for k in ("rise_time", "settling_time")))


def main():
    build = sys.argv[1] if len(sys.argv) > 1 else "build/release"
    bench = subprocess.run(
        [f"{build}/bench/bench_step_response", "--benchmark_filter=BM_StepResponseAndMetrics/./6$",
         "--benchmark_format=json", "--benchmark_repetitions=5",
         "--benchmark_report_aggregates_only=true"],
        capture_output=True, text=True, check=True)
    unit = {"us": 1e-6, "ns": 1e-9, "ms": 1e-3}
    ours = {}
    for b in json.loads(bench.stdout)["benchmarks"]:
        if b.get("aggregate_name") == "median":
            family = int(b["run_name"].split("/")[1])
            ours[family] = b["real_time"] * unit[b["time_unit"]]
    # The transient sweep point of the Butterworth-6 ratio k-scaling (design, poles, step
    # and frequency metrics, the row: more work than the SciPy side does).
    points = subprocess.run(
        [f"{build}/bench/bench_step_response", "--benchmark_filter=BM_TransientPoint",
         "--benchmark_format=json", "--benchmark_repetitions=5",
         "--benchmark_report_aggregates_only=true"],
        capture_output=True, text=True, check=True)
    ks = {}
    for b in json.loads(points.stdout)["benchmarks"]:
        if b.get("aggregate_name") == "median":
            ks[int(b["run_name"].split("/")[1])] = b["real_time"] * unit[b["time_unit"]]
    problems = [("cra", cra(6), ours[0]), ("cdm", cdm(6), ours[1]), ("butterworth", butterworth(6), ours[2])]
    for k100 in sorted(ks):
        problems.append((f"bw6 ratio k={k100 / 100:g}", ratio_scaled(BUTTERWORTH6_PAPER, k100 / 100), ks[k100]))
    print(f"{'problem':<18} {'scipy samples':>13} {'scipy time':>11} {'ctrlsweep':>10} {'speed-up':>9}")
    for name, den, our_time in problems:
        exact = json.loads(subprocess.run(
            [f"{build}/ctrlsweep", "analyze", "step", "--den", ",".join(map(repr, den)), "--json"],
            capture_output=True, text=True, check=True).stdout)
        horizon = 1.5 * exact["settling_time"]
        samples = 16
        while not within_tolerance(exact, scipy_metrics(den, horizon, samples)):
            samples *= 2
        runs = 20
        seconds = timeit.timeit(lambda: scipy_metrics(den, horizon, samples), number=runs) / runs
        print(f"{name:<18} {samples:>13} {seconds * 1e3:>9.3f}ms {our_time * 1e6:>8.2f}us "
              f"{seconds / our_time:>8.0f}x")


if __name__ == "__main__":
    main()
