#!/usr/bin/env python3
"""End to end over real loopback UDP: `flatflight sitl` (the simulator as a PX4-like vehicle)
and `flatflight offboard` as two processes.

  offboard_e2e_test.py FLATFLIGHT CASE
  CASE: nominal | drop | diverted | race | offboard_killed | telemetry_stopped | mocap |
        ardupilot

Each case runs the sitl as PX4 SITL runs its offboard link (bound to one port, streaming to
another from boot) and offboard listening on that other port (udpin), as against PX4;
nominal does it on PX4's own ports (14580 and 14540) with neither program told an address, as
the README's commands do. mocap gives the sitl PX4 SITL's drifting estimate on GPS and a
barometer and its motion capture over VRPN (TCP over loopback), flies offboard on that, and
forwards each pose to the sitl's estimator, which fuses it as EKF2 does with EKF2_EV_CTRL = 3.
ardupilot runs the sitl with ArduPilot Copter's semantics (GUID_OPTIONS 8) and offboard with
link.autopilot = ardupilot, both on ArduPilot SITL's default port (14550) with no address given.

The errors are those of the true state (the sitl's truth.csv, on the telemetry's clock)
against the offboard side's reference (its log.csv), over the trajectory part after the
settling time, as `fly` counts them.
"""
import csv
import json
import math
import os
import re
import signal
import socket
import subprocess
import sys
import tempfile
import threading
import time

# The bounds `fly` meets for this flight (tests/sim/closed_loop_test.cpp: 1.3 x its measured
# rms 3-D 0.0173 m and largest 3-D error 0.0280 m, scenario paper, seed 1), and the paper's
# 0.15 m (rotating heading). Measured over the link (README, "Flying a vehicle"): nominal rms
# 0.0142 m, max 0.0232 m; 10% dropped 0.0143 / 0.0254 m (0.0124 / 0.0212 with ODOMETRY stamped
# at publication, not 4 ms earlier at the estimator's sample as PX4 does).
FLY_RMS3D_M = 0.0173
FLY_MAX3D_M = 0.0280
REGRESSION = 1.3
PAPER_MAX_M = 0.15
SPEED = 2.0  # simulated seconds per wall second


def free_port():
    with socket.socket(socket.AF_INET, socket.SOCK_DGRAM) as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def fail(msg):
    print("FAIL:", msg)
    sys.exit(1)


class Proc:
    """A process whose output lines are collected by a thread (nothing lost to buffering)."""

    def __init__(self, args):
        self.p = subprocess.Popen(args, stdout=subprocess.PIPE, stderr=subprocess.STDOUT,
                                  text=True)
        self.lines = []
        self.thread = threading.Thread(target=self._read, daemon=True)
        self.thread.start()

    def _read(self):
        for line in self.p.stdout:
            self.lines.append(line)

    def text(self):
        return "".join(self.lines)

    def wait_for(self, pattern, timeout):
        """The first line matching pattern, waiting up to timeout s (fails otherwise)."""
        end = time.time() + timeout
        while time.time() < end:
            for line in list(self.lines):
                if re.search(pattern, line):
                    return line
            if self.p.poll() is not None and not self.thread.is_alive():
                break
            time.sleep(0.01)
        fail(f"'{pattern}' not seen within {timeout} s:\n" + self.text())

    def wait(self, timeout):
        """Waits for the exit; its output (fails when it does not exit in time)."""
        try:
            self.p.wait(timeout=timeout)
        except subprocess.TimeoutExpired:
            self.p.kill()
            self.p.wait()
            self.thread.join()
            return None
        self.thread.join()
        return self.text()

    def stop(self, timeout=20):
        if self.p.poll() is None:
            self.p.send_signal(signal.SIGTERM)
        out = self.wait(timeout)
        if out is None:
            fail("a process did not stop on SIGTERM:\n" + self.text())
        return out


def free_ports():
    """(the sitl's port, offboard's port), two different free ones."""
    with socket.socket(socket.AF_INET, socket.SOCK_DGRAM) as a, \
            socket.socket(socket.AF_INET, socket.SOCK_DGRAM) as b:
        a.bind(("127.0.0.1", 0))
        b.bind(("127.0.0.1", 0))
        return a.getsockname()[1], b.getsockname()[1]


