#!/usr/bin/python3
"""PDFRAC LPS benchmark: 16^3 sc block, LAMMPS's peri/lps vs pair_style pd/lps compat lps.

Runs the same input with LAMMPS's pair_style peri/lps and with pair_style pd/lps compat lps
(optionally also the plain pd/lps model, and pd/lps/omp on 2 threads where the binary has it),
one MPI rank each, one LAMMPS process per run, the styles interleaved; checks that compat lps
gives peri/lps's forces, energy and dilatation at the end of an NVE run, and reports the time
per step and in Pair, the speed ratio, bond updates per second and LAMMPS's memory estimate,
on the periodic block and (--boundary s) on the free one.

Entry point: bench/lps/run.sh (or /usr/bin/python3 bench/lps/lps_bench.py). See bench/README.md.
Exit status: 0 = checks hold, 1 = a check failed, 2 = a LAMMPS run failed.
"""

import datetime
import math
import os
import re
import sys

sys.dont_write_bytecode = True    # no __pycache__ next to the imported modules

import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.dirname(HERE))
import lmpbench as lb  # noqa: E402  (bench/lmpbench.py)
import block_bench as bb  # noqa: E402  (its force dump reader and comparison)

# ---------------------------------------------------------------- the problem
A_LAT = 0.0005                 # sc lattice constant (m); node volume a^3 = 1.25e-10 m^3
DENSITY = 2200.0               # kg/m^3
K_BULK, G_SHEAR = 14.0e9, 11.0e9
DELTA = 0.0015001              # horizon = 3.0002 a: 122 partners per inner node
S00, ALPHA = 0.5, 0.0          # critical stretch far above any stretch here: nothing breaks
PARTNERS = 122                 # lattice vectors with |n|^2 <= 9
DT = 1.0e-8                    # s
SKIN = 0.0001                  # neighbour skin (m) = 0.2 a
TARGET = 5.0                   # peri/lps / pd/lps compat lps, Pair time (reported, not enforced)
COEFF = f"{K_BULK:.17g} {G_SHEAR:.17g} {DELTA:.17g} {S00:.17g}"

STYLES = {
    "peri": dict(label="peri/lps",
                 pair=f"pair_style      peri/lps\npair_coeff      * * {COEFF} {ALPHA:.17g}\n",
                 damage="damage/atom", thermo=""),
    "pd": dict(label="pd/lps compat lps",
               pair=f"pair_style      pd/lps compat lps\npair_coeff      * * raw {COEFF}\n",
               damage="pd/damage/atom", thermo=" f_PD_FAMILY[1] f_PD_FAMILY[2]"),
    "plain": dict(label="pd/lps (plain model)",
                  pair=f"pair_style      pd/lps\npair_coeff      * * raw {COEFF}\n",
                  damage="pd/damage/atom", thermo=" f_PD_FAMILY[1] f_PD_FAMILY[2]"),
}
BOUNDARY = {"p": "periodic", "s": "free"}


def make_input(style, n, boundary, nsteps, prefix, dil):
    """LAMMPS input: identical for every style except the pair style and the computes; dil:
    the per-atom dilatation compute style, or None"""
    s = STYLES[style]
    dil_lines = f"compute         dil all {dil}\n" if dil else ""
    dil_dump = (f"write_dump      all custom {prefix}.dil id c_dil modify sort id "
                f"format float %.17g\n") if dil else ""
    return f"""# PDFRAC bench: {BOUNDARY[boundary]} {n}^3 sc block, {s['label']}
{lb.sc_block_lines(n, A_LAT, DENSITY, boundary)}{s['pair']}neighbor        {SKIN:.17g} bin
neigh_modify    every 1 delay 0 check yes
timestep        {DT:.17g}
fix             1 all nve
compute         dmg all {s['damage']}
compute         dmax all reduce max c_dmg
{dil_lines}thermo          0

# 1) build the bonds on the undeformed lattice (peri/lps creates them at its first setup)
run             0

# 2) smooth non-uniform displacement + velocity fields (period = box length)
{lb.displacement_lines(bb.DISP_AMP)}{lb.velocity_lines(bb.VEL_AMP)}\
displace_atoms  all move v_ux v_uy v_uz units box
velocity        all set v_vx v_vy v_vz units box
thermo_style    custom step pe ke press c_dmax{s['thermo']}
thermo_modify   format float %.17g

# 3) the timed NVE run, then the forces (and dilatations) of its last step
run             {nsteps}
write_dump      all custom {prefix}.f id fx fy fz modify sort id format float %.17g
{dil_dump}"""


