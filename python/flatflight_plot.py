#!/usr/bin/env python3
"""Writes the PNG figures of a flatflight run directory.

Usage: flatflight_plot.py fly RUN_DIR | flatflight_plot.py compare COMPARE_DIR
       flatflight_plot.py plan PLAN_DIR
       flatflight_plot.py report RUN_DIR | flatflight_plot.py animate RUN_DIR
       flatflight_plot.py campaign OUT_DIR [KEY_X,KEY_Y]
       flatflight_plot.py reference CSV PNG TITLE
(called by `flatflight fly --plot / --report / --animate`, `compare --plot`, `plan --plot`
and `reference --plot`).
"""

import importlib
import os
import sys
import types


def _module(name):
    # Files only, no window: the Agg backend, chosen before a figures module imports pyplot.
    import matplotlib

    matplotlib.use("Agg")
    # Loaded from the files beside this script as a package of their own, so that the figures
    # need no compiled module (the flatflight package's __init__ imports it) and still import
    # one another (`from . import course`).
    if "flatflight_figures" not in sys.modules:
        package = types.ModuleType("flatflight_figures")
        package.__path__ = [os.path.join(os.path.dirname(os.path.abspath(__file__)), "flatflight")]
        sys.modules["flatflight_figures"] = package
    return importlib.import_module("flatflight_figures." + name)


def main(argv):
    if not ((len(argv) == 3
             and argv[1] in ("fly", "compare", "report", "animate", "campaign", "plan"))
            or (len(argv) == 4 and argv[1] == "campaign")
            or (len(argv) == 5 and argv[1] == "reference")):
        print(__doc__.strip(), file=sys.stderr)
        return 2
    try:
        if argv[1] == "reference":
            paths = [_module("plot").plot_reference(argv[2], argv[3], argv[4])]
        elif argv[1] == "fly":
            paths = _module("plot").plot_run(argv[2])
        elif argv[1] == "compare":
            paths = _module("plot").plot_compare(argv[2])
        elif argv[1] == "plan":
            paths = _module("plan_figures").plot_plan(argv[2])
        elif argv[1] == "campaign":
            keys = argv[3].split(",") if len(argv) == 4 else None
            paths = _module("plot").plot_campaign(argv[2], keys)
        elif argv[1] == "report":
            paths = [_module("report").write_report(argv[2])]
        else:
            paths = [_module("animate").write_animation(argv[2])]
    except (OSError, ValueError, KeyError) as e:
        print(f"flatflight_plot: cannot plot {argv[2]}: {e}", file=sys.stderr)
        return 1
    if argv[1] != "reference":  # the program names the figure it renames into place
        print("wrote " + ", ".join(os.path.basename(p) for p in paths))
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
