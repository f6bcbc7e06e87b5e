#!/usr/bin/env python3
"""Peer comparison: SciPy doing a transient sweep point's work, against ctrlsweep.

Problems: the order-6 CRA, CDM and Butterworth polynomials (ctrlsweep side:
BM_StepResponseAndMetrics, the zero-order-hold path with the step metrics only) and the
Butterworth-6 ratio k-scaling at k = 1, 1.5, 2, 3 (ctrlsweep side: BM_TransientPoint, a
whole sweep point: design, poles, step, frequency and pole metrics, the result row), and
the whole ratio sweep over k in [1, 3] (ctrlsweep side: BM_SweepButterworthRatio, the mean
evaluation time per point of a 20,000-point sweep on one thread). The ctrlsweep times are
Google Benchmark medians of the same invocation; its metrics are exact (`ctrlsweep
analyze step --json`) and serve as the reference for SciPy's accuracy.

SciPy is timed two ways:

* "converged" -- what a SciPy user does without knowing the answer, per point: the
  poles (numpy.roots); rise time, settling time and overshoot from scipy.signal.step on SciPy's own horizon (7 / min |Re p|, doubled
  until the response ends inside the 2 % band) with the sample count doubled from SciPy's
  default 100 until no metric moves by more than its tolerance between two successive
  runs (0.01 percentage points of overshoot, 0.1 % in time); the bandwidth and resonant
  peak on a logarithmic frequency grid refined the same way (0.1 %, 0.01 dB). Its time is
  the sum of every run the refinement needed; its accuracy against the exact metrics is
  printed beside it.
* "hindsight" -- the smallest sample count whose step metrics match ctrlsweep's exact
  ones, on a horizon of 1.5 x the exact settling time, step metrics only: a lower bound
  on SciPy's cost that no user reaches without the exact answer in hand.

Usage: bench/peer/scipy_step.py BUILD_DIR [CPU]   (e.g. build/release; CPU: the one both sides
run on, default the highest allowed -- see one_cpu.py)
Needs Debian's python3-scipy (installed by scripts/install_deps.sh).
"""
import json
import math
import subprocess
import sys
import time
import timeit

import numpy as np
import scipy.signal as sg

import one_cpu  # bench/peer/one_cpu.py

OVERSHOOT_TOL = 0.01    # percentage points
TIME_TOL = 1e-3         # relative
FREQ_TOL = 1e-3         # relative (bandwidth)
PEAK_DB_TOL = 0.01      # dB (resonant peak)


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


def step_metrics(t, y, yf):
    """stepinfo-style metrics from samples, by linear interpolation (as MATLAB's stepinfo on data)."""
    def crossing(level):
        k = int(np.argmax(y >= level))
        return t[k - 1] + (level - y[k - 1]) / (y[k] - y[k - 1]) * (t[k] - t[k - 1])

    out = np.nonzero(np.abs(y - yf) > 0.02 * abs(yf))[0]
    k = out[-1]
    if k + 1 >= len(t):
        return None  # still outside the band at the horizon
    level = yf + (0.02 if y[k] > yf else -0.02) * abs(yf)
    settling = t[k] + (level - y[k]) / (y[k + 1] - y[k]) * (t[k + 1] - t[k])
    return {"rise_time": crossing(0.9 * yf) - crossing(0.1 * yf),
            "settling_time": settling,
            "overshoot_pct": max(0.0, 100.0 * (y.max() / yf - 1.0))}


def frequency_metrics(system, poles, points):
    magnitudes = np.abs(poles)
    w = np.logspace(math.log10(magnitudes.min()) - 2.0, math.log10(magnitudes.max()) + 1.0, points)
    _, h = sg.freqresp(system, w)
    mag = np.abs(h)
    dc = abs(system.num[-1] / system.den[-1])
    below = np.nonzero(mag < dc * 10 ** (-3 / 20))[0]
    bandwidth = math.inf
    if len(below):
        i = below[0]
        level = math.log(dc * 10 ** (-3 / 20))
        a, b = math.log(mag[i - 1]), math.log(mag[i])
        bandwidth = math.exp(math.log(w[i - 1]) + (level - a) / (b - a) * (math.log(w[i]) - math.log(w[i - 1])))
    return {"bandwidth": bandwidth, "resonant_peak_db": 20 * math.log10(max(mag.max(), dc) / dc)}


