"""Outputs appear whole or not at all: failures, a full disk and interrupts (SIGINT, SIGTERM) leave
no partial file and no stray temporary. Bad trajectory and xacro files give clear errors."""
import json
import os
import resource
import signal
import subprocess
import sys
import textwrap
import time
import zipfile
from pathlib import Path

import numpy as np
import pytest

import lagrangian_zoo as lz
from lagrangian_zoo.atomic import atomic_output, stray_temporaries, write_text
from lagrangian_zoo.errors import ModelError, TrajectoryFileError
from lagrangian_zoo.trajectory import Trajectory
from lagrangian_zoo.urdf_build import build_urdf

ROOT = Path(__file__).resolve().parent.parent
ENV = dict(os.environ, PYTHONPATH=str(ROOT))
CLI = [sys.executable, "-m", "lagrangian_zoo"]


def _listing(folder):
    return sorted(p.relative_to(folder).as_posix() for p in Path(folder).rglob("*"))


def test_failure_keeps_the_old_file_and_leaves_no_temporary(tmp_path):
    target = tmp_path / "out.json"
    write_text(target, "old")
    with pytest.raises(RuntimeError):
        with atomic_output(target, "w", encoding="utf-8") as f:
            f.write("half of the new")
            raise RuntimeError("the caller fails mid-write")
    assert target.read_text() == "old" and _listing(tmp_path) == ["out.json"]
    with pytest.raises(KeyboardInterrupt):
        with atomic_output(tmp_path / "new.bin") as f:
            f.write(b"x" * 1000)
            raise KeyboardInterrupt
    assert _listing(tmp_path) == ["out.json"]


def test_permissions_are_those_of_a_plain_open(tmp_path):
    plain = tmp_path / "plain"
    plain.write_text("x")
    write_text(tmp_path / "atomic", "x")
    assert (tmp_path / "atomic").stat().st_mode == plain.stat().st_mode
    os.chmod(plain, 0o640)
    write_text(plain, "y")  # an existing file keeps its mode
    assert (plain.stat().st_mode & 0o777) == 0o640 and plain.read_text() == "y"


def test_a_device_is_written_in_place_not_replaced():
    with pytest.raises(OSError):  # /dev/full stays the device: the write fails as it should
        write_text("/dev/full", "x" * 100000)
    assert Path("/dev/full").is_char_device()


def _limit_file_size(limit):
    def preexec():
        signal.signal(signal.SIGXFSZ, signal.SIG_IGN)  # then a write past the limit fails with EFBIG
        resource.setrlimit(resource.RLIMIT_FSIZE, (limit, limit))
    return preexec


@pytest.mark.slow
@pytest.mark.parametrize("argv,name", [
    (["simulate", "rotary_pendulum", "--t-final", "2", "--dt", "1e-4"], "t.npz"),
    (["replay", "{npz}"], "t.html"),
])
def test_a_full_disk_leaves_nothing(tmp_path, torque_test, argv, name):
    """A file-size limit of 100 kB stands in for a full disk: the write fails part-way."""
    npz = torque_test.save(tmp_path / "in.npz")
    out = tmp_path / "out"
    out.mkdir()
    argv = [a.format(npz=npz) for a in argv] + ["-o", str(out / name)]
    res = subprocess.run(CLI + argv, env=ENV, capture_output=True, text=True, preexec_fn=_limit_file_size(100_000))
    assert res.returncode == 2, res.stderr
    assert "Traceback" not in res.stderr and len(res.stderr.strip().splitlines()) == 1, res.stderr
    assert "File too large" in res.stderr
    assert _listing(out) == []


_INTERRUPT_MID_WRITE = textwrap.dedent("""
    import os, signal, sys
    import numpy.lib.format as fmt
    from lagrangian_zoo.cli import main
    real, calls = fmt.write_array, [0]
    def write_array(*args, **kwargs):  # the signal arrives after the third array of the archive
        calls[0] += 1
        if calls[0] == 3:
            os.kill(os.getpid(), getattr(signal, sys.argv[1]))
        return real(*args, **kwargs)
    fmt.write_array = write_array
    sys.exit(main(sys.argv[2:]))
""")


def _sigint_default():
    """A command started in the background of a non-interactive shell inherits SIGINT ignored
    (and Python then keeps it ignored); the child gets the default disposition, as from a terminal."""
    signal.signal(signal.SIGINT, signal.SIG_DFL)


@pytest.mark.parametrize("sig,code", [("SIGTERM", 143), ("SIGINT", 130)])
def test_signal_in_the_middle_of_writing_a_trajectory(tmp_path, sig, code):
    out = tmp_path / "out"
    res = subprocess.run([sys.executable, "-c", _INTERRUPT_MID_WRITE, sig, "simulate", "rotary_pendulum",
                          "--t-final", "0.3", "-o", str(out / "t.npz")], env=ENV, capture_output=True, text=True,
                         preexec_fn=_sigint_default)
    assert res.returncode == code, res.stderr
    assert "Traceback" not in res.stderr
    assert _listing(out) == []  # the folder was made, the file never appeared, no temporary


