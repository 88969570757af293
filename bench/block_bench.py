#!/usr/bin/python3
"""PDFRAC benchmark: periodic 16^3 simple cubic block, peri/pmb vs pd/bond compat pmb.

Runs the same input with LAMMPS's pair_style peri/pmb and with pair_style pd/bond compat pmb
(one MPI rank each, one LAMMPS process per run, runs interleaved), checks that both give the
same forces (after a non-uniform deformation and at the end of an NVE run), and reports time
per step, bond updates per second, the speed ratio and LAMMPS's memory estimate.

Entry point: bench/run-block.sh (or /usr/bin/python3 bench/block_bench.py). See bench/README.md.
Exit status: 0 = agreement within tolerance, 1 = disagreement or a failed run.
"""

import datetime
import math
import os
import re
import sys

sys.dont_write_bytecode = True    # no __pycache__ next to the imported module

import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)
import lmpbench as lb  # noqa: E402  (bench/lmpbench.py)

# ---------------------------------------------------------------- the problem
A_LAT = 0.0005                 # sc lattice constant (m); node volume a^3
DELTA = 3.0015 * A_LAT         # horizon 0.00150075 m: 122 partners per node
DENSITY = 2200.0               # kg/m^3
C_MICRO = 1.6863e22            # micromodulus c (peri/pmb's kspring)
S00 = 0.05                     # critical stretch, large: nothing may break (max stretch ~1e-3)
PARTNERS = 122                 # lattice vectors with |n|^2 <= 9 (6+12+8+6+24+24+12+30)
DT = 1.0e-7                    # s; stable limit sqrt(2 rho / sum_j V c/|xi|) = 1.44e-7 s
SKIN = 0.0001                  # neighbour skin (m) = 0.2 a; nothing moves that far here
DISP_AMP = 2.0e-6              # displacement amplitude (m): max strain ~ 2 pi A/L * 1.5 ~ 2e-3
VEL_AMP = 0.5                  # velocity amplitude (m/s)
LJ_CUT = 0.8 * DELTA           # reference lj/cut: 56 pairs per atom in range, 80 in its list

STYLES = {
    "pmb": {
        "pair": "pair_style      peri/pmb\n"
                f"pair_coeff      * * {C_MICRO:.17g} {DELTA:.17g} {S00:.17g} 0.0\n",
        "damage": "compute         dmg all damage/atom\n",
        "extra_thermo": "",
        "label": "peri/pmb",
    },
    "pd": {
        "pair": "pair_style      pd/bond compat pmb\n"
                f"pair_coeff      * * raw {C_MICRO:.17g} {DELTA:.17g} {S00:.17g} 0\n",
        "damage": "compute         dmg all pd/damage/atom\n",
        "extra_thermo": " f_PD_FAMILY[1] f_PD_FAMILY[2]",
        "label": "pd/bond compat pmb",
    },
}


def block_lines(n):
    """The n^3 simple cubic block of atom_style peri nodes shared by every input."""
    return lb.sc_block_lines(n, A_LAT, DENSITY)


def make_baseline_input(n, nsteps=0, pair="zero"):
    """Same box, atoms and ghost cutoff, no bonds: pair_style zero with cutoff delta; with
    nsteps, a timed NVE run of what LAMMPS does in a step besides the pair style. With
    pair="lj": LAMMPS's own lj/cut (negligible epsilon, cutoff 0.8 delta, about pd/bond's pair
    time) with the same ghost shell, the reference for what threads give a LAMMPS pair style."""
    timed = (f"{lb.displacement_lines(DISP_AMP)}displace_atoms  all move v_ux v_uy v_uz units box\n"
             f"variable        vx atom {VEL_AMP:.17g}*sin(2*PI*z/v_L)\n"
             f"velocity        all set v_vx 0 0 units box\ntimestep        {DT:.17g}\n"
             f"thermo          0\nrun             {nsteps}\n") if nsteps else ""
    if pair == "lj":
        pair_lines = (f"pair_style      lj/cut {LJ_CUT:.17g}\npair_coeff      * * 1e-30 {0.8 * A_LAT:.17g}\n"
                      f"comm_modify     cutoff {DELTA + SKIN:.17g}\n")
    else:
        pair_lines = f"pair_style      zero {DELTA:.17g} nocoeff\npair_coeff      * *\n"
    return f"""# PDFRAC bench: baseline, {n}^3 sc block without bonds ({pair})
{block_lines(n)}{pair_lines}neighbor        {SKIN:.17g} bin
neigh_modify    every 1 delay 0 check yes
fix             1 all nve
run             0
run             0
{timed}"""