def read_column(path, natoms):
    """the second column of a sorted `id value` dump"""
    data = np.loadtxt(path, skiprows=9, ndmin=2)
    if data.shape != (natoms, 2) or not np.array_equal(data[:, 0], np.arange(1, natoms + 1)):
        raise RuntimeError(f"{path}: expected {natoms} rows of id value sorted by id")
    return data[:, 1]


def rel_diff(a, b):
    return abs(a - b) / abs(b) if b != 0.0 else abs(a)


# ---------------------------------------------------------------- running
def variants(plain, threads):
    """(key, input style, OpenMP threads or None, label) of the runs of one repeat"""
    v = [("peri", "peri", None, STYLES["peri"]["label"]), ("pd", "pd", None, STYLES["pd"]["label"])]
    if plain:
        v.append(("plain", "plain", None, STYLES["plain"]["label"]))
    if threads:
        v.append((f"omp{threads}", "pd", threads, f"pd/lps/omp compat lps, {threads} threads"))
    return v


def run_lammps(lmp, style, n, boundary, nsteps, workdir, tag, key, threads, dil):
    """one LAMMPS process, 1 MPI rank; threads: -sf omp -pk omp THREADS, OMP_NUM_THREADS=THREADS"""
    prefix = os.path.join(workdir, f"{key}-{boundary}-{tag}")
    with open(prefix + ".in", "w") as fh:
        fh.write(make_input(style, n, boundary, nsteps, prefix, dil))
    cmd = [lmp, "-nocite", "-in", prefix + ".in", "-log", prefix + ".log", "-screen", "none"]
    if threads:
        cmd += ["-sf", "omp", "-pk", "omp", str(threads)]
    text, wall = lb.run_lmp(cmd, workdir, prefix + ".log", f"{key} {boundary} run {tag}",
                            threads=threads or 1)
    log = lb.parse_log(text)
    seg = lb.last_segment(text)
    m = re.search(r"total # of bonds = (\d+)", text)
    last = seg["thermo"][-1] if seg["thermo"] else {}
    return dict(loop=seg["loop"], steps=seg["steps"], atoms=seg["atoms"], procs=seg["procs"],
                mpi_tasks=seg["mpi_tasks"], threads=seg["threads"], cpu_use=seg["cpu_use"],
                neigh_builds=seg["neigh_builds"], pair=seg["breakdown"]["Pair"][1],
                breakdown=seg["breakdown"], mem=seg["mem"][2],
                mem_all=[s["mem"][2] for s in log["segments"] if s["mem"]], last=last,
                peri_bonds_directed=int(m.group(1)) if m else None, wall=wall, prefix=prefix)


def pd_dilatation_compute(lmp):
    """a per-atom compute of pd/lps's dilatation in the binary, or None"""
    found = sorted(c for c in lb.lmp_styles(lmp, "Compute")
                   if c.startswith("pd/") and ("dilatation" in c or "theta" in c))
    return found[0] if found else None


