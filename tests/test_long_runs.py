"""Long runs: 60 s at 1 kHz (60,001 samples) of every mechanism; the memory held is the stored
trajectory and nothing that grows with the steps.

Each mechanism runs in a fresh process (the test process's own memory would hide everything)
which reports its anonymous resident memory (RssAnon, the heap; sampled every 2 ms by a thread
for the peak): before the run, after it with the result held, its peak, and what stays once the
result is dropped and the heap trimmed (malloc_trim). A per-step leak, in Python or in
Pinocchio's C++, would stay; a per-step overhead in the recording would raise the peak above the
stored arrays.
"""
import json
import os
import subprocess
import sys
from pathlib import Path

import pytest

import lagrangian_zoo as lz

ROOT = Path(__file__).resolve().parent.parent
PROBE = r"""
import gc, json, sys, threading, time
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

name = sys.argv[1]
mech = lz.load(name)
spec = mech.spec
sc = spec.scenario("passive" if "passive" in spec.scenarios else spec.default_scenario, mech)
plant = mech.plant(friction=sc.friction, elements=sc.elements)
q0, v0 = mech.to_model(sc.p0, sc.pd0)
run = lambda: simulate(plant, q0, v0, 60.0, inputs=sc.inputs, dt=1e-3)
simulate(plant, q0, v0, 0.1, inputs=sc.inputs, dt=1e-3)  # warm-up: imports, caches, first allocations
gc.collect()
before = anon()
start = time.perf_counter()
res, peak1 = sampled(run)
wall = time.perf_counter() - start
held = anon()
stored = sum(a.nbytes for a in res.values() if isinstance(a, np.ndarray))
n = len(res["t"])
finite = all(bool(np.all(np.isfinite(a))) for a in res.values() if isinstance(a, np.ndarray))
del res
gc.collect()
import ctypes
ctypes.CDLL("libc.so.6").malloc_trim(0)  # hand freed heap back to the system: what stays is retained
after = anon()
print(json.dumps({"scenario": sc.name, "samples": n, "wall_s": wall, "stored_MB": stored / 1e6,
                  "held_MB": (held - before) / 1e6, "peak_over_start_MB": (peak1 - before) / 1e6,
                  "retained_after_free_MB": (after - before) / 1e6, "finite": finite}))
"""


@pytest.mark.slow
@pytest.mark.parametrize("name", lz.list_mechanisms())
def test_60_s_at_1_khz_holds_only_the_trajectory(name):
    res = subprocess.run([sys.executable, "-c", PROBE, name], env=dict(os.environ, PYTHONPATH=str(ROOT)),
                         capture_output=True, text=True, timeout=1200)
    assert res.returncode == 0, res.stderr[-2000:]
    m = json.loads(res.stdout.strip().splitlines()[-1])
    print(f"\n{name}: {json.dumps(m)}")
    assert m["samples"] == 60001 and m["finite"]
    # held with the result: the stored arrays (+ allocator slack of a few MB)
    assert m["held_MB"] <= 1.25 * m["stored_MB"] + 8, m
    # peak: the preallocated record and the result's arrays side by side at the end (<= 2x), + slack
    assert m["peak_over_start_MB"] <= 2.0 * m["stored_MB"] + 16, m
    # the result dropped, nothing stays but heap fragments (rotary: 2.3 MB); a leak of 140 bytes per
    # step (one small numpy array) would keep 8 MB more
    assert m["retained_after_free_MB"] <= 8, m
