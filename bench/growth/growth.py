#!/usr/bin/python3
"""PDFRAC growth benchmark: pd/bond time per step and memory vs problem size and horizon ratio.

A periodic n^3 simple cubic block (n = round(N^(1/3)) for each requested node count N), pair_style
pd/bond model 3d (volume hhb, kernel constant, contact none), horizon delta = (m + 0.0015) a for
each horizon ratio m. One LAMMPS process (or one mpirun) per (N, m). For every run it records the
number of bonds, the loop time per step, ns per bond update, LAMMPS's memory estimate, the peak
resident set size and the set-up time; it fits t_step = t0 + k * bonds and reports the bytes per
bond, flags runs whose ns/bond is far from the median, writes a CSV and a PNG.

Entry point: bench/growth/run.sh (or /usr/bin/python3 bench/growth/growth.py). See README.md.
Exit status: 0 = all runs of the grid ok (or skipped by the memory guard), 1 = a run failed or
failed a check.
"""

import argparse
import csv
import datetime
import math
import os
import re
import subprocess
import sys
import time

sys.dont_write_bytecode = True    # no __pycache__ next to the imported module

import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
BENCH = os.path.dirname(HERE)
sys.path.insert(0, BENCH)
import lmpbench as lb  # noqa: E402  (bench/lmpbench.py)

REPO = lb.REPO
DEFAULT_OUT = os.path.join(BENCH, "out", "growth")

# ---------------------------------------------------------------- the problem
A_LAT = 0.0005            # sc lattice constant a (m); node volume a^3
DENSITY = 2200.0          # kg/m^3
C_MICRO = 1.6863e22       # micromodulus c (as bench/block_bench.py)
S0 = 0.05                 # critical stretch, large: nothing may break (max stretch ~ 3e-3)
DELTA_OFF = 0.0015        # delta = (m + DELTA_OFF) a, off the lattice distances
SKIN_CELLS = 0.2          # neighbour skin in units of a (as block_bench.py)
STRAIN_AMP = 1.0e-3       # displacement amplitude = STRAIN_AMP * L / (2 pi): same strain at any n
DT_FACTOR = 0.8           # timestep = DT_FACTOR x the stable bound (f_PD_FAMILY[3])
HHB_EXTRA = 0.5           # volume hhb: bonds up to delta + a/2 (family cutoff)

DEFAULT_SIZES = "1e4,3e4,1e5,3e5,1e6"
DEFAULT_M = "2,3,4,5,6"
QUICK_SIZES = "1000,3375,8000"
QUICK_M = "2,3"

FIELDS = ["nodes", "m", "steps", "np", "status", "n_edge", "requested_nodes", "delta",
          "bonds", "bonds_expected", "bonds_per_node", "broken", "loop_s", "ms_per_step",
          "ns_per_bond", "mem_max_mb", "mem_avg_mb", "bytes_per_bond", "peak_rss_mb",
          "rss_bytes_per_bond", "rss_method", "run_rss_mb", "run_rss_bytes_per_bond", "est_mem_mb", "wall_s", "setup_s", "pair_frac",
          "neigh_builds", "dt", "load1", "date", "lmp", "log", "error"]
KEY = ("nodes", "m", "steps", "np")

TIME_BIN = "/usr/bin/time"


# ---------------------------------------------------------------- geometry and estimates
def family_cutoff_cells(m):
    """Longest bond of volume hhb, in units of a: delta + a/2."""
    return m + DELTA_OFF + HHB_EXTRA


def partners_per_node(m):
    """Lattice vectors 0 < |n| < delta/a + 1/2: the hhb family of a bulk node (weight > 0)."""
    r = family_cutoff_cells(m)
    k = int(math.floor(r)) + 1
    g = np.arange(-k, k + 1)
    x, y, z = np.meshgrid(g, g, g, indexing="ij")
    d2 = x * x + y * y + z * z
    return int(np.count_nonzero((d2 > 0) & (d2 < r * r)))


def min_edge(m):
    """Smallest block edge (cells) whose periodic box exceeds twice the ghost cutoff."""
    return int(math.floor(2.0 * (family_cutoff_cells(m) + SKIN_CELLS))) + 1


PROCESS_MB = 64.0        # guard: fixed cost per LAMMPS process (libraries, MPI, neighbour pages)


GUARD_BYTES_PER_BOND = 16.0     # default of --guard-bytes-per-bond
GUARD_BYTES_PER_NODE = 2048.0


def estimate_memory(nodes, m, ranks=1, per_bond=GUARD_BYTES_PER_BOND):
    """Guard estimate (bytes, all ranks): per_bond B/bond + 2 KB/node + the family build's
    temporary full neighbour list, 4 B x (4/3) pi (rc/a)^3 per node with rc = cutoff + skin,
    + PROCESS_MB per rank."""
    bonds = nodes * partners_per_node(m) // 2
    rc = family_cutoff_cells(m) + SKIN_CELLS
    neigh = 4.0 * (4.0 / 3.0) * math.pi * rc ** 3
    return (per_bond * bonds + GUARD_BYTES_PER_NODE * nodes + neigh * nodes
            + PROCESS_MB * 2**20 * ranks)