def close(a, b, key):
    if key == "overshoot_pct":
        return abs(a - b) <= OVERSHOOT_TOL
    if key == "resonant_peak_db":
        return abs(a - b) <= PEAK_DB_TOL
    if math.isinf(a) or math.isinf(b):
        return a == b
    return abs(a - b) <= (FREQ_TOL if key == "bandwidth" else TIME_TOL) * abs(b)


def scipy_converged(den):
    """One sweep point as a SciPy user computes it; returns (metrics, seconds, samples)."""
    start = time.perf_counter()
    num = [den[-1]]
    system = sg.lti(num, den)
    poles = np.roots(den)
    yf = num[0] / den[-1]
    horizon = 7.0 / np.min(np.abs(poles.real))  # SciPy's own default response time
    samples, previous = 100, None
    while True:
        t, y = sg.step(system, T=np.linspace(0.0, horizon, samples))
        m = step_metrics(t, y, yf)
        if m is None:
            horizon *= 2.0
            previous = None
            continue
        if previous is not None and all(close(m[k], previous[k], k) for k in m):
            break
        previous, samples = m, 2 * samples
    points, previous_f = 500, None
    while True:
        f = frequency_metrics(system, poles, points)
        if previous_f is not None and all(close(f[k], previous_f[k], k) for k in f):
            break
        previous_f, points = f, 2 * points
    m.update(f)
    return m, time.perf_counter() - start, samples


def scipy_hindsight(den, exact):
    """The smallest sampling that meets the tolerances, found knowing the exact answer; timed."""
    num = [den[-1]]
    yf = num[0] / den[-1]
    horizon = 1.5 * exact["settling_time"]

    def run(samples):
        t, y = sg.step(sg.lti(num, den), T=np.linspace(0.0, horizon, samples))
        return step_metrics(t, y, yf)

    samples = 16
    while True:
        m = run(samples)
        if m is not None and all(close(m[k], exact[k], k) for k in ("overshoot_pct", "rise_time", "settling_time")):
            break
        samples *= 2
    runs = 20
    return timeit.timeit(lambda: run(samples), number=runs) / runs, samples


def worst_error(m, exact):
    """The largest error of SciPy's metrics, each in its own tolerance's units."""
    worst, which = 0.0, ""
    for key in m:
        a, b = m[key], exact[key]
        if key == "overshoot_pct":
            e = abs(a - b) / OVERSHOOT_TOL
        elif key == "resonant_peak_db":
            e = abs(a - b) / PEAK_DB_TOL
        elif math.isinf(a) or math.isinf(b):
            e = 0.0 if a == b else math.inf
        else:
            e = abs(a - b) / abs(b) / (FREQ_TOL if key == "bandwidth" else TIME_TOL)
        if e > worst:
            worst, which = e, key
    return worst, which


def medians(build, bench, benchmark_filter):
    out = subprocess.run(
        [f"{build}/bench/{bench}", f"--benchmark_filter={benchmark_filter}", "--benchmark_format=json",
         "--benchmark_repetitions=5", "--benchmark_report_aggregates_only=true"],
        capture_output=True, text=True, check=True)
    unit = {"us": 1e-6, "ns": 1e-9, "ms": 1e-3}
    return {b["run_name"]: b for b in json.loads(out.stdout)["benchmarks"] if b.get("aggregate_name") == "median"}, unit


def exact_metrics(build, den):
    exact = json.loads(subprocess.run(
        [f"{build}/ctrlsweep", "analyze", "step", "--den", ",".join(map(repr, den)), "--json"],
        capture_output=True, text=True, check=True).stdout)
    return {key: math.inf if value is None else value for key, value in exact.items()}  # JSON null: infinite


