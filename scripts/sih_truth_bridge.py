#!/usr/bin/env python3
"""PX4 SIH's ground truth as a motion-capture bridge, for checking flatflight against PX4 SITL
(README, "Against real PX4"): HIL_STATE_QUATERNION from PX4's GCS link (it sends to UDP 14550;
start the stream in PX4's shell: mavlink stream -u 18570 -s HIL_STATE_QUATERNION -r 100) out
as ODOMETRY in LOCAL_NED, its origin the first sample, to offboard's
link.mocap.source=udpin://127.0.0.1:PORT.

  sih_truth_bridge.py PORT [RATE_HZ]

PX4 leaves HIL_STATE_QUATERNION's time_usec 0: the bridge stamps its own monotonic clock, as a
motion-capture PC stamps its own.
"""
import math
import socket
import struct
import sys
import time

EARTH_RADIUS_M = 6371000.0
HIL_STATE_QUATERNION, ODOMETRY, ODOMETRY_CRC_EXTRA = 115, 331, 91


def crc_x25(data, crc=0xFFFF):
    """MAVLink's CRC-16/MCRF4XX."""
    for b in data:
        tmp = b ^ (crc & 0xFF)
        tmp = (tmp ^ (tmp << 4)) & 0xFF
        crc = ((crc >> 8) ^ (tmp << 8) ^ (tmp << 3) ^ (tmp >> 4)) & 0xFFFF
    return crc


def frames(datagram):
    """(message id, payload zero-extended to 255 bytes) of each MAVLink 2 frame."""
    i = 0
    while i + 12 <= len(datagram):
        if datagram[i] != 0xFD:
            i += 1
            continue
        n = datagram[i + 1]
        msgid = datagram[i + 7] | (datagram[i + 8] << 8) | (datagram[i + 9] << 16)
        yield msgid, datagram[i + 10:i + 10 + n].ljust(255, b"\0")
        i += 12 + n + (13 if datagram[i + 2] & 1 else 0)


def odometry_frame(seq, t_us, ned, q):
    nan = float("nan")
    body = struct.pack("<Q3f4f", t_us, *ned, *q)
    body += struct.pack("<6f", *([nan] * 6))  # velocity and rates: not sent
    body += struct.pack("<21f", nan, *([0.0] * 20)) + struct.pack("<21f", nan, *([0.0] * 20))
    body += bytes([1, 12, 0, 6, 100])  # LOCAL_NED, BODY_FRD, reset 0, MOCAP, quality 100
    header = bytes([len(body), 0, 0, seq & 0xFF, 250, 197, ODOMETRY & 0xFF, ODOMETRY >> 8, 0])
    crc = crc_x25(bytes([ODOMETRY_CRC_EXTRA]), crc_x25(header + body))
    return b"\xFD" + header + body + struct.pack("<H", crc)


def main():
    out_port = int(sys.argv[1])
    rate_hz = float(sys.argv[2]) if len(sys.argv) > 2 else 100.0
    rx = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
    rx.bind(("127.0.0.1", 14550))
    tx = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
    seq, origin, last = 0, None, 0.0
    while True:
        datagram, _ = rx.recvfrom(2048)
        for msgid, payload in frames(datagram):
            if msgid != HIL_STATE_QUATERNION:
                continue
            _, qw, qx, qy, qz, _, _, _, lat, lon, alt = struct.unpack_from("<Q4f3f3i", payload)
            if origin is None:
                origin = (lat, lon, alt)
            now = time.monotonic()
            if now - last < 1.0 / rate_hz - 1e-4:
                continue
            last = now
            deg = 1e-7 * math.pi / 180.0
            north = (lat - origin[0]) * deg * EARTH_RADIUS_M
            east = (lon - origin[1]) * deg * EARTH_RADIUS_M * math.cos(origin[0] * deg)
            down = -(alt - origin[2]) * 1e-3
            frame = odometry_frame(seq, int(now * 1e6), (north, east, down), (qw, qx, qy, qz))
            tx.sendto(frame, ("127.0.0.1", out_port))
            seq += 1


if __name__ == "__main__":
    main()