def process_tree(root):
    """PIDs of root and all its descendants (from /proc/*/stat)."""
    children = {}
    for d in os.listdir("/proc"):
        if not d.isdigit():
            continue
        try:
            with open(f"/proc/{d}/stat") as fh:
                st = fh.read()
            ppid = int(st[st.rfind(")") + 2:].split()[1])
        except (OSError, ValueError, IndexError):
            continue
        children.setdefault(ppid, []).append(int(d))
    out, todo = [], [root]
    while todo:
        p = todo.pop()
        out.append(p)
        todo.extend(children.get(p, []))
    return out


def tree_rss(pids, name):
    """Summed VmRSS (bytes) of pids, and of those among them whose command name is name
    (the LAMMPS ranks, without /usr/bin/time, mpirun and OpenMPI's orted)."""
    total = named = 0
    for p in pids:
        try:
            with open(f"/proc/{p}/status") as fh:
                st = fh.read()
            rss = int(re.search(r"^VmRSS:\s*(\d+)", st, re.M).group(1)) * 1024
            comm = re.search(r"^Name:\s*(.*)$", st, re.M).group(1).strip()
        except (OSError, ValueError, AttributeError):
            continue
        total += rss
        if comm == name[:15]:
            named += rss
    return total, named


def auto_steps(bonds, updates, lo=5, hi=200):
    return int(min(hi, max(lo, round(updates / max(bonds, 1)))))


# ---------------------------------------------------------------- LAMMPS input and log
def make_input(n, m, steps, mark="timed.mark"):
    delta = (m + DELTA_OFF) * A_LAT
    L = n * A_LAT
    amp = STRAIN_AMP * L / (2.0 * math.pi)
    return f"""# PDFRAC growth benchmark: periodic {n}^3 sc block, pd/bond model 3d, m = {m:g}
{lb.sc_block_lines(n, A_LAT, DENSITY)}pair_style      pd/bond model 3d contact none
pair_coeff      * * raw {C_MICRO:.17g} {delta:.17g} {S0:.17g}
neighbor        {SKIN_CELLS * A_LAT:.17g} bin
neigh_modify    every 1 delay 0 check yes
fix             1 all nve
thermo          0

# 1) build the families on the undeformed lattice; the stable time step
run             0
timestep        $({DT_FACTOR}*f_PD_FAMILY[3])

# 2) small smooth periodic displacement (max strain ~ {STRAIN_AMP:g} x 2), so forces are non-zero
{lb.displacement_lines(amp)}displace_atoms  all move v_ux v_uy v_uz units box
thermo_style    custom step pe ke f_PD_FAMILY[1] f_PD_FAMILY[2] f_PD_FAMILY[3]
thermo_modify   format float %.17g

# 3) the timed NVE run (thermo 0: energies on its first and last step only); the mark file
#    tells the benchmark's memory sampler that the family build is over
print           "timed run starts" file {mark}
run             {steps}
"""


def parse_log(text):
    """The timed run (the last run segment, lmpbench.parse_log) of a growth log."""
    seg = lb.last_segment(text)
    res = {k: seg[k] for k in ("loop", "procs", "steps", "atoms")}
    pair = seg["breakdown"].get("Pair")
    res["pair_frac"] = pair[3] / 100.0 if pair else float("nan")
    res["mem_avg_mb"], res["mem_max_mb"] = seg["mem"][1], seg["mem"][2]
    res["neigh_builds"] = seg["neigh_builds"] if seg["neigh_builds"] is not None else -1
    rows = seg["thermo"]
    if not rows:
        raise RuntimeError("no thermo output of the timed run in the log")
    res["thermo"] = rows
    last = rows[-1]
    if "f_PD_FAMILY[1]" not in last:
        raise RuntimeError("no f_PD_FAMILY[1] column in the thermo output of the timed run")
    res["bonds"] = int(last["f_PD_FAMILY[1]"])
    res["broken"] = int(last["f_PD_FAMILY[2]"])
    res["dt_stable"] = last["f_PD_FAMILY[3]"]
    return res


# ---------------------------------------------------------------- running
def run_one(args, nodes_req, n, m, steps, rundir):
    """One LAMMPS process; returns a CSV row (status ok / failed). If the executable cannot
    start because the lead is relinking it (missing or truncated shared library), wait and
    try again, up to 2 minutes."""
    for attempt in range(lb.RETRIES + 1):
        row = run_attempt(args, nodes_req, n, m, steps, rundir)
        out = row.get("_output", "")
        if not (row["status"] == "failed" and lb.RELINK in out):
            break
        print("\n    the LAMMPS executable cannot start (being relinked?); retrying in 5 s ...",
              end=" ", flush=True)
        time.sleep(5)
    row.pop("_output", None)
    return row