def make_input(style, n, nsteps, out_prefix):
    """LAMMPS input: identical except for the pair style/coeff and the damage compute."""
    s = STYLES[style]
    return f"""# PDFRAC bench: periodic {n}^3 sc block, {s['label']}
{block_lines(n)}{s['pair']}neighbor        {SKIN:.17g} bin
neigh_modify    every 1 delay 0 check yes
timestep        {DT:.17g}
fix             1 all nve
{s['damage']}compute         dmax all reduce max c_dmg
thermo          0

# 1) build the bonds on the undeformed lattice (peri/pmb creates them at its first setup)
run             0

# 2) smooth periodic non-uniform displacement + velocity fields (period = box length)
{lb.displacement_lines(DISP_AMP)}{lb.velocity_lines(VEL_AMP)}displace_atoms  all move v_ux v_uy v_uz units box
velocity        all set v_vx v_vy v_vz units box
thermo_style    custom step pe ke press c_dmax{s['extra_thermo']}
thermo_modify   format float %.17g

# 3) forces of the deformed state
run             0
write_dump      all custom {out_prefix}.f0 id fx fy fz modify sort id format float %.17g

# 4) the timed NVE run (energy/virial only on its first and last step: thermo 0)
run             {nsteps}
write_dump      all custom {out_prefix}.f1 id fx fy fz modify sort id format float %.17g
"""


# ---------------------------------------------------------------- log parsing
def parse_log(text):
    """The last run segment of a block log (lmpbench.parse_log), in this script's terms:
    breakdown {section: (avg s, %total)}, mem_mb (min, avg, max) of the timed run and the max
    of every run (mem_mb_all), thermo: one list of rows per run, peri's directed bond count."""
    log = lb.parse_log(text)
    seg = lb.last_segment(text)
    res = {k: seg[k] for k in ("loop", "procs", "steps", "atoms", "mpi_tasks", "threads",
                               "cpu_use", "neigh_builds")}
    res["breakdown"] = {k: (v[1], v[3]) for k, v in seg["breakdown"].items()}
    res["breakdown_max"] = {k: v[2] for k, v in seg["breakdown"].items()}    # slowest rank
    res["mem_mb"] = list(seg["mem"])
    res["mem_mb_all"] = [s["mem"][2] for s in log["segments"] if s["mem"]]
    res["thermo"] = [s["thermo"] for s in log["segments"] if s["thermo"]]
    m = re.search(r"total # of bonds = (\d+)", text)
    res["peri_bonds_directed"] = int(m.group(1)) if m else None
    return res


def read_forces(path, natoms):
    data = np.loadtxt(path, skiprows=9)
    if data.shape != (natoms, 4):
        raise RuntimeError(f"{path}: expected {natoms} rows of id fx fy fz, got {data.shape}")
    if not np.array_equal(data[:, 0], np.arange(1, natoms + 1)):
        raise RuntimeError(f"{path}: atom ids are not 1..{natoms} in order")
    return data[:, 1:]


def force_diff(f_pd, f_pmb):
    """max_i |f_pd,i - f_pmb,i| / max_i |f_pmb,i| (Euclidean norms per node)."""
    den = np.max(np.linalg.norm(f_pmb, axis=1))
    num = np.max(np.linalg.norm(f_pd - f_pmb, axis=1))
    return num / den, den


