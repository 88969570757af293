#!/usr/bin/python3
"""pdtrade: accuracy-versus-cost sweeps of a PDFRAC scene over the horizon delta and the grid
ratio m = delta/dx (delta-, m- and delta-m-convergence in the sense of Bobaru et al.).

  pdtrade.py SCENE.in --mode delta|m|deltam|grid --delta LIST --m LIST [--var NAME=VALUE ...]
             [--profile FILE] [--param NAME=EXPR ...] [--np N | --jobs J] [--out DIR]
             [--sweep NAME=LIST ...] [--reference METRIC=VALUE ...]
             [--metric NAME --tolerance TOL] [--force] [--timeout S]

Each run is one LAMMPS process (or one mpirun -np N) in its own folder OUT/runs/<run>/, with
-var delta D -var m M, the --var values and one value of each --sweep variable. Per run it records nodes, bonds, steps, wall and
loop time, peak memory and the scene's accuracy metrics (read from the thermo output through
a profile, see profiles/ and README.md), and writes OUT/sweep.csv (one row per run),
OUT/history-<run>.csv (time histories), OUT/path-<run>.csv (crack path) and PNG plots.
A run whose row in sweep.csv is 'ok' with the same scene, delta, m and variables is not
run again (resume) unless --force. Failed runs are reported with their ERROR line and log,
and make the exit status non-zero (1), after all runs. See README.md.
"""

import argparse
import concurrent.futures as cf
import csv
import datetime
import json
import math
import os
import re
import signal
import subprocess
import sys
import threading
import time

STDBUF = next((p for p in ("/usr/bin/stdbuf", "/bin/stdbuf") if os.access(p, os.X_OK)), None)
HERE = os.path.dirname(os.path.abspath(__file__))
REPO = os.path.dirname(os.path.dirname(HERE))
sys.path.insert(0, os.path.join(REPO, "bench"))
import lmpbench  # noqa: E402  (finding lmp, relink retries, log parsing)

import numpy as np  # noqa: E402

# ---------------------------------------------------------------- CSV layout
BASE_COLS = ["run", "status", "delta", "m", "dx", "vars", "np", "nodes", "bonds", "steps",
             "t_end_s", "wall_s", "loop_s", "peak_rss_mb", "lmp_mem_mb"]
BRANCH = ["branch_time", "branch_x", "branch_angle"]   # nan when the crack has not branched
METRICS = ["tip_speed_max", "tip_speed_mean", "t_init", "branch_time", "branch_x",
           "branch_angle", "crack_length", "tip_x_final", "spread_final"]
UNITS = dict(tip_speed_max="m/s", tip_speed_mean="m/s", t_init="s", branch_time="s",
             branch_x="m", branch_angle="deg", crack_length="m", tip_x_final="m",
             spread_final="m", path_rms="m", nodes="", bonds="", wall_s="s",
             peak_rss_mb="MB")
TAIL_COLS = ["path_rms", "variant", "log", "error", "finished"]
NUMERIC = ["delta", "m", "dx", "np", "nodes", "bonds", "steps", "t_end_s", "wall_s", "loop_s",
           "peak_rss_mb", "lmp_mem_mb"] + METRICS + ["path_rms"]


def all_cols():
    return BASE_COLS + METRICS + ["err_" + k for k in METRICS] + TAIL_COLS


SCALARS = False   # the scene prints its metrics ("PDTRADE name value" lines), no crack tips


def use_profile_metrics(profile):
    """a profile with "scalars" ({name: unit}) replaces the crack metrics by the values the
    scene prints as "PDTRADE name value" lines"""
    global METRICS, NUMERIC, SCALARS
    sc = profile.get("scalars")
    if not sc:
        return
    SCALARS = True
    METRICS = list(sc)
    UNITS.update(sc)
    NUMERIC = [k for k in NUMERIC if k not in
               ("tip_speed_max", "tip_speed_mean", "t_init", "branch_time", "branch_x",
                "branch_angle", "crack_length", "tip_x_final", "spread_final")] + METRICS


# ---------------------------------------------------------------- small helpers
def fnum(v):
    """float or nan"""
    try:
        return float(v)
    except (TypeError, ValueError):
        return math.nan


def fmt(v):
    if v is None:
        return ""
    if isinstance(v, float):
        return "nan" if math.isnan(v) else f"{v:.6g}"
    return str(v)


def parse_list(s):
    return [float(w) for w in re.split(r"[,\s]+", s.strip()) if w]


def run_name(delta, m, sweep=()):
    """d<delta>-m<m>, then -<NAME><value> for each --sweep variable"""
    return f"d{delta:g}-m{m:g}" + "".join(f"-{k}{v}" for k, v in sweep)


def scene_defaults(path):
    """NAME -> first value of the 'variable NAME index VALUE ...' lines of a LAMMPS input"""
    res = {}
    for line in open(path, errors="replace"):
        w = line.split("#")[0].split()
        if len(w) >= 4 and w[0] == "variable" and w[2] == "index":
            res.setdefault(w[1], w[3])
    return res


def evaluate(expr, ns):
    """a profile expression (Python syntax; names: delta, m, dx, the scene's variables, math)"""
    if expr is None:
        return None
    if isinstance(expr, (int, float)):
        return float(expr)
    env = {k: getattr(math, k) for k in dir(math) if not k.startswith("_")}
    env.update(min=min, max=max, abs=abs)
    return float(eval(str(expr), {"__builtins__": {}}, dict(env, **ns)))


def namespace(scene, delta, m, user_vars):
    ns = {}
    for k, v in list(scene_defaults(scene).items()) + list(user_vars.items()):
        f = fnum(v)
        if not math.isnan(f):
            ns[k] = f
    ns.update(delta=delta, m=m, dx=delta / m if m else math.nan)
    return ns