def main():
    build = sys.argv[1] if len(sys.argv) > 1 else "build/release"
    cpu = one_cpu.pin(sys.argv, 2)
    print(f"both sides pinned to CPU {cpu}")
    # Each problem's ctrlsweep time is measured just before its SciPy time (the VM's speed
    # drifts within minutes): (name, polynomial, bench program, benchmark filter).
    problems = [("cra n=6 (zoh path)", cra(6), "BM_StepResponseAndMetrics/0/6$"),
                ("cdm n=6 (zoh path)", cdm(6), "BM_StepResponseAndMetrics/1/6$"),
                ("butterworth n=6 (zoh path)", butterworth(6), "BM_StepResponseAndMetrics/2/6$")]
    for k100 in (100, 150, 200, 300):
        problems.append((f"bw6 ratio k={k100 / 100:g} (point)", ratio_scaled(BUTTERWORTH6_PAPER, k100 / 100),
                         f"BM_TransientPoint/{k100}$"))
    print("SciPy 'converged': poles, step and frequency metrics refined until they stop moving (no reference);")
    print("SciPy 'hindsight': the fewest samples meeting the tolerances, found with the exact answer, step only.")
    print("error: SciPy's worst metric error in units of its tolerance (<= 1 meets it).")
    print(f"{'problem':<28} {'ctrlsweep':>10} {'converged':>10} {'samples':>8} {'error':>12} {'speed-up':>9}"
          f" {'hindsight':>10} {'samples':>8} {'speed-up':>9}")
    for name, den, benchmark_filter in problems:
        measured, unit = medians(build, "bench_step_response", benchmark_filter)
        (ours,) = measured.values()
        our_time = ours["real_time"] * unit[ours["time_unit"]]
        exact = exact_metrics(build, den)
        runs = 5
        converged = [scipy_converged(den) for _ in range(runs)]
        seconds = sorted(c[1] for c in converged)[runs // 2]
        metrics, samples = converged[0][0], converged[0][2]
        error, key = worst_error(metrics, exact)
        hind_seconds, hind_samples = scipy_hindsight(den, exact)
        print(f"{name:<28} {our_time * 1e6:>8.2f}us {seconds * 1e3:>8.2f}ms {samples:>8} {error:>5.2f} {key:<6.6} "
              f"{seconds / our_time:>8.0f}x {hind_seconds * 1e3:>8.3f}ms {hind_samples:>8} {hind_seconds / our_time:>8.0f}x")

    # The whole sweep: SciPy 'converged' on 41 points spread over k in [1, 3] (their mean
    # stands for the 20,000 of BM_SweepButterworthRatio), against the benchmark's mean
    # evaluation time per point. The VM's speed drifts by tens of per cent within minutes,
    # so the two sides alternate over three rounds (each side a median of five there) and
    # the ratio is given per round and as their median.
    grid = np.linspace(1.0, 3.0, 41)
    dens = [ratio_scaled(BUTTERWORTH6_PAPER, float(k)) for k in grid]
    worst = (0.0, "", 0.0)
    for k, den in zip(grid, dens):
        error, key = worst_error(scipy_converged(den)[0], exact_metrics(build, den))
        if error > worst[0]:
            worst = (error, key, float(k))
    rounds = []
    for _ in range(3):
        sweep, _ = medians(build, "bench_sweep", "BM_SweepButterworthRatio/threads:1/store:0")
        sweep_us = next(iter(sweep.values()))["us_per_point_eval"]
        runs = 5
        mean = sum(sorted(scipy_converged(den)[1] for _ in range(runs))[runs // 2] for den in dens) / len(dens)
        rounds.append((sweep_us, mean, mean / (sweep_us * 1e-6)))
    print(f"\nButterworth-6 ratio sweep, k in [1, 3], one thread (ctrlsweep: BM_SweepButterworthRatio, evaluation "
          f"per point; SciPy 'converged': mean over {len(grid)} values of k; worst SciPy error "
          f"{worst[0]:.2f} x tolerance, {worst[1]} at k = {worst[2]:.2f}):")
    for i, (ours_us, theirs, ratio) in enumerate(rounds, 1):
        print(f"  round {i}: ctrlsweep {ours_us:.2f} us per point, SciPy {theirs * 1e3:.2f} ms per point: {ratio:.0f}x")
    print(f"  speed-up (median of the rounds): {sorted(r[2] for r in rounds)[1]:.0f}x")

if __name__ == "__main__":
    main()
