# SPDX-License-Identifier: BSD-3-Clause
"""A vkvio process serving the viewer, and a Foxglove WebSocket client (python3-websocket) with a
ROS 2 CDR reader: what tests/viewer and bench/viewer_overhead.py talk to the viewer with."""
import json
import re
import struct
import subprocess
import threading
import time

SUBPROTOCOL = "foxglove.websocket.v1"


class Viewer:
    """A vkvio process serving the viewer; its stderr is collected and the port read from it."""

    def __init__(self, args, timeout_s=60):
        self.proc = subprocess.Popen([str(a) for a in args], stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
        self.stderr_lines = []
        self.port = None
        self._ready = threading.Event()
        self._reader = threading.Thread(target=self._read, daemon=True)
        self._reader.start()
        if not self._ready.wait(timeout_s) or self.port is None:
            self.stop()
            raise AssertionError("the viewer did not start:\n" + "".join(self.stderr_lines))

    def _read(self):
        for line in self.proc.stderr:
            self.stderr_lines.append(line)
            match = re.search(r"viewer: http://[^:]+:(\d+)/", line)
            if match and self.port is None:
                self.port = int(match.group(1))
                self._ready.set()
        self._ready.set()

    def wait(self, timeout_s=120):
        out = self.proc.stdout.read()
        rc = self.proc.wait(timeout_s)
        self._reader.join(5)
        return rc, out, "".join(self.stderr_lines)

    def stop(self):
        if self.proc.poll() is None:
            self.proc.terminate()
        return self.wait()


class FoxgloveClient:
    """What a Foxglove client does: offer the subprotocol, read serverInfo and advertise,
    subscribe by topic, and decode binary Message Data (opcode 1, uint32 subscription, uint64 time)."""

    def __init__(self, port, timeout_s=10):
        import websocket  # python3-websocket
        self.ws = websocket.create_connection(f"ws://127.0.0.1:{port}/", subprotocols=[SUBPROTOCOL],
                                              timeout=timeout_s)
        self.server_info = json.loads(self.ws.recv())
        self.channels = {c["topic"]: c for c in json.loads(self.ws.recv())["channels"]}
        self.topic_of = {}

    def subscribe(self, *topics):
        subs = []
        for topic in topics:
            sub_id = len(self.topic_of) + 1
            self.topic_of[sub_id] = topic
            subs.append({"id": sub_id, "channelId": self.channels[topic]["id"]})
        self.ws.send(json.dumps({"op": "subscribe", "subscriptions": subs}))

    def receive(self, deadline_s=20):
        """(topic, t_ns, CDR payload) of the next Message Data."""
        end = time.time() + deadline_s
        while time.time() < end:
            message = self.ws.recv()
            if isinstance(message, str):
                continue
            assert message[0] == 0x01, f"unexpected binary opcode {message[0]}"
            sub_id, t_ns = struct.unpack_from("<IQ", message, 1)
            return self.topic_of[sub_id], t_ns, bytes(message[13:])
        raise AssertionError("no message data in time")

    def close(self):
        self.ws.close()


class Cdr:
    """Reads ROS 2 little-endian CDR (alignment counted from after the 4-byte header)."""

    def __init__(self, data):
        assert data[:2] == b"\x00\x01", "not little-endian CDR"
        self.data, self.pos = data, 4

    def _get(self, fmt, size):
        self.pos += (size - (self.pos - 4) % size) % size
        value = struct.unpack_from("<" + fmt, self.data, self.pos)[0]
        self.pos += size
        return value

    def u32(self):
        return self._get("I", 4)

    def i32(self):
        return self._get("i", 4)

    def f64(self):
        return self._get("d", 8)

    def string(self):
        n = self.u32()
        s = self.data[self.pos:self.pos + n - 1].decode()
        self.pos += n
        return s

    def header(self):
        sec, nsec = self.i32(), self.u32()
        return sec * 1_000_000_000 + nsec, self.string()

    def pose(self):
        return [self.f64() for _ in range(7)]  # x y z, qx qy qz qw


def read_trajectory_csv(path):
    rows = {}
    with open(path) as f:
        for line in f:
            if line.startswith("#") or not line.strip():
                continue
            v = line.strip().split(",")
            rows[int(v[0])] = [float(x) for x in v[1:8]]  # px py pz qw qx qy qz
    return rows
