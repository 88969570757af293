#!/usr/bin/python3
"""Run in.peri-compare with pair_style peri/pmb and with pair_style pd/bond compat pmb and
compare the two runs: forces, positions, damaged nodes, per-atom damage (converted to one
definition), broken bonds, timings.

    ./compare.py                 1 MPI rank per run, 1000 steps
    ./compare.py --np 1 2        also on 2 ranks (and 1-vs-2-rank round-off of each style)
    ./compare.py --analyse-only  reuse the dumps and logs in out/

Environment: LMP (LAMMPS binary, default: the lmp that tools/find-lmp prints), MPIRUN
(default mpirun, used only for more than one rank), OUT (default of --out).

Exit status: 1 if, at a dumped step before the first contact (a node pair closer than
peri/pmb's contact distance) in either run, the forces differ by more than --ftol relative
(max |f_pd - f_pmb| over max |f_pmb|); 1 also if pd/bond has contact forces (it accepts the
`contact` keyword) and the number of damaged nodes differs at the last step; 2 if a run fails.

Damage definitions (the two computes differ, see README.md):
  peri/pmb  compute damage/atom:   d = 1 - sum_intact V_j / sum_family V_j
  pd/bond   compute pd/damage/atom: d = 1 - sum_intact w_ij V_j / sum_family w_ij V_j
with w_ij the partial-volume weight. All nodes here have the same volume, so the peri/pmb
damage times the family size N_i is the number of broken bonds k_i, and the pd/bond damage
times W_i = sum_family w_ij is the broken weight. The script splits the broken weight into
broken bonds per bond length (the weights of the 4 bond-length classes are rationally
independent, so the split is unique) and so converts the pd/bond damage to peri/pmb's
definition, k_i / N_i, atom by atom.
"""

import argparse
import datetime
import gzip
import itertools
import os
import re
import resource
import shutil
import subprocess
import sys
import time

import numpy as np
from scipy.spatial import cKDTree

HERE = os.path.dirname(os.path.abspath(__file__))
INPUT = "in.peri-compare"
STYLES = ("pmb", "pd")
NAMES = {"pmb": "peri/pmb", "pd": "pd/bond"}

# the scene's numbers (in.peri-compare), needed to rebuild families and contact distances
A = 0.0005          # node spacing = lattice constant = cbrt(node volume)
DELTA = 0.0015001   # horizon


# ---------------------------------------------------------------- running

def find_lmp():
    """$LMP, else the lmp that tools/find-lmp prints"""
    if os.environ.get("LMP"):
        return os.environ["LMP"]
    tool = os.path.join(HERE, "..", "..", "tools", "find-lmp")
    try:
        return subprocess.check_output([tool], text=True).strip()
    except (OSError, subprocess.CalledProcessError):
        sys.exit("ERROR: no LAMMPS executable (tools/find-lmp found none; set LMP=/path/to/lmp)")

def lmp_command(lmp, np_):
    if np_ == 1:
        return [lmp]
    mpirun = os.environ.get("MPIRUN", "mpirun")
    return [mpirun, "-np", str(np_), lmp]


def run_lammps(lmp, np_, style, logfile, extra, env):
    cmd = lmp_command(lmp, np_) + ["-in", INPUT, "-log", logfile, "-screen", "none",
                                   "-var", "style", style] + extra
    t0 = time.time()
    r0 = resource.getrusage(resource.RUSAGE_CHILDREN)
    res = subprocess.run(cmd, cwd=HERE, env=env, stdout=subprocess.PIPE,
                         stderr=subprocess.STDOUT, text=True)
    r1 = resource.getrusage(resource.RUSAGE_CHILDREN)
    wall = time.time() - t0
    cpu = (r1.ru_utime - r0.ru_utime) + (r1.ru_stime - r0.ru_stime)
    if res.returncode != 0:
        print("FAILED: " + " ".join(cmd))
        print(res.stdout[-3000:])
        log = os.path.join(HERE, logfile)
        if os.path.exists(log):
            print("".join(open(log).readlines()[-20:]))
        sys.exit(2)
    with open(os.path.join(HERE, logfile), "a") as fh:    # for the timing summary
        fh.write(f"# compare.py: wall {wall:.3f} s, cpu {cpu:.3f} s (all processes)\n")
    return wall