# ---------------------------------------------------------------- running one case
class Runner:
    def __init__(self, args, lmp):
        self.args = args
        self.lmp = lmp
        self.procs = set()
        self.lock = threading.Lock()
        self.stopping = False

    def kill_all(self):
        self.stopping = True
        with self.lock:
            for p in list(self.procs):
                try:
                    os.killpg(p.pid, signal.SIGTERM)
                except OSError:
                    pass

    def command(self, scene, log, delta, m, user_vars):
        cmd = [self.lmp, "-in", scene, "-log", log, "-var", "delta", repr(delta),
               "-var", "m", f"{m:g}"]
        for k, v in user_vars.items():
            cmd += ["-var", k] + v.split()
        # each run has its own folder (the working directory): the examples' inputs write their
        # files (tip file, final dump) into it, not into their default out/ (a --var outdir=...
        # given above comes first and wins)
        cmd += ["-var", "outdir", "."]
        if self.args.np:
            cmd = self.args.mpirun.split() + ["-np", str(self.args.np)] + cmd
        if STDBUF:   # line-buffered screen output: LAMMPS stops on an error without flushing
            cmd = [STDBUF, "-oL", "-eL"] + cmd
        return cmd

    def launch(self, cmd, cwd, out_path, env, timeout):
        """run cmd; returns (exit code or None on timeout, wall s, peak RSS MB of the largest
        process (rusage of the child and its waited-for descendants))"""
        with open(out_path, "w") as out:
            t0 = time.time()
            try:
                p = subprocess.Popen(cmd, cwd=cwd, env=env, stdout=out, stderr=subprocess.STDOUT,
                                     start_new_session=True)
            except OSError as e:
                out.write(f"cannot start {cmd[0]}: {e}\n")
                return 127, 0.0, math.nan
            with self.lock:
                self.procs.add(p)
            timed_out = []

            def on_timeout():
                timed_out.append(True)
                try:
                    os.killpg(p.pid, signal.SIGKILL)
                except OSError:
                    pass
            timer = threading.Timer(timeout, on_timeout) if timeout else None
            if timer:
                timer.start()
            _, status, ru = os.wait4(p.pid, 0)
            p.returncode = os.waitstatus_to_exitcode(status)
            wall = time.time() - t0
            if timer:
                timer.cancel()
            with self.lock:
                self.procs.discard(p)
        return (None if timed_out else p.returncode), wall, ru.ru_maxrss / 1024.0

    def run(self, case, profile):
        """run one case; returns its row (dict)"""
        args = self.args
        delta, m, user_vars, scene = case["delta"], case["m"], case["vars"], case["scene"]
        name = case["run"]
        rdir = os.path.join(args.out, "runs", name)
        os.makedirs(rdir, exist_ok=True)
        log = os.path.join(rdir, "log.lammps")
        outp = os.path.join(rdir, "screen.txt")
        row = dict(run=name, delta=delta, m=m, dx=delta / m if m else math.nan,
                   vars=vars_str(user_vars), np=args.np or 1, log=os.path.relpath(log, args.out))
        cmd = self.command(scene, log, delta, m, user_vars)
        with open(os.path.join(rdir, "command.txt"), "w") as fh:
            fh.write(" ".join(cmd) + "\n")
        env = lmpbench.lmp_env(1)
        for attempt in range(lmpbench.RETRIES + 1):
            if self.stopping:
                raise KeyboardInterrupt
            if os.path.exists(log):
                os.remove(log)
            if not os.path.isfile(self.lmp):
                rc, wall, rss = 127, 0.0, math.nan
                open(outp, "w").write(f"{self.lmp} not found\n")
            else:
                rc, wall, rss = self.launch(cmd, rdir, outp, env, args.timeout)
            screen = open(outp, errors="replace").read()
            relink = rc not in (0, None) and (lmpbench.RELINK in screen
                                              or not os.path.isfile(self.lmp) or rc == 127)
            if not relink or attempt == lmpbench.RETRIES or self.stopping:
                break
            print(f"  {name}: the LAMMPS executable cannot start (being relinked?); retry in 5 s",
                  flush=True)
            time.sleep(5)
        if self.stopping:
            raise KeyboardInterrupt
        row.update(wall_s=wall, peak_rss_mb=rss, finished=datetime.datetime.now()
                   .strftime("%Y-%m-%d %H:%M:%S"))
        text = open(log, errors="replace").read() if os.path.exists(log) else ""
        errs = lmpbench.error_lines(screen + "\n" + text)
        errs = [e for e in errs if e.startswith("ERROR")] or errs   # LAMMPS's own first
        errs = [e for e in errs if not any(o != e and o.startswith(e) for o in errs)]
        if rc is None:
            row.update(status="timeout", error=f"timed out after {args.timeout:g} s"
                       + (f"; {' | '.join(errs)}" if errs else ""))
            return row
        if rc != 0 or re.search(r"^ERROR", text, re.M):
            tail = "" if errs else " last output: " + " / ".join(screen.strip().splitlines()[-3:])
            row.update(status="failed", error=f"exit {rc}; " + (" | ".join(errs) or
                                                                 "no ERROR line") + tail)
            return row
        try:
            analyse(row, text, rdir, case, profile, args.out)
            row["status"] = "ok"
        except Exception as e:  # an unreadable log is a failed run, reported
            row.update(status="failed", error=f"analysis: {type(e).__name__}: {e}")
        return row


def vars_str(user_vars):
    return " ".join(f"{k}={v}" for k, v in sorted(user_vars.items()))


# ---------------------------------------------------------------- analysis of one log
def thermo_table(text):
    """thermo rows of all run segments, one per step (the first occurrence), as a dict of
    numpy arrays"""
    rows = {}
    for r in lmpbench.parse_log(text)["thermo"]:
        rows.setdefault(int(r["Step"]), r)
    keys = []
    for r in rows.values():
        for k in r:
            if k not in keys:
                keys.append(k)
    steps = sorted(rows)
    return {k: np.array([rows[s].get(k, math.nan) for s in steps]) for k in keys}