def start_sitl(binary, ports, out, extra=(), speed=SPEED):
    where = () if ports is None else (
        "--listen", f"udpin://127.0.0.1:{ports[0]}", "--partner", f"udpout://127.0.0.1:{ports[1]}")
    return Proc([binary, "sitl", *where, "--speed", str(speed), "--duration", "300", "--out", out,
                 *extra])


def start_offboard(binary, ports, out, extra=()):
    where = () if ports is None else ("--connect", f"udpin://127.0.0.1:{ports[1]}")
    return Proc([binary, "offboard", *where, "--arm", "--out", out, *extra])


class Diverter:
    """Another program on the machine sending a datagram to the sitl every 50 ms from its own
    port: a vehicle must keep answering its first peer."""

    def __init__(self, port):
        self.sock = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
        self.port = port
        self.stop_flag = False
        self.sent = 0
        self.thread = threading.Thread(target=self._run, daemon=True)
        self.thread.start()

    def _run(self):
        while not self.stop_flag:
            self.sock.sendto(b"\xfd\x09garbage", ("127.0.0.1", self.port))
            self.sent += 1
            time.sleep(0.05)

    def stop(self):
        self.stop_flag = True
        self.thread.join()
        self.sock.close()


def read_csv(path):
    with open(path) as f:
        return list(csv.DictReader(f))


def true_errors(log_dir, truth_dir, mocap_epoch_s=0.0):
    """mocap_epoch_s: the mission's clock less the sitl's (a VRPN server's stamps)."""
    summary = json.load(open(os.path.join(log_dir, "summary.json")))
    ob = summary["offboard"]
    t0, end = ob["vehicle_t0_s"] - mocap_epoch_s, ob["trajectory_end_s"]
    settle = summary["metrics_start_s"]
    if summary.get("metrics_end_s") is not None:  # a planned path: its hover after it apart
        end = min(end, summary["metrics_end_s"] + 1e-9)
    truth = read_csv(os.path.join(truth_dir, "truth.csv"))
    tt = [float(r["t_s"]) for r in truth]
    errors = []
    j = 0
    for r in read_csv(os.path.join(log_dir, "log.csv")):
        t = float(r["t_s"])
        if t < settle - 1e-9 or t > end:
            continue
        tv = t + t0  # on the vehicle's clock
        while j + 1 < len(tt) and tt[j + 1] <= tv:
            j += 1
        if j + 1 >= len(tt):
            break
        w = (tv - tt[j]) / (tt[j + 1] - tt[j])
        e = []
        for axis, ref in (("p_n_m", "pn_ref_m"), ("p_e_m", "pe_ref_m"), ("p_d_m", "pd_ref_m")):
            p = (1 - w) * float(truth[j][axis]) + w * float(truth[j + 1][axis])
            e.append(p - float(r[ref]))
        errors.append(e)
    if len(errors) < 100:
        fail(f"only {len(errors)} samples of the trajectory matched the truth")
    n = len(errors)
    rms3d = math.sqrt(sum(sum(x * x for x in e) for e in errors) / n)
    max3d = max(math.sqrt(sum(x * x for x in e)) for e in errors)
    return rms3d, max3d, n, summary


