#!/usr/bin/env python3
"""The sitl's VRPN server read by a second, independent decoder, written here from VRPN's
protocol as its sources describe it (vrpn_Connection.C: the cookie, marshall_message, the
sender and type descriptions; vrpn_Tracker.C: encode_to), not from flatflight's client.

  vrpn_decode_test.py FLATFLIGHT

For each world frame the sitl serves (z_up, y_up, enu, ned) a vehicle standing on the ground at
N, E, D = 1, 2, 0 facing north must be reported where that frame puts it, level; the stamps are
the server's clock at 100 Hz; one connection is made as VRPN's own clients make it by default
(a UDP request "HOST PORT" to the server's port, the server connecting back over TCP).
"""
import math
import re
import socket
import struct
import subprocess
import sys
import threading
import time

COOKIE = b"vrpn: ver. 07.35  0".ljust(24, b"\0")


def fail(msg):
    print("FAIL:", msg)
    sys.exit(1)


def recv_exact(sock, n):
    data = b""
    while len(data) < n:
        chunk = sock.recv(n - len(data))
        if not chunk:
            fail(f"the server closed the connection after {len(data)} of {n} bytes")
        data += chunk
    return data


def read_poses(sock, count):
    """(time, sender name, sensor, position, quaternion x y z w) of the first `count` poses."""
    peer = recv_exact(sock, 24)
    if not peer.startswith(b"vrpn: ver. 07."):
        fail(f"the server's cookie {peer!r} is not VRPN 07")
    senders, types, poses = {}, {}, []
    while len(poses) < count:
        # Header: length (header + payload, without padding), seconds, microseconds, sender,
        # type, all big-endian 32-bit; then a sequence number and padding to 24 bytes.
        length, sec, usec, sender, mtype = struct.unpack(">IIIii", recv_exact(sock, 20))
        recv_exact(sock, 4)
        payload_len = length - 24
        padded = (payload_len + 7) // 8 * 8
        body = recv_exact(sock, padded)[:payload_len]
        if mtype in (-1, -2):  # a sender or type named: length (with its zero), name, zero
            (n,) = struct.unpack(">I", body[:4])
            name = body[4:4 + n - 1].decode()
            (senders if mtype == -1 else types)[sender] = name
        elif types.get(mtype) == "vrpn_Tracker Pos_Quat":
            sensor, _ = struct.unpack(">ii", body[:8])
            values = struct.unpack(">7d", body[8:64])
            poses.append((sec + usec * 1e-6, senders.get(sender), sensor, values[:3], values[3:]))
    return poses


def start_sitl(binary, frame):
    p = subprocess.Popen([binary, "sitl", "--listen", "udpin://127.0.0.1:0", "--partner", "none",
                          "--spawn", "1,2,0", "--vrpn", "0", "--vrpn-frame", frame,
                          "--vrpn-tracker", "quad7", "--speed", "2", "--duration", "60"],
                         stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    for line in p.stdout:
        m = re.search(r"VRPN tracker quad7 on port (\d+)", line)
        if m:
            threading.Thread(target=lambda: [None for _ in p.stdout], daemon=True).start()
            return p, int(m.group(1))
    fail("the sitl did not say its VRPN port")


def connect_direct(port):
    sock = socket.create_connection(("127.0.0.1", port), timeout=5)
    sock.sendall(COOKIE)
    return sock


def connect_back(port):
    """VRPN's default: listen on TCP, ask by UDP, accept the server's connection."""
    listener = socket.socket()
    listener.bind(("127.0.0.1", 0))
    listener.listen(1)
    listener.settimeout(5)
    request = f"127.0.0.1 {listener.getsockname()[1]}".encode() + b"\0"
    with socket.socket(socket.AF_INET, socket.SOCK_DGRAM) as udp:
        udp.sendto(request, ("127.0.0.1", port))
    try:
        sock, _ = listener.accept()
    except socket.timeout:
        fail("the server did not connect back after the UDP request")
    listener.close()
    sock.settimeout(5)
    sock.sendall(COOKIE)
    return sock


# Where a vehicle at N, E, D = 1, 2, 0, level, facing north, is in each frame, and its attitude
# (x, y, z, w): none where the rigid body was made facing north along the world's x; in ROS's
# ENU the body's forward x points north, +y, a quarter turn about up from east.
H = math.sqrt(0.5)
EXPECTED = {"z_up": ((1.0, -2.0, 0.0), (0, 0, 0, 1)), "y_up": ((1.0, 0.0, 2.0), (0, 0, 0, 1)),
            "enu": ((2.0, 1.0, 0.0), (0, 0, H, H)), "ned": ((1.0, 2.0, 0.0), (0, 0, 0, 1))}


def main():
    binary = sys.argv[1]
    for frame, (want, want_q) in EXPECTED.items():
        sitl, port = start_sitl(binary, frame)
        try:
            for how, connect in (("tcp", connect_direct), ("udp request", connect_back)):
                if how == "udp request" and frame != "z_up":
                    continue
                with connect(port) as sock:
                    poses = read_poses(sock, 50)
                t, sender, sensor, p, q = poses[-1]
                print(f"{frame} ({how}): sender {sender}, sensor {sensor}, position "
                      f"({p[0]:.4f}, {p[1]:.4f}, {p[2]:.4f}), quaternion xyzw "
                      f"({q[0]:.4f}, {q[1]:.4f}, {q[2]:.4f}, {q[3]:.4f}), stamp {t:.3f}")
                if sender != "quad7" or sensor != 0:
                    fail(f"pose from sender {sender}, sensor {sensor}")
                # The scenario's motion capture: 0.5 mm of noise; the vehicle rests on the ground.
                if max(abs(a - b) for a, b in zip(p, want)) > 0.003:
                    fail(f"{frame}: position {p}, expected {want}")
                # The same rotation whatever the quaternion's sign; 0.3 deg of noise.
                if abs(abs(sum(a * b for a, b in zip(q, want_q))) - 1.0) > 1e-4:
                    fail(f"{frame}: attitude {q}, expected {want_q} (level, facing north)")
                # A lab's server stamps its UNIX clock: within a day of ours; 100 Hz of the
                # simulated clock (twice ours).
                if abs(t - time.time()) > 86400:
                    fail(f"stamp {t} is not a UNIX time")
                steps = [b[0] - a[0] for a, b in zip(poses, poses[1:])]
                if not all(abs(d - 0.01) < 2e-6 for d in steps):
                    fail(f"stamps not 10 ms apart: {steps[:5]}")
        finally:
            sitl.terminate()
            sitl.wait(10)
    print("PASS")


if __name__ == "__main__":
    main()