def first_match(text, regexes):
    for rx in regexes:
        mm = re.search(rx, text, re.M)
        if mm:
            return int(mm.group(1))
    return None


def windowed_speed(t, x, w):
    """dx/dt from the difference over a window of w seconds around each sample (at least the
    neighbouring samples)"""
    n = len(t)
    v = np.full(n, math.nan)
    for i in range(n):
        j = max(0, min(i - 1, int(np.searchsorted(t, t[i] - 0.5 * w, "left"))))
        k = min(n - 1, max(i + 1, int(np.searchsorted(t, t[i] + 0.5 * w, "right")) - 1))
        if k > j and t[k] > t[j]:
            v[i] = (x[k] - x[j]) / (t[k] - t[j])
    return v


def interp_cross(t, y, level):
    """first time y exceeds level (linear interpolation), or nan"""
    idx = np.nonzero(y > level)[0]
    if len(idx) == 0:
        return math.nan
    i = idx[0]
    if i == 0:
        return float(t[0])
    return float(t[i - 1] + (level - y[i - 1]) * (t[i] - t[i - 1]) / (y[i] - y[i - 1]))


def read_avetime(path):
    """a fix ave/time file (scalar mode): the last '#' line names the columns"""
    names, data = None, []
    for line in open(path, errors="replace"):
        if line.startswith("#"):
            names = line[1:].split()
        elif line.strip():
            try:
                data.append([float(w) for w in line.split()])
            except ValueError:
                pass
    if not names or not data:
        return None
    names = ["Step" if n == "TimeStep" else n for n in names]
    rows = {}
    for r in data:
        if len(r) == len(names):
            rows.setdefault(int(r[0]), r)
    steps = sorted(rows)
    return {n: np.array([rows[s][i] for s in steps]) for i, n in enumerate(names)}


def variant_table(variant, thermo, rdir, tcfg):
    """the table a variant reads: its 'file' (fix ave/time output in the run folder) if it
    names one that exists, else the thermo output"""
    f = variant.get("file")
    if f and rdir and os.path.exists(os.path.join(rdir, f)):
        tab = read_avetime(os.path.join(rdir, f))
        tc = tcfg.get("column", "Time")
        if tab and tc in tab:
            tab["_t"] = tab[tc] * float(tcfg.get("scale", 1.0))
            return tab, f
    return thermo, "thermo"


def pick_variant(profile, thermo, forced, rdir=None):
    """(name, variant, table, source): the forced or the profile's variant; 'auto' takes the
    first variant (cracktip, then reduce, then the others) whose tip_x column is there"""
    name = forced or profile.get("variant", "auto")
    tcfg = profile.get("time", {})
    if name == "auto":
        order = ["cracktip", "reduce"] + [k for k in profile["variants"]
                                          if k not in ("cracktip", "reduce")]
        for cand in order:
            v = profile["variants"].get(cand)
            if v:
                tab, src = variant_table(v, thermo, rdir, tcfg)
                if v.get("tip_x") in tab:
                    return cand, v, tab, src
        name = "reduce"
    v = profile["variants"][name]
    tab, src = variant_table(v, thermo, rdir, tcfg)
    return name, v, tab, src


def crack_metrics(th, variant, vname, ns, prm):
    """the crack metrics of one run from its thermo table; returns (metrics, history)"""
    t = th["_t"]
    res = {}
    col = lambda key: th[variant[key]] if variant.get(key) in th else None  # noqa: E731
    tipx = col("tip_x")
    if tipx is None:
        raise ValueError(f"thermo column {variant.get('tip_x')} (tip x) not in the log "
                         f"(columns: {' '.join(k for k in th if not k.startswith('_'))})")
    tipx = np.maximum.accumulate(tipx)        # the leading tip does not retreat
    x0 = prm["x0"]
    hist = {"t_s": t, "tip_x": tipx}
    w = prm["speed_window"] or 0.0
    if vname == "cracktip":
        speed = col("speed")
        hist["tip_speed"] = speed
        for k in ("ntips", "length", "tip_y", "speed_max", "branch_time"):
            if col(k) is not None:
                hist[k] = col(k)
        smax = col("speed_max")
        res["tip_speed_max"] = float(np.nanmax(smax)) if smax is not None else \
            float(np.nanmax(speed))
        bt = col("branch_time")
        nz = np.nonzero(bt > 0)[0] if bt is not None else []
        res["branch_time"] = float(bt[nz[0]]) if len(nz) else math.nan
        for key, c in (("branch_x", "branch_x"), ("branch_angle", "branch_angle")):
            cc = col(c)
            res[key] = float(cc[nz[0]]) if cc is not None and len(nz) else math.nan
        if col("branch_x") is None and not math.isnan(res["branch_time"]):
            res["branch_x"] = float(np.interp(res["branch_time"], t, tipx))
        ln = col("length")
        res["crack_length"] = float(ln[-1]) if ln is not None else float(tipx[-1] - x0)
    else:
        speed = windowed_speed(t, tipx, w)
        hist["tip_speed"] = speed
        spread = col("spread")
        res["tip_speed_max"] = float(np.nanmax(speed)) if np.isfinite(speed).any() else math.nan
        if spread is not None:
            hist["spread"] = spread
            bt = interp_cross(t, spread, prm["branch_y"])
            res["branch_time"] = bt
            res["branch_x"] = float(np.interp(bt, t, tipx)) if not math.isnan(bt) else math.nan
            # full angle between the branch envelopes: 2 atan(d max|y| / d tip x) after branching
            res["branch_angle"] = math.nan
            # fitted from the branching point (tip x at bt, branch_y) and the rows after it
            sel = t > bt if not math.isnan(bt) else np.zeros(len(t), bool)
            if sel.any():
                fx = np.concatenate([[res["branch_x"]], tipx[sel]])
                fy = np.concatenate([[prm["branch_y"]], spread[sel]])
            if sel.any() and np.ptp(fx) > 0:
                slope = np.polyfit(fx, fy, 1)[0]
                res["branch_angle"] = 2.0 * math.degrees(math.atan(max(slope, 0.0)))
        res["crack_length"] = float(tipx[-1] - x0)
    if col("broken") is not None:
        hist["broken"] = col("broken")
    # crack initiation: the tip has advanced by init_advance beyond its first position
    t_init = interp_cross(t, tipx - tipx[0], prm["init_advance"])
    res["t_init"] = t_init
    if prm.get("mean_window"):
        t0, t1 = prm["mean_window"]
    else:
        t0, t1 = t_init, t[-1]
    if not math.isnan(t0) and t1 > t0:
        if vname == "cracktip":
            sel = (t >= t0) & (t <= t1) & np.isfinite(speed)
            res["tip_speed_mean"] = float(np.trapz(speed[sel], t[sel]) / (t[sel][-1] - t[sel][0])) \
                if sel.sum() > 1 else math.nan
        else:
            res["tip_speed_mean"] = float((np.interp(t1, t, tipx) - np.interp(t0, t, tipx))
                                          / (t1 - t0))
    else:
        res["tip_speed_mean"] = math.nan
    res["tip_x_final"] = float(tipx[-1])
    sp = hist.get("spread")
    res["spread_final"] = float(sp[-1]) if sp is not None else math.nan
    return res, hist


