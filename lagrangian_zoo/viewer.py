"""Live meshcat viewer for notebooks: meshcat's server as a subprocess on ports you choose.

meshcat starts its server on fixed default ports (ZMQ 6000, web 7000, or the next free ones) and
leaves ending it to the caller. ``LiveViewer`` takes explicit ports, refuses ports in use with a
clear error, and always ends the process: on ``close()``, at the end of a ``with`` block, and at
interpreter exit. Offline pages need no server at all: see ``lagrangian_zoo.replay``.

    with LiveViewer(zmq_port=6010, web_port=7010) as viewer:
        viewer.show(traj)
        print(viewer.web_url)   # open in a browser while the block runs
"""
from __future__ import annotations

import atexit
import base64
import socket
import subprocess
import sys

from .errors import ZooError

_SERVER = """
import sys
from meshcat.servers.zmqserver import ZMQWebSocketBridge
host, zmq_port, web_port = sys.argv[1], int(sys.argv[2]), int(sys.argv[3])
bridge = ZMQWebSocketBridge(zmq_url="tcp://%s:%d" % (host, zmq_port), host=host, port=web_port)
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
    def __init__(self, zmq_port: int = 6010, web_port: int = 7010, host: str = "127.0.0.1", timeout: float = 20.0):
        for what, port in (("zmq_port", zmq_port), ("web_port", web_port)):
            if not (isinstance(port, int) and 1024 <= port <= 65535):
                raise ZooError(f"{what} = {port!r} is not allowed; use an integer port 1024-65535")
            if not port_free(host, port):
                raise ZooError(f"{what} {port} on {host} is in use; choose another port")
        if zmq_port == web_port:
            raise ZooError(f"zmq_port and web_port must differ (both {zmq_port})")
        self.host, self.zmq_port, self.web_port, self.timeout = host, zmq_port, web_port, timeout
        self.proc = None
        self.socket = None
        self.web_url = None

    def start(self) -> "LiveViewer":
        import zmq

        self.proc = subprocess.Popen([sys.executable, "-u", "-c", _SERVER, self.host, str(self.zmq_port),
                                      str(self.web_port)], stdout=subprocess.PIPE, stderr=subprocess.DEVNULL,
                                     start_new_session=True)
        atexit.register(self.close)
        lines = {}
        while len(lines) < 2:
            line = self.proc.stdout.readline().decode().strip()
            if not line and self.proc.poll() is not None:
                self.close()
                raise ZooError("the meshcat server exited before it was ready")
            key, _, value = line.partition("=")
            if key in ("zmq_url", "web_url"):
                lines[key] = value
        self.web_url = lines["web_url"]
        self.socket = zmq.Context.instance().socket(zmq.REQ)
        self.socket.setsockopt(zmq.RCVTIMEO, int(self.timeout * 1000))
        self.socket.setsockopt(zmq.LINGER, 0)
        self.socket.connect(lines["zmq_url"])
        return self

    def send_packed(self, packed: list[str]) -> None:
        """Send commands in the base64-msgpack form of ``replay.scene_commands``."""
        import umsgpack

        if self.socket is None:
            raise ZooError("the viewer is not running; use `with LiveViewer(...)` or call start()")
        for item in packed:
            raw = base64.b64decode(item)
            cmd = umsgpack.unpackb(raw)
            self.socket.send_multipart([cmd["type"].encode(), cmd.get("path", "").encode(), raw])
            self.socket.recv()

    def show(self, traj, fps: float = 30.0, mech=None) -> None:
        import pinocchio as pin

        from .mechanism import load
        from .replay import _overrides_of, resample, scene_commands

        mech = mech or load(traj.mechanism, variant=traj.variant or "consistent", **_overrides_of(traj))
        gmodel = pin.buildGeomFromUrdfString(mech.model, mech.urdf, pin.GeometryType.VISUAL)
        times, Q = resample(mech.model, traj.t, traj.q, fps)
        self.send_packed(scene_commands(mech.model, gmodel, times, Q, fps))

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

    def __enter__(self):
        return self.start()

    def __exit__(self, *exc):
        self.close()
