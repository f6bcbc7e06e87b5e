#!/usr/bin/env python3
"""Peer comparison: one dithered didf_ex1 run (1 s, rtol 1e-6) in SciPy vs ctrlsweep.

SciPy's solve_ivp (LSODA, the issue's reference, and DOP853) integrates the same
loop -- G = 100/(s+100), K = 1, all-pass shifter, dither l sin(10 pi w0 t), designed
kp, kq = -2, -1, injection subtract -- with int e^2 as a state; the residual amplitude
is compared with a DOP853 run at rtol 1e-11 ("accuracy"), and the time per run with the
Google Benchmark median of bench_disturbance (BM_DidfDithered, ERK and Adams) measured
in the same invocation on the same machine.

Usage: bench/peer/scipy_didf.py BUILD_DIR   (e.g. build/release)
"""
import json
import subprocess
import sys
import time

import numpy as np
from scipy.integrate import solve_ivp

W0, L, KP, KQ, HORIZON = 100.0, 1.0, -2.0, -1.0, 1.0
W2 = 10 * np.pi * W0


def rhs(t, s):
    x, z, _ = s
    e = -x
    v = e
    h = v - 2 * W0 * z
    c = 2 * (L * np.sin(W2 * t)) ** 2 * (KP * v + KQ * h)
    u = v + np.cos(W0 * t) - c
    return [-100 * x + 100 * u, -W0 * z + v, e * e]


def residual(method, rtol, atol):
    period = 2 * np.pi / W0
    window_start = HORIZON - np.floor(0.3 * HORIZON / period + 1e-9) * period
    sol = solve_ivp(rhs, (0, HORIZON), [0, 0, 0], method=method, rtol=rtol, atol=atol,
                    t_eval=[window_start, HORIZON])
    return np.sqrt(2 * (sol.y[2][1] - sol.y[2][0]) / (HORIZON - window_start)), sol.nfev


def main():
    build = sys.argv[1] if len(sys.argv) > 1 else "build/release"
    reference, _ = residual("DOP853", 1e-11, 1e-13)
    bench = json.loads(subprocess.run(
        [f"{build}/bench/bench_disturbance", "--benchmark_filter=BM_DidfDithered/[02]$",
         "--benchmark_format=json", "--benchmark_repetitions=3",
         "--benchmark_report_aggregates_only=true"], capture_output=True, text=True, check=True).stdout)
    print(f"reference residual (DOP853, rtol 1e-11): {reference:.8f}")
    print(f"{'run':<22} {'time':>10} {'residual':>12} {'rel. error':>11}")
    for b in bench["benchmarks"]:
        if b.get("aggregate_name") != "median":
            continue
        seconds = b["real_time"] * {"ms": 1e-3, "us": 1e-6, "ns": 1e-9}[b["time_unit"]]
        print(f"{'ctrlsweep ' + b['label']:<22} {seconds * 1e3:>8.2f}ms {b['residual']:>12.8f} "
              f"{b['residual'] / reference - 1:>+11.2e}")
        if b["label"] == "erk":
            ours = seconds
    for method in ("LSODA", "DOP853"):
        start = time.perf_counter()
        value, nfev = residual(method, 1e-6, 1e-9)
        seconds = time.perf_counter() - start
        print(f"{'scipy ' + method:<22} {seconds * 1e3:>8.1f}ms {value:>12.8f} "
              f"{value / reference - 1:>+11.2e}   ({nfev} rhs, {seconds / ours:.0f}x ctrlsweep erk)")


if __name__ == "__main__":
    main()
