"""Pinning for the peer comparisons: both sides on one CPU.

The two vCPUs of a shared VM can run at different speeds for minutes at a time (on the
machine these benchmarks were written on, the same benchmark took 12.6 us per point on
CPU 0 and 9.8 us on CPU 1, back to back). A ratio of two timings means something only
when both ran on the same CPU, so the scripts pin themselves before they time anything;
the benchmark programs they start inherit the affinity.
"""
import os


def pin(argv, position):
    """Pins this process to the CPU named by argv[position] (default: the highest CPU it
    may run on) and returns that CPU."""
    allowed = os.sched_getaffinity(0)
    cpu = int(argv[position]) if len(argv) > position else max(allowed)
    if cpu not in allowed:
        raise SystemExit(f"CPU {cpu} is not one this process may run on ({sorted(allowed)})")
    os.sched_setaffinity(0, {cpu})
    return cpu
