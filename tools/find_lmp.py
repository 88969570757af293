"""The lmp executable for the Python tools: $LMP, else the one tools/find-lmp prints."""
import os
import subprocess
import sys

HERE = os.path.dirname(os.path.abspath(__file__))


def find_lmp():
    if os.environ.get("LMP"):
        return os.environ["LMP"]
    try:
        return subprocess.check_output([os.path.join(HERE, "find-lmp")], text=True).strip()
    except (OSError, subprocess.CalledProcessError):
        sys.exit("ERROR: no LAMMPS executable (tools/find-lmp found none; set LMP=/path/to/lmp)")
