#!/usr/bin/python3
"""PDFRAC MPI benchmark: parallel efficiency of examples/crack-branching on 1 and 2 MPI ranks.

Runs examples/crack-branching/in.crack-branching unchanged (through a two-line wrapper input
that includes it and then writes the final damage at full precision) with `mpirun -np 1` and
`mpirun -np 2`, OMP_NUM_THREADS=1, the runs interleaved (1, 2, 1, 2, ...), each in its own
folder. Timings are the fastest of the repeats; the loop time of a run is the sum of the
`Loop time of` lines of its run segments (the input runs in segments up to its snapshot
times), the breakdown the sum of each section's min / avg / max over the segments.

Reports the loop time on each rank count, efficiency = T1 / (2 T2) (loop and Pair only), the
breakdown with min / avg / max over ranks, memory per rank, and checks that every run agrees
with the first 1-rank run: broken bonds in every thermo row, and the final damage per node id
(full-precision dump, |d - d_ref| <= --dtol, default 1e-9; the example's own %.6g dump
damage.final.crack-branching is compared too, to one unit in its 6th significant digit).

Entry point: bench/mpi/run.sh. See bench/mpi/README.md.
Exit status: 0 = all checks hold, 1 = a check failed, 2 = a LAMMPS run failed.
"""

import datetime
import os
import sys

sys.dont_write_bytecode = True    # no __pycache__ next to the imported modules

import numpy as np
from scipy.spatial import cKDTree

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.dirname(HERE))
import lmpbench as lb  # noqa: E402  (bench/lmpbench.py)

EXAMPLE, INPUT = lb.example_input("crack-branching")
OWN_DUMP = "damage.final.crack-branching"     # written by the example (id x y c_dmg, %.6g)
FULL_DUMP = "damage.full"                     # written by the wrapper (%.17g)
BROKEN_COLS = ("c_bonds[2]", "f_PD_FAMILY[2]", "v_broken")


def wrapper_text():
    return (f"# bench/mpi wrapper: the example unchanged, then its final damage at full precision\n"
            f"include {INPUT}\n"
            f"write_dump all custom {FULL_DUMP} id x y c_dmg modify sort id "
            f"format float %.17g\n")


def read_damage(path):
    """(ids, positions (n, 2), damage) sorted by id from a LAMMPS custom dump of id x y c_dmg"""
    with open(path) as fh:
        lines = fh.readlines()
    n = int(lines[3])
    data = np.array(" ".join(lines[9:9 + n]).split(), dtype=float).reshape(n, -1)
    order = np.argsort(data[:, 0])
    return data[order, 0].astype(np.int64), data[order, 1:3], data[order, -1]


def match_nodes(x_ref, x):
    """index map m with x[m[i]] the node at x_ref[i] (nearest final position), the largest
    matching distance, and the node spacing; None if the match is not one-to-one or a match
    is farther than a quarter of the node spacing. create_atoms numbers the nodes rank by
    rank, so a node's id is not the same on 1 and 2 ranks; its position (to round-off) is."""
    spacing = np.median(cKDTree(x_ref).query(x_ref, k=2)[0][:, 1])
    dist, m = cKDTree(x).query(x_ref)
    if len(np.unique(m)) != len(m) or dist.max() > 0.25 * spacing:
        return None, dist.max(), spacing
    return m, dist.max(), spacing


def broken_series(res):
    """{step: broken bonds} from the thermo rows, and the column used"""
    for col in BROKEN_COLS:
        rows = {int(t["Step"]): t[col] for t in res["thermo"] if col in t}
        if rows:
            return rows, col
    return {}, None


def cpu_use(r):
    """LAMMPS's % CPU use (100 % per rank = the ranks had their cores)"""
    return "?" if r["cpu_use"] is None else f"{r['cpu_use']:.0f} %"


def fmt_int(v):
    return "none" if v is None else f"{int(v)}"


