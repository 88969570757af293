"""Helpers shared by the PDFRAC benchmarks (bench/block_bench.py, bench/scene/scene_bench.py,
bench/mpi/mpi_bench.py, bench/growth/growth.py, bench/lps/lps_bench.py, bench/summary.py):
finding the LAMMPS binary and the styles it has, running it (with retries while the lead
relinks it), reading its log (thermo, loop times, timing breakdown, memory, threads),
describing the machine and its load, the shared pieces of the block inputs, and the report
(screen + result file + JSON of the key numbers).
No LAMMPS code or data in here, only parsing of LAMMPS's text output.
"""

import argparse
import json
import os
import re
import subprocess
import sys
import time

BENCH = os.path.dirname(os.path.abspath(__file__))
REPO = os.path.dirname(BENCH)
FIND_LMP = os.path.join(REPO, "tools", "find-lmp")   # the one place that knows the builds
SECTIONS = ("Pair", "Neigh", "Comm", "Output", "Modify", "Other")
NUM = r"[-+]?(?:\d+\.?\d*|\.\d+)(?:[eE][-+]?\d+)?"
RELINK = "error while loading shared libraries"     # the lead is relinking the build
RETRIES = 24                                        # x 5 s: up to 2 minutes


class RunFailed(RuntimeError):
    pass


# ---------------------------------------------------------------- the binary
def default_lmp():
    """$LMP, else the lmp that tools/find-lmp prints ($PDFRAC_BUILD_DIR, $PDFRAC_LAMMPS, the
    default version's build, the newest build), else None"""
    if os.environ.get("LMP"):
        return os.environ["LMP"]
    try:
        return subprocess.check_output([FIND_LMP], text=True, stderr=subprocess.DEVNULL).strip()
    except (OSError, subprocess.CalledProcessError):
        return None


def find_lmp():
    """default_lmp(); waits up to 2 minutes if the lead is relinking it."""
    for _ in range(RETRIES):
        lmp = default_lmp()
        if lmp and os.path.isfile(lmp) and os.access(lmp, os.X_OK):
            return lmp
        print(f"waiting for {lmp or 'a PDFRAC build (tools/find-lmp)'} ...", flush=True)
        time.sleep(5)
    sys.exit(f"ERROR: LAMMPS executable {lmp or '(tools/find-lmp found none)'} not found "
             f"(set LMP=/path/to/lmp)")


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


def rebuilt_note(lmp, build0):
    """None, or a sentence saying that the binary or its libraries changed since build0"""
    now = build_stamp(lmp)
    if now == build0:
        return None
    return f"the LAMMPS binary or library changed during the runs (rebuilt?): now {build_line(now)}"


# ---------------------------------------------------------------- running
def lmp_env(threads=1):
    env = dict(os.environ, OMP_NUM_THREADS=str(threads))
    if os.getuid() == 0:
        env.update(OMPI_ALLOW_RUN_AS_ROOT="1", OMPI_ALLOW_RUN_AS_ROOT_CONFIRM="1")
    return env


def error_lines(text):
    """the distinct lines of text that contain ERROR, in order"""
    return list(dict.fromkeys(l.strip() for l in text.splitlines() if "ERROR" in l))


def run_lmp(cmd, cwd, log, what, threads=1):
    """Run one LAMMPS process (cmd ends with its arguments; -log is given by the caller), with
    OMP_NUM_THREADS=threads. If it cannot start because the lead is relinking the build (missing
    binary, or a shared library that cannot be loaded), wait and try again, up to 2 minutes.
    Returns (log text, wall seconds). Raises RunFailed with the log path and ERROR line(s)."""
    for attempt in range(RETRIES + 1):
        if os.path.exists(log):
            os.remove(log)
        t0 = time.time()
        try:
            p = subprocess.run(cmd, cwd=cwd, env=lmp_env(threads), stdout=subprocess.PIPE,
                               stderr=subprocess.STDOUT, text=True)
            out, rc = p.stdout, p.returncode
        except OSError as e:
            out, rc = f"cannot start {cmd[0]}: {e}", None
        wall = time.time() - t0
        if RELINK not in out and rc is not None or attempt == RETRIES:
            break
        print(f"{what}: the LAMMPS executable cannot start (being relinked?); retrying in 5 s",
              flush=True)
        time.sleep(5)
    text = open(log, errors="replace").read() if os.path.exists(log) else ""
    if rc != 0 or re.search(r"^ERROR", text, re.M):
        err = error_lines(text + "\n" + out)
        tail = "" if err else "\n    last output: " + out[-800:].strip().replace("\n", "\n    ")
        raise RunFailed(f"{what} failed (exit {rc}); log {log}; "
                        f"{' | '.join(err) or 'no ERROR line'}{tail}")
    return text, wall