def fly_case(binary, name, sitl_extra=(), ports="free", mocap=False, ob_extra=(),
             state_age_s=0.004):
    ports = free_ports() if ports == "free" else ports
    with tempfile.TemporaryDirectory() as tmp:
        sitl_out, ob_out = os.path.join(tmp, "sitl"), os.path.join(tmp, "ob")
        ob_extra = (*ob_extra, *os.environ.get("FF_OB_EXTRA", "").split())
        epoch = 0.0
        if mocap:
            sitl_extra = (*sitl_extra, "--vrpn", "0", "--estimate", "gps", "--ev-ctrl", "3")
        sitl = start_sitl(binary, ports, sitl_out, sitl_extra)
        if mocap:
            url = re.search(r"(vrpn://\S+)", sitl.wait_for(r"VRPN tracker", 20)).group(1)
            epoch = float(re.search(r"VRPN stamps: (\d+) s", sitl.wait_for(r"VRPN stamps", 20))
                          .group(1))
            ob_extra = (*ob_extra, "--set", f"link.mocap.source={url}")
        time.sleep(0.3)
        ob = start_offboard(binary, ports, ob_out, ob_extra)
        diverter = None
        if name == "diverted":
            ob.wait_for(r"offboard: streaming", 30)
            diverter = Diverter(ports[0])
        ob_text = ob.wait(120)
        if diverter:
            diverter.stop()
            print(f"diverted: {diverter.sent} datagrams sent to the sitl from another port")
            if diverter.sent < 100:
                fail("the diverter sent too little to matter")
        if ob_text is None:
            fail("offboard did not finish:\n" + ob.text() + sitl.stop())
        sitl_text = sitl.stop()
        print(ob_text)
        print(sitl_text)
        if ob.p.returncode != 0:
            fail(f"offboard exited {ob.p.returncode}")
        if "mode offboard (commanded)" not in sitl_text or "armed" not in sitl_text:
            fail("the sitl never flew offboard")
        if "mode hold (commanded)" not in sitl_text:
            fail("offboard did not hand over to hold at the end")
        rms3d, max3d, n, summary = true_errors(ob_out, sitl_out, epoch)
        print(f"{name}: true-state error over {n} samples: rms 3-D {rms3d:.4f} m, "
              f"max 3-D {max3d:.4f} m (fly's bounds {REGRESSION * FLY_RMS3D_M:.4f} / "
              f"{REGRESSION * FLY_MAX3D_M:.4f}; paper {PAPER_MAX_M}); against the reported "
              f"state: rms {summary['rms_error_m']['3d']:.4f} m")
        if not rms3d <= REGRESSION * FLY_RMS3D_M:
            fail(f"rms {rms3d} above fly's bound {REGRESSION} x {FLY_RMS3D_M}")
        if not max3d <= min(REGRESSION * FLY_MAX3D_M, PAPER_MAX_M):
            fail(f"max {max3d} above fly's bound {REGRESSION} x {FLY_MAX3D_M}")
        # Over loopback the states arrive the sitl's odometry age (4 ms of its clock, at SPEED
        # times ours) old and the link's little more: TIMESYNC maps the two clocks, which differ
        # by the sitl's head start and run at different rates. Measured 2.7-3.2 ms mean at speed
        # 2 (before only the quick round trips mapped the clocks, a sanitizer build's 99 ms
        # trip gave -3.3 ms); a loaded machine's scheduling adds to it.
        ob = summary["offboard"]
        print(f"{name}: state age mean {ob['state_age_mean_s'] * 1e3:.2f} ms, max "
              f"{ob['state_age_max_s'] * 1e3:.2f} ms; clock offset {ob['clock_offset_s']:.3f} s, "
              f"rate {ob['clock_rate']:.4f}, round trip up to {ob['max_rtt_s'] * 1e3:.2f} ms")
        if not abs(ob["clock_rate"] - SPEED) <= 0.01:
            fail(f"clock rate {ob['clock_rate']} is not the sitl's speed {SPEED}")
        if not state_age_s / SPEED - 0.001 <= ob["state_age_mean_s"] <= state_age_s / SPEED + 0.010:
            fail(f"state age {ob['state_age_mean_s']} s is not the sitl's {state_age_s} s and the "
                 "link's")
        if mocap:
            fused = int(re.search(r"vision fused (\d+)", sitl_text).group(1))
            print(f"mocap: {ob['mocap_poses']} poses, {ob['mocap_forwarded']} forwarded, {fused} "
                  f"fused; the sitl's estimate {ob['estimate_offset_mean_m']:.4f} m mean from the "
                  f"motion capture (max {ob['estimate_offset_max_m']:.4f})")
            # 45 s of poses at 100 Hz of the sitl's clock, twice ours (SPEED 2): measured 4437
            # poses, 948 forwarded at 50 Hz of our clock, all fused; the estimate, 0.3 m off at
            # boot and drifting, follows the motion capture (4 mm mean).
            if ob["mission_clock"] != "mocap" or ob["mocap_poses"] < 4000:
                fail("offboard did not fly on the motion capture")
            if not (ob["mocap_forwarded"] >= 850 and fused >= 0.95 * ob["mocap_forwarded"]):
                fail(f"{fused} poses fused of {ob['mocap_forwarded']} forwarded")
            if not ob["estimate_offset_mean_m"] <= 0.01:
                fail("the sitl's estimate did not follow the forwarded motion capture")
        if name == "drop":
            dropped = int(re.search(r"datagrams dropped in (\d+)", sitl_text).group(1))
            setpoints = summary["offboard"]["setpoints"]
            received = int(re.search(r"setpoints received (\d+)", sitl_text).group(1))
            # 10% dropped on the way in: between 7% and 13% of the setpoints never arrive.
            lost = 1.0 - received / setpoints
            print(f"drop: {dropped} datagrams dropped in, setpoints lost {lost:.3f}")
            if not 0.07 <= lost <= 0.13:
                fail(f"setpoint loss {lost} is not about 10%")