def read_dump(path, dcol):
    """x, y, damage of a LAMMPS text dump (last snapshot)"""
    with open(path) as fh:
        lines = fh.read().splitlines()
    start = max(i for i, l in enumerate(lines) if l.startswith("ITEM: ATOMS"))
    keys = lines[start].split()[2:]
    data = np.loadtxt(lines[start + 1:], ndmin=2)
    get = lambda k: data[:, keys.index(k)]  # noqa: E731
    return get("x"), get("y"), get(dcol)


def crack_path(rdir, profile, ns, prm, hist):
    """crack path: max |y| of the cracked nodes (damage >= dthr) in each x bin of a common
    grid, from the final damage dump if the profile names one, else from the history
    (spread or tip y against tip x). Returns (x grid, y, source)."""
    p = profile.get("path") or {}
    xa, xb = (evaluate(e, ns) for e in p.get("x", ["x0", "0.5*Lx"]))
    grid = np.linspace(xa, xb, int(p.get("n", 41)))
    h = grid[1] - grid[0]
    y = np.full(len(grid), math.nan)
    dump = os.path.join(rdir, p["dump"]) if p.get("dump") else None
    if dump and os.path.exists(dump):
        x, yy, d = read_dump(dump, p.get("damage", "c_dmg"))
        sel = d >= prm["dthr"]
        x, yy = x[sel], np.abs(yy[sel])
        half = 0.5 * max(h, ns["dx"]) * (1 + 1e-9)   # bins at least one node spacing wide
        for i, g in enumerate(grid):
            sel = np.abs(x - g) <= half
            if sel.any():
                y[i] = float(yy[sel].max())
        if not p.get("keep_dump", False):
            os.remove(dump)
        return grid, y, "dump"
    ycol = hist.get("spread", hist.get("tip_y"))
    if ycol is not None:
        tx = hist["tip_x"]
        half = 0.5 * max(h, ns["dx"]) * (1 + 1e-9)
        for i, g in enumerate(grid):
            sel = np.abs(tx - g) <= half
            if sel.any():
                y[i] = float(np.nanmax(np.abs(ycol[sel])))
    return grid, y, "thermo"


def analyse(row, text, rdir, case, profile, out):
    log = lmpbench.parse_log(text)
    row["nodes"] = log["atoms"]
    row["steps"] = log["steps"]
    row["loop_s"] = log["loop"]
    row["lmp_mem_mb"] = log["mem"][2] if log["mem"] else math.nan
    th = thermo_table(text)
    bcfg = profile.get("bonds", {})
    if SCALARS:
        bonds = first_match(text, bcfg.get("regex", []))
        row["bonds"] = bonds if bonds is not None else math.nan
        printed = dict(re.findall(r"^PDTRADE (\w+) (\S+)", text, re.M))
        missing = [k for k in METRICS if k not in printed]
        if missing:
            raise ValueError(f"the scene did not print PDTRADE lines for {', '.join(missing)}")
        row.update({k: float(printed[k]) for k in METRICS})
        row["t_end_s"] = math.nan
        row["variant"] = "scalars"
        return
    tcfg = profile.get("time", {})
    tc = tcfg.get("column", "Time")
    if tc not in th:
        raise ValueError(f"time column {tc} not in the thermo output")
    th["_t"] = th[tc] * float(tcfg.get("scale", 1.0))
    row["t_end_s"] = float(th["_t"][-1])
    bonds = first_match(text, bcfg.get("regex", []))
    if bonds is None and bcfg.get("column") in th:
        bonds = int(th[bcfg["column"]][-1])
    row["bonds"] = bonds if bonds is not None else math.nan
    ns = namespace(case["scene"], case["delta"], case["m"], case["vars"])
    prm = {k: evaluate(v, ns) if not isinstance(v, list) else [evaluate(e, ns) for e in v]
           for k, v in dict(profile.get("params", {}), **case["params"]).items()}
    ns.update({k: v for k, v in prm.items() if isinstance(v, float)})
    vname, variant, tab, src = pick_variant(profile, th, case["variant"], rdir)
    row["variant"] = vname if src == "thermo" else f"{vname} ({src})"
    met, hist = crack_metrics(tab, variant, vname, ns, prm)
    row.update(met)
    name = row["run"]
    write_columns(os.path.join(out, f"history-{name}.csv"), hist)
    gx, gy, src = crack_path(rdir, profile, ns, prm, hist)
    if np.isfinite(gy).any():     # final branch spread: the largest |y| on the crack path
        row["spread_final"] = float(np.nanmax(gy))
    write_columns(os.path.join(out, f"path-{name}.csv"), {"x": gx, "y_max_abs": gy})


