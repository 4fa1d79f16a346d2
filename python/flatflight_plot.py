#!/usr/bin/env python3
"""Writes the PNG figures of a flatflight run directory.

Usage: flatflight_plot.py fly RUN_DIR | flatflight_plot.py compare COMPARE_DIR
(called by `flatflight fly --plot` and `flatflight compare --plot`).
"""

import importlib.util
import os
import sys


def _plot_module():
    # Files only, no window: the Agg backend, chosen before the figures module imports pyplot.
    import matplotlib

    matplotlib.use("Agg")
    # Loaded by path so that the figures need no compiled module.
    path = os.path.join(os.path.dirname(os.path.abspath(__file__)), "flatflight", "plot.py")
    spec = importlib.util.spec_from_file_location("flatflight_plot_figures", path)
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def main(argv):
    if len(argv) != 3 or argv[1] not in ("fly", "compare"):
        print(__doc__.strip(), file=sys.stderr)
        return 2
    plot = _plot_module()
    try:
        paths = plot.plot_run(argv[2]) if argv[1] == "fly" else plot.plot_compare(argv[2])
    except (OSError, ValueError, KeyError) as e:
        print(f"flatflight_plot: cannot plot {argv[2]}: {e}", file=sys.stderr)
        return 1
    print("wrote " + ", ".join(os.path.basename(p) for p in paths))
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