def lmp_styles(lmp, kind):
    """The names of the styles of one kind ("Pair", "Compute", "Fix", ...) that `lmp -h`
    lists; an empty set if it cannot be run"""
    try:
        out = subprocess.run([lmp, "-h"], stdout=subprocess.PIPE, stderr=subprocess.DEVNULL,
                             text=True, env=lmp_env(), timeout=120).stdout
    except (OSError, subprocess.TimeoutExpired):
        return set()
    m = re.search(rf"^\* {kind} styles:?[ \t]*\n(.*?)(?=^\*|\Z)", out, re.M | re.S)
    return set(m.group(1).split()) if m else set()


# ---------------------------------------------------------------- the log
def parse_log(text):
    """All run segments of a LAMMPS log. Returns a dict:
    segments: list of {loop, procs (LAMMPS: MPI tasks x threads), steps, atoms, mpi_tasks,
                       threads, cpu_use, neigh_builds,
                       breakdown {section: (min, avg, max, %total)},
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
        mm = re.search(rf"^({NUM})% CPU use with (\d+) MPI tasks x (\d+) OpenMP threads", after,
                       re.M)
        seg["cpu_use"] = float(mm.group(1)) if mm else None
        seg["mpi_tasks"] = int(mm.group(2)) if mm else None
        seg["threads"] = int(mm.group(3)) if mm else None
        mm = re.search(r"^Neighbor list builds = (\d+)", after, re.M)
        seg["neigh_builds"] = int(mm.group(1)) if mm else None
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


def last_segment(text, need_mem=True):
    """The last run segment of a log (parse_log), checked to have a memory line."""
    seg = parse_log(text)["segments"][-1]
    if need_mem and seg["mem"] is None:
        raise RunFailed("no 'Per MPI rank memory allocation' line in the log")
    return seg


# ---------------------------------------------------------------- inputs
def sc_block_lines(n, a, density, boundary="p"):
    """A periodic n^3 simple cubic block of atom_style peri nodes, node volume a^3; with
    boundary "s" a free one (shrink-wrapped, the lattice points 0..n-1 on each axis)."""
    hi = n if boundary == "p" else n - 1
    return f"""units           si
boundary        {boundary} {boundary} {boundary}
atom_style      peri
atom_modify     map array
lattice         sc {a:.17g}
region          box block 0 {hi} 0 {hi} 0 {hi}
create_box      1 box
create_atoms    1 box
set             group all density {density:.17g}
set             group all volume {a ** 3:.17g}
"""


def displacement_lines(amp):
    """Atom-style variables ux, uy, uz: a smooth periodic displacement field (period = box
    length lx, different in each component) of amplitude amp (m)."""
    return f"""variable        L equal lx
variable        ux atom {amp:.17g}*(sin(2*PI*y/v_L)+0.5*cos(2*PI*(x+z)/v_L))
variable        uy atom {amp:.17g}*(sin(2*PI*z/v_L)*cos(2*PI*x/v_L)+0.3*sin(4*PI*y/v_L))
variable        uz atom {amp:.17g}*(sin(2*PI*x/v_L)+0.4*cos(2*PI*(y-z)/v_L))
"""


def velocity_lines(amp):
    """Atom-style variables vx, vy, vz: a smooth periodic velocity field (period = box length
    lx, needs v_L of displacement_lines) of amplitude amp (m/s)."""
    return f"""variable        vx atom {amp:.17g}*sin(2*PI*z/v_L)
