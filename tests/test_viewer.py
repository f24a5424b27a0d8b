"""The live viewer starts meshcat's server on the ports we choose and always ends it."""
import socket
import urllib.request

import pytest

from lagrangian_zoo.errors import ZooError
from lagrangian_zoo.viewer import LiveViewer, port_free


def free_port():
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def test_live_viewer_serves_on_chosen_ports_and_ends(torque_test):
    zp, wp = free_port(), free_port()
    with LiveViewer(zmq_port=zp, web_port=wp) as viewer:
        assert viewer.web_url == f"http://127.0.0.1:{wp}/static/"
        page = urllib.request.urlopen(viewer.web_url, timeout=10).read().decode()
        assert "MeshCat" in page
        viewer.show(torque_test, fps=5)  # every command acknowledged by the server
        proc = viewer.proc
        assert not port_free("127.0.0.1", wp)
    assert proc.poll() is not None, "meshcat server still running after the with block"
    assert port_free("127.0.0.1", wp) and port_free("127.0.0.1", zp)


def test_live_viewer_refuses_busy_or_bad_ports():
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        s.listen()
        busy = s.getsockname()[1]
        with pytest.raises(ZooError, match=f"web_port {busy} on 127.0.0.1 is in use"):
            LiveViewer(zmq_port=free_port(), web_port=busy)
    with pytest.raises(ZooError, match="zmq_port = 80 is not allowed"):
        LiveViewer(zmq_port=80, web_port=free_port())
