#!/usr/bin/env python3
"""Peer comparison: one dithered didf_ex1 run (1 s, rtol 1e-6) in SciPy vs ctrlsweep.

SciPy's solve_ivp (LSODA, the usual reference, and DOP853) integrates the same loop --
G = 100/(s+100), K = 1, all-pass shifter, dither l sin(10 pi w0 t), designed kp, kq =
-2, -1, injection subtract -- with int e^2 as a state, at w_d = 50, 100 and 150 rad/s.
Accuracy: the residual amplitude against a DOP853 run at rtol 1e-11. Time: SciPy per
run against the Google Benchmark medians of bench_disturbance (BM_DidfDitheredAt: the
default path, the one-period map, at each w_d; BM_DidfDithered: the exact path, dopri5 and
ARKODE's ERK at w_d = 100), and against a 40-run sweep (`ctrlsweep run`, w_d = 50..150, one
thread, start-up amortised: its wall time over 40), measured in the same invocation (LSODA:
the median of three runs); the ctrlsweep residuals come from `ctrlsweep simulate` with the
defaults.

Usage: bench/peer/scipy_didf.py BUILD_DIR [CPU]   (e.g. build/release; CPU: the one both sides
run on, default the highest allowed -- see one_cpu.py)
"""
import json
import subprocess
import sys
import time

import numpy as np
from scipy.integrate import solve_ivp

import one_cpu  # bench/peer/one_cpu.py

W0, L, KP, KQ, HORIZON = 100.0, 1.0, -2.0, -1.0, 1.0
W2 = 10 * np.pi * W0


def make_rhs(w_d):
    def rhs(t, s):
        x, z, _ = s
        e = -x
        v = e
        h = v - 2 * W0 * z
        c = 2 * (L * np.sin(W2 * t)) ** 2 * (KP * v + KQ * h)
        u = v + np.cos(w_d * t) - c
        return [-100 * x + 100 * u, -W0 * z + v, e * e]
    return rhs


def residual(w_d, method, rtol, atol):
    period = 2 * np.pi / w_d
    window_start = HORIZON - np.floor(0.3 * HORIZON / period + 1e-9) * period
    sol = solve_ivp(make_rhs(w_d), (0, HORIZON), [0, 0, 0], method=method, rtol=rtol, atol=atol,
                    t_eval=[window_start, HORIZON])
    return np.sqrt(2 * (sol.y[2][1] - sol.y[2][0]) / (HORIZON - window_start)), sol.nfev


def ctrlsweep_residual(build, w_d):
    out = subprocess.run([f"{build}/ctrlsweep", "simulate", "didf_ex1", "--set", "method=didf",
                          "--set", f"w_d={w_d}", "--json"], capture_output=True, text=True, check=True)
    return json.loads(out.stdout)["residual_amplitude"]


SWEEP_SPEC = """[sweep]
name = "peer-didf-40"
scenario = "didf_ex1"
methods = ["didf"]
[grid]
w_d = { linspace = [50.0, 150.0, 40] }
"""


def sweep_seconds_per_run(build):
    """A 40-run dithered sweep on one thread: the mean of the points' own evaluation times
    (wall_seconds, as the sweep stored them; the sweep's start-up and storage are not in them)."""
    import tempfile
    with tempfile.TemporaryDirectory() as folder:
        spec, db = f"{folder}/peer.toml", f"{folder}/peer.db"
        with open(spec, "w") as f:
            f.write(SWEEP_SPEC)
        subprocess.run([f"{build}/ctrlsweep", "run", spec, "--db", db, "--threads", "1", "--quiet"],
                       capture_output=True, text=True, check=True)
        out = subprocess.run([f"{build}/ctrlsweep", "query", "--db", db, "--format", "csv",
                              "SELECT avg(wall_seconds), count(*) FROM v_disturbance WHERE status = 'ok'"],
                             capture_output=True, text=True, check=True)
        mean, count = out.stdout.strip().splitlines()[-1].split(",")
    if int(count) != 40:
        raise SystemExit(f"the 40-run sweep stored {count} ok points")
    return float(mean)


def main():
    build = sys.argv[1] if len(sys.argv) > 1 else "build/release"
    cpu = one_cpu.pin(sys.argv, 2)
    print(f"both sides pinned to CPU {cpu}")
    bench = json.loads(subprocess.run(
        [f"{build}/bench/bench_disturbance",
         "--benchmark_format=json", "--benchmark_repetitions=5", "--benchmark_filter=BM_DidfDithered(/[234]|At/.*)$",
         "--benchmark_report_aggregates_only=true"], capture_output=True, text=True, check=True).stdout)
    ours, at = {}, {}
    for b in bench["benchmarks"]:
        if b.get("aggregate_name") != "median":
            continue
        seconds = b["real_time"] * {"ms": 1e-3, "us": 1e-6, "ns": 1e-9}[b["time_unit"]]
        if b["run_name"].startswith("BM_DidfDitheredAt/"):
            at[float(b["run_name"].split("/")[1])] = seconds
        else:
            ours[b["label"]] = seconds
    print(f"ctrlsweep per run at w_d = 100 (bench_disturbance medians): exact {ours['exact'] * 1e3:.3f} ms, "
          f"dopri5 {ours['dopri5'] * 1e3:.2f} ms, ARKODE erk {ours['erk'] * 1e3:.2f} ms")
    per_run = sweep_seconds_per_run(build)
    print(f"ctrlsweep per run in a 40-run sweep (w_d = 50..150, 1 thread): {per_run * 1e3:.3f} ms")
    print(f"{'w_d':>5} {'reference':>12} {'ctrlsweep':>12} {'rel.err':>9} {'time':>8} {'LSODA':>12} {'rel.err':>9} "
          f"{'LSODA time':>11} {'speed-up':>9} {'in sweep':>9}")
    for w_d in (50.0, 100.0, 150.0):
        reference, _ = residual(w_d, "DOP853", 1e-11, 1e-13)
        mine = ctrlsweep_residual(build, w_d)
        times = []
        for _ in range(3):  # the median of three LSODA runs
            start = time.perf_counter()
            lsoda, _ = residual(w_d, "LSODA", 1e-6, 1e-9)
            times.append(time.perf_counter() - start)
        seconds = sorted(times)[1]
        print(f"{w_d:>5.0f} {reference:>12.8f} {mine:>12.8f} {mine / reference - 1:>+9.1e} {at[w_d] * 1e3:>6.3f}ms "
              f"{lsoda:>12.8f} {lsoda / reference - 1:>+9.1e} {seconds * 1e3:>9.1f}ms {seconds / at[w_d]:>8.0f}x "
              f"{seconds / per_run:>8.0f}x")


if __name__ == "__main__":
    main()
