"""Live meshcat viewer for notebooks: meshcat's server as a subprocess on ports you choose.

meshcat starts its server on fixed default ports (ZMQ 6000, web 7000, or the next free ones) and
leaves ending it to the caller. ``LiveViewer`` takes explicit ports (refusing ports in use with a
clear error) or, when none are given, lets the server bind the first free ones (bound by the server
itself, so two viewers started at once cannot race for a port), and always ends the process: on
``close()``, at the end of a ``with`` block (also on an exception or Ctrl-C), at interpreter exit,
and, should the Python process die without any of these (SIGKILL), by itself within a second (it
watches its parent). Offline pages need no server at all: see ``lagrangian_zoo.replay``.

    with LiveViewer() as viewer:                       # or LiveViewer(zmq_port=6010, web_port=7010)
        viewer.show(traj)
        print(viewer.web_url)   # open in a browser while the block runs
"""
from __future__ import annotations

import atexit
import base64
import os
import socket
import subprocess
import sys
import time

from .errors import ZooError

_SERVER = """
import os, sys, threading, time
from meshcat.servers.zmqserver import ZMQWebSocketBridge
parent = os.getppid()
def watch_parent():  # the Python process that started us died without ending us: end too
    while os.getppid() == parent:
        time.sleep(0.25)
    os._exit(0)
threading.Thread(target=watch_parent, daemon=True).start()
host, zmq_port, web_port = sys.argv[1], sys.argv[2], sys.argv[3]
zmq_url = None if zmq_port == "auto" else "tcp://%s:%d" % (host, int(zmq_port))
bridge = ZMQWebSocketBridge(zmq_url=zmq_url, host=host, port=None if web_port == "auto" else int(web_port))
print("zmq_url=" + bridge.zmq_url, flush=True)
print("web_url=" + bridge.web_url, flush=True)
bridge.run()
"""


def port_free(host: str, port: int) -> bool:
    """True if nothing listens on (host, port); connections lingering in TIME_WAIT don't count."""
    with socket.socket(socket.AF_INET, socket.SOCK_STREAM) as s:
        s.setsockopt(socket.SOL_SOCKET, socket.SO_REUSEADDR, 1)
        try:
            s.bind((host, port))
        except OSError:
            return False
    return True


class LiveViewer:
    def __init__(self, zmq_port: int | None = None, web_port: int | None = None, host: str = "127.0.0.1",
                 timeout: float = 20.0):
        """Ports 1024-65535, or None: the first free one from meshcat's defaults (6000, 7000), bound by
        the server. timeout [s]: for the server to start and for each command's reply."""
        for what, port in (("zmq_port", zmq_port), ("web_port", web_port)):
            if port is None:
                continue
            if isinstance(port, bool) or not (isinstance(port, int) and 1024 <= port <= 65535):
                raise ZooError(f"{what} = {port!r} is not allowed; use an integer port 1024-65535")
            if not port_free(host, port):
                raise ZooError(f"{what} {port} on {host} is in use; choose another port")
        if zmq_port == web_port and zmq_port is not None:
            raise ZooError(f"zmq_port and web_port must differ (both {zmq_port})")
        self.host, self.zmq_port, self.web_port, self.timeout = host, zmq_port, web_port, timeout
        self.proc = None
        self.socket = None
        self.web_url = None

    def start(self) -> "LiveViewer":
        import zmq

        auto = lambda port: "auto" if port is None else str(port)  # noqa: E731
        self.proc = subprocess.Popen([sys.executable, "-u", "-c", _SERVER, self.host, auto(self.zmq_port),
                                      auto(self.web_port)], stdout=subprocess.PIPE, stderr=subprocess.DEVNULL,
                                     start_new_session=True)
        atexit.register(self.close)
        try:
            lines = self._read_urls()
        except BaseException:  # not ready in time, exited, or Ctrl-C while waiting: end it
            self.close()
            raise
        self.web_url = lines["web_url"]
        self.zmq_port = int(lines["zmq_url"].rsplit(":", 1)[1])
        self.web_port = int(self.web_url.split(":")[2].split("/")[0])
        self.socket = zmq.Context.instance().socket(zmq.REQ)
        self.socket.setsockopt(zmq.RCVTIMEO, int(self.timeout * 1000))
        self.socket.setsockopt(zmq.LINGER, 0)
        self.socket.connect(lines["zmq_url"])
        return self

    def _read_urls(self) -> dict:
        import selectors

        lines, buffer = {}, b""
        deadline = time.monotonic() + self.timeout
        with selectors.DefaultSelector() as sel:
            sel.register(self.proc.stdout, selectors.EVENT_READ)
            while len(lines) < 2:
                left = deadline - time.monotonic()
                if left <= 0:
                    raise ZooError(f"the meshcat server did not start within {self.timeout:g} s")
                if not sel.select(timeout=left):
                    continue
                chunk = os.read(self.proc.stdout.fileno(), 4096)
                if not chunk:
                    raise ZooError("the meshcat server exited before it was ready (ports taken meanwhile?)")
                buffer += chunk
                *done, buffer = buffer.split(b"\n")
                for line in done:
                    key, _, value = line.decode(errors="replace").strip().partition("=")
                    if key in ("zmq_url", "web_url"):
                        lines[key] = value
        return lines

    def send_packed(self, packed: list[str]) -> None:
        """Send commands in the base64-msgpack form of ``replay.scene_commands``."""
        import umsgpack
        import zmq

        if self.socket is None:
            raise ZooError("the viewer is not running; use `with LiveViewer(...)` or call start()")
        for item in packed:
            raw = base64.b64decode(item)
            cmd = umsgpack.unpackb(raw)
            self.socket.send_multipart([cmd["type"].encode(), cmd.get("path", "").encode(), raw])
            try:
                self.socket.recv()
            except zmq.Again:  # the server died or hangs: a REQ socket cannot be used again
                self.close()
                raise ZooError(f"the meshcat server did not answer within {self.timeout:g} s; viewer closed") from None

    def show(self, traj, fps: float = 30.0, mech=None) -> None:
        import pinocchio as pin

        from .mechanism import load
        from .replay import _overrides_of, add_slider_rails, ground_contacts, resample, scene_commands

        mech = mech or load(traj.mechanism, variant=traj.variant or "consistent", **_overrides_of(traj))
        gmodel = pin.buildGeomFromUrdfString(mech.model, mech.urdf, pin.GeometryType.VISUAL)
        add_slider_rails(mech.model, gmodel)  # as the offline page draws it (replay.replay_html)
        times, Q = resample(mech.model, traj.t, traj.q, fps)
        self.send_packed(scene_commands(mech.model, gmodel, times, Q, fps,
                                        contacts=ground_contacts(mech, traj.scenario)))

    def close(self) -> None:
        if self.socket is not None:
            self.socket.close()
            self.socket = None
        if self.proc is not None and self.proc.poll() is None:
            self.proc.terminate()
            try:
                self.proc.wait(timeout=5)
            except subprocess.TimeoutExpired:
                self.proc.kill()
                self.proc.wait()
        if self.proc is not None and self.proc.stdout:
            self.proc.stdout.close()
        atexit.unregister(self.close)

    def __enter__(self):
        return self.start()

    def __exit__(self, *exc):
        self.close()