# ---------------------------------------------------------------- one block
def bench_block(say, lmp, args, boundary, var, dil_pd, workdir, failures):
    """the interleaved runs, checks and report of one block; returns its key numbers"""
    n = args.cells
    natoms = n ** 3
    label = {v[0]: v[3] for v in var}
    keys = [v[0] for v in var]
    checked = [k for k in keys if k != "plain" and k != "peri"]   # compat lps, serial and omp
    wl = max(len(l) for l in label.values())
    say(f"--- {BOUNDARY[boundary]} block (boundary {boundary} {boundary} {boundary}), "
        f"{natoms} nodes")
    where = f"{BOUNDARY[boundary]} block"
    runs = {k: [] for k in keys}
    for k in range(args.repeat):
        for key, style, threads, _ in var:
            dil = "dilatation/atom" if style == "peri" else (dil_pd if style == "pd" else None)
            r = run_lammps(lmp, style, n, boundary, args.steps, workdir, str(k), key, threads,
                           dil)
            runs[key].append(r)
            say(f"run {k} {label[key]:<{wl}s}: loop {r['loop']:.4f} s "
                f"({1e3 * r['loop'] / r['steps']:.3f} ms/step), Pair {r['pair']:.4f} s, "
                f"wall {r['wall']:.1f} s"
                + (f", {r['cpu_use']:.0f} % CPU use" if r["cpu_use"] is not None else ""))

    # ------------------------------------------------------------ sanity of all runs
    for key, style, threads, _ in var:
        for k, r in enumerate(runs[key]):
            if (r["atoms"], r["steps"], r["procs"]) != (natoms, args.steps, threads or 1):
                failures.append(f"{where} {label[key]} run {k}: loop reports {r['atoms']} "
                                f"atoms, {r['steps']} steps, {r['procs']} procs")
            if threads and (r["mpi_tasks"], r["threads"]) != (1, threads):
                failures.append(f"{where} {label[key]} run {k}: LAMMPS reports "
                                f"{r['mpi_tasks']} MPI tasks x {r['threads']} OpenMP threads")
            last = r["last"]
            if not last or not all(math.isfinite(v) for v in last.values()):
                failures.append(f"{where} {label[key]} run {k}: thermo at the end {last}")
            elif not abs(last["c_dmax"]) < 1e-12:
                failures.append(f"{where} {label[key]} run {k}: damage {last['c_dmax']} at "
                                f"the end, bonds broke")
    pb = runs["peri"][0]["peri_bonds_directed"]
    bonds = runs["pd"][0]["last"].get("f_PD_FAMILY[1]")
    bonds = int(bonds) if bonds is not None else None
    if pb is None or bonds is None or pb != 2 * bonds:
        failures.append(f"{where}: peri/lps built {pb} directed bonds, pd/lps {bonds} "
                        f"(stored once): not half of them")
    if boundary == "p" and bonds != PARTNERS * natoms // 2:
        failures.append(f"{where}: pd/lps built {bonds} bonds, expected "
                        f"{PARTNERS * natoms // 2}")
    for key in keys[1:]:
        broken = runs[key][0]["last"].get("f_PD_FAMILY[2]")
        if broken != 0:
            failures.append(f"{where}: {label[key]} reports {broken} broken bonds")
    bonds = bonds or (pb or 0) // 2
    say(f"bonds: peri/lps {pb} directed (= {(pb or 0) / 2:.0f} physical), pd/lps {bonds} "
        f"stored once; nothing broke")

    # ------------------------------------------------------------ agreement with peri/lps
    worst = {k: 0.0 for k in keys[1:]}
    pe_worst = {k: 0.0 for k in keys[1:]}
    for k in range(args.repeat):
        f_peri = bb.read_forces(runs["peri"][k]["prefix"] + ".f", natoms)
        if not np.max(np.linalg.norm(f_peri, axis=1)) > 0.0:
            failures.append(f"{where} run {k}: peri/lps forces are all zero")
        pe_peri = runs["peri"][k]["last"]["PotEng"]
        for key in keys[1:]:
            d, fmax = bb.force_diff(bb.read_forces(runs[key][k]["prefix"] + ".f", natoms), f_peri)
            dpe = rel_diff(runs[key][k]["last"]["PotEng"], pe_peri)
            worst[key], pe_worst[key] = max(worst[key], d), max(pe_worst[key], dpe)
            if k == 0:
                say(f"  {label[key]:<{wl}s}: max|f - f_peri| / max|f_peri| = {d:.3e} "
                    f"(max|f_peri| = {fmax:.6g} N/m^3), final PotEng rel. diff {dpe:.2e}"
                    + ("  (another model: not checked)" if key == "plain" else ""))
            if key in checked and not d <= args.tol:
                failures.append(f"{where} run {k}: {label[key]} forces differ from peri/lps's "
                                f"by {d:.3e} > {args.tol:g}")
            if key in checked and not dpe <= args.etol:
                failures.append(f"{where} run {k}: {label[key]} final PotEng differs from "
                                f"peri/lps's by {dpe:.2e} > {args.etol:g}")
    e_peri, e_pd = runs["peri"][0]["last"], runs["pd"][0]["last"]
    say(f"  final PotEng peri/lps {e_peri['PotEng']:.17g}, compat lps {e_pd['PotEng']:.17g}; "
        f"KinEng rel. diff {rel_diff(e_pd['KinEng'], e_peri['KinEng']):.2e}, Press "
        f"{rel_diff(e_pd['Press'], e_peri['Press']):.2e}")
    dil_diff = None
    if dil_pd:
        dil_diff = 0.0
        for k in range(args.repeat):
            t_peri = read_column(runs["peri"][k]["prefix"] + ".dil", natoms)
            t_pd = read_column(runs["pd"][k]["prefix"] + ".dil", natoms)
            d = float(np.max(np.abs(t_pd - t_peri)) / np.max(np.abs(t_peri)))
            dil_diff = max(dil_diff, d)
            if not d <= args.tol:
                failures.append(f"{where} run {k}: dilatation differs by {d:.3e} > "
                                f"{args.tol:g}")
        say(f"  dilatation (compute dilatation/atom vs compute {dil_pd}): max|dtheta| / "
            f"max|theta| = {dil_diff:.3e} (worst of {args.repeat})")
        dil_note = f"{dil_diff:.2e}"
    else:
        dil_note = "skipped (the binary has no per-atom compute of pd/lps's dilatation)"
        say(f"  dilatation: {dil_note}; peri/lps's compute dilatation/atom is dumped, pd/lps "
            f"keeps its theta inside the pair style")
    for key in checked:
        say(f"  worst over the {args.repeat} run pairs, {label[key]}: forces {worst[key]:.3e}, "
            f"PotEng {pe_worst[key]:.2e} (tolerances {args.tol:g}, {args.etol:g})")

    # ------------------------------------------------------------ speed and memory
    best = {k: min(runs[k], key=lambda r: r["pair"]) for k in keys}
    fast = {k: min(runs[k], key=lambda r: r["loop"]) for k in keys}
    say(f"timing (fastest of {args.repeat}; bond updates = {bonds} physical bonds x steps, "
        f"each bond counted once although peri/lps visits it twice per pass):")
    for k in keys:
        say(f"  {label[k]:<{wl}s}: {1e3 * fast[k]['loop'] / args.steps:8.3f} ms/step, Pair "
            f"{1e3 * best[k]['pair'] / args.steps:8.3f} ms/step, "
            f"{bonds * args.steps / fast[k]['loop'] / 1e6:7.2f} M bond updates/s, "
            f"{fast[k]['mem']:.4g} MB per rank; all runs "
            + ", ".join(f"{x['loop']:.3f}" for x in runs[k]) + " s")
        cpu = fast[k]["cpu_use"]
        say(f"    breakdown ({'?' if cpu is None else f'{cpu:.0f}'} % CPU use, neighbour builds "
            f"{fast[k]['neigh_builds']}):")
        lb.fmt_breakdown(say, fast[k]["breakdown"], fast[k]["loop"], minmax=False)
    ratio = {k: fast["peri"]["loop"] / fast[k]["loop"] for k in keys[1:]}
    ratio_pair = {k: best["peri"]["pair"] / best[k]["pair"] for k in keys[1:]}
    med = {k: float(np.median([a["pair"] / b["pair"] for a, b in zip(runs["peri"], runs[k])]))
           for k in keys[1:]}
    for k in keys[1:]:
        met = ("; target >= %gx: %s" % (TARGET, "met" if ratio_pair[k] >= TARGET else "NOT met")
               if k == "pd" else "")
        say(f"{BOUNDARY[boundary]} block, speed ratio peri/lps / {label[k]}: Pair "
            f"{ratio_pair[k]:.2f}x (median of the run pairs {med[k]:.2f}x), whole step "
            f"{ratio[k]:.2f}x{met}")
    say()
    ms = {k: 1e3 * fast[k]["loop"] / args.steps for k in keys}
    return dict(nodes=natoms, bonds=bonds, ms_per_step=ms,
                pair_ms_per_step={k: 1e3 * best[k]["pair"] / args.steps for k in keys},
                bond_updates_per_s={k: bonds / (ms[k] * 1e-3) for k in keys},
                mem_mb={k: fast[k]["mem"] for k in keys}, ratio=ratio, ratio_pair=ratio_pair,
                ratio_pair_median=med, force_diff=worst, pe_diff=pe_worst,
                dilatation_diff=dil_diff, dilatation=dil_note)