def write_columns(path, cols):
    keys = list(cols)
    with open(path, "w", newline="") as fh:
        w = csv.writer(fh)
        w.writerow(keys)
        for i in range(len(cols[keys[0]])):
            w.writerow([fmt(float(cols[k][i])) for k in keys])


def read_columns(path):
    with open(path) as fh:
        rows = list(csv.reader(fh))
    return {k: np.array([fnum(r[i]) for r in rows[1:]]) for i, k in enumerate(rows[0])}


# ---------------------------------------------------------------- the sweep table
def read_sweep(path):
    if not os.path.exists(path):
        return []
    with open(path, newline="") as fh:
        return list(csv.DictReader(fh))


def write_sweep(path, rows):
    tmp = path + ".tmp"
    with open(tmp, "w", newline="") as fh:
        w = csv.DictWriter(fh, fieldnames=all_cols(), extrasaction="ignore")
        w.writeheader()
        for r in rows:
            w.writerow({k: fmt(r.get(k)) for k in all_cols()})
    os.replace(tmp, path)


def same_case(row, case):
    return (row.get("run") == case["run"] and row.get("vars", "") == vars_str(case["vars"])
            and math.isclose(fnum(row.get("delta")), case["delta"], rel_tol=1e-9)
            and math.isclose(fnum(row.get("m")), case["m"], rel_tol=1e-9))


def reference_values(rows, refs):
    """per metric: (reference value, source text). The finest run: smallest dx, then smallest
    delta, then largest m."""
    ok = [r for r in rows if r.get("status") == "ok"]
    res = {}
    finest = min(ok, key=lambda r: (fnum(r["dx"]), fnum(r["delta"]), -fnum(r["m"]))) if ok \
        else None
    for k in METRICS:
        if k in refs:
            res[k] = (refs[k], "given")
        elif finest is not None:
            res[k] = (fnum(finest.get(k)), f"finest run {finest['run']}")
    return res, finest


def add_errors(rows, refs, out):
    ref, finest = reference_values(rows, refs)
    for r in rows:
        for k in METRICS:
            v, (rv, _) = fnum(r.get(k)), ref.get(k, (math.nan, ""))
            if r.get("status") != "ok" or math.isnan(v) or math.isnan(rv):
                r["err_" + k] = math.nan
            elif rv != 0:
                r["err_" + k] = abs(v - rv) / abs(rv)
            else:
                r["err_" + k] = abs(v - rv)
        r["path_rms"] = math.nan
    # crack path: RMS of the difference to the finest run's path where both have cracked nodes
    if finest is not None:
        pref = os.path.join(out, f"path-{finest['run']}.csv")
        if os.path.exists(pref):
            yr = read_columns(pref)["y_max_abs"]
            for r in rows:
                p = os.path.join(out, f"path-{r['run']}.csv")
                if r.get("status") == "ok" and os.path.exists(p):
                    y = read_columns(p)["y_max_abs"]
                    if len(y) == len(yr):
                        both = np.isfinite(y) & np.isfinite(yr)
                        r["path_rms"] = float(np.sqrt(np.mean((y[both] - yr[both]) ** 2))) \
                            if both.any() else math.nan
    return ref, finest