def main():
    ap = lb.arg_parser(__doc__.split("\n\n")[0],
                       repeat=(2, "runs per rank count, interleaved; the fastest counts "
                                  "(default 2)"))
    ap.add_argument("-var", dest="var", nargs="+", action="append", default=[],
                    metavar=("NAME", "VALUE"),
                    help="passed to lmp as -var NAME VALUE... (repeatable), e.g. -var tend 10; "
                         "images defaults to 0 here, outdir to . (the run's folder)")
    ap.add_argument("--np", type=int, default=2, help="ranks of the parallel run (default 2)")
    ap.add_argument("--dtol", type=float, default=1e-9,
                    help="max |damage difference| per node (default 1e-9)")
    ap.add_argument("--keep", action="store_true", help="keep the damage dumps")
    ap.add_argument("--out", default=os.path.join(lb.BENCH, "out", "mpi"),
                    help="output folder (default bench/out/mpi)")
    args = ap.parse_args()
    if args.repeat < 1 or args.np < 2:
        sys.exit("ERROR: -r must be >= 1 and --np >= 2")
    for v in args.var:
        if len(v) < 2:
            sys.exit(f"ERROR: -var needs a name and a value, got {v}")
    if not any(v[0] == "images" for v in args.var):
        args.var.insert(0, ["images", "0"])
    if not any(v[0] == "outdir" for v in args.var):   # the example's files in the run folder
        args.var.insert(0, ["outdir", "."])
    varargs = [w for v in args.var for w in ["-var"] + v]

    lmp = lb.find_lmp()
    build0 = lb.build_stamp(lmp)
    mpirun = os.environ.get("MPIRUN", "mpirun")
    stamp = datetime.datetime.now().strftime("%Y%m%d-%H%M%S")
    work = os.path.join(args.out, f"mpi-{stamp}")
    os.makedirs(work, exist_ok=True)
    wrapper = os.path.join(work, "in.wrapper")
    with open(wrapper, "w") as fh:
        fh.write(wrapper_text())
    say = lb.Report()
    failures = []
    nps = (1, args.np)

    la0, l0 = say.header(f"PDFRAC MPI benchmark {stamp}: examples/crack-branching/in.crack-branching",
                         lmp, build0,
                         f"runs: 1 and {args.np} MPI ranks, OMP_NUM_THREADS=1, {args.repeat} runs "
                         f"per rank count (interleaved, fastest counts); lmp {' '.join(varargs)}",
                         lmp_extra=f"; mpirun: {mpirun}")
    if args.np > (os.cpu_count() or 1):
        say(f"WARNING: {args.np} ranks on {os.cpu_count()} cores (oversubscribed)")
    say()

    runs = {n: [] for n in nps}
    try:
        for k in range(args.repeat):
            for n in nps:
                rdir = os.path.join(work, f"np{n}-{k}")
                os.makedirs(rdir, exist_ok=True)
                log = os.path.join(rdir, "log.lammps")
                cmd = [mpirun, "-np", str(n)]
                if n > (os.cpu_count() or 1):
                    cmd.append("--oversubscribe")
                cmd += [lmp, "-nocite", "-in", wrapper, "-log", log, "-screen", "none"] + varargs
                text, wall = lb.run_lmp(cmd, rdir, log, f"{n}-rank run {k}")
                r = lb.parse_log(text)
                r.update(wall=wall, log=log, dir=rdir)
                runs[n].append(r)
                say(f"run {k} on {n} rank(s): loop {r['loop']:8.3f} s over {r['steps']} steps in "
                    f"{len([s for s in r['segments'] if s['steps'] > 0])} segments "
                    f"({1e3 * r['loop'] / max(r['steps'], 1):.3f} ms/step), {wall:.2f} s wall, "
                    f"{cpu_use(r)} CPU use")
    except lb.RunFailed as e:
        return say.run_failed(e, lmp, build0, os.path.join(args.out, f"mpi-{stamp}.txt"))
    say.runs_done()
    say()

    note = lb.rebuilt_note(lmp, build0)
    if note:
        failures.append(f"{note}; the runs mix builds, rerun")
    ref = runs[1][0]
    for n in nps:
        for k, r in enumerate(runs[n]):
            if r["procs"] != n or r["steps"] != ref["steps"] or r["atoms"] != ref["atoms"]:
                failures.append(f"{n}-rank run {k}: loop reports {r['steps']} steps, {r['atoms']} "
                                f"atoms on {r['procs']} procs (reference: {ref['steps']} steps, "
                                f"{ref['atoms']} atoms)")

    # ---------------------------------------------- timings
    best = {n: min(runs[n], key=lambda r: r["loop"]) for n in nps}
    t1, t2 = best[1]["loop"], best[args.np]["loop"]
    p1, p2 = best[1]["breakdown"]["Pair"][1], best[args.np]["breakdown"]["Pair"][1]
    eff = t1 / (args.np * t2)
    effp = p1 / (args.np * p2)
    say(f"timing (fastest of {args.repeat}; {ref['atoms']} nodes, {ref['steps']} steps):")
    for n in nps:
        r = best[n]
        allr = ", ".join(f"{x['loop']:.3f}" for x in runs[n])
        mem = (f"{r['mem'][0]:.2f} / {r['mem'][1]:.2f} / {r['mem'][2]:.2f} MB" if r["mem"]
               else "?")
        say(f"  {n} rank(s): loop {r['loop']:.4f} s = {1e3 * r['loop'] / r['steps']:.4f} ms/step "
            f"(all runs: {allr} s), wall {r['wall']:.2f} s, {cpu_use(r)} CPU use, memory per rank min/avg/max {mem}")
        say(f"    breakdown (sums over the run segments; log "
            f"{os.path.relpath(r['log'], lb.REPO)}):")
        lb.fmt_breakdown(say, r["breakdown"], r["loop"], minmax=True)
    say(f"  efficiency T1 / ({args.np} T{args.np}): loop {100 * eff:.1f} %, Pair only "
        f"{100 * effp:.1f} % (speed-up {t1 / t2:.2f}x on {args.np} ranks)")
    say()

    # ---------------------------------------------- checks
    say("checks (every run against 1-rank run 0):")
    ref_b, col = broken_series(ref)
    if not ref_b:
        failures.append("no broken-bond column (" + ", ".join(BROKEN_COLS) + ") in the thermo "
                        "output")
    last = max(ref_b) if ref_b else None
    for fname, tol in ((FULL_DUMP, args.dtol), (OWN_DUMP, args.dtol)):
        if not os.path.exists(os.path.join(ref["dir"], fname)):
            say(f"  {fname}: not written by the input, not compared")
            if fname == FULL_DUMP:
                failures.append(f"{fname} missing in {ref['dir']}")
            continue
        ids0, x0, d0 = read_damage(os.path.join(ref["dir"], fname))
        for n in nps:
            for k, r in enumerate(runs[n]):
                if r is ref:
                    continue
                path = os.path.join(r["dir"], fname)
                if not os.path.exists(path):
                    failures.append(f"{n}-rank run {k}: {fname} missing")
                    continue
                ids, x, d = read_damage(path)
                m, dmatch, spacing = match_nodes(x0, x)
                if m is None:
                    failures.append(f"{n}-rank run {k}: {fname}: nodes cannot be matched by "
                                    f"position (largest distance {dmatch:.3g} m, spacing "
                                    f"{spacing:.3g} m)")
                    continue
                nid = int(np.count_nonzero(ids[m] != ids0))
                d = d[m]
                diff = np.abs(d - d0)
                lim = tol
                if fname == OWN_DUMP:     # %.6g: one unit in the 6th significant digit
                    mag = np.floor(np.log10(np.maximum(np.abs(d0), 1e-300)))
                    lim = np.maximum(tol, 1.01 * 10.0 ** (mag - 5))
                nbad = int(np.count_nonzero(diff > lim))
                ok = nbad == 0
                say(f"  {n}-rank run {k}: {fname}: {len(ids)} nodes matched by final position "
                    f"(max distance {dmatch:.2g} m; {nid} have another id)")
                say(f"    final damage max |d - d_ref| "
                    f"{diff.max():.3g}, {nbad} nodes over "
                    f"{'%g' % tol if fname == FULL_DUMP else 'one unit in the 6th digit'}"
                    f", damaged nodes {int(np.count_nonzero(d > 1e-9))} / "
                    f"{int(np.count_nonzero(d0 > 1e-9))}  {'OK' if ok else 'FAIL'}")
                if not ok:
                    failures.append(f"{n}-rank run {k}: final damage differs from 1-rank run 0 "
                                    f"at {nbad} nodes (max {diff.max():.3g}, {fname})")
    for n in nps:
        for k, r in enumerate(runs[n]):
            if r is ref:
                continue
            b, _ = broken_series(r)
            common = sorted(set(b) & set(ref_b))
            diff = [st for st in common if b[st] != ref_b[st]]
            ok = not diff and last in b
            say(f"  {n}-rank run {k}: broken bonds ({col}) at step {last}: {fmt_int(b.get(last))} vs "
                f"{fmt_int(ref_b.get(last))}; {len(common)} thermo rows compared, {len(diff)} differ"
                f"  {'OK' if ok else 'FAIL'}")
            if not ok:
                failures.append(f"{n}-rank run {k}: broken bonds differ from 1-rank run 0"
                                + (f" first at step {diff[0]} ({b[diff[0]]} vs {ref_b[diff[0]]})"
                                   if diff else f" (no row at step {last})"))

    say()
    say.summary_head(l0, la0)
    say(f"  loop time 1 rank {t1:.3f} s, {args.np} ranks {t2:.3f} s ({ref['steps']} steps, fastest "
        f"of {args.repeat}); efficiency {100 * eff:.1f} % (Pair only {100 * effp:.1f} %)")
    if ref_b:
        say(f"  broken bonds at the end: {int(ref_b[last])} ({col})")
    say.data.update(np=args.np, repeat=args.repeat, nodes=ref["atoms"], steps=ref["steps"],
                    lmp_vars=varargs, loop_1=t1, loop_n=t2,
                    ms_per_step_1=1e3 * t1 / ref["steps"], ms_per_step_n=1e3 * t2 / ref["steps"],
                    efficiency=eff, efficiency_pair=effp, speedup=t1 / t2,
                    mem_mb={str(n): best[n]["mem"][2] if best[n]["mem"] else None for n in nps},
                    broken=int(ref_b[last]) if ref_b else None)
    say.verdict(failures, "OK: all checks hold")
    res = os.path.join(args.out, f"mpi-{stamp}.txt")
    say.write(res)
    if not failures and not args.keep:
        for n in nps:
            for r in runs[n]:
                for fname in (FULL_DUMP, OWN_DUMP):
                    p = os.path.join(r["dir"], fname)
                    if os.path.exists(p):
                        os.remove(p)
    print(f"results: {res} (logs in {work})")
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