# ---------------------------------------------------------------- running
def variants(threads):
    """(key, input style, OpenMP threads or None, label) of the runs of one repeat"""
    v = [("pmb", "pmb", None, STYLES["pmb"]["label"]), ("pd", "pd", None, STYLES["pd"]["label"])]
    if threads:
        v += [("omp1", "pd", 1, "pd/bond/omp, 1 thread"),
              (f"omp{threads}", "pd", threads, f"pd/bond/omp, {threads} threads")]
    return v


def run_lammps(lmp, style, n, nsteps, workdir, tag, key=None, threads=None, ranks=None):
    """One LAMMPS process; threads: with -sf omp -pk omp THREADS (pd/bond/omp, nve/omp) and
    OMP_NUM_THREADS=THREADS, else OMP_NUM_THREADS=1; ranks: on that many MPI ranks (mpirun,
    env MPIRUN), else one."""
    prefix = os.path.join(workdir, f"{key or style}-{tag}")
    with open(prefix + ".in", "w") as fh:
        fh.write(make_baseline_input(n, nsteps, style) if style in ("zero", "lj") else
                 make_input(style, n, nsteps, prefix))
    cmd = [lmp, "-nocite", "-in", prefix + ".in", "-log", prefix + ".log", "-screen", "none"]
    if ranks:
        cmd = [os.environ.get("MPIRUN", "mpirun"), "-np", str(ranks)] + (
            ["--oversubscribe"] if ranks > (os.cpu_count() or 1) else []) + cmd
    if threads:
        cmd += ["-sf", "omp", "-pk", "omp", str(threads)]
    text, wall = lb.run_lmp(cmd, workdir, prefix + ".log", f"{key or style} run {tag}",
                            threads=threads or 1)
    res = parse_log(text)
    res["wall"] = wall
    res["prefix"] = prefix
    return res


