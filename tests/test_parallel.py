"""Parallel use: two replay, demo or live-viewer runs at once do not interfere; every server
started is ended, also on an error, an interrupt, or the death of the process that started it."""
import json
import os
import signal
import subprocess
import sys
import textwrap
import time
import urllib.request
from pathlib import Path

import numpy as np
import pytest

from lagrangian_zoo import list_mechanisms
from lagrangian_zoo.atomic import stray_temporaries
from lagrangian_zoo.errors import ZooError
from lagrangian_zoo.replay import replay_html
from lagrangian_zoo.trajectory import Trajectory
from lagrangian_zoo.viewer import LiveViewer, port_free

ROOT = Path(__file__).resolve().parent.parent
ENV = dict(os.environ, PYTHONPATH=str(ROOT))
CLI = [sys.executable, "-m", "lagrangian_zoo"]


def children(pid=None) -> set:
    """Live child processes of ``pid`` (default: this one), from /proc."""
    pid = os.getpid() if pid is None else pid
    out = set()
    for entry in Path("/proc").iterdir():
        if entry.name.isdigit():
            try:
                stat = (entry / "stat").read_text()
            except OSError:
                continue
            fields = stat.rsplit(")", 1)[1].split()
            if int(fields[1]) == pid and fields[0] != "Z":
                out.add(int(entry.name))
    return out


def alive(pid) -> bool:
    try:
        stat = Path(f"/proc/{pid}/stat").read_text()
    except OSError:
        return False
    return stat.rsplit(")", 1)[1].split()[0] != "Z"


def test_two_live_viewers_at_once_get_free_ports_and_both_end(torque_test):
    before = children()
    with LiveViewer() as a, LiveViewer() as b:
        assert len({a.zmq_port, a.web_port, b.zmq_port, b.web_port}) == 4
        assert children() - before == {a.proc.pid, b.proc.pid}
        for viewer in (a, b):
            assert "MeshCat" in urllib.request.urlopen(viewer.web_url, timeout=10).read().decode()
            viewer.show(torque_test, fps=5)
        ports = (a.zmq_port, a.web_port, b.zmq_port, b.web_port)
    assert children() == before
    assert all(port_free("127.0.0.1", p) for p in ports)


@pytest.mark.parametrize("exc", [RuntimeError, KeyboardInterrupt])
def test_server_ends_on_error_and_interrupt(exc):
    before = children()
    with pytest.raises(exc):
        with LiveViewer() as viewer:
            pid = viewer.proc.pid
            raise exc("inside the block")
    assert not alive(pid) and children() == before


_ORPHAN = textwrap.dedent("""
    from lagrangian_zoo.viewer import LiveViewer
    v = LiveViewer().start()
    print(v.proc.pid, flush=True)
    import time; time.sleep(60)
""")


@pytest.mark.parametrize("sig", [signal.SIGKILL, signal.SIGTERM])
def test_server_ends_when_its_python_process_dies(sig):
    """No atexit handler runs on SIGKILL or on an unhandled SIGTERM: the server watches its parent."""
    proc = subprocess.Popen([sys.executable, "-c", _ORPHAN], env=ENV, stdout=subprocess.PIPE, text=True)
    server = int(proc.stdout.readline())
    assert alive(server)
    proc.send_signal(sig)
    proc.wait(timeout=10)
    end = time.monotonic() + 10
    while alive(server) and time.monotonic() < end:
        time.sleep(0.1)
    assert not alive(server), "meshcat server outlived the process that started it"


def test_a_dead_server_is_a_clear_error(torque_test):
    import zmq
    with LiveViewer() as viewer:
        viewer.timeout = 2  # for the reply only (starting may take longer on a loaded machine)
        viewer.socket.setsockopt(zmq.RCVTIMEO, 2000)
        viewer.proc.kill()
        viewer.proc.wait()
        with pytest.raises(ZooError, match="did not answer within 2 s"):
            viewer.show(torque_test, fps=5)


