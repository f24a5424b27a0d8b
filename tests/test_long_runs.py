"""Long runs at 1 kHz of every mechanism: the memory held is the stored trajectory and nothing that
grows with the steps.

Each mechanism runs in a fresh process (the test process's own memory would hide everything)
which reports its anonymous resident memory (RssAnon, the heap; sampled every 2 ms by a thread
for the peak): before a run, after it with the result held (heap trimmed), its peak, and what stays once the
result is dropped and the heap trimmed (malloc_trim). A per-step leak, in Python or in
Pinocchio's C++, would stay; a per-step overhead in the recording would raise the peak above the
stored arrays.

The process makes two runs, SHORT then LONG = 4 SHORT (2,501 and 10,001 samples). Memory that grows
with the number of steps shows in what changes from the short run to the long one, at any horizon,
while the fixed costs (imports, caches, allocator slack) cancel: the checks are on those
differences, with a slack per step, plus the absolute bounds of the long run. Until 2026-12 this
was one 60 s run (60,001 samples) with fixed slacks of 8-16 MB: 6 min of the suite, 150 s for
rail_vehicle alone. The per-step sensitivity kept is stated at each check; it is that of the 60 s
run (held, peak) or finer (retained).
"""
import json
import os
import subprocess
import sys
from pathlib import Path

import pytest

import lagrangian_zoo as lz

ROOT = Path(__file__).resolve().parent.parent
SHORT, LONG = 2.5, 10.0     # [s] at 1 kHz: 2,500 and 10,000 steps
PROBE = r"""
import ctypes, gc, json, sys, threading, time
import numpy as np
import lagrangian_zoo as lz
from lagrangian_zoo.simulate import simulate

def anon():
    # anonymous resident memory [B]: the heap; file-backed pages (libraries) are left out, as the
    # kernel may drop and re-read those under memory pressure from other processes
    with open("/proc/self/status") as f:
        for line in f:
            if line.startswith("RssAnon:"):
                return int(line.split()[1]) * 1024

def sampled(fn):
    # (fn(), the peak of anon() while it ran, sampled every 2 ms by a thread)
    peak, stop = [anon()], threading.Event()
    def watch():
        while not stop.is_set():
            peak[0] = max(peak[0], anon())
            stop.wait(0.002)
    th = threading.Thread(target=watch)
    th.start()
    try:
        out = fn()
    finally:
        stop.set()
        th.join()
    return out, max(peak[0], anon())

def trimmed():
    gc.collect()
    ctypes.CDLL("libc.so.6").malloc_trim(0)  # hand freed heap back to the system: what stays is retained
    return anon()

name, horizons = sys.argv[1], [float(a) for a in sys.argv[2:]]
mech = lz.load(name)
spec = mech.spec
sc = spec.scenario("passive" if "passive" in spec.scenarios else spec.default_scenario, mech)
plant = mech.plant(friction=sc.friction, elements=sc.elements)
q0, v0 = mech.to_model(sc.p0, sc.pd0)
simulate(plant, q0, v0, 0.1, inputs=sc.inputs, dt=1e-3)  # warm-up: imports, caches, first allocations
before = trimmed()
runs = []
for horizon in horizons:
    start = time.perf_counter()
    res, peak = sampled(lambda: simulate(plant, q0, v0, horizon, inputs=sc.inputs, dt=1e-3))
    wall = time.perf_counter() - start
    held = trimmed()   # with the result alive: what it holds, without heap freed during the run and not yet trimmed
    stored = sum(a.nbytes for a in res.values() if isinstance(a, np.ndarray))
    n = len(res["t"])
    finite = all(bool(np.all(np.isfinite(a))) for a in res.values() if isinstance(a, np.ndarray))
    del res
    after = trimmed()
    # all relative to `before`, the trimmed heap before the first run: what a run retains accumulates
    runs.append({"t_final": horizon, "samples": n, "wall_s": wall, "stored_MB": stored / 1e6,
                 "held_MB": (held - before) / 1e6, "peak_over_start_MB": (peak - before) / 1e6,
                 "retained_after_free_MB": (after - before) / 1e6, "finite": finite})
print(json.dumps({"scenario": sc.name, "runs": runs}))
"""


@pytest.mark.slow
@pytest.mark.parametrize("name", lz.list_mechanisms())
def test_long_run_holds_only_the_trajectory(name):
    res = subprocess.run([sys.executable, "-c", PROBE, name, str(SHORT), str(LONG)],
                         env=dict(os.environ, PYTHONPATH=str(ROOT)), capture_output=True, text=True, timeout=1200)
    assert res.returncode == 0, res.stderr[-2000:]
    m = json.loads(res.stdout.strip().splitlines()[-1])
    print(f"\n{name}: {json.dumps(m)}")
    short, long = m["runs"]
    assert short["samples"] == 2501 and long["samples"] == 10001 and short["finite"] and long["finite"], m
    steps = long["samples"] - short["samples"]           # 7,500 more steps in the long run
    d_stored = long["stored_MB"] - short["stored_MB"]
    # held with the result: the stored arrays (+ allocator slack of a few MB) ...
    assert long["held_MB"] <= 1.25 * long["stored_MB"] + 8, m
    # ... and what the 7,500 more steps add is their stored samples: 25 % + 133 B per step of slack, the
    # 60 s run's fixed 8 MB spread over its 60,000 steps (1.0 MB here). Held is taken with the heap trimmed
    # (the result alive): arrays of 20-240 KB, about glibc's mmap threshold, freed during the run but not
    # yet handed back made the untrimmed figure depend on the horizon (rotary: +160 B per step at 10 s,
    # +37 B at 60 s). Measured: rotary 1.14 MB more held for 1.14 MB more stored, walking_leg 2.35 for 2.34
    assert long["held_MB"] - short["held_MB"] <= 1.25 * d_stored + 8 / 60_000 * steps, m
    # peak: the preallocated record and the result's arrays side by side at the end (<= 2x), + slack;
    # again per step: 2x the added samples + 267 B per step (the 60 s run's 16 MB over its 60,000 steps)
    assert long["peak_over_start_MB"] <= 2.0 * long["stored_MB"] + 16, m
    assert long["peak_over_start_MB"] - short["peak_over_start_MB"] <= 2.0 * d_stored + 16 / 60_000 * steps, m
    # the result dropped, nothing stays but heap fragments (rotary: 2.3 MB after 60 s) ...
    assert long["retained_after_free_MB"] <= 8, m
    # ... that do not grow with the steps: the long run's 10,000 steps may keep at most 100 B each
    # (1.0 MB) more than the short run kept, finer than the 60 s run's 8 MB (133 B per step); a leak of
    # one small object per step (a 100-byte bytes object in a list: 144 B) kept 1.53-1.77 MB in a trial (rotary
    # and walking_leg, the check failed as it should). Measured: 0-25 B per step
    assert long["retained_after_free_MB"] - short["retained_after_free_MB"] <= 100e-6 * (long["samples"] - 1), m