def run_attempt(args, nodes_req, n, m, steps, rundir):
    nodes = n ** 3
    tag = f"N{nodes}-m{m:g}-s{steps}-np{args.np}"
    prefix = os.path.join(rundir, tag)
    mark = prefix + ".mark"
    if os.path.exists(mark):
        os.remove(mark)
    with open(prefix + ".in", "w") as fh:
        fh.write(make_input(n, m, steps, os.path.basename(mark)))
    log = prefix + ".log"
    if os.path.exists(log):
        os.remove(log)
    lmp = lb.find_lmp()
    cmd = [lmp, "-nocite", "-in", prefix + ".in", "-log", log, "-screen", "none"]
    if args.np > 1:
        cmd = args.mpirun.split() + ["-np", str(args.np)] + cmd
    # Peak RSS: /usr/bin/time -v reports its child's ru_maxrss (with mpirun: the largest of
    # mpirun and its ranks). Without it, os.wait4 on our own child; that value cannot be below
    # this Python process's RSS at the fork (Linux keeps the pre-exec high-water mark).
    timefile = prefix + ".time"
    if os.path.exists(timefile):
        os.remove(timefile)
    use_time = os.access(TIME_BIN, os.X_OK)
    if use_time:
        cmd = [TIME_BIN, "-v", "-o", timefile] + cmd
    env = lb.lmp_env()
    bonds_exp = nodes * partners_per_node(m) // 2
    row = dict(nodes=nodes, m=f"{m:g}", steps=steps, np=args.np, n_edge=n,
               requested_nodes=nodes_req, delta=f"{(m + DELTA_OFF) * A_LAT:.10g}",
               bonds_expected=bonds_exp, est_mem_mb=f"{estimate_memory(nodes, m, args.np, args.guard_bytes_per_bond) / 2**20:.1f}",
               load1=f"{os.getloadavg()[0]:.2f}",
               date=datetime.datetime.now().strftime("%Y-%m-%d %H:%M:%S"), lmp=lmp, log=log,
               error="")
    t0 = time.time()
    with open(prefix + ".out", "w") as out:
        try:
            p = subprocess.Popen(cmd, env=env, cwd=rundir, stdout=out, stderr=subprocess.STDOUT)
        except OSError as e:
            row.update(status="failed", error=f"cannot start {cmd[0]}: {e}")
            return row
        # memory watchdog: the summed RSS of the process tree is polled; above --mem-limit
        # the tree (only the processes this run started) is killed, pid by pid
        # (sampled every 0.1 s); the samples taken once the mark file exists give the RSS of
        # the timed run, after the family build's temporary memory is gone
        killed = None
        run_rss = None
        while True:
            pid, status, ru = os.wait4(p.pid, os.WNOHANG)
            if pid == p.pid:
                break
            time.sleep(0.1)
            in_run = os.path.exists(mark)
            tree = process_tree(p.pid)
            rss, rss_lmp = tree_rss(tree, os.path.basename(lmp))
            if in_run and rss_lmp > 0:
                run_rss = max(run_rss or 0, rss_lmp)
            if rss > args.mem_limit * 2**30 and killed is None:
                killed = rss
                for q in reversed(tree):
                    try:
                        os.kill(q, 9)
                    except OSError:
                        pass
        p.returncode = os.waitstatus_to_exitcode(status)
    wall = time.time() - t0
    rss_kb, row["rss_method"] = ru.ru_maxrss, "wait4 (floor: python's RSS)"
    if use_time:
        tt = open(timefile, errors="replace").read() if os.path.exists(timefile) else ""
        mm = re.search(r"Maximum resident set size \(kbytes\): (\d+)", tt)
        if mm:
            rss_kb, row["rss_method"] = int(mm.group(1)), "/usr/bin/time -v"
    row["wall_s"] = f"{wall:.3f}"
    row["peak_rss_mb"] = f"{rss_kb / 1024.0:.1f}"
    row["run_rss_mb"] = f"{run_rss / 2**20:.1f}" if run_rss else ""
    text = open(log, errors="replace").read() if os.path.exists(log) else ""
    outtext = open(prefix + ".out", errors="replace").read()
    row["_output"] = outtext[-2000:]
    if not text:
        row["log"] = prefix + ".out"      # no LAMMPS log: point to the captured output
    if killed is not None:
        row.update(status="failed",
                   error=f"killed by the memory watchdog: RSS of the run's processes "
                         f"{killed / 2**30:.3g} GB > --mem-limit {args.mem_limit:g} GB (guard "
                         f"estimate {float(row['est_mem_mb']) / 1024:.3g} GB: raise "
                         f"--guard-bytes-per-bond)")
        return row
    if p.returncode != 0 or re.search(r"^ERROR", text + "\n" + outtext, re.M):
        err = lb.error_lines(text + "\n" + outtext)
        row.update(status="failed",
                   error=(err[0] if err else f"exit status {p.returncode}, no ERROR line; "
                          f"last output: {outtext.strip()[-200:]!r}"))
        return row
    try:
        r = parse_log(text)
    except (RuntimeError, ValueError, KeyError) as e:
        row.update(status="failed", error=f"log not understood: {e}")
        return row
    per = r["loop"] / max(r["steps"], 1)
    bonds = r["bonds"]
    mem_total = r["mem_avg_mb"] * args.np            # LAMMPS's estimate summed over ranks
    rss_total = rss_kb / 1024.0 * args.np      # approximate: largest process x ranks
    row.update(status="ok", bonds=bonds, bonds_per_node=f"{2.0 * bonds / nodes:.2f}",
               broken=r["broken"], loop_s=f"{r['loop']:.6g}", ms_per_step=f"{1e3 * per:.6g}",
               ns_per_bond=f"{1e9 * per / bonds:.5g}" if bonds else "nan",
               mem_max_mb=f"{r['mem_max_mb']:.6g}", mem_avg_mb=f"{r['mem_avg_mb']:.6g}",
               bytes_per_bond=f"{mem_total * 2**20 / bonds:.4g}" if bonds else "nan",
               rss_bytes_per_bond=f"{rss_total * 2**20 / bonds:.4g}" if bonds else "nan",
               run_rss_bytes_per_bond=(f"{run_rss / bonds:.4g}" if bonds and run_rss else ""),
               setup_s=f"{wall - r['loop']:.3f}", pair_frac=f"{r['pair_frac']:.4f}",
               neigh_builds=r["neigh_builds"], dt=f"{r['dt_stable'] * DT_FACTOR:.6g}")
    # ---- checks (a failed check makes the row 'bad')
    bad = []
    if r["steps"] != steps or r["atoms"] != nodes or r["procs"] != args.np:
        bad.append(f"loop reports {r['steps']} steps, {r['atoms']} atoms, {r['procs']} procs; "
                   f"expected {steps}, {nodes}, {args.np}")
    if bonds != bonds_exp:
        bad.append(f"{bonds} bonds, expected {bonds_exp} (hhb: {partners_per_node(m)} "
                   f"partners per node / 2)")
    if r["broken"] != 0:
        bad.append(f"{r['broken']} bonds broke (s0 = {S0} should keep them all)")
    if not all(math.isfinite(v) for row_ in r["thermo"] for v in row_.values()):
        bad.append("non-finite thermo output")
    if not r["thermo"][0].get("PotEng", 0.0) > 0.0:
        bad.append("potential energy after the displacement is not positive: forces zero?")
    if bad:
        row.update(status="bad", error="; ".join(bad))
    return row