def _wait_for(predicate, timeout=60.0):
    end = time.monotonic() + timeout
    while time.monotonic() < end:
        if predicate():
            return True
        time.sleep(0.05)
    return False


@pytest.mark.slow
@pytest.mark.parametrize("sig,code", [(signal.SIGTERM, 143), (signal.SIGINT, 130)])
def test_interrupted_long_simulate_leaves_no_file(tmp_path, sig, code):
    out = tmp_path / "sub" / "long.npz"
    proc = subprocess.Popen(CLI + ["simulate", "rotary_pendulum", "--scenario", "swing_up_and_balance",
                                   "--t-final", "60", "-o", str(out)], env=ENV, stderr=subprocess.PIPE, text=True,
                            preexec_fn=_sigint_default)
    # the command makes the output folder once it runs (its signal handling in place); then it loads
    # and integrates (60 s of a 500 Hz controller takes far longer than the second waited here)
    assert _wait_for(out.parent.is_dir, timeout=120)
    time.sleep(1.0)
    assert proc.poll() is None
    proc.send_signal(sig)
    _, err = proc.communicate(timeout=30)
    assert proc.returncode == code, err
    assert "Traceback" not in err
    assert _listing(tmp_path) == ["sub"]  # the folder it made, and no file or temporary in it


def _complete(path: Path):
    """The file is whole: it parses as what its suffix says."""
    if path.suffix == ".npz":
        Trajectory.load(path)
        with zipfile.ZipFile(path) as z:
            assert z.testzip() is None
    elif path.suffix == ".png":
        import matplotlib.image
        assert matplotlib.image.imread(path).size > 0
    elif path.suffix == ".html":
        assert path.read_text(encoding="utf-8").rstrip().endswith("</html>")
    elif path.suffix == ".urdf":
        assert "</robot>" in path.read_text()
    elif path.suffix == ".json":
        json.loads(path.read_text())
    else:
        raise AssertionError(f"unexpected output {path}")


@pytest.mark.slow
def test_interrupted_demo_leaves_only_whole_files(tmp_path):
    out = tmp_path / "d"
    proc = subprocess.Popen(CLI + ["demo", "--out", str(out), "--no-progress"], env=ENV,
                            stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)
    try:
        # interrupt once the first run's files are being written (its .npz exists)
        assert _wait_for(lambda: any(out.rglob("*.npz")), timeout=120), "demo wrote no trajectory"
        time.sleep(0.15)
    finally:
        proc.send_signal(signal.SIGTERM)
    _, err = proc.communicate(timeout=60)
    assert proc.returncode in (143, 0), err
    files = [p for p in out.rglob("*") if p.is_file()]
    assert files and stray_temporaries(out) == []
    for p in files:
        _complete(p)