def _without_uuids(page: str):
    """The page with meshcat's random object uuids taken out of its commands (they differ per run)."""
    import base64
    import json
    import re

    import umsgpack

    blob = re.search(r"var ZOO_COMMANDS = (\[.*?\]);", page, re.S)
    cmds = json.dumps([umsgpack.unpackb(base64.b64decode(c)) for c in json.loads(blob.group(1))], default=str)
    ids = {}  # each uuid renamed by its order of first appearance: the references between objects stay
    cmds = re.sub(r"[0-9a-f]{8}-[0-9a-f]{4}-[0-9a-f]{4}-[0-9a-f]{4}-[0-9a-f]{12}",
                  lambda m: ids.setdefault(m.group(0), f"id{len(ids)}"), cmds)
    return page[:blob.start()] + page[blob.end():], json.dumps(cmds, sort_keys=True, default=str)


@pytest.mark.slow
def test_two_replays_at_once_write_their_own_pages(torque_test, tmp_path):
    npz = torque_test.save(tmp_path / "t.npz")
    outs = [tmp_path / f"r{k}" / "page.html" for k in range(2)]
    procs = [subprocess.Popen(CLI + ["replay", str(npz), "-o", str(o)], env=ENV, stderr=subprocess.PIPE, text=True)
             for o in outs]
    for p in procs:
        assert p.wait(timeout=120) == 0, p.stderr.read()
    expected = replay_html(Trajectory.load(npz))  # the page is a function of the trajectory
    for o in outs:
        assert _without_uuids(o.read_text(encoding="utf-8")) == _without_uuids(expected)
        assert stray_temporaries(o.parent) == []


# The demo command (lagrangian_zoo.cli.main, what `python -m lagrangian_zoo` runs) with each scenario cut to
# its first 200 steps or 0.2 s (the conformance suite's horizon), whichever is shorter: every mechanism,
# every demo scenario and every kind of output (URDF, .npz, PNG, replay page, summary) is still written by
# both processes at once, and the runs still compared bit for bit; only the simulated time is shorter.
# The full-length demo is test_cli.py's (in-process) and test_atomic_outputs.py's (this command,
# interrupted). Two full demos took 82 s of the suite; what two processes could share (a temporary's
# name, a folder, a cache) does not depend on how long a run is.
SHORT_DEMO = textwrap.dedent("""
    import sys
    import lagrangian_zoo.cli.demo as demo
    from lagrangian_zoo.cli import main
    full = demo.run_scenario
    def cut(mech, scenario):
        sc = mech.spec.scenario(scenario, mech)
        return full(mech, scenario, t_final=min(sc.t_final, 0.2, 200 * sc.dt))
    demo.run_scenario = cut
    sys.exit(main(sys.argv[1:]))
""")


@pytest.mark.slow
def test_two_demos_at_once_do_not_interfere(tmp_path):
    outs = [tmp_path / f"d{k}" for k in range(2)]
    procs = [subprocess.Popen([sys.executable, "-c", SHORT_DEMO, "demo", "--out", str(o), "--no-progress"], env=ENV,
                              stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True) for o in outs]
    for p in procs:
        assert p.wait(timeout=900) == 0, p.stderr.read()
    a = sorted(p.relative_to(outs[0]) for p in outs[0].rglob("*") if p.is_file())
    b = sorted(p.relative_to(outs[1]) for p in outs[1].rglob("*") if p.is_file())
    assert a == b and a
    rows = json.loads((outs[0] / "summary.json").read_text())   # the runs were the cut ones, of every mechanism
    assert {r["mechanism"] for r in rows} == set(list_mechanisms()) and max(r["t_final"] for r in rows) <= 0.2 + 1e-9
    for rel in a:
        if rel.suffix == ".npz":  # the same runs: the same numbers, bit for bit
            ta, tb = Trajectory.load(outs[0] / rel), Trajectory.load(outs[1] / rel)
            for k in ("t", "q", "v", "u", "energy"):
                np.testing.assert_array_equal(getattr(ta, k), getattr(tb, k))
        elif rel.suffix == ".html":
            assert _without_uuids((outs[0] / rel).read_text()) == _without_uuids((outs[1] / rel).read_text())
        elif rel.suffix == ".urdf":
            assert (outs[0] / rel).read_bytes() == (outs[1] / rel).read_bytes()
    assert stray_temporaries(tmp_path) == []