variable        vy atom {amp:.17g}*cos(2*PI*x/v_L)
variable        vz atom {amp:.17g}*sin(2*PI*(x+y)/v_L)
"""


# ---------------------------------------------------------------- the machine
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


def example_input(name):
    """(folder, input file) of examples/NAME/in.NAME"""
    folder = os.path.join(REPO, "examples", name)
    return folder, os.path.join(folder, f"in.{name}")


def add_count_arg(ap, flags, env, default, help):
    """an integer option whose default comes from the environment variable env"""
    ap.add_argument(*flags, type=int, default=int(os.environ.get(env, default)), help=help)


def arg_parser(description, steps=None, repeat=None):
    """an ArgumentParser with -n/--steps (env STEPS) and -r/--repeat (env REPEAT) if given as
    (default, help)"""
    ap = argparse.ArgumentParser(description=description)
    for opt, flags, env in ((steps, ("-n", "--steps"), "STEPS"),
                            (repeat, ("-r", "--repeat"), "REPEAT")):
        if opt:
            add_count_arg(ap, flags, env, *opt)
    return ap


# ---------------------------------------------------------------- the report
class Report:
    """Prints lines and keeps them for the result file; data: key numbers for the JSON file
    written next to it (read by bench/summary.py)."""

    def __init__(self):
        self.lines = []
        self.data = {}

    def __call__(self, s=""):
        print(s, flush=True)
        self.lines.append(s)

    def header(self, title, lmp, build0, runs, lmp_extra=""):
        """title, binary, build, machine and load lines; returns the load average tuple
        and its line"""
        la0, l0 = load_line("before")
        self(title)
        self(f"lmp: {lmp}{lmp_extra}")
        self(f"build: {build_line(build0)}")
        self(f"machine: {machine_line()}")
        self(l0)
        self(runs)
        if la0[0] > 0.5:
            self(f"WARNING: load average {la0[0]:.2f} > 0.5 on {os.cpu_count()} cores: other "
                 f"processes compete, timings are provisional")
        self.data.update(machine=machine_line(), load_before=list(la0))
        return la0, l0

    def run_failed(self, err, lmp, build0, path):
        """a failed LAMMPS run: the error, a rebuild note, the result file; exit status 2"""
        self(f"ERROR: {err}")
        note = rebuilt_note(lmp, build0)
        if note:
            self(f"({note})")
        self.data.update(ok=False, run_failed=str(err))
        self.write(path)
        return 2

    def runs_done(self):
        """note the load average right after the runs (for summary_head)"""
        self.after = load_line("after")
        return self.after

    def summary_head(self, l0, la0):
        """the summary's machine and load lines; returns the load average after the runs"""
        la1, l1 = getattr(self, "after", None) or self.runs_done()
        self("summary:")
        self(f"  machine: {machine_line()}")
        self(f"  {l0}")
        self(f"  {l1}")
        if max(la0[0], la1[0]) > 0.5:
            self("  timings provisional: load average above 0.5")
        self.data["load_after"] = list(la1)
        return la1

    def verdict(self, failures, ok_text):
        """FAILED: and the list, or the OK line"""
        if failures:
            self("FAILED:")
            for f in failures:
                self(f"  - {f}")
        else:
            self(ok_text)
        self.data.update(ok=not failures, failures=list(failures))

    def finish(self, failures, ok_text, path, workdir, dump_ends, keep):
        """the verdict, the result file, the dumps (names ending in dump_ends) in workdir
        deleted if every check holds and not keep, the results: line; returns the exit status
        (1 if a check failed)"""
        self.verdict(failures, ok_text)
        self.write(path)
        kept = bool(failures) or keep
        if not kept:
            for f in os.listdir(workdir):
                if f.endswith(dump_ends):
                    os.remove(os.path.join(workdir, f))
        print(f"results: {path} (LAMMPS inputs and logs{', dumps' if kept else ''} in {workdir})")
        return 1 if failures else 0

    def write(self, path):
        with open(path, "w") as fh:
            fh.write("\n".join(self.lines) + "\n")
        if self.data:
            with open(os.path.splitext(path)[0] + ".json", "w") as fh:
                json.dump(dict(self.data, result=path), fh, indent=1, sort_keys=True)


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
        lo, avg, hi = bd[name][:3]
        share = 100.0 * avg / loop if loop > 0 else 0.0
        if minmax:
            los = f"{lo:10.4f}" if lo is not None else f"{'':10s}"
            his = f"{hi:10.4f}" if hi is not None else f"{'':10s}"
            imb = f"{hi / avg:8.3f}" if hi is not None and avg > 0 else f"{'':8s}"
            say(f"    {name:8s} {los} {avg:10.4f} {his} {imb} {share:8.1f} %")
        else:
            say(f"    {name:8s} {avg:10.4f} {share:8.1f} %")