# ---------------------------------------------------------------- CSV
def read_csv(path):
    if not os.path.exists(path):
        return []
    with open(path, newline="") as fh:
        return list(csv.DictReader(fh))


def write_csv(path, rows):
    tmp = path + ".tmp"
    with open(tmp, "w", newline="") as fh:
        w = csv.DictWriter(fh, fieldnames=FIELDS, extrasaction="ignore")
        w.writeheader()
        for r in rows:
            w.writerow({k: r.get(k, "") for k in FIELDS})
    os.replace(tmp, path)


def key_of(r):
    return (int(r["nodes"]), f"{float(r['m']):g}", int(r["steps"]), int(r["np"]))


# ---------------------------------------------------------------- analysis
def fit_linear_rel(x, y):
    """y = a + b x, least squares on the relative residuals (weights 1/y): data spanning
    decades are fitted evenly. Returns a, b and the relative residuals."""
    x = np.asarray(x, float)
    y = np.asarray(y, float)
    A = np.vstack([np.ones_like(x), x]).T / y[:, None]
    coef, *_ = np.linalg.lstsq(A, np.ones_like(y), rcond=None)
    return coef[0], coef[1], (coef[0] + coef[1] * x - y) / y


def fit_linear_abs(x, y):
    """y = a + b x, ordinary least squares: the largest runs dominate (asymptotic slope)."""
    x = np.asarray(x, float)
    y = np.asarray(y, float)
    b, a = np.polyfit(x, y, 1)
    return a, b, (a + b * x - y) / y


def fit_power(x, y):
    """Exponent p of y ~ x^p (log-log least squares); p = 1 for linear growth."""
    return float(np.polyfit(np.log(np.asarray(x, float)), np.log(np.asarray(y, float)), 1)[0])


def spread(v):
    v = np.asarray(v, float)
    med = float(np.median(v))
    return med, float(v.min()), float(v.max()), float(v.std() / v.mean()) if len(v) > 1 else 0.0


def make_plot(rows, path, np_ranks, fit_t, fit_m):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, (ax1, ax2) = plt.subplots(1, 2, figsize=(13, 5.2))
    ms = sorted({float(r["m"]) for r in rows})
    colors = plt.rcParams["axes.prop_cycle"].by_key()["color"]
    for i, m in enumerate(ms):
        rr = sorted((r for r in rows if float(r["m"]) == m), key=lambda r: int(r["bonds"]))
        b = np.array([int(r["bonds"]) for r in rr], float)
        c = colors[i % len(colors)]
        ax1.loglog(b, [float(r["ms_per_step"]) for r in rr], "o-", color=c, label=f"m = {m:g}")
        ax2.loglog(b, [float(r["mem_avg_mb"]) * np_ranks for r in rr], "o-", color=c,
                   label=f"m = {m:g} LAMMPS estimate")
        ax2.loglog(b, [float(r["peak_rss_mb"]) * np_ranks for r in rr], "s--", color=c,
                   mfc="none", label=f"m = {m:g} peak RSS")
        rb_ = [(x, float(r["run_rss_mb"])) for x, r in zip(b, rr) if r.get("run_rss_mb")]
        if rb_:
            ax2.loglog([v[0] for v in rb_], [v[1] for v in rb_], "^:", color=c, mfc="none",
                       label=f"m = {m:g} RSS during the timed run")
        ax2.loglog(b, [float(r["est_mem_mb"]) for r in rr], "x", color="0.5", ms=5,
                   label="guard estimate" if i == 0 else None)
    ball = np.array([int(r["bonds"]) for r in rows], float)
    xs = np.geomspace(ball.min(), ball.max(), 100)
    if fit_t is not None:
        t0, k = fit_t
        ys = 1e3 * (t0 + k * xs)
        ax1.loglog(xs[ys > 0], ys[ys > 0], "k:", lw=1.5,
                   label=f"fit t = t0 + k bonds\nk = {1e9 * k:.3g} ns/bond, t0 = {1e3 * t0:.3g} ms")
    if fit_m is not None:
        m0, bb = fit_m
        ys = (m0 + bb * xs) / 2**20
        ax2.loglog(xs[ys > 0], ys[ys > 0], "k:", lw=1.5,
                   label=f"fit LAMMPS = M0 + b bonds\nb = {bb:.3g} B/bond, M0 = {m0 / 2**20:.3g} MB")
    ax1.set_xlabel("bonds (each counted once)")
    ax1.set_ylabel("loop time per step (ms)")
    ax1.set_title(f"pd/bond model 3d, periodic sc block, {np_ranks} MPI rank(s)")
    ax2.set_xlabel("bonds (each counted once)")
    ax2.set_ylabel("memory, all ranks (MB)")
    ax2.set_title("LAMMPS 'Per MPI rank memory allocation' x ranks; RSS")
    for ax in (ax1, ax2):
        ax.grid(True, which="both", alpha=0.3)
        ax.legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)