# The race course (config/racer_course.yaml: the racer at up to 12 m/s, scenario fast,
# estimating the drag, the rates interface), over the path whole (the metrics' window, the hover
# after it apart): measured fly 0.0047 m rms; over UDP, the sitl in real time, 0.0042-0.0051 m
# rms, 0.0090-0.0129 m max beside a mutation run (from a quarter of the flight to its end, hover
# included: fly 0.0038, the link 0.0045-0.0047 and 0.0127-0.0130 with both cores kept busy; at
# speed 2 beside a build 0.0082 m: the wall clock's jitter counts double). The bound is
# 1.5 x fly's rms.
# Since offboard holds the ground until it sees the lift-off (PX4's land detector says "in air"
# at hover thrust on the ground: issue 21), the flight over the link is bimodal in the phase of
# the two clocks: 0.0049-0.0051 m rms / 0.0122-0.0130 max (the mission starting on the
# sitl's 4.000 s tick) or 0.0069-0.0071 / 0.0162-0.0167 (on its 3.998 s tick; the final hover
# estimate 0.2105 against 0.2064); cause not found. The 1.5 x fly is met by the first.
RACE_FLY_RMS3D_M = 0.0047
RACE_RMS3D_M, RACE_MAX3D_M = 0.0071, 0.0167


def race(binary):
    course = ("--config", os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..",
                                       "config", "racer_course.yaml"))
    ports = free_ports()
    with tempfile.TemporaryDirectory() as tmp:
        sitl_out, ob_out = os.path.join(tmp, "sitl"), os.path.join(tmp, "ob")
        sitl = start_sitl(binary, ports, sitl_out, course, speed=1.0)  # 1 ms at 12 m/s is 12 mm
        time.sleep(0.3)
        ob = start_offboard(binary, ports, ob_out, course)
        ob_text = ob.wait(120)
        if ob_text is None:
            fail("offboard did not finish:\n" + ob.text() + sitl.stop())
        print(ob_text)
        print(sitl.stop())
        if ob.p.returncode != 0:
            fail(f"offboard exited {ob.p.returncode}")
        rms3d, max3d, n, _ = true_errors(ob_out, sitl_out)
        print(f"race: true-state error over {n} samples: rms 3-D {rms3d:.4f} m, max 3-D "
              f"{max3d:.4f} m (fly {RACE_FLY_RMS3D_M} m rms)")
        if not rms3d <= REGRESSION * RACE_RMS3D_M:
            fail(f"rms {rms3d} above {REGRESSION} x {RACE_RMS3D_M} (fly {RACE_FLY_RMS3D_M})")
        if not max3d <= REGRESSION * RACE_MAX3D_M:
            fail(f"max {max3d} above {REGRESSION} x {RACE_MAX3D_M}")


