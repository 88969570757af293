"""Helpers shared by bench/scene/scene_bench.py and bench/mpi/mpi_bench.py: finding the LAMMPS
binary, running it, reading its log (thermo, loop times, timing breakdown, memory) and
describing the machine. No LAMMPS code or data in here, only parsing of LAMMPS's text output.
"""

import os
import re
import subprocess
import sys
import time

BENCH = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
REPO = os.path.dirname(BENCH)
DEFAULT_LMP = os.path.join(REPO, "build", "lammps", "lmp")
SECTIONS = ("Pair", "Neigh", "Comm", "Output", "Modify", "Other")
NUM = r"[-+]?(?:\d+\.?\d*|\.\d+)(?:[eE][-+]?\d+)?"


class RunFailed(RuntimeError):
    pass


def find_lmp():
    """$LMP or the PDFRAC build; waits up to 2 minutes if the lead is relinking it."""
    lmp = os.environ.get("LMP", DEFAULT_LMP)
    for _ in range(24):
        if os.path.isfile(lmp) and os.access(lmp, os.X_OK):
            return lmp
        print(f"waiting for {lmp} ...", flush=True)
        time.sleep(5)
    sys.exit(f"ERROR: LAMMPS executable {lmp} not found (set LMP=/path/to/lmp)")


def build_files(lmp):
    """the binary and the LAMMPS shared libraries it loads (ldd), resolved"""
    files = [os.path.realpath(lmp)]
    try:
        out = subprocess.run(["ldd", lmp], stdout=subprocess.PIPE, stderr=subprocess.DEVNULL,
                             text=True).stdout
        for m in re.finditer(r"=>\s*(\S*lammps\S*)", out):
            files.append(os.path.realpath(m.group(1)))
    except OSError:
        pass
    return files


def build_stamp(lmp):
    """(path, mtime_ns, size) of the binary and its LAMMPS libraries: changes if rebuilt"""
    res = []
    for f in build_files(lmp):
        try:
            st = os.stat(f)
            res.append((f, st.st_mtime_ns, st.st_size))
        except OSError:
            res.append((f, None, None))
    return tuple(res)


def build_line(stamp):
    return "; ".join(f"{os.path.basename(f)} "
                     + (time.strftime("%Y-%m-%d %H:%M:%S", time.localtime(t / 1e9)) if t else "?")
                     for f, t, _ in stamp)


def lmp_env():
    env = dict(os.environ, OMP_NUM_THREADS="1")
    if os.getuid() == 0:
        env.update(OMPI_ALLOW_RUN_AS_ROOT="1", OMPI_ALLOW_RUN_AS_ROOT_CONFIRM="1")
    return env


def run_lmp(cmd, cwd, log, what):
    """Run one LAMMPS process (cmd ends with its arguments; -log is given by the caller).
    Returns (log text, wall seconds). Raises RunFailed with the log path and ERROR line(s)."""
    t0 = time.time()
    p = subprocess.run(cmd, cwd=cwd, env=lmp_env(), stdout=subprocess.PIPE,
                       stderr=subprocess.STDOUT, text=True)
    wall = time.time() - t0
    text = open(log).read() if os.path.exists(log) else ""
    if p.returncode != 0 or re.search(r"^ERROR", text, re.M):
        err = [l for l in (text + "\n" + p.stdout).splitlines() if "ERROR" in l]
        tail = "" if err else "\n    last output: " + p.stdout[-800:].strip().replace("\n", "\n    ")
        raise RunFailed(f"{what} failed (exit {p.returncode}); log {log}; "
                        f"{' | '.join(dict.fromkeys(err)) or 'no ERROR line'}{tail}")
    return text, wall