# ---------------------------------------------------------------- main
def main():
    ap = lb.arg_parser(__doc__.split("\n")[0],
                       steps=(200, "NVE steps of the timed run (default 200, env STEPS)"),
                       repeat=(3, "runs per style, interleaved; timings use the fastest "
                                  "(default 3, env REPEAT)"))
    ap.add_argument("--boundary", default="p",
                    help="p (periodic block, default), s (free block) or p,s (both, one after "
                         "the other)")
    ap.add_argument("--cells", type=int, default=16, help="block edge in lattice cells (16)")
    ap.add_argument("--plain", action="store_true",
                    help="also run the plain pd/lps model (timed, its forces not checked)")
    ap.add_argument("--threads", type=int, default=2, metavar="N",
                    help="also run pd/lps/omp compat lps with N threads if the binary has it "
                         "(default 2; 0 = off)")
    ap.add_argument("--tol", type=float, default=1e-8,
                    help="force and dilatation tolerance, max|df| / max|f| (1e-8)")
    ap.add_argument("--etol", type=float, default=1e-8, help="final PotEng tolerance (1e-8)")
    ap.add_argument("--out", default=os.path.join(lb.BENCH, "out"),
                    help="output directory (default bench/out)")
    ap.add_argument("--keep", action="store_true", help="keep the dumps also when checks pass")
    args = ap.parse_args()
    bounds = args.boundary.split(",")
    if args.steps < 1 or args.repeat < 1 or args.cells < 7 or args.threads < 0 or \
            not bounds or any(b not in BOUNDARY for b in bounds):
        sys.exit("ERROR: need -n >= 1, -r >= 1, --cells >= 7, --threads >= 0, --boundary "
                 "p, s or p,s")

    lmp = lb.find_lmp()
    build0 = lb.build_stamp(lmp)
    stamp = datetime.datetime.now().strftime("%Y%m%d-%H%M%S")
    os.makedirs(args.out, exist_ok=True)
    workdir = os.path.join(args.out, f"lps-{stamp}")
    os.makedirs(workdir)
    res_path = os.path.join(args.out, f"lps-{stamp}.txt")
    pair_styles = lb.lmp_styles(lmp, "Pair")
    say = lb.Report()
    failures = []
    threads = args.threads if args.threads and "pd/lps/omp" in pair_styles else 0
    var = variants(args.plain, threads)
    dil_pd = pd_dilatation_compute(lmp)

    la0, l0 = say.header(
        f"PDFRAC LPS benchmark {stamp}: peri/lps vs pd/lps compat lps", lmp, build0,
        f"runs: {args.steps} NVE steps, {args.repeat} runs per style (interleaved: "
        + ", ".join(v[0] for v in var) + ", ...), 1 MPI rank, OMP_NUM_THREADS=1 but for "
        "the threaded style")
    say(f"problem: {args.cells}^3 sc block ({', '.join(BOUNDARY[b] for b in bounds)}), "
        f"a = {A_LAT} m, V = a^3, density {DENSITY:g}, delta = {DELTA:g} m "
        f"(= {DELTA / A_LAT:.4f} a, {PARTNERS} partners per inner node)")
    say(f"         K = {K_BULK:g}, G = {G_SHEAR:g}, s00 = {S00:g}, alpha = {ALPHA:g}; "
        f"dt = {DT:g} s, skin = {SKIN:g} m; displacement {bb.DISP_AMP:g} m, velocity "
        f"{bb.VEL_AMP:g} m/s (smooth fields)")
    if args.threads and not threads:
        say("pd/lps/omp: not in this binary's pair styles, skipped")
    if not pair_styles >= {"peri/lps", "pd/lps"}:
        say("WARNING: `lmp -h` does not list both peri/lps and pd/lps")
    say()

    blocks = {}
    try:
        for b in bounds:
            blocks[b] = bench_block(say, lmp, args, b, var, dil_pd, workdir, failures)
    except (lb.RunFailed, RuntimeError) as e:
        return say.run_failed(e, lmp, build0, res_path)
    say.runs_done()
    note = lb.rebuilt_note(lmp, build0)
    if note:
        failures.append(f"{note}; the runs mix builds, rerun")

    say.summary_head(l0, la0)
    for b, d in blocks.items():
        say(f"  {BOUNDARY[b]} block: peri/lps {d['ms_per_step']['peri']:.3f} ms/step (Pair "
            f"{d['pair_ms_per_step']['peri']:.3f}), pd/lps compat lps "
            f"{d['ms_per_step']['pd']:.3f} ms/step (Pair {d['pair_ms_per_step']['pd']:.3f}); "
            f"ratio Pair {d['ratio_pair']['pd']:.2f}x, whole step {d['ratio']['pd']:.2f}x "
            f"(target >= {TARGET:g}x, reported); forces {d['force_diff']['pd']:.2e}, PotEng "
            f"{d['pe_diff']['pd']:.2e}, dilatation "
            + ("skipped" if d["dilatation_diff"] is None else f"{d['dilatation_diff']:.2e}"))
    say.data.update(steps=args.steps, repeat=args.repeat, cells=args.cells,
                    labels={v[0]: v[3] for v in var}, order=[v[0] for v in var],
                    boundaries=bounds, blocks=blocks, target=TARGET, tol=args.tol,
                    etol=args.etol, threads=threads or None, dilatation_compute=dil_pd)
    return say.finish(failures, "OK: pd/lps compat lps gives peri/lps's forces and energy, "
                                "nothing broke", res_path, workdir, (".f", ".dil"), args.keep)


if __name__ == "__main__":
    sys.exit(main())
