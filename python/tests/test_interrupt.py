"""Long calls honour Ctrl-C: a flight of 2000 simulated seconds at 10 kHz physics (several
seconds of computing) stops with KeyboardInterrupt soon after SIGINT. The pre-flight check
before it (0.09 s here) does not poll: a 9999 s flight's check, 0.44 s, could still be
running when the signal came."""

import os
import signal
import subprocess
import sys
import time

CODE = """
import sys, flatflight
print("start", flush=True)
try:
    flatflight.fly(None, ["simulation.duration_s=2000", "simulation.physics_rate_hz=10000",
                          "scenario=ideal"])
    print("finished", flush=True)
except KeyboardInterrupt:
    print("interrupted", flush=True)
    sys.exit(7)
"""


def test_fly_stops_on_sigint():
    p = subprocess.Popen([sys.executable, "-c", CODE], stdout=subprocess.PIPE, text=True,
                         env=dict(os.environ))
    assert p.stdout.readline().strip() == "start"
    time.sleep(0.5)
    sent = time.monotonic()
    p.send_signal(signal.SIGINT)
    out, _ = p.communicate(timeout=30)
    assert "interrupted" in out and p.returncode == 7
    assert time.monotonic() - sent < 1.0  # the flight itself would take several seconds more
