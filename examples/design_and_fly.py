#!/usr/bin/env python3
"""Designs the LQR gains, flies the paper's figure eight in two scenarios and plots them.

Usage: PYTHONPATH=build/python /usr/bin/python3 examples/design_and_fly.py [OUT_DIR]
Writes OUT_DIR/example_errors.png and prints one line per scenario.
"""

import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

import flatflight  # noqa: E402


def main(out_dir):
    os.makedirs(out_dir, exist_ok=True)
    # Stiffer position weights than the defaults; the design reports its closed-loop poles.
    config = {"controller": {"q_position": [25.0, 25.0, 36.0]}}
    gains = flatflight.design_gains(config)
    slowest = max(gains["closed_loop_eigenvalues"].real)
    print(f"LQR: K is {gains['K'].shape[0]}x{gains['K'].shape[1]}, slowest pole {slowest:.3f} 1/s, "
          f"residual {gains['relative_residual']:.1e}")

    fig, axes = plt.subplots(2, 1, figsize=(8, 6), sharex=True)
    for ax, scenario in zip(axes, ("ideal", "paper")):
        log, summary = flatflight.fly(config, [f"scenario={scenario}"])
        for k, name in enumerate(("north", "east", "down")):
            ax.plot(log["t_s"], log["error"][:, k], label=name)
        ax.set_ylabel("position error [m]")
        ax.set_title(f"scenario {scenario}: rms 3-D error {summary['rms_error_m']['3d']:.4f} m")
        ax.grid(True, alpha=0.3)
        ax.legend(loc="upper right")
        print(f"{scenario:>6}: rms 3-D {summary['rms_error_m']['3d']:.4f} m, "
              f"max |error| {np.max(np.abs(log['error'][log['t_s'] >= 5.0, :3])):.4f} m")
    axes[-1].set_xlabel("time [s]")
    fig.suptitle("Flatness controller on the paper's figure eight, rotating heading")
    fig.tight_layout()
    path = os.path.join(out_dir, "example_errors.png")
    fig.savefig(path, dpi=110)
    print(f"wrote {path}")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1] if len(sys.argv) > 1 else "out/example"))