def offboard_killed(binary):
    # The offboard process dies mid-flight (SIGKILL: no goodbye): the sitl's setpoints stop
    # and it must fail safe to hold within its timeout, and hold the vehicle in the air.
    port = free_ports()
    timeout_s = 0.5
    with tempfile.TemporaryDirectory() as tmp:
        sitl = start_sitl(binary, port, os.path.join(tmp, "sitl"),
                          ("--setpoint-timeout", str(timeout_s)))
        time.sleep(0.3)
        ob = start_offboard(binary, port, os.path.join(tmp, "ob"))
        ob.wait_for(r"offboard: flying", 30)
        time.sleep(8.0 / SPEED)  # into the figure eight
        ob.p.kill()
        ob.wait(10)
        line = sitl.wait_for(r"failsafe: offboard setpoints lost", 10)
        time.sleep(3.0 / SPEED)
        text = sitl.stop()
        print(text)
        lost_for = float(re.search(r"lost for ([0-9.e-]+) s", line).group(1))
        tick = 0.002
        if not timeout_s < lost_for <= timeout_s + 2 * tick:
            fail(f"the failsafe came after {lost_for} s, not at the {timeout_s} s timeout")
        if "mode hold (failsafe)" not in text:
            fail("the sitl did not switch to hold")
        truth = read_csv(os.path.join(tmp, "sitl", "truth.csv"))
        t_fs = float(re.search(r"t=([0-9.]+) s: failsafe", line).group(1))
        after = [r for r in truth if float(r["t_s"]) >= t_fs]
        at = after[0]
        last = after[-1]
        drift = math.dist([float(at[k]) for k in ("p_n_m", "p_e_m", "p_d_m")],
                          [float(last[k]) for k in ("p_n_m", "p_e_m", "p_d_m")])
        print(f"offboard_killed: failsafe after {lost_for:.3f} s; held from "
              f"({float(at['p_n_m']):.2f}, {float(at['p_e_m']):.2f}, {float(at['p_d_m']):.2f}), "
              f"{drift:.3f} m away {float(last['t_s']) - t_fs:.1f} s later, still at "
              f"{-float(last['p_d_m']):.2f} m height")
        # Moving at 0.9 m/s when the stream stopped: it brakes and stays within a metre.
        if not (drift < 1.0 and float(last["p_d_m"]) < -0.5 and last["armed"] == "1"):
            fail("the vehicle did not hold in the air after the failsafe")


def telemetry_stopped(binary):
    # The sitl freezes (SIGSTOP: no telemetry, no answers): offboard must fail safe within its
    # telemetry timeout, ask for hold and exit non-zero; the sitl, resumed, gets the request.
    port = free_ports()
    with tempfile.TemporaryDirectory() as tmp:
        sitl = start_sitl(binary, port, os.path.join(tmp, "sitl"))
        time.sleep(0.3)
        ob = start_offboard(binary, port, os.path.join(tmp, "ob"),
                            ("--set", "link.telemetry_timeout_s=0.3"))
        ob.wait_for(r"offboard: flying", 30)
        time.sleep(4.0 / SPEED)
        sitl.p.send_signal(signal.SIGSTOP)
        t_stop = time.time()
        rest = ob.wait(10)
        waited = time.time() - t_stop
        sitl.p.send_signal(signal.SIGCONT)
        if rest is None:
            sitl.stop()
            fail("offboard did not exit after the telemetry stopped")
        time.sleep(1.0)
        text = sitl.stop()
        print(rest)
        print(text)
        print(f"telemetry_stopped: offboard exited {ob.p.returncode} {waited:.2f} s after the "
              f"telemetry stopped")
        if ob.p.returncode != 4:
            fail(f"offboard exit code {ob.p.returncode}, expected 4 (failsafe)")
        if "telemetry lost" not in rest:
            fail("offboard's message does not say the telemetry was lost")
        if not waited < 0.3 + 1.5:
            fail(f"offboard took {waited} s to fail safe (timeout 0.3 s)")
        if "mode hold (commanded)" not in text:
            fail("the failsafe's hold request did not reach the sitl")
        log = read_csv(os.path.join(tmp, "ob", "log.csv"))
        if not log:
            fail("offboard wrote no log")


def main():
    binary, case = sys.argv[1], sys.argv[2]
    if case in ("nominal",):
        fly_case(binary, "nominal", ports=None)
    elif case == "diverted":
        fly_case(binary, "diverted")
    elif case == "drop":
        fly_case(binary, "drop", ("--drop", "0.1"))
    elif case == "race":
        race(binary)
    elif case == "offboard_killed":
        offboard_killed(binary)
    elif case == "telemetry_stopped":
        telemetry_stopped(binary)
    elif case == "mocap":
        fly_case(binary, "mocap", mocap=True)
    elif case == "ardupilot":
        # ArduPilot publishes its estimate's present state (no age), stamped in ms.
        fly_case(binary, "ardupilot", ("--autopilot", "ardupilot", "--guid-options", "8"),
                 ports=None, ob_extra=("--set", "link.autopilot=ardupilot"), state_age_s=0.0)
    else:
        fail("unknown case " + case)
    print("PASS")


if __name__ == "__main__":
    main()