def pd_has_contact(lmp, env):
    """True if this build's pd/bond accepts the contact keyword (a 0-step run)."""
    cmd = [lmp, "-in", INPUT, "-log", "none", "-screen", "none", "-var", "style", "pd",
           "-var", "contact", "pmb", "-var", "nsteps", "0"]
    res = subprocess.run(cmd, cwd=HERE, env=env, stdout=subprocess.PIPE,
                         stderr=subprocess.STDOUT, text=True)
    return res.returncode == 0


# ---------------------------------------------------------------- reading

def read_dump(path):
    """{step: array (natoms, 8) of id x y z fx fy fz dmg}, rows sorted by id"""
    frames = {}
    with open(path) as fh:
        text = fh.read()
    for block in text.split("ITEM: TIMESTEP\n")[1:]:
        lines = block.split("\n", 8)
        step = int(lines[0])
        natoms = int(lines[2])
        data = np.array(lines[8].split(), dtype=float).reshape(-1, 8)[:natoms]
        data = data[np.argsort(data[:, 0])]
        frames[step] = data
    return frames


def track_frames(path):
    """yield (step, x) from a gzipped id x y z dump, rows sorted by id"""
    with gzip.open(path, "rt") as fh:
        while True:
            head = [fh.readline() for _ in range(9)]
            if not head[0]:
                return
            natoms = int(head[3])
            body = "".join(fh.readline() for _ in range(natoms))
            data = np.array(body.split(), dtype=float).reshape(natoms, 4)
            data = data[np.argsort(data[:, 0])]
            yield int(head[1]), data[:, 1:4]


def read_log(path):
    """thermo rows {step: {column: value}}, loop time, Pair time (avg over ranks), procs,
    CPU time of the run's processes (written by compare.py, None in other logs)"""
    thermo, loop, pair, procs, cpu = {}, None, None, None, None
    header = None
    with open(path) as fh:
        for line in fh:
            words = line.split()
            if words[:1] == ["Step"]:
                header = words
                continue
            if header is not None:
                if len(words) == len(header) and re.fullmatch(r"-?\d+", words[0]):
                    thermo[int(words[0])] = dict(zip(header, map(float, words)))
                    continue
                header = None
            m = re.match(r"# compare.py: wall \S+ s, cpu (\S+) s", line)
            if m:
                cpu = float(m.group(1))
            m = re.match(r"Loop time of (\S+) on (\d+) procs for (\d+) steps", line)
            if m:
                loop, procs = float(m.group(1)), int(m.group(2))
            if words[:2] == ["Pair", "|"]:
                pair = float(words[4])    # Pair | min | avg | max | %varavg | %total
    return thermo, loop, pair, procs, cpu


# ---------------------------------------------------------------- families and contact