def test_truncated_trajectory_is_a_clear_error(torque_test, tmp_path):
    data = torque_test.save(tmp_path / "t.npz").read_bytes()
    for cut in (len(data) // 3, len(data) - 100, 30):
        bad = tmp_path / f"cut{cut}.npz"
        bad.write_bytes(data[:cut])
        with pytest.raises(TrajectoryFileError, match="not a readable .npz trajectory"):
            Trajectory.load(bad)


def test_trajectory_of_another_mechanism_is_refused(torque_test, tmp_path):
    """Every other registered mechanism's name on a rotary-pendulum file: a clear error, by width or
    by joint names, never a page of the wrong model."""
    from lagrangian_zoo.errors import ZooError
    from lagrangian_zoo.replay import replay_html

    others = [n for n in lz.list_mechanisms() if n != "rotary_pendulum"]
    for name in others:
        path = torque_test.save(tmp_path / "t.npz")
        with np.load(path, allow_pickle=False) as z:
            data = {k: z[k] for k in z.files}
        data.update(mechanism=np.array(name), params=np.array("{}"), variant=np.array("consistent"))
        np.savez(path, **data)
        with pytest.raises(ZooError, match=f"{name}"):
            replay_html(Trajectory.load(path), fps=5)


def test_xacro_missing_argument_and_malformed(tmp_path):
    src = tmp_path / "a.urdf.xacro"
    src.write_text("<robot name='x' xmlns:xacro='http://www.ros.org/wiki/xacro'>"
                   "<link name='a'><inertial><mass value='$(arg m)'/>"
                   "<inertia ixx='1' iyy='1' izz='1' ixy='0' ixz='0' iyz='0'/></inertial></link></robot>")
    with pytest.raises(ModelError, match=r"xacro could not process .*a.urdf.xacro.*\bm\b"):
        build_urdf(src)
    assert "<mass value=\"2\"/>" in build_urdf(src, {"m": 2})
    src.write_text("<robot name='x'><link name='a'>")  # truncated
    with pytest.raises(ModelError, match="malformed xacro"):
        build_urdf(src)


def _raw_writes(source: str):
    """(line, call) of every file write in ``source`` that is not inside ``with atomic_output(...)``:
    Path.write_text/write_bytes, open(..., 'w'/'a'/'x'), savefig, np.save/savez/savetxt, to_csv."""
    import ast

    tree = ast.parse(source)
    guarded = set()
    for node in ast.walk(tree):
        if isinstance(node, ast.With) and any(
                isinstance(item.context_expr, ast.Call) and getattr(item.context_expr.func, "id",
                                                                     getattr(item.context_expr.func, "attr", ""))
                == "atomic_output" for item in node.items):
            guarded |= {id(n) for n in ast.walk(node)}
    found = []
    for node in ast.walk(tree):
        if not isinstance(node, ast.Call) or id(node) in guarded:
            continue
        name = getattr(node.func, "attr", getattr(node.func, "id", ""))
        if name in ("save", "savez", "savez_compressed", "savetxt"):  # numpy's; Trajectory.save is atomic
            if isinstance(node.func, ast.Attribute) and getattr(node.func.value, "id", "") in ("np", "numpy"):
                found.append((node.lineno, name))
        elif name in ("write_text", "write_bytes", "savefig"):
            if name == "write_text" and isinstance(node.func, ast.Name):
                continue  # lagrangian_zoo.atomic.write_text imported by name
            found.append((node.lineno, name))
        elif name == "open" and isinstance(node.func, ast.Name):
            mode = node.args[1] if len(node.args) > 1 else next((k.value for k in node.keywords if k.arg == "mode"),
                                                                 None)
            if isinstance(mode, ast.Constant) and set(str(mode.value)) & set("wax"):
                found.append((node.lineno, f"open(..., {mode.value!r})"))
    return found


def test_every_output_of_the_library_goes_through_atomic_output():
    """A guard for outputs added later: the library (and its scripts) write files only through
    lagrangian_zoo.atomic; a plain write_text/savefig/open('w') would leave partial files again."""
    offenders = []
    for path in sorted([*(ROOT / "lagrangian_zoo").rglob("*.py"), *(ROOT / "scripts").glob("*.py")]):
        if path.name == "atomic.py":
            continue
        offenders += [f"{path.relative_to(ROOT)}:{line}: {call}" for line, call in _raw_writes(path.read_text())]
    assert offenders == [], "write through lagrangian_zoo.atomic (atomic_output / write_text):\n" + "\n".join(offenders)
    # the guard sees what it must
    assert _raw_writes("p.write_text('x')\nopen(f, 'w')\nfig.savefig(p)\nnp.savez(p, a=1)") == [
        (1, "write_text"), (2, "open(..., 'w')"), (3, "savefig"), (4, "savez")]
    assert _raw_writes("with atomic_output(p) as f:\n    fig.savefig(f)\n"
                       "write_text(p, 'x')\nopen(p)\ntraj.save(p)") == []


@pytest.mark.parametrize("sig,exc", [(signal.SIGTERM, "Terminated"), (signal.SIGINT, "KeyboardInterrupt")])
def test_a_signal_a_library_swallows_still_ends_the_command_and_writes_no_file(tmp_path, sig, exc):
    """trimesh (under yourdfpy) wraps its optional imports in ``except BaseException``: a SIGTERM or
    Ctrl-C landing there was lost, and the command ran on and wrote its output with exit 0 (found
    with the CLI interrupted 1.6 s after start). Here a stand-in library swallows the signal's
    exception; the write that follows must not commit, and the block must still raise it."""
    from lagrangian_zoo import interrupts
    target = tmp_path / "out.txt"
    with pytest.raises(BaseException) as caught:
        with interrupts.sigterm_raises():
            try:                                   # the library that swallows everything
                os.kill(os.getpid(), sig)
                time.sleep(1.0)                    # the handler runs here
            except BaseException:
                pass
            write_text(target, "must not appear")
    assert type(caught.value).__name__ == exc
    assert _listing(tmp_path) == []
    with interrupts.sigterm_raises():              # the next block starts clean
        write_text(target, "fine")
    assert target.read_text() == "fine"


def test_a_signal_inside_xacro_is_the_signal_not_a_bad_file(tmp_path, monkeypatch):
    """Ctrl-C inside xacro.process_file surfaced as "xacro could not process ...: UnboundLocalError"
    (xacro's own KeyboardInterrupt handling fails; seen under pytest-xdist) and the CLI exited 2 as for
    a bad file. A stand-in xacro does the same; the build must raise the interrupt instead."""
    import xacro

    from lagrangian_zoo import interrupts

    def interrupted_xacro(path, mappings=None):
        try:
            os.kill(os.getpid(), signal.SIGINT)
            time.sleep(1.0)
        except KeyboardInterrupt:
            raise UnboundLocalError("cannot access local variable 'ArgException'") from None

    monkeypatch.setattr(xacro, "process_file", interrupted_xacro)
    src = tmp_path / "m.urdf.xacro"
    src.write_text('<robot name="m"/>')
    with pytest.raises(KeyboardInterrupt):
        with interrupts.sigterm_raises():
            build_urdf(src)