# ---------------------------------------------------------------- plots
def plot_all(rows, mode, out, ref, finest, tol, metric, sweeps=()):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    ok = [r for r in rows if r.get("status") == "ok"]
    files = []
    if not ok:
        return files
    shown = [k for k in METRICS if any(np.isfinite(fnum(r.get(k))) for r in ok)]
    quantities = shown + ["nodes", "bonds", "wall_s", "peak_rss_mb"]

    from matplotlib.ticker import NullFormatter

    def quiet_log(a):
        """no labels on the minor ticks of log axes (they crowd narrow ranges)"""
        for ax_ in (a.xaxis, a.yaxis):
            if ax_.get_scale() == "log":
                ax_.set_minor_formatter(NullFormatter())

    def grid_axes(n):
        nc = min(4, n)
        nr = (n + nc - 1) // nc
        fig, ax = plt.subplots(nr, nc, figsize=(4.0 * nc, 3.2 * nr), squeeze=False)
        for a in ax.flat[n:]:
            a.set_visible(False)
        return fig, ax.flat

    def vs(xkey, gkey, fname, title):
        if sweeps and len({fnum(r[xkey]) for r in ok}) < 2:
            return    # one delta (or m) and a --sweep: the sweep's own plot instead
        fig, axes = grid_axes(len(quantities))
        groups = sorted({fnum(r[gkey]) for r in ok}) if gkey else [None]
        for q, a in zip(quantities, axes):
            for g in groups:
                sel = sorted((r for r in ok if g is None or fnum(r[gkey]) == g),
                             key=lambda r: fnum(r[xkey]))
                xs = [fnum(r[xkey]) for r in sel]
                ys = [fnum(r.get(q)) for r in sel]
                lab = None if g is None else f"{gkey} = {g:g}"
                a.plot(xs, ys, "o-", label=lab)
                if mode == "deltam" and xkey == "delta":
                    for r, x_, y_ in zip(sel, xs, ys):
                        a.annotate(f"m={fnum(r['m']):g}", (x_, y_), fontsize=7)
            if q in ref and q in METRICS and ref[q][1] == "given":
                a.axhline(ref[q][0], color="k", ls=":", lw=1)
            a.set_xlabel(xkey + (" (m)" if xkey == "delta" else "")
                         + (" (-var)" if xkey in sweeps else ""))
            u = UNITS.get(q, "")
            a.set_ylabel(q + (f" ({u})" if u else ""))
            if xkey == "delta":
                a.set_xscale("log")
                a.invert_xaxis()
            if q in ("nodes", "bonds", "wall_s", "peak_rss_mb"):
                a.set_yscale("log")
            if gkey and len(groups) > 1:
                a.legend(fontsize=7)
            quiet_log(a)
        fig.suptitle(title)
        fig.tight_layout()
        path = os.path.join(out, fname)
        fig.savefig(path, dpi=90)
        plt.close(fig)
        files.append(path)

    if mode in ("delta", "deltam", "grid"):
        vs("delta", "m" if mode == "grid" else None, "metrics-vs-delta.png",
           "metrics vs delta (finer to the right)" + (", m annotated" if mode == "deltam" else ""))
    if mode in ("m", "deltam", "grid"):
        vs("m", "delta" if mode == "grid" else None, "metrics-vs-m.png", "metrics vs m")
    for k in sweeps:     # each swept variable, one line per horizon when there are several
        if not all(np.isfinite(fnum(r.get(k))) for r in ok):
            continue     # values that are not numbers (yes/no, names): no plot against them
        many = len({fnum(r["delta"]) for r in ok}) > 1
        vs(k, "delta" if many else None, f"metrics-vs-{k}.png",
           f"metrics vs {k}" + ("" if many else f" (delta = {fnum(ok[0]['delta']):g} m, "
                                                f"m = {fnum(ok[0]['m']):g})"))

    # error against cost
    errs = [k for k in shown if k in ref] + ([] if SCALARS else ["path_rms"])
    fig, axes = grid_axes(len(errs))
    for k, a in zip(errs, axes):
        ek = "err_" + k if k != "path_rms" else k
        pts = [(fnum(r["wall_s"]), fnum(r.get(ek)), r["run"]) for r in ok]
        pts = [p for p in pts if np.isfinite(p[0]) and np.isfinite(p[1]) and p[1] > 0]
        if pts:
            a.loglog([p[0] for p in pts], [p[1] for p in pts], "o")
            for x_, y_, n_ in pts:
                a.annotate(n_, (x_, y_), fontsize=6)
        if tol and k == metric:
            a.axhline(tol, color="r", ls="--", lw=1, label=f"tolerance {tol:g}")
            a.legend(fontsize=7)
        quiet_log(a)
        a.set_xlabel("wall time (s)")
        a.set_ylabel("RMS path difference (m)" if k == "path_rms" else f"relative error {k}")
        src = ref.get(k, (0, f"finest run {finest['run']}" if finest else ""))[1]
        a.set_title(f"vs {src}", fontsize=8)
    fig.suptitle("error against cost (the reference run itself has error 0: not shown)")
    fig.tight_layout()
    path = os.path.join(out, "error-vs-cost.png")
    fig.savefig(path, dpi=90)
    plt.close(fig)
    files.append(path)

    # histories and paths overlaid
    if SCALARS:
        return files
    fig, ax = plt.subplots(1, 2, figsize=(11, 4))
    for r in sorted(ok, key=lambda r: -fnum(r["dx"])):
        h = os.path.join(out, f"history-{r['run']}.csv")
        if os.path.exists(h):
            c = read_columns(h)
            ax[0].plot(c["t_s"] * 1e6, c["tip_speed"], label=r["run"])
        p = os.path.join(out, f"path-{r['run']}.csv")
        if os.path.exists(p):
            c = read_columns(p)
            ax[1].plot(c["x"] * 1e3, c["y_max_abs"] * 1e3, ".-", label=r["run"])
    ax[0].set_xlabel("time (us)")
    ax[0].set_ylabel("leading tip speed (m/s)")
    ax[1].set_xlabel("x (mm)")
    ax[1].set_ylabel("max |y| of cracked nodes (mm)")
    ax[1].set_title("crack path", fontsize=9)
    for a in ax:
        a.legend(fontsize=6)
    fig.tight_layout()
    path = os.path.join(out, "histories.png")
    fig.savefig(path, dpi=90)
    plt.close(fig)
    files.append(path)
    return files