def parse_log(text):
    """All run segments of a LAMMPS log. Returns a dict:
    segments: list of {loop, procs, steps, atoms, breakdown {section: (min, avg, max, %total)},
                       mem (min, avg, max) MB or None, thermo [rows as dicts]}
    loop, steps: sums over the segments with steps > 0; cpu_use: LAMMPS's "% CPU use",
    loop-weighted mean over those segments; breakdown: per section the sums of
    min, avg and max over those segments; mem: largest max over all segments."""
    segs = []
    pos = 0
    for m in re.finditer(rf"^Loop time of ({NUM}) on (\d+) procs for (\d+) steps with (\d+) atoms",
                         text, re.M):
        before = text[pos:m.start()]
        nxt = text.find("Loop time of", m.end())
        after = text[m.end(): nxt if nxt >= 0 else len(text)]
        pos = m.end()
        seg = dict(loop=float(m.group(1)), procs=int(m.group(2)), steps=int(m.group(3)),
                   atoms=int(m.group(4)), breakdown={}, mem=None, thermo=[])
        mem = re.findall(rf"Per MPI rank memory allocation \(min/avg/max\) = ({NUM}) \| ({NUM}) \| "
                         rf"({NUM}) Mbytes", before)
        if mem:
            seg["mem"] = tuple(float(v) for v in mem[-1])
        # thermo block: header "Step ..." then rows up to this Loop line
        hdr = list(re.finditer(r"^\s*Step\s(.*)$", before, re.M))
        if hdr:
            keys = ["Step"] + hdr[-1].group(1).split()
            for line in before[hdr[-1].end():].splitlines():
                w = line.split()
                if len(w) == len(keys) and re.fullmatch(r"-?\d+", w[0]):
                    try:
                        seg["thermo"].append(dict(zip(keys, map(float, w))))
                    except ValueError:
                        pass
        mm = re.search(rf"^({NUM})% CPU use with", after, re.M)
        seg["cpu_use"] = float(mm.group(1)) if mm else None
        for name in SECTIONS:
            mm = re.search(rf"^{name}\s*\|(.*)$", after, re.M)
            if not mm:
                continue
            cols = [c.strip() for c in mm.group(1).split("|")]
            if name == "Other":          # "Other |   | avg |   |   | %total"
                nums = [float(c) for c in cols if c]
                seg["breakdown"][name] = (None, nums[0], None, nums[-1])
            else:
                seg["breakdown"][name] = (float(cols[0]), float(cols[1]), float(cols[2]),
                                          float(cols[4]))
        segs.append(seg)
    if not segs:
        raise RunFailed("no 'Loop time of' line in the log")
    timed = [s for s in segs if s["steps"] > 0]
    res = dict(segments=segs, loop=sum(s["loop"] for s in timed),
               steps=sum(s["steps"] for s in timed), procs=segs[-1]["procs"],
               atoms=segs[-1]["atoms"])
    bd = {}
    for name in SECTIONS:
        vals = [s["breakdown"][name] for s in timed if name in s["breakdown"]]
        if vals:
            bd[name] = tuple(None if any(v[k] is None for v in vals) else sum(v[k] for v in vals)
                             for k in range(3))
    res["breakdown"] = bd
    # LAMMPS's "% CPU use" (CPU time / wall time of the ranks), loop-weighted over the segments:
    # well below 100 % per rank means the ranks waited for the cores
    cu = [(s["cpu_use"], s["loop"]) for s in timed if s["cpu_use"] is not None]
    tot = sum(w for _, w in cu)
    res["cpu_use"] = sum(c * w for c, w in cu) / tot if cu and tot > 0 else None
    mems = [s["mem"] for s in segs if s["mem"]]
    res["mem"] = max(mems, key=lambda v: v[2]) if mems else None
    res["thermo"] = [row for s in segs for row in s["thermo"]]
    m = re.findall(r"Neighbor list builds = (\d+)", text)
    res["neigh_builds"] = sum(int(v) for v in m) if m else None
    return res


def cpu_model():
    try:
        out = subprocess.run(["lscpu"], stdout=subprocess.PIPE, text=True).stdout
        m = re.search(r"Model name:\s*(.*)", out)
        return m.group(1).strip() if m else "?"
    except OSError:
        return "?"


def machine_line():
    return f"{os.cpu_count()} cores, lscpu model name '{cpu_model()}'"


def load_line(tag):
    la = os.getloadavg()
    return la, f"load average {tag}: {la[0]:.2f} {la[1]:.2f} {la[2]:.2f} (1/5/15 min)"


class Report:
    """Prints lines and keeps them for the result file."""

    def __init__(self):
        self.lines = []

    def __call__(self, s=""):
        print(s, flush=True)
        self.lines.append(s)

    def write(self, path):
        with open(path, "w") as fh:
            fh.write("\n".join(self.lines) + "\n")


def fmt_breakdown(say, bd, loop, minmax):
    """Print the timing breakdown rows. minmax: also the min and max over ranks."""
    if minmax:
        say(f"    {'section':8s} {'min (s)':>10s} {'avg (s)':>10s} {'max (s)':>10s} "
            f"{'max/avg':>8s} {'% of loop':>9s}")
    else:
        say(f"    {'section':8s} {'time (s)':>10s} {'% of loop':>9s}")
    for name in SECTIONS:
        if name not in bd:
            continue
        lo, avg, hi = bd[name]
        share = 100.0 * avg / loop if loop > 0 else 0.0
        if minmax:
            los = f"{lo:10.4f}" if lo is not None else f"{'':10s}"
            his = f"{hi:10.4f}" if hi is not None else f"{'':10s}"
            imb = f"{hi / avg:8.3f}" if hi is not None and avg > 0 else f"{'':8s}"
            say(f"    {name:8s} {los} {avg:10.4f} {his} {imb} {share:8.1f} %")
        else:
            say(f"    {name:8s} {avg:10.4f} {share:8.1f} %")