class Families:
    """the initial bond families (r0^2 <= delta^2, as peri/pmb and pd/bond volume pmb)"""

    def __init__(self, x0):
        self.x0 = x0
        n = len(x0)
        pairs = cKDTree(x0).query_pairs(DELTA, output_type="ndarray")
        r0 = np.linalg.norm(x0[pairs[:, 0]] - x0[pairs[:, 1]], axis=1)
        keep = r0 * r0 <= DELTA * DELTA
        pairs, r0 = pairs[keep], r0[keep]
        half = 0.5 * A
        # peri/pmb's vfrac_scale (pd/bond volume pmb uses the same expression)
        w = np.where(np.abs(r0 - DELTA) <= half,
                     (-1.0 / (2 * half)) * r0 + (1.0 + ((DELTA - half) / (2 * half))), 1.0)
        self.N = np.bincount(pairs.ravel(), minlength=n).astype(float)
        self.W = np.bincount(pairs[:, 0], w, n) + np.bincount(pairs[:, 1], w, n)
        # bond classes by weight: class 0 = full weight, then one class per partial weight
        partial = np.unique(np.round(w[w < 1.0], 12))
        self.wclass = np.concatenate(([1.0], partial))
        cls = np.zeros(len(w), dtype=int)
        for k, wk in enumerate(partial, start=1):
            cls[np.abs(w - wk) < 1e-9] = k
        self.count = np.zeros((n, len(self.wclass)), dtype=int)
        for end in (0, 1):
            np.add.at(self.count, (pairs[:, end], cls), 1)
        self.nbonds = len(pairs)
        # smallest |sum_k m_k w_k| over nonzero integer vectors with |m_k| <= class sizes:
        # the resolution of the split of a broken weight into bonds
        ranges = [range(-m, m + 1) for m in self.count[:, 1:].max(axis=0)]
        combos = np.array(list(itertools.product(*ranges)), dtype=float)
        frac = np.abs(combos @ self.wclass[1:])
        frac = np.abs(frac - np.round(frac))
        nonzero = np.any(combos != 0, axis=1)
        self.resolution = frac[nonzero].min()

    def split_broken_weight(self, B):
        """broken bonds per node from broken weights B (pd/bond damage x W).
        Returns (k, ambiguous count, worst residual)."""
        n = len(B)
        k = np.zeros(n, dtype=int)
        amb, worst = 0, 0.0
        tol = 0.25 * self.resolution
        for i in np.nonzero(B > 1e-9)[0]:
            ranges = [np.arange(m + 1) for m in self.count[i, 1:]]
            grid = np.array(np.meshgrid(*ranges, indexing="ij")).reshape(len(ranges), -1).T
            part = grid @ self.wclass[1:]
            full = B[i] - part
            nfull = np.round(full)
            resid = np.abs(full - nfull)
            ok = (resid < tol) & (nfull >= 0) & (nfull <= self.count[i, 0])
            sol = np.nonzero(ok)[0]
            if len(sol) != 1:
                amb += 1
                sol = [np.argmin(resid)]
            s = sol[0]
            worst = max(worst, resid[s])
            k[i] = int(nfull[s]) + int(grid[s].sum())
        return k, amb, worst


def contact_pairs(x, x0):
    """(number of node pairs closer than peri/pmb's contact distance d = min(0.9 r0, 1.35 a),
    smallest r/d over the pairs within 1.35 a)"""
    dmax = 1.35 * A
    pairs = cKDTree(x).query_pairs(dmax, output_type="ndarray")
    if len(pairs) == 0:
        return 0, np.inf
    r = np.linalg.norm(x[pairs[:, 0]] - x[pairs[:, 1]], axis=1)
    r0 = np.linalg.norm(x0[pairs[:, 0]] - x0[pairs[:, 1]], axis=1)
    d = np.minimum(0.9 * r0, dmax)
    return int(np.count_nonzero(r < d)), float((r / d).min())


def first_contact(outdir, style, frames, x0):
    """(first step with a contact pair or None, last step known contact-free or earlier,
    closest approach r/d before it, source). Uses the every-step track dump if there is one,
    else the full dumps (then a contact between two dumped steps can be missed)."""
    path = os.path.join(outdir, f"track.{style}.lammpstrj.gz")
    if os.path.exists(path):
        frames_iter = track_frames(path)
        source = "every step"
    else:
        frames_iter = ((st, frames[st][:, 1:4]) for st in sorted(frames))
        source = "dumped steps"
    closest, prev, free_until = np.inf, -1, -1
    for st, x in frames_iter:
        if source == "every step" and st != prev + 1:
            break
        n, q = contact_pairs(x, x0)
        if n > 0:
            return st, free_until, closest, source
        closest = min(closest, q)
        if source == "every step" or st == prev + 1:
            free_until = st
        prev = st
    return None, free_until, closest, source


# ---------------------------------------------------------------- comparison