# ---------------------------------------------------------------- report
def table(rows, say):
    cols = [("run", "run", "s"), ("status", "status", "s"), ("nodes", "nodes", "d"),
            ("bonds", "bonds", "d"), ("steps", "steps", "d"), ("wall_s", "wall s", ".3g"),
            ("peak_rss_mb", "RSS MB", ".4g"), ("tip_speed_max", "vmax m/s", ".4g"),
            ("tip_speed_mean", "vmean m/s", ".4g"), ("branch_time", "t_branch us", "us"),
            ("crack_length", "length mm", "mm"), ("path_rms", "path mm", "mm"),
            ("err_tip_speed_max", "err vmax", ".2%"), ("err_branch_time", "err tbr", ".2%")]

    def cell(r, k, f):
        v = r.get(k)
        if f == "s":
            return str(v or "")
        x = fnum(v)
        if math.isnan(x):
            return "-"
        if f == "d":
            return f"{int(x)}"
        if f == "us":
            return f"{x * 1e6:.4g}"
        if f == "mm":
            return f"{x * 1e3:.4g}"
        return format(x, f)
    if SCALARS:
        cols = cols[:7] + [(k, k, ".5g") for k in METRICS] + \
            [("err_" + k, "err " + k, ".2%") for k in METRICS]
    cells = [[h for _, h, _ in cols]] + [[cell(r, k, f) for k, _, f in cols] for r in rows]
    wid = [max(len(c[i]) for c in cells) for i in range(len(cols))]
    for c in cells:
        say("  " + "  ".join(s.rjust(w) for s, w in zip(c, wid)))


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0],
                                 formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("scene", nargs="?", help="LAMMPS input taking -var delta and -var m "
                    "(default: the profile's input)")
    ap.add_argument("--mode", choices=["delta", "m", "deltam", "grid"], required=True,
                    help="delta: m fixed, delta -> 0; m: delta fixed, m grows; deltam: pairs "
                    "(delta_i, m_i); grid: every combination")
    ap.add_argument("--delta", required=True, help="horizons (m), comma or space separated")
    ap.add_argument("--m", required=True, help="grid ratios delta/dx")
    ap.add_argument("--var", action="append", default=[], metavar="NAME=VALUE",
                    help="more LAMMPS -var values (repeatable)")
    ap.add_argument("--sweep", action="append", default=[], metavar="NAME=LIST",
                    help="also sweep the scene's variable NAME over LIST (comma separated; "
                    "repeatable: every combination), for every (delta, m) of the mode")
    ap.add_argument("--profile", default=os.path.join(HERE, "profiles", "crack-branching.json"))
    ap.add_argument("--variant", help="profile variant (default: the profile's, e.g. auto)")
    ap.add_argument("--param", action="append", default=[], metavar="NAME=EXPR",
                    help="override a profile parameter (e.g. branch_y=0.5e-3)")
    par = ap.add_mutually_exclusive_group()
    par.add_argument("--np", type=int, default=0, help="run each case with mpirun -np N")
    par.add_argument("--jobs", type=int, default=1, help="independent runs at once (1 rank each)")
    ap.add_argument("--mpirun", default=os.environ.get("MPIRUN", "mpirun"))
    ap.add_argument("--out", help="output folder (default tools/pdtrade/out/<scene>-<mode>-<stamp>)")
    ap.add_argument("--reference", action="append", default=[], metavar="METRIC=VALUE",
                    help="reference value of a metric (default: the finest run)")
    ap.add_argument("--metric", default="tip_speed_max", help="metric for --tolerance")
    ap.add_argument("--tolerance", type=float, help="relative tolerance: report the cheapest run "
                    "within it")
    ap.add_argument("--force", action="store_true", help="run again runs already done")
    ap.add_argument("--timeout", type=float, default=0, help="seconds per run (0 = none)")
    ap.add_argument("--no-plots", action="store_true", help="write no PNGs")
    ap.add_argument("--dry-run", action="store_true", help="print the runs, run nothing")
    args = ap.parse_args(argv)

    profile = json.load(open(args.profile))
    use_profile_metrics(profile)
    if SCALARS and args.metric not in METRICS:
        args.metric = METRICS[0]
    scene = os.path.abspath(args.scene or os.path.join(REPO, profile["input"]))
    if not os.path.isfile(scene):
        ap.error(f"scene {scene} not found")
    deltas, ms = parse_list(args.delta), parse_list(args.m)
    if args.mode == "delta":
        if len(ms) != 1:
            ap.error("--mode delta keeps m fixed: give one --m value")
        pairs = [(d, ms[0]) for d in deltas]
    elif args.mode == "m":
        if len(deltas) != 1:
            ap.error("--mode m keeps delta fixed: give one --delta value")
        pairs = [(deltas[0], m) for m in ms]
    elif args.mode == "deltam":
        if len(deltas) != len(ms):
            ap.error("--mode deltam pairs the lists: give as many m values as delta values")
        pairs = list(zip(deltas, ms))
    else:
        pairs = [(d, m) for d in deltas for m in ms]
    user_vars = dict(profile.get("vars", {}))
    for kv in args.var:
        k, _, v = kv.partition("=")
        if not _ or k in ("delta", "m"):
            ap.error(f"--var {kv}: expected NAME=VALUE (not delta or m)")
        user_vars[k] = v
    sweeps = []
    for kv in args.sweep:
        k, _, v = kv.partition("=")
        vals = [w for w in re.split(r"[,\s]+", v.strip()) if w]
        if not _ or not vals or k in ("delta", "m", "outdir") or not re.fullmatch(r"\w+", k):
            ap.error(f"--sweep {kv}: expected NAME=V1,V2,... (NAME a variable other than "
                     f"delta, m and outdir)")
        if k in dict(sweeps):
            ap.error(f"--sweep {k} given twice")
        if any(kv2.partition("=")[0] == k for kv2 in args.var):
            ap.error(f"--sweep {k} and --var {k} both given")
        sweeps.append((k, vals))
    combos = [[]]
    for k, vals in sweeps:
        combos = [c + [(k, v)] for c in combos for v in vals]
    params = {}
    for kv in args.param:
        k, _, v = kv.partition("=")
        if not _:
            ap.error(f"--param {kv}: expected NAME=EXPR")
        params[k] = v
    refs = {}
    for kv in args.reference:
        k, _, v = kv.partition("=")
        if k not in METRICS:
            ap.error(f"--reference {kv}: metric must be one of {', '.join(METRICS)}")
        refs[k] = float(v)
    sname = os.path.basename(scene)
    sname = sname[3:] if sname.startswith("in.") else os.path.splitext(sname)[0]
    if not args.out:
        args.out = os.path.join(HERE, "out",
                                f"{sname}-{args.mode}-{time.strftime('%Y%m%d-%H%M%S')}")
    args.out = os.path.abspath(args.out)
    os.makedirs(args.out, exist_ok=True)
    csv_path = os.path.join(args.out, "sweep.csv")

    cases = [dict(run=run_name(d, m, sw), delta=d, m=m, vars=dict(user_vars, **dict(sw)),
                  sweep=dict(sw), scene=scene, params=params, variant=args.variant)
             for d, m in pairs for sw in combos]
    names = [c["run"] for c in cases]
    if len(set(names)) != len(names):
        ap.error("the same (delta, m" + (", " + ", ".join(k for k, _ in sweeps) if sweeps
                                         else "") + ") appears twice")
    old = read_sweep(csv_path)
    rows = {r["run"]: r for r in old}
    todo, done = [], []
    for c in cases:
        r = rows.get(c["run"])
        if r and r.get("status") == "ok" and same_case(r, c) and not args.force:
            done.append(c["run"])
        else:
            todo.append(c)
    others = [n for n in rows if n not in names]

    say = print
    lmp = lmpbench.find_lmp() if todo and not args.dry_run else (lmpbench.default_lmp() or "lmp")
    la0, l0 = lmpbench.load_line("before")
    say(f"pdtrade: scene {scene}, profile {os.path.basename(args.profile)}, mode {args.mode}")
    say(f"  lmp: {lmp}{f' via {args.mpirun} -np {args.np}' if args.np else ''}"
        f"{f', {args.jobs} runs at once' if args.jobs > 1 else ''}")
    say(f"  vars: {vars_str(user_vars) or '-'}; params: {vars_str(params) or '-'}"
        + "".join(f"; sweep {k}: {' '.join(v)}" for k, v in sweeps))
    say(f"  machine: {lmpbench.machine_line()}; {l0}")
    say(f"  out: {args.out}")
    say(f"  {len(cases)} runs in the sweep: {len(done)} done already (kept; --force runs them "
        f"again), {len(todo)} to run")
    if others:
        say(f"  note: sweep.csv has {len(others)} rows of other runs, kept but not analysed: "
            f"{' '.join(others)}")
    if args.dry_run:
        for c in todo:
            say(f"    would run {c['run']}: delta {c['delta']:g} m, m {c['m']:g}"
                + "".join(f", {k} {v}" for k, v in c["sweep"].items()))
        return 0

    runner = Runner(args, lmp)
    build0 = lmpbench.build_stamp(lmp)
    ran, interrupted = [], False

    def finish(row):
        rows[row["run"]] = row
        ran.append(row["run"])
        ordered = [rows[n] for n in names if n in rows] + [rows[n] for n in others]
        write_sweep(csv_path, ordered)
        st = row["status"]
        extra = (f"{int(fnum(row.get('nodes')))} nodes, {fmt(row.get('bonds'))} bonds, "
                 f"{fmt(row.get('steps'))} steps, {fnum(row['wall_s']):.3g} s wall, "
                 f"peak RSS {fnum(row['peak_rss_mb']):.4g} MB" if st == "ok"
                 else f"{row.get('error')}; log {os.path.join(args.out, row.get('log', ''))}")
        print(f"  [{len(ran)}/{len(todo)}] {row['run']}: {st}: {extra}", flush=True)

    def on_signal(signum, frame):
        raise KeyboardInterrupt
    # explicit handlers: a shell starts background jobs with SIGINT ignored
    signal.signal(signal.SIGTERM, on_signal)
    signal.signal(signal.SIGINT, on_signal)
    try:
        if args.jobs > 1 and not args.np:
            with cf.ThreadPoolExecutor(args.jobs) as pool:
                futs = [pool.submit(runner.run, c, profile) for c in todo]
                try:
                    for f in cf.as_completed(futs):
                        finish(f.result())
                except KeyboardInterrupt:
                    runner.kill_all()
                    for f in futs:
                        f.cancel()
                    raise
        else:
            for c in todo:
                finish(runner.run(c, profile))
    except KeyboardInterrupt:
        runner.kill_all()
        interrupted = True
        say(f"pdtrade: interrupted after {len(ran)} of {len(todo)} runs; sweep.csv keeps the "
            f"finished ones; run the same command again to resume")

    ordered = [rows[n] for n in names if n in rows]
    ref, finest = add_errors(ordered, refs, args.out)
    write_sweep(csv_path, ordered + [rows[n] for n in others])
    by_run = {c["run"]: c for c in cases}
    for r in ordered:    # the swept values as columns of the rows, for the plots
        r.update(by_run[r["run"]]["sweep"])
    plots = [] if args.no_plots else plot_all(ordered, args.mode, args.out, ref, finest,
                                              args.tolerance, args.metric,
                                              [k for k, _ in sweeps])
    la1, l1 = lmpbench.load_line("after")
    say("")
    say(f"summary ({len(ordered)} of {len(cases)} runs have rows; times in s, speeds in m/s; "
        f"errors relative, vs {'given values / ' if refs else ''}"
        f"{'finest run ' + finest['run'] if finest else 'no finished run'}):")
    table(ordered, say)
    say(f"  {l0}; {l1}" + ("  (timings provisional: load > 0.5)"
                           if max(la0[0], la1[0]) > 0.5 else ""))
    note = lmpbench.rebuilt_note(lmp, build0)
    if note:
        say(f"  note: {note}")
    if args.tolerance is not None:
        ek = "err_" + args.metric
        cand = [r for r in ordered if r.get("status") == "ok" and np.isfinite(fnum(r.get(ek)))
                and fnum(r.get(ek)) <= args.tolerance
                and (refs.get(args.metric) is not None or r is not finest)]
        if cand:
            best = min(cand, key=lambda r: fnum(r["wall_s"]))
            say(f"  cheapest run within {args.tolerance:g} (relative) on {args.metric}: "
                f"{best['run']} (error {fnum(best[ek]):.3g}, wall {fnum(best['wall_s']):.3g} s, "
                f"{best['nodes']} nodes)")
        else:
            say(f"  no run other than the reference is within {args.tolerance:g} (relative) "
                f"on {args.metric}")
    say(f"  wrote {csv_path}, history-<run>.csv, path-<run>.csv, "
        + ", ".join(os.path.basename(p) for p in plots))
    failed = [r for r in ordered if r.get("status") != "ok"]
    summary = dict(runs=len(cases), skipped=done, ran=ran, failed=[r["run"] for r in failed],
                   interrupted=interrupted, out=args.out)
    with open(os.path.join(args.out, "summary.json"), "w") as fh:
        json.dump(summary, fh, indent=1)
    if failed:
        say(f"FAILED: {len(failed)} run(s):")
        for r in failed:
            say(f"  - {r['run']}: {r.get('status')}: {r.get('error')}; log "
                f"{os.path.join(args.out, r.get('log', ''))}")
    if interrupted:
        return 130
    missing = [c["run"] for c in cases if c["run"] not in rows]
    if missing:
        say(f"FAILED: no result for {' '.join(missing)}")
    return 1 if failed or missing else 0


if __name__ == "__main__":
    sys.exit(main())
