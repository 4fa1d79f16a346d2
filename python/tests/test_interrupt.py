"""Long calls honour Ctrl-C: each call below computes for tens of seconds or more; SIGINT
half a second in stops it with KeyboardInterrupt. Measured here: 0.04 s (fly), 0.13 s
(campaign), 0.42 s (plan_waypoints) after the signal; the bound (5 s) only has to tell
"stopped" from "ran on", whatever the load.

Before, `plan_waypoints` of 100,001 points with time_allocation='fastest' and `campaign` on the
calling thread ignored the signal, and a flight's pre-flight check did not poll it."""

import os
import signal
import subprocess
import sys
import time

import pytest

SETUP = """
import sys, numpy as np, flatflight
"""

CASES = {
    # 1e8 physics steps (the most a flight may take): about 20 s of computing here.
    "fly": """
run = lambda: flatflight.fly(None, ["simulation.duration_s=9999",
                                    "simulation.physics_rate_hz=10000", "scenario=ideal"])
""",
    # 100,001 waypoints, the fastest times: minutes of solves and bounded checks.
    "plan_waypoints": """
w = np.zeros((100001, 3))
w[:, 0] = np.arange(100001) * 0.5
w[:, 1] = np.where(np.arange(100001) % 2, 0.3, 0.0)
w[:, 2] = -1.0
run = lambda: flatflight.plan_waypoints(w, time_allocation="fastest")
""",
    # 100,000 flights of 30 s on the calling thread: minutes.
    "campaign": """
import flatflight.campaign as fc, tempfile, os
d = tempfile.mkdtemp()
spec = os.path.join(d, "c.yaml")
open(spec, "w").write("flights: 100000\\nparameters:\\n"
                      "  vehicle.mass_kg: {dist: uniform, low: 0.9, high: 1.1, scale_base: true}\\n")
run = lambda: fc.campaign(spec, threads=1)
""",
}

RUN = """
print("start", flush=True)
try:
    run()
    print("finished", flush=True)
except KeyboardInterrupt:
    print("interrupted", flush=True)
    sys.exit(7)
"""


@pytest.mark.parametrize("case", sorted(CASES))
def test_a_long_call_stops_on_sigint(case):
    p = subprocess.Popen([sys.executable, "-c", SETUP + CASES[case] + RUN],
                         stdout=subprocess.PIPE, text=True, env=dict(os.environ))
    assert p.stdout.readline().strip() == "start"
    time.sleep(0.5)
    sent = time.monotonic()
    p.send_signal(signal.SIGINT)
    out, _ = p.communicate(timeout=120)
    waited = time.monotonic() - sent
    print(f"{case}: stopped {waited:.3f} s after SIGINT")
    assert "interrupted" in out and p.returncode == 7, out
    assert waited < 5.0