def main():
    ap = lb.arg_parser(__doc__.split("\n")[0],
                       steps=(200, "NVE steps of the timed run (default 200, env STEPS)"),
                       repeat=(3, "runs per style, interleaved; timings use the fastest "
                                  "(default 3)"))
    ap.add_argument("--cells", type=int, default=16, help="block edge in lattice cells (16)")
    ap.add_argument("--tol", type=float, default=1e-8, help="force agreement tolerance")
    ap.add_argument("--threads", type=int, default=0, metavar="N",
                    help="also run pd/bond/omp (-sf omp -pk omp T, OMP_NUM_THREADS=T) with "
                         "T = 1 and T = N threads, interleaved with the other runs (default: off)")
    ap.add_argument("--out", default=os.path.join(HERE, "out"), help="output directory")
    ap.add_argument("--keep", action="store_true",
                    help="keep the force dumps also when the check passes")
    args = ap.parse_args()
    if args.steps < 1 or args.repeat < 1 or args.cells < 7:
        sys.exit("ERROR: need --steps >= 1, --repeat >= 1, --cells >= 7 (box > 2 delta)")
    if args.threads and args.threads < 2:
        sys.exit("ERROR: --threads N needs N >= 2 (1 thread is always run with it)")

    lmp = lb.find_lmp()
    stamp = datetime.datetime.now().strftime("%Y%m%d-%H%M%S")
    os.makedirs(args.out, exist_ok=True)
    workdir = os.path.join(args.out, f"block-{stamp}")
    os.makedirs(workdir)
    n = args.cells
    natoms = n ** 3
    bonds = PARTNERS * natoms // 2      # physical bonds, each counted once
    load0 = os.getloadavg()
    var = variants(args.threads)
    label = {v[0]: v[3] for v in var}
    keys = [v[0] for v in var]
    omp = keys[2:]                      # the pd/bond/omp runs (empty without --threads)
    wl = max(19, *(len(l) for l in label.values()))

    runs = {k: [] for k in keys}
    failures = []
    say = lb.Report()

    say(f"PDFRAC block benchmark {stamp}")
    say(f"lmp: {lmp}")
    say(f"machine: {os.cpu_count()} cores, lscpu model name '{lb.cpu_model()}', "
        f"load average before {load0[0]:.2f} {load0[1]:.2f} {load0[2]:.2f}")
    say(f"problem: periodic {n}^3 sc block, a = {A_LAT} m, delta = 3.0015 a = {DELTA:.8g} m, "
        f"{natoms} nodes, {PARTNERS} partners/node, {bonds} bonds (each counted once)")
    say(f"         c = {C_MICRO:g}, s00 = {S00:g}, alpha = 0, density {DENSITY:g}, "
        f"V = a^3, dt = {DT:g} s, skin = {SKIN:g} m, {args.steps} NVE steps, "
        f"{args.repeat} runs per style, 1 MPI rank")
    if args.threads:
        say(f"         threads: pd/bond/omp runs with -sf omp -pk omp T, OMP_NUM_THREADS=T, "
            f"T = 1 and {args.threads}, interleaved with the others "
            f"(the other runs: OMP_NUM_THREADS=1)")
        if args.threads > (os.cpu_count() or 1):
            say(f"WARNING: {args.threads} threads on {os.cpu_count()} cores (oversubscribed)")
    if load0[0] > 1.0:
        say(f"WARNING: load average {load0[0]:.2f} on {os.cpu_count()} cores before the runs: "
            f"other processes compete, timings will be slow and noisy")
    say()

    try:
        # LAMMPS's step without the pair style (ghost copies, fix nve/omp, thread arrays) and
        # LAMMPS's own lj/cut/omp, with 1 and with T threads, in the same rounds as the
        # pd/bond/omp runs: the cost of the cores' exchange changes from minute to minute
        zero_runs = {t: [] for t in ((1, args.threads) if args.threads else ())}
        lj_runs = {t: [] for t in zero_runs}
        # and LAMMPS's domain decomposition of the same pair style: pd/bond on T MPI ranks
        rank_runs = []
        for k in range(args.repeat):
            for key, style, threads, _ in var:
                r = run_lammps(lmp, style, n, args.steps, workdir, str(k), key, threads)
                runs[key].append(r)
                say(f"run {k} {label[key]:<{wl}s}: loop {r['loop']:.4f} s "
                    f"({1e3 * r['loop'] / r['steps']:.3f} ms/step), Pair "
                    f"{r['breakdown']['Pair'][0]:.4f} s ({r['breakdown']['Pair'][1]:.1f} %), "
                    f"wall {r['wall']:.1f} s"
                    + (f", {r['cpu_use']:.0f} % CPU use" if threads and r["cpu_use"] else ""))
            for t in zero_runs:
                zero_runs[t].append(run_lammps(lmp, "zero", n, args.steps, workdir, f"t{t}-{k}",
                                               f"zero{t}", t))
                lj_runs[t].append(run_lammps(lmp, "lj", n, args.steps, workdir, f"t{t}-{k}",
                                             f"lj{t}", t))
            if args.threads:
                rank_runs.append(run_lammps(lmp, "pd", n, args.steps, workdir, str(k),
                                            f"ranks{args.threads}", ranks=args.threads))
        base = run_lammps(lmp, "zero", n, 0, workdir, "base")
    except RuntimeError as e:
        say(f"ERROR: {e}")
        say.data.update(ok=False, run_failed=str(e))
        say.write(os.path.join(args.out, f"block-{stamp}.txt"))
        return 1
    load1 = os.getloadavg()
    say()

    # ------------------------------------------------------------ sanity of all runs
    for style in keys:
        want = dict((v[0], v[2]) for v in var)[style] or 1     # "procs" = MPI tasks x threads
        for r in runs[style]:
            if r["atoms"] != natoms or r["steps"] != args.steps or r["procs"] != want:
                failures.append(f"{style}: loop reports {r['atoms']} atoms, {r['steps']} steps, "
                                f"{r['procs']} procs")
            if style in omp and (r["threads"], r["mpi_tasks"]) != (want, 1):
                failures.append(f"{style}: LAMMPS reports {r['mpi_tasks']} MPI tasks x "
                                f"{r['threads']} OpenMP threads, expected 1 x {want}")
            last = r["thermo"][-1][-1]
            # pd/damage/atom is 1 - intact/initial family volume: round-off ~1e-16 only
            if not abs(last["c_dmax"]) < 1e-12:
                failures.append(f"{style}: damage {last['c_dmax']} at the end, bonds broke")
            if not all(math.isfinite(v) for v in last.values()):
                failures.append(f"{style}: non-finite thermo output {last}")
    pb = runs["pmb"][0]["peri_bonds_directed"]
    if pb != 2 * bonds:
        failures.append(f"peri/pmb built {pb} directed bonds, expected {2 * bonds}")
    for style in ["pd"] + omp:
        last = runs[style][0]["thermo"][-1][-1]
        if last["f_PD_FAMILY[1]"] != bonds or last["f_PD_FAMILY[2]"] != 0:
            failures.append(f"{label[style]} reports {last['f_PD_FAMILY[1]']:.0f} bonds, "
                            f"{last['f_PD_FAMILY[2]']:.0f} broken; expected {bonds}, 0")
    pd_last = runs["pd"][0]["thermo"][-1][-1]
    say(f"bonds: peri/pmb {pb} directed (= {pb / 2:.0f} physical), pd/bond "
        f"{pd_last['f_PD_FAMILY[1]']:.0f} stored once; broken: pd/bond "
        f"{pd_last['f_PD_FAMILY[2]']:.0f}, max damage pmb {runs['pmb'][0]['thermo'][-1][-1]['c_dmax']:g} "
        f"pd {pd_last['c_dmax']:g}")

    # ------------------------------------------------------------ force agreement
    worst = 0.0
    worst_omp = {s: [0.0, 0.0] for s in omp}      # vs pd/bond, vs peri/pmb
    for k in range(args.repeat):
        for which, what in (("f0", "after the deformation (step 0)"),
                            ("f1", f"at the end (step {args.steps})")):
            f_pmb = read_forces(runs["pmb"][k]["prefix"] + "." + which, natoms)
            f_pd = read_forces(runs["pd"][k]["prefix"] + "." + which, natoms)
            d, fmax = force_diff(f_pd, f_pmb)
            worst = max(worst, d)
            if k == 0:
                say(f"force agreement {what}: max|f_pd - f_pmb| / max|f_pmb| = {d:.3e} "
                    f"(max|f_pmb| = {fmax:.6g} N/m^3)")
            if not (d <= args.tol):
                failures.append(f"run {k} {which}: force difference {d:.3e} > {args.tol:g}")
            if not fmax > 0.0:
                failures.append(f"run {k} {which}: peri/pmb forces are all zero")
            for s in omp:
                f_omp = read_forces(runs[s][k]["prefix"] + "." + which, natoms)
                d_pd, _ = force_diff(f_omp, f_pd)
                d_pmb, _ = force_diff(f_omp, f_pmb)
                worst_omp[s] = [max(worst_omp[s][0], d_pd), max(worst_omp[s][1], d_pmb)]
                if k == 0:
                    say(f"  {label[s]}: max|f - f_pd| / max|f_pd| = {d_pd:.3e}, "
                        f"max|f - f_pmb| / max|f_pmb| = {d_pmb:.3e}")
                for d_, ref in ((d_pd, "pd/bond"), (d_pmb, "peri/pmb")):
                    if not (d_ <= args.tol):
                        failures.append(f"run {k} {which}: {label[s]} forces differ from "
                                        f"{ref}'s by {d_:.3e} > {args.tol:g}")
    # energies: same bond energy in all styles
    for idx, what in ((0, "step 0"), (-1, f"step {args.steps}")):
        e = {s: runs[s][0]["thermo"][-1][idx] for s in keys}
        for key in ("PotEng", "KinEng", "Press"):
            ref = e["pmb"][key]
            for s in ["pd"] + omp:
                rel = abs(e[s][key] - ref) / abs(ref) if ref != 0.0 else abs(e[s][key])
                if s == "pd":
                    say(f"  {what} {key}: peri/pmb {ref:.12g}, pd/bond {e['pd'][key]:.12g}, "
                        f"rel. diff {rel:.2e}")
                if not (rel <= 1e-6):
                    failures.append(f"{what} {key} differs by {rel:.2e}"
                                    + (f" ({label[s]})" if s != "pd" else ""))
    say(f"worst force difference over all {args.repeat} run pairs: {worst:.3e} "
        f"(tolerance {args.tol:g})")
    for s in omp:
        say(f"worst force difference of {label[s]} over all {args.repeat} runs: "
            f"{worst_omp[s][0]:.3e} vs pd/bond, {worst_omp[s][1]:.3e} vs peri/pmb")
    say()

    # ------------------------------------------------------------ speed
    best = {s: min(runs[s], key=lambda r: r["loop"]) for s in runs}
    say(f"timing (fastest of {args.repeat}; bond updates = {bonds} physical bonds x steps, "
        f"each bond counted once although peri/pmb visits it twice):")
    for s in keys:
        r = best[s]
        per = r["loop"] / r["steps"]
        bd = r["breakdown"]
        parts = ", ".join(f"{k} {v[0]:.4f} s {v[1]:.1f}%" for k, v in bd.items())
        say(f"  {label[s]:<{wl}s}: {1e3 * per:8.3f} ms/step, "
            f"{bonds / per / 1e6:8.2f} M bond updates/s, "
            f"Pair {1e3 * bd['Pair'][0] / r['steps']:.3f} ms/step; all runs "
            + ", ".join("%.3f" % x["loop"] for x in runs[s]) + " s")
        say(f"    breakdown: {parts}; neighbour builds {r['neigh_builds']}")
    ratio = best["pmb"]["loop"] / best["pd"]["loop"]
    ratio_pair = best["pmb"]["breakdown"]["Pair"][0] / best["pd"]["breakdown"]["Pair"][0]
    med = {s: float(np.median([r["loop"] for r in runs[s]])) for s in runs}
    say(f"speed ratio pd/bond vs peri/pmb (loop time pmb / pd): {ratio:.2f}x "
        f"(median of runs {med['pmb'] / med['pd']:.2f}x; Pair time only {ratio_pair:.2f}x)")
    ms = {s: 1e3 * best[s]["loop"] / args.steps for s in keys}
    pair_ms = {s: 1e3 * best[s]["breakdown"]["Pair"][0] / args.steps for s in keys}
    say.data.update(steps=args.steps, repeat=args.repeat, nodes=natoms, bonds=bonds,
                    labels=label, order=keys, ms_per_step=ms, pair_ms_per_step=pair_ms,
                    bond_updates_per_s={s: bonds / (ms[s] * 1e-3) for s in keys},
                    ratio=ratio, ratio_median=med["pmb"] / med["pd"], ratio_pair=ratio_pair,
                    force_diff=worst, threads=args.threads or None)
    if omp:
        o1, oN = omp
        T = args.threads
        sp = best[o1]["loop"] / best[oN]["loop"]
        sp_pair = best[o1]["breakdown"]["Pair"][0] / best[oN]["breakdown"]["Pair"][0]
        sp_med = float(np.median([a["loop"] / b["loop"] for a, b in zip(runs[o1], runs[oN])]))
        ov = best[o1]["loop"] / best["pd"]["loop"]
        ov_pair = best[o1]["breakdown"]["Pair"][0] / best["pd"]["breakdown"]["Pair"][0]
        ov_med = float(np.median([a["loop"] / b["loop"] for a, b in zip(runs[o1], runs["pd"])]))
        say(f"threads (pd/bond/omp; fastest of {args.repeat}; CPU use of those runs "
            + ", ".join(f"{label[s]} {best[s]['cpu_use']:.0f} %" for s in omp) + "):")
        target = f"; target >= 1.8x for 2 threads: {'met' if sp >= 1.8 else 'NOT met'}"
        say(f"  speed-up {T} threads vs 1 thread: loop {sp:.2f}x (median of the run pairs "
            f"{sp_med:.2f}x), Pair only {sp_pair:.2f}x" + (target if T == 2 else ""))
        say(f"  thread efficiency (speed-up / {T}): loop {100 * sp / T:.1f} %, Pair only "
            f"{100 * sp_pair / T:.1f} %")
        say(f"  pd/bond/omp with 1 thread vs pd/bond: loop {ov:.3f}x ({100 * (ov - 1):+.1f} %; "
            f"median of the run pairs {100 * (ov_med - 1):+.1f} %), Pair only "
            f"{100 * (ov_pair - 1):+.1f} % (overhead of the threaded style)")
        z1 = min(r["loop"] for r in zero_runs[1]) / args.steps
        zN = min(r["loop"] for r in zero_runs[T]) / args.steps
        p1 = best[o1]["breakdown"]["Pair"][0] / args.steps
        bound = (p1 + z1) / (p1 / T + zN)
        say(f"  LAMMPS's step without bonds (pair_style zero, same atoms and ghosts, fix nve/omp): "
            f"{1e3 * z1:.3f} ms with 1 thread, {1e3 * zN:.3f} ms with {T}; with {T}x in Pair the "
            f"step could be at most {bound:.2f}x faster ((Pair_1 + that_1) / (Pair_1 / {T} + "
            f"that_{T}))")
        # the same bound from the timed runs' own rest of the step (loop - Pair), which
        # includes the cost of reading across cores what the pair threads wrote
        r1 = best[o1]["loop"] / args.steps - p1
        rN = best[oN]["loop"] / args.steps - best[oN]["breakdown"]["Pair"][0] / args.steps
        bound_run = (p1 + r1) / (p1 / T + rN)
        say(f"  rest of the step in these runs (loop - Pair): {1e3 * r1:.3f} ms with 1 thread, "
            f"{1e3 * rN:.3f} ms with {T}; with {T}x in Pair and that rest the step could be at "
            f"most {bound_run:.2f}x faster")
        lj1 = min(lj_runs[1], key=lambda r: r["loop"])
        ljN = min(lj_runs[T], key=lambda r: r["loop"])
        lj_sp = lj1["loop"] / ljN["loop"]
        lj_sp_pair = lj1["breakdown"]["Pair"][0] / ljN["breakdown"]["Pair"][0]
        lj_rounds = [a["loop"] / b["loop"] for a, b in zip(lj_runs[1], lj_runs[T])]
        pd_rounds = [a["loop"] / b["loop"] for a, b in zip(runs[o1], runs[oN])]
        say(f"  LAMMPS's own threaded pair style on the same atoms and ghosts (lj/cut/omp, cutoff "
            f"0.8 delta, Pair {1e3 * lj1['breakdown']['Pair'][0] / args.steps:.3f} ms/step with "
            f"1 thread): {T} threads vs 1: loop {lj_sp:.2f}x, Pair only {lj_sp_pair:.2f}x")
        say(f"  loop speed-up round by round, pd/bond/omp | lj/cut/omp: "
            + ", ".join(f"{a:.2f} | {b:.2f}" for a, b in zip(pd_rounds, lj_rounds)))
        # the same pair style decomposed by LAMMPS into T MPI ranks of one thread each
        rk = min(rank_runs, key=lambda r: r["loop"])
        rk_sp = best["pd"]["loop"] / rk["loop"]
        rk_sp_pair = best["pd"]["breakdown"]["Pair"][0] / rk["breakdown_max"]["Pair"]
        rk_rounds = [a["loop"] / b["loop"] for a, b in zip(runs["pd"], rank_runs)]
        say(f"  LAMMPS's domain decomposition instead (pd/bond on {T} MPI ranks, 1 thread "
            f"each): loop {rk_sp:.2f}x (median of the run pairs {np.median(rk_rounds):.2f}x), "
            f"Pair (slowest rank) {rk_sp_pair:.2f}x; Comm "
            f"{1e3 * best['pd']['breakdown']['Comm'][0] / args.steps:.3f} ms/step on 1 rank, "
            f"{1e3 * rk['breakdown']['Comm'][0] / args.steps:.3f} on {T} (average of the ranks)")
        say.data.update(ranks_speedup=rk_sp, ranks_speedup_pair=rk_sp_pair,
                        ranks_rounds=rk_rounds)
        say.data.update(lj_speedup=lj_sp, lj_speedup_pair=lj_sp_pair, lj_rounds=lj_rounds,
                        pd_rounds=pd_rounds,
                        lj_pair_ms_1=1e3 * lj1["breakdown"]["Pair"][0] / args.steps)
        say.data.update(zero_ms_1=1e3 * z1, zero_ms_T=1e3 * zN, thread_speedup_bound=bound,
                        rest_ms_1=1e3 * r1, rest_ms_T=1e3 * rN,
                        thread_speedup_bound_run=bound_run)
        say.data.update(thread_speedup=sp, thread_speedup_pair=sp_pair,
                        thread_speedup_median=sp_med, thread_efficiency=sp / T,
                        thread_efficiency_pair=sp_pair / T, omp1_overhead=ov - 1,
                        omp1_overhead_pair=ov_pair - 1, omp1_overhead_median=ov_med - 1,
                        force_diff_omp=worst_omp)
    say(f"load average after {load1[0]:.2f} {load1[1]:.2f} {load1[2]:.2f} (2 cores are shared: "
        f"timings are noisy)")
    say()

    # ------------------------------------------------------------ memory
    say("memory (LAMMPS 'Per MPI rank memory allocation', the timed run; estimate from the "
        "styles' memory_usage(), per-atom arrays sized for local + ghost atoms):")
    mem = {s: best[s]["mem_mb"][2] for s in runs}
    for s in keys:
        say(f"  {label[s]:<{wl}s}: {mem[s]:.4g} Mbytes = "
            f"{mem[s] * 2 ** 20 / bonds:.1f} bytes per bond (total / {bonds} bonds); "
            f"per run: {', '.join(f'{m:.4g}' for m in best[s]['mem_mb_all'])} MB")
    mb0 = base["mem_mb"][2]
    say(f"  baseline (same atoms, ghosts, half neighbour list; pair_style zero, no bonds): "
        f"{mb0:.4g} Mbytes")
    for s in keys:
        say(f"  {label[s]:<{wl}s}: above baseline {mem[s] - mb0:.4g} Mbytes = "
            f"{(mem[s] - mb0) * 2 ** 20 / bonds:.1f} bytes per bond")
    say(f"  difference pd - pmb: {(mem['pd'] - mem['pmb']) * 2 ** 20 / bonds:+.1f} bytes per bond")
    say()
    say.data.update(mem_mb=mem, mem_baseline_mb=mb0,
                    bytes_per_bond={s: mem[s] * 2 ** 20 / bonds for s in keys},
                    bytes_per_bond_above_baseline={s: (mem[s] - mb0) * 2 ** 20 / bonds
                                                   for s in keys},
                    machine=f"{os.cpu_count()} cores, lscpu model name '{lb.cpu_model()}'",
                    load_before=list(load0), load_after=list(load1))

    return say.finish(failures, "OK: forces agree within tolerance, nothing broke",
                      os.path.join(args.out, f"block-{stamp}.txt"), workdir, (".f0", ".f1"),
                      args.keep)


if __name__ == "__main__":
    sys.exit(main())