def compare(outdir, np_, args, have_contact):
    dumps = {s: read_dump(os.path.join(outdir, f"dump.{s}.lammpstrj")) for s in STYLES}
    logs = {s: read_log(os.path.join(outdir, f"log.{s}")) for s in STYLES}
    steps = sorted(set(dumps["pmb"]) & set(dumps["pd"]))
    x0 = dumps["pmb"][steps[0]][:, 1:4]
    if steps[0] != 0 or not np.array_equal(x0, dumps["pd"][0][:, 1:4]):
        sys.exit("the two runs do not start from the same nodes")
    fam = Families(x0)
    natoms = len(x0)
    last = steps[-1]

    print(f"\n=== {np_} MPI rank(s): {natoms} nodes, {fam.nbonds} bonds "
          f"(family size {int(fam.N.min())}-{int(fam.N.max())}), dumped steps "
          f"{steps[0]}-{last} ({len(steps)} frames)")

    # contact: a node pair closer than peri/pmb's contact distance. Steps before the first
    # contact in either run (known contact-free at every step) are "before contact".
    contact_free = None
    fc_min = None
    for s in STYLES:
        fc, free, closest, source = first_contact(outdir, s, dumps[s], x0)
        what = (f"first contact at step {fc}" if fc is not None
                else f"no contact up to step {max(free, 0)}")
        print(f"{NAMES[s]} run ({source}): {what}; contact-free up to step {free}, "
              f"closest approach before contact r/d = {closest:.4f}")
        contact_free = free if contact_free is None else min(contact_free, free)
        if fc is not None:
            fc_min = fc if fc_min is None else min(fc_min, fc)

    rows = []
    fail = []
    report = sorted(set(s for s in args.report if s in dumps["pmb"]) | {last})
    for st in steps:
        a, b = dumps["pmb"][st], dumps["pd"][st]
        fa, fb = a[:, 4:7], b[:, 4:7]
        fmax = np.linalg.norm(fa, axis=1).max()
        df = np.linalg.norm(fb - fa, axis=1).max()
        frel = df / fmax if fmax > 0 else df
        dx = np.linalg.norm(b[:, 1:4] - a[:, 1:4], axis=1).max()
        pre = st <= contact_free
        post = fc_min is not None and st >= fc_min
        if pre and frel > args.ftol:
            fail.append(f"step {st}: relative force difference {frel:.3g} > {args.ftol:g} "
                        f"before contact")
        if st in report:
            dp, dd = a[:, 7], b[:, 7]
            kp = dp * fam.N                              # peri/pmb: broken bonds per node
            kp_round = np.round(kp)
            kd, amb, worst = fam.split_broken_weight(dd * fam.W)   # pd/bond: split weight
            conv = kd / fam.N                            # pd/bond damage, peri/pmb's definition
            rows.append(dict(
                step=st, pre=pre, post=post, frel=frel, fmax=fmax, dx=dx,
                nd_pmb=int(np.count_nonzero(dp > 1e-9)), nd_pd=int(np.count_nonzero(dd > 1e-9)),
                raw=np.abs(dd - dp).max(), conv=np.abs(conv - dp).max(),
                nk_pmb=int(kp_round.sum()) // 2, nk_pd=int(kd.sum()) // 2,
                kint=np.abs(kp - kp_round).max(), amb=amb, worst=worst,
                nk_log=logs["pd"][0].get(st, {}).get("f_PD_FAMILY[2]"),
                ndiff=int(np.count_nonzero(np.abs(conv - dp) > 1e-9))))

    print(f"split of pd/bond broken weights into bonds: resolution {fam.resolution:.3g} "
          f"(weights {', '.join(f'{w:.6g}' for w in fam.wclass)})")
    hdr = ("step  contact  max|df|/max|f|   max|f| (N/m^3)  max|dx| (m)  damaged nodes     "
           "broken bonds        max |d_pd - d_pmb|         nodes with")
    hdr2 = ("                                                              pmb    pd        "
            "pmb     pd (f_PD)   raw        converted       other damage")
    print(hdr)
    print(hdr2)
    for r in rows:
        nk_log = "" if r["nk_log"] is None else f"({int(r['nk_log'])})"
        tag = "no " if r["pre"] else ("yes" if r["post"] else "?  ")
        print(f"{r['step']:5d}  {tag}      {r['frel']:11.3e}   "
              f"{r['fmax']:13.4e}  {r['dx']:11.3e}  {r['nd_pmb']:5d} {r['nd_pd']:5d}   "
              f"{r['nk_pmb']:7d} {r['nk_pd']:7d} {nk_log:9s} {r['raw']:9.3e}  {r['conv']:9.3e}"
              f"       {r['ndiff']:5d}")
        if r["amb"] or r["kint"] > 1e-6:
            print(f"       warning: {r['amb']} ambiguous weight splits, "
                  f"peri/pmb broken-bond counts off integers by {r['kint']:.2g}")
    pre_rows = [st for st in steps if st <= contact_free]
    if pre_rows:
        worst = max(np.linalg.norm(dumps["pd"][st][:, 4:7] - dumps["pmb"][st][:, 4:7],
                                   axis=1).max()
                    / max(np.linalg.norm(dumps["pmb"][st][:, 4:7], axis=1).max(), 1e-300)
                    for st in pre_rows)
        print(f"before contact ({len(pre_rows)} dumped steps, {pre_rows[0]}-{pre_rows[-1]}): "
              f"max relative force difference {worst:.3e} (tolerance {args.ftol:g})")

    end = rows[-1]
    if have_contact and end["nd_pmb"] != end["nd_pd"]:
        fail.append(f"step {end['step']}: damaged nodes differ, peri/pmb {end['nd_pmb']}, "
                    f"pd/bond {end['nd_pd']}")

    tfile = {st: os.path.join(outdir, f"log.time.{st}") for st in STYLES}
    timed = all(os.path.exists(p) for p in tfile.values())
    times = {st: read_log(tfile[st] if timed else os.path.join(outdir, f"log.{st}"))[1:]
             for st in STYLES}
    print("timing (" + ("runs without dumps" if timed else
                        "the dumping runs: loop and CPU times include output") + "):")
    for st in STYLES:
        loop, pair, procs, cpu = times[st]
        cpus = f"   CPU {cpu:8.3f} s" if cpu is not None else ""
        print(f"  {NAMES[st]:9s} loop {loop:8.3f} s   Pair {pair:8.3f} s{cpus}")
    (lp, pp, _, cp), (ld, pd, _, cd) = times["pmb"], times["pd"]
    cpus = f", CPU {cp / cd:.2f}" if cp and cd else ""
    print(f"  speed ratio peri/pmb / pd/bond: loop {lp / ld:.2f}, Pair {pp / pd:.2f}{cpus}")
    return fail, dumps


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--np", type=int, nargs="+", default=[1], help="MPI ranks (1 and/or 2)")
    ap.add_argument("--nsteps", type=int, default=1000)
    ap.add_argument("--fine", type=int, default=20, help="dump every step up to this one")
    ap.add_argument("--coarse", type=int, default=10, help="then every this many steps")
    ap.add_argument("--track", type=int, default=None,
                    help="dump positions every step up to this one to find the first contact "
                         "(default: min(nsteps, 500); 0 = none)")
    ap.add_argument("--report", type=int, nargs="+", default=[0, 10, 20, 50, 100, 200, 300, 500, 700, 1000],
                    help="steps printed in the table (the last dumped step is always added)")
    ap.add_argument("--ftol", type=float, default=1e-8)
    ap.add_argument("--contact", default="auto",
                    help="pd/bond contact keyword value (auto = none given)")
    ap.add_argument("--out", default=os.environ.get("OUT", "out"),
                    help="work folder (relative to this folder; default $OUT, else out)")
    ap.add_argument("--no-timing", action="store_true", help="skip the runs without dumps")
    ap.add_argument("--analyse-only", action="store_true")
    ap.add_argument("--save-logs", action="store_true",
                    help="copy the timing logs to log.<date>.peri-compare-<style>.g++.<np>")
    args = ap.parse_args()

    lmp = find_lmp()
    env = dict(os.environ)
    if os.getuid() == 0:
        env.update(OMPI_ALLOW_RUN_AS_ROOT="1", OMPI_ALLOW_RUN_AS_ROOT_CONFIRM="1")
    env.setdefault("OMP_NUM_THREADS", "1")
    have_contact = pd_has_contact(lmp, env)
    print(f"LAMMPS: {lmp}; pd/bond contact forces: "
          f"{'yes' if have_contact else 'no (the contact keyword is unknown)'}")

    track = min(args.nsteps, 500) if args.track is None else args.track
    common = ["-var", "nsteps", str(args.nsteps), "-var", "fine", str(args.fine),
              "-var", "coarse", str(args.coarse), "-var", "contact", args.contact]
    failures = []
    per_np = {}
    for np_ in args.np:
        rel = os.path.join(args.out, f"np{np_}")
        outdir = os.path.join(HERE, rel)
        if not args.analyse_only:
            os.makedirs(outdir, exist_ok=True)
            for s in STYLES:
                for stale in (f"track.{s}.lammpstrj.gz", f"log.time.{s}"):
                    if os.path.exists(os.path.join(outdir, stale)):
                        os.remove(os.path.join(outdir, stale))
            for s in STYLES:
                w = run_lammps(lmp, np_, s, os.path.join(rel, f"log.{s}"),
                               common + ["-var", "dump", "1", "-var", "track", str(track),
                                         "-var", "out", rel], env)
                print(f"ran {NAMES[s]} on {np_} rank(s) with dumps: {w:.1f} s wall")
                if not args.no_timing:
                    w = run_lammps(lmp, np_, s, os.path.join(rel, f"log.time.{s}"),
                                   common + ["-var", "dump", "0"], env)
                    print(f"ran {NAMES[s]} on {np_} rank(s) without dumps: {w:.1f} s wall")
        fail, dumps = compare(outdir, np_, args, have_contact)
        failures += [f"{np_} rank(s): {f}" for f in fail]
        per_np[np_] = dumps
        if args.save_logs:
            date = datetime.date.today().strftime("%d%b%y")
            for s in STYLES:
                src = os.path.join(outdir, f"log.time.{s}")
                if not os.path.exists(src):
                    src = os.path.join(outdir, f"log.{s}")
                dst = os.path.join(HERE, f"log.{date}.peri-compare-{s}.g++.{np_}")
                shutil.copyfile(src, dst)
                print(f"saved {os.path.basename(dst)}")

    if len(per_np) > 1:
        n1, n2 = sorted(per_np)[:2]
        print(f"\n=== each style on {n1} vs {n2} ranks (round-off of the summation order)")
        print("step   max|dx| peri/pmb   max|dx| pd/bond   damaged nodes pmb  pd")
        for st in sorted(set(per_np[n1]["pmb"]) & set(per_np[n2]["pmb"])):
            if st not in args.report and st != max(per_np[n1]["pmb"]):
                continue
            d = [np.linalg.norm(per_np[n2][s][st][:, 1:4] - per_np[n1][s][st][:, 1:4],
                                axis=1).max() for s in STYLES]
            nd = [f"{np.count_nonzero(per_np[n1][s][st][:, 7] > 1e-9)}/"
                  f"{np.count_nonzero(per_np[n2][s][st][:, 7] > 1e-9)}" for s in STYLES]
            print(f"{st:5d}   {d[0]:14.3e}   {d[1]:14.3e}     {nd[0]:>11s}  {nd[1]:>11s}")

    if failures:
        print("\nFAIL:\n  " + "\n  ".join(failures))
        sys.exit(1)
    print("\nOK")


if __name__ == "__main__":
    main()