def parse_list(s, conv):
    try:
        return [conv(v) for v in s.replace(" ", "").split(",") if v]
    except ValueError:
        sys.exit(f"ERROR: cannot parse list '{s}'")


# ---------------------------------------------------------------- main
def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--sizes", help=f"node counts N, comma-separated; edge n = round(N^(1/3)) "
                    f"(default {DEFAULT_SIZES}; --quick: {QUICK_SIZES})")
    ap.add_argument("--m", help=f"horizon ratios m = delta/a (default {DEFAULT_M}; "
                    f"--quick: {QUICK_M})")
    ap.add_argument("--steps", default="auto",
                    help="steps of the timed run: an integer, or 'auto' (default) = "
                         "round(UPDATES / bonds) clamped to [5, 200]")
    ap.add_argument("--updates", type=float,
                    help="bond updates per timed run for --steps auto (default 2e8, "
                         "~1 s of loop time; --quick: 2e7)")
    ap.add_argument("--np", type=int, default=1, help="MPI ranks (default 1 = no mpirun)")
    ap.add_argument("--mpirun", default=os.environ.get("MPIRUN", "mpirun"),
                    help="MPI launcher command for --np > 1 (default 'mpirun', env MPIRUN)")
    ap.add_argument("--mem-limit", type=float, default=16.0,
                    help="skip runs whose estimated memory (all ranks) exceeds this, GB "
                         "(default 16)")
    ap.add_argument("--guard-bytes-per-bond", type=float, default=GUARD_BYTES_PER_BOND,
                    help="per-bond term of the memory guard's estimate, bytes (default "
                         f"{GUARD_BYTES_PER_BOND:g}); a run whose processes exceed --mem-limit "
                         "anyway is killed by a watchdog and recorded as failed")
    ap.add_argument("--quick", action="store_true",
                    help="tiny grid for a smoke test (< 1 minute)")
    ap.add_argument("--csv", help="results CSV (default bench/out/growth/growth.csv; "
                    "--quick: growth-quick.csv)")
    ap.add_argument("--png", help="plot (default: the CSV's name with .png)")
    ap.add_argument("--force", action="store_true",
                    help="re-run grid points that already have an ok row in the CSV")
    ap.add_argument("--report-all", action="store_true",
                    help="table, fits and plot over all ok rows of the CSV with this --np, "
                         "not only the current grid")
    ap.add_argument("--dry-run", action="store_true",
                    help="print the grid, steps and memory estimates; run nothing")
    args = ap.parse_args()

    sizes = parse_list(args.sizes or (QUICK_SIZES if args.quick else DEFAULT_SIZES),
                       lambda v: int(round(float(v))))
    mlist = parse_list(args.m or (QUICK_M if args.quick else DEFAULT_M), float)
    updates = args.updates or (2e7 if args.quick else 2e8)
    if args.steps != "auto":
        try:
            fixed_steps = int(args.steps)
        except ValueError:
            sys.exit("ERROR: --steps must be an integer or 'auto'")
        if fixed_steps < 1:
            sys.exit("ERROR: --steps must be >= 1")
    else:
        fixed_steps = None
    if args.np < 1 or any(s < 1 for s in sizes) or any(m <= 0 for m in mlist):
        sys.exit("ERROR: need --np >= 1, sizes >= 1, m > 0")
    csv_path = os.path.abspath(args.csv or os.path.join(
        DEFAULT_OUT, "growth-quick.csv" if args.quick else "growth.csv"))
    png_path = os.path.abspath(args.png or os.path.splitext(csv_path)[0] + ".png")
    outdir = os.path.dirname(csv_path)
    rundir = os.path.join(outdir, "runs-" + os.path.splitext(os.path.basename(csv_path))[0])
    os.makedirs(rundir, exist_ok=True)
    limit = args.mem_limit * 2**30

    # ---- the grid: (requested N, n, m, steps, estimate)
    grid = []
    for m in mlist:
        for N in sizes:
            n = max(1, int(round(N ** (1.0 / 3.0))))
            nodes = n ** 3
            bonds = nodes * partners_per_node(m) // 2
            steps = fixed_steps or auto_steps(bonds, updates)
            grid.append(dict(N=N, n=n, m=m, nodes=nodes, bonds=bonds, steps=steps,
                             est=estimate_memory(nodes, m, args.np,
                                                 args.guard_bytes_per_bond)))
    grid.sort(key=lambda g: (g["bonds"], g["m"]))     # small runs first
    load0 = os.getloadavg()
    mem_avail = None
    try:
        with open("/proc/meminfo") as fh:
            mi = dict(l.split(":", 1) for l in fh)
        mem_avail = int(mi["MemAvailable"].split()[0]) * 1024
    except (OSError, KeyError, ValueError):
        pass
    print("PDFRAC growth benchmark " + datetime.datetime.now().strftime("%Y-%m-%d %H:%M:%S"))
    print(f"machine: {os.cpu_count()} cores, '{lb.cpu_model()}', load average "
          f"{load0[0]:.2f} {load0[1]:.2f} {load0[2]:.2f}"
          + (f", MemAvailable {mem_avail / 2**30:.1f} GB" if mem_avail else ""))
    print(f"problem: periodic n^3 sc block, a = {A_LAT} m, pair_style pd/bond model 3d "
          f"(volume hhb, contact none), raw c = {C_MICRO:g}, delta = (m + {DELTA_OFF}) a, "
          f"s0 = {S0}, skin = {SKIN_CELLS} a, dt = {DT_FACTOR} x stable bound, "
          f"{args.np} MPI rank(s), OMP_NUM_THREADS=1")
    print(f"grid: N = {', '.join(str(s) for s in sizes)} x m = "
          f"{', '.join(f'{m:g}' for m in mlist)}; steps "
          + (f"{fixed_steps}" if fixed_steps else f"auto = {updates:.3g} / bonds in [5, 200]")
          + f"; memory limit {args.mem_limit:g} GB")
    if mem_avail and limit > mem_avail:
        print(f"WARNING: --mem-limit {args.mem_limit:g} GB exceeds MemAvailable "
              f"{mem_avail / 2**30:.1f} GB")
    print(f"lmp: {lb.default_lmp()}" + (f"; mpirun: {args.mpirun} -np {args.np}"
                                                         if args.np > 1 else ""))
    print(f"csv: {csv_path}\n")

    if args.dry_run:
        print(f"{'nodes':>8} {'n':>4} {'m':>4} {'bonds':>11} {'steps':>5} {'est GB':>7}  note")
        for g in grid:
            note = ("skip: memory" if g["est"] > limit else
                    "skip: box too small" if g["n"] < min_edge(g["m"]) else "")
            print(f"{g['nodes']:8d} {g['n']:4d} {g['m']:4g} {g['bonds']:11d} {g['steps']:5d} "
                  f"{g['est'] / 2**30:7.2f}  {note}")
        return 0

    rows = read_csv(csv_path)
    index = {key_of(r): i for i, r in enumerate(rows)}
    current = []          # keys of this grid
    failed = []
    for g in grid:
        key = (g["nodes"], f"{g['m']:g}", g["steps"], args.np)
        current.append(key)
        label = f"N = {g['nodes']:>8d} (n = {g['n']:3d}), m = {g['m']:g}, {g['steps']:3d} steps"
        old = rows[index[key]] if key in index else None
        if old is not None and old["status"] == "ok" and not args.force:
            print(f"{label}: ok in the CSV, not re-run (--force to re-run)")
            continue
        base = dict(nodes=g["nodes"], m=f"{g['m']:g}", steps=g["steps"], np=args.np,
                    n_edge=g["n"], requested_nodes=g["N"], bonds_expected=g["bonds"],
                    delta=f"{(g['m'] + DELTA_OFF) * A_LAT:.10g}",
                    est_mem_mb=f"{g['est'] / 2**20:.1f}",
                    date=datetime.datetime.now().strftime("%Y-%m-%d %H:%M:%S"))
        if g["est"] > limit:
            row = dict(base, status="skipped",
                       error=f"estimated {g['est'] / 2**30:.3g} GB > --mem-limit "
                             f"{args.mem_limit:g} GB")
            print(f"{label}: SKIPPED, {row['error']}")
        elif g["n"] < min_edge(g["m"]):
            row = dict(base, status="skipped",
                       error=f"box edge {g['n']} cells < {min_edge(g['m'])} (= 2 x ghost "
                             f"cutoff + 1): bonds would wrap onto periodic images")
            print(f"{label}: SKIPPED, {row['error']}")
        else:
            print(f"{label}: running (~{g['bonds']} bonds, estimate "
                  f"{g['est'] / 2**20:.0f} MB) ...", end=" ", flush=True)
            row = run_one(args, g["N"], g["n"], g["m"], g["steps"], rundir)
            if row["status"] == "ok":
                print(f"{float(row['ms_per_step']):.4g} ms/step, "
                      f"{float(row['ns_per_bond']):.3g} ns/bond, loop {float(row['loop_s']):.2f} s, "
                      f"set-up {float(row['setup_s']):.2f} s, LAMMPS {row['mem_max_mb']} MB, "
                      f"peak RSS {row['peak_rss_mb']} MB, RSS in the timed run "
                      f"{row['run_rss_mb'] or '-'} MB", flush=True)
            else:
                print(f"{row['status'].upper()}: {row['error']}\n    log: {row['log']}",
                      flush=True)
                failed.append(row)
        if key in index:
            rows[index[key]] = row
        else:
            index[key] = len(rows)
            rows.append(row)
        write_csv(csv_path, rows)

    # ---------------------------------------------------------------- report
    if args.report_all:
        rep = [r for r in rows if int(r["np"]) == args.np]
    else:
        cur = set(current)
        rep = [r for r in rows if key_of(r) in cur]
    rep.sort(key=lambda r: (float(r["m"]), int(r["nodes"])))
    ok = [r for r in rep if r["status"] == "ok"]
    print()
    hdr = (f"{'nodes':>8} {'m':>3} {'bonds':>11} {'b/node':>6} {'steps':>5} {'ms/step':>9} "
           f"{'ns/bond':>8} {'LMP MB':>8} {'B/bond':>7} {'pkRSS MB':>8} {'pkRSS B/b':>9} {'runRSS':>8} "
           f"{'est MB':>8} {'setup s':>7} {'load':>5}  flag")
    print(hdr)
    print("-" * len(hdr))
    med_ns = float(np.median([float(r["ns_per_bond"]) for r in ok])) if ok else float("nan")
    flagged = []
    for r in rep:
        if r["status"] != "ok":
            what = r["status"].upper()
            print(f"{int(r['nodes']):8d} {float(r['m']):3g} {'-':>11} {'':>6} {int(r['steps']):5d} "
                  f"{what}: {r['error']}" + (f" (log {r['log']})" if r.get("log") else ""))
            continue
        ns = float(r["ns_per_bond"])
        flag = ""
        if abs(ns - med_ns) > 0.3 * med_ns:
            flag = f"NONLINEAR ({100 * (ns / med_ns - 1):+.0f} % vs median)"
            flagged.append(r)
        print(f"{int(r['nodes']):8d} {float(r['m']):3g} {int(r['bonds']):11d} "
              f"{float(r['bonds_per_node']):6.1f} {int(r['steps']):5d} "
              f"{float(r['ms_per_step']):9.4g} {ns:8.3g} {float(r['mem_max_mb']):8.5g} "
              f"{float(r['bytes_per_bond']):7.3g} {float(r['peak_rss_mb']):8.5g} "
              f"{float(r['rss_bytes_per_bond']):9.3g} "
              f"{float(r['run_rss_mb']) if r.get('run_rss_mb') else float('nan'):8.5g} "
              f"{float(r['est_mem_mb']):8.5g} "
              f"{float(r['setup_s']):7.2f} {float(r['load1']):5.2f}  {flag}")
    print("(ms/step = loop time / steps; ns/bond = ms/step / bonds; LMP MB = 'Per MPI rank memory"
          " allocation' max of the timed run; B/bond = its avg x ranks / bonds; pkRSS = peak"
          " resident set of the largest process; runRSS = largest RSS of the LAMMPS processes (summed over ranks;"
          " not time/mpirun/orted) sampled every 0.1 s during the timed run, MB, nan if no sample; est = the guard's estimate, all ranks;"
          " setup = wall - loop time)")

    fit_t = fit_m = None
    if ok:
        print()
        ns = [float(r["ns_per_bond"]) for r in ok]
        med, lo, hi, rel = spread(ns)
        print(f"ns per bond update: median {med:.4g}, min {lo:.4g}, max {hi:.4g}, "
              f"std/mean {100 * rel:.1f} % over {len(ok)} runs")
        bpb = [float(r["bytes_per_bond"]) for r in ok]
        med, lo, hi, rel = spread(bpb)
        print(f"LAMMPS estimate bytes per bond (total / bonds): median {med:.4g}, min {lo:.4g}, "
              f"max {hi:.4g}, std/mean {100 * rel:.1f} %")
        rbb = [float(r["rss_bytes_per_bond"]) for r in ok]
        med, lo, hi, rel = spread(rbb)
        print(f"peak RSS bytes per bond (total / bonds):        median {med:.4g}, min {lo:.4g}, "
              f"max {hi:.4g}, std/mean {100 * rel:.1f} %")
        okr = [r for r in ok if r.get("run_rss_mb")]
        if okr:
            med, lo, hi, rel = spread([float(r["run_rss_bytes_per_bond"]) for r in okr])
            print(f"RSS during the timed run, bytes per bond:       median {med:.4g}, "
                  f"min {lo:.4g}, max {hi:.4g}, std/mean {100 * rel:.1f} % ({len(okr)} runs "
                  f"sampled)")
        b = np.array([int(r["bonds"]) for r in ok], float)
        nodes = np.array([int(r["nodes"]) for r in ok], float)
        t = np.array([float(r["ms_per_step"]) * 1e-3 for r in ok])
        mem = np.array([float(r["mem_avg_mb"]) * args.np * 2**20 for r in ok])
        rss = np.array([float(r["peak_rss_mb"]) * args.np * 2**20 for r in ok])
        if len(set(b)) >= 2:
            t0, k, res = fit_linear_rel(b, t)
            fit_t = (t0, k)
            print(f"fit t_step = t0 + k * bonds (relative least squares, {len(ok)} runs): "
                  f"k = {1e9 * k:.4g} ns/bond, t0 = {1e3 * t0:.4g} ms; residuals "
                  f"{100 * np.min(res):+.1f} .. {100 * np.max(res):+.1f} %; log-log slope "
                  f"{fit_power(b, t):.3f} (1 = linear)")
            for m in sorted({float(r["m"]) for r in ok}):
                sel = np.array([float(r["m"]) == m for r in ok])
                if len(set(b[sel])) >= 2:
                    t0m, km, _ = fit_linear_rel(b[sel], t[sel])
                    print(f"    m = {m:g}: k = {1e9 * km:.4g} ns/bond, t0 = {1e3 * t0m:.4g} ms, "
                          f"log-log slope {fit_power(b[sel], t[sel]):.3f}")
            m0, bb, res = fit_linear_abs(b, mem)
            fit_m = (m0, bb)
            print(f"fit LAMMPS memory = M0 + b * bonds (ordinary least squares): b = {bb:.4g} bytes/bond, "
                  f"M0 = {m0 / 2**20:.4g} MB; residuals {100 * np.min(res):+.1f} .. "
                  f"{100 * np.max(res):+.1f} %")
            r0, rb, res = fit_linear_abs(b, rss)
            print(f"fit peak RSS      = R0 + b * bonds (ordinary least squares): b = {rb:.4g} bytes/bond, "
                  f"R0 = {r0 / 2**20:.4g} MB; residuals {100 * np.min(res):+.1f} .. "
                  f"{100 * np.max(res):+.1f} %")
            br = np.array([int(r["bonds"]) for r in okr], float)
            if len(set(br)) >= 2:
                rr0, rrb, res = fit_linear_abs(br, [float(r["run_rss_mb"]) * 2**20 for r in okr])
                print(f"fit RSS during run = R0 + b * bonds (ordinary least squares): b = "
                      f"{rrb:.4g} bytes/bond, R0 = {rr0 / 2**20:.4g} MB; residuals "
                      f"{100 * np.min(res):+.1f} .. {100 * np.max(res):+.1f} %")
            # per node and per bond separately: needs runs with different bonds per node
            if len({float(r["m"]) for r in ok}) >= 2 and len(ok) >= 3:
                A = np.vstack([np.ones_like(b), nodes, b]).T
                for name, y in (("LAMMPS memory", mem), ("peak RSS", rss)):
                    c, *_ = np.linalg.lstsq(A, y, rcond=None)
                    print(f"fit {name:<13s} = C + p * nodes + q * bonds: q = {c[2]:.4g} "
                          f"bytes/bond, p = {c[1]:.4g} bytes/node, C = {c[0] / 2**20:.4g} MB")
        est = np.array([float(r["est_mem_mb"]) * 2**20 for r in ok])
        print(f"memory guard estimate / peak RSS: {np.min(est / rss):.2f} .. "
              f"{np.max(est / rss):.2f} (>= 1: the guard is conservative)")
        # the guard's estimate grows by its per-bond term plus the build's neighbour list
        eb = fit_linear_abs(b, est)[1] if len(set(b)) >= 2 else 0.0
        if len(set(b)) >= 2 and rb > eb:
            need = args.guard_bytes_per_bond + 1.25 * (rb - eb)
            print(f"WARNING: the peak RSS grows by {rb:.3g} bytes/bond, more than the guard's "
                  f"estimate ({eb:.3g} bytes/bond with its neighbour list): large runs may be "
                  f"under-estimated (the watchdog still kills a run above --mem-limit); "
                  f"consider --guard-bytes-per-bond {math.ceil(need)}")
        if flagged:
            print(f"NONLINEAR: {len(flagged)} run(s) with ns/bond more than 30 % from the median "
                  f"{med_ns:.4g}: " + ", ".join(f"N = {r['nodes']} m = {r['m']}" for r in flagged))
        else:
            print(f"no run's ns/bond deviates by more than 30 % from the median {med_ns:.4g}")
        loads = [float(r["load1"]) for r in ok]
        if max(loads) >= 0.5:
            print(f"WARNING: load average up to {max(loads):.2f} before some runs (2 shared "
                  f"cores): timings are provisional")
        try:
            make_plot(ok, png_path, args.np, fit_t, fit_m)
            print(f"plot: {png_path}")
        except Exception as e:       # a missing matplotlib must not hide the measurements
            print(f"ERROR: plot failed: {e}")
            failed.append({"error": f"plot: {e}"})
    print(f"csv: {csv_path} ({len(rows)} rows); inputs and logs: {rundir}")
    bad_rows = [r for r in rep if r["status"] in ("failed", "bad")]
    if bad_rows or failed:
        print(f"FAILED: {len(bad_rows)} run(s) failed or failed a check")
        for r in bad_rows:
            print(f"  - N = {r['nodes']}, m = {r['m']}, {r['steps']} steps: {r['status']}: "
                  f"{r['error']} (log {r.get('log', '')})")
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
