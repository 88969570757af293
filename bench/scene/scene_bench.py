#!/usr/bin/python3
"""PDFRAC scene benchmark: LAMMPS's projectile-cylinder scene (examples/peri-compare), timed
with pair_style peri/pmb and with pair_style pd/bond compat pmb (contact forces on, the default).

One MPI rank per run, OMP_NUM_THREADS=1, one LAMMPS process per run, the timed runs of the two
styles interleaved (pmb, pd, pmb, pd, ...); timings are the fastest of the repeats. Before the
timed runs, one check run per style writes the per-atom damage at steps 0 and N and the positions
at every step up to --track; the checks read them with examples/peri-compare/compare.py's
functions (imported, not copied):
  - broken bonds at step N: peri/pmb's from its damage (sum_i d_i N_i / 2, N_i the family
    size), pd/bond's f_PD_FAMILY[2]; they must be equal (pd/bond's converted damage too);
  - damaged nodes (damage > 1e-9) at step N equal;
  - first contact step (a node pair closer than peri/pmb's contact distance) equal;
  - every timed run ends with the same damaged nodes (and pd/bond broken bonds) as its check
    run (the runs are deterministic on one rank).

Entry point: bench/scene/run.sh. See bench/scene/README.md.
Exit status: 0 = all checks hold, 1 = a check failed, 2 = a LAMMPS run failed.
"""

import datetime
import os
import sys

sys.dont_write_bytecode = True    # no __pycache__ next to the imported modules

import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.dirname(HERE))
import lmpbench as lb  # noqa: E402  (bench/lmpbench.py)

EXAMPLE, INPUT = lb.example_input("peri-compare")
sys.path.insert(0, EXAMPLE)
import compare as pc  # noqa: E402  (examples/peri-compare/compare.py)

NAMES = {"pmb": "peri/pmb", "pd": "pd/bond compat pmb"}


def cpu_use(r):
    return "?" if r["cpu_use"] is None else f"{r['cpu_use']:.0f} %"


def lmp_args(lmp, style, log, extra):
    return [lmp, "-nocite", "-in", INPUT, "-log", log, "-screen", "none",
            "-var", "style", style] + extra


def main():
    ap = lb.arg_parser(__doc__.split("\n\n")[0],
                       steps=(1000, "steps per run (default 1000 = the example, env STEPS)"),
                       repeat=(3, "timed runs per style, interleaved; the fastest counts "
                                  "(default 3)"))
    ap.add_argument("--track", type=int, default=None,
                    help="check runs dump positions every step up to this one to find the first "
                         "contact (default min(steps, 500), as compare.py)")
    ap.add_argument("--contact", default="auto",
                    help="pd/bond contact keyword value (default auto = compat pmb's default, "
                         "contact on)")
    ap.add_argument("--no-check-runs", action="store_true",
                    help="skip the check runs (only the timed runs' thermo is compared)")
    ap.add_argument("--keep", action="store_true", help="keep the check runs' dumps")
    ap.add_argument("--out", default=os.path.join(lb.BENCH, "out", "scene"),
                    help="output folder (default bench/out/scene)")
    args = ap.parse_args()
    if args.steps < 1 or args.repeat < 1:
        sys.exit("ERROR: -n and -r must be positive")
    track = min(args.steps, 500) if args.track is None else min(args.track, args.steps)

    lmp = lb.find_lmp()
    build0 = lb.build_stamp(lmp)
    stamp = datetime.datetime.now().strftime("%Y%m%d-%H%M%S")
    work = os.path.join(args.out, f"scene-{stamp}")
    os.makedirs(work, exist_ok=True)
    say = lb.Report()
    failures = []

    la0, l0 = say.header(f"PDFRAC scene benchmark {stamp}: examples/peri-compare/in.peri-compare",
                         lmp, build0,
                         f"runs: {args.steps} steps, 1 MPI rank, OMP_NUM_THREADS=1, {args.repeat} "
                         f"timed runs per style (interleaved, fastest counts), pd/bond contact: "
                         f"{args.contact}")
    say()

    common = ["-var", "nsteps", str(args.steps), "-var", "contact", args.contact]
    check = {}
    runs = {"pmb": [], "pd": []}
    try:
        # ---------------------------------------------- check runs (dumps, not timed)
        if not args.no_check_runs:
            cdir = os.path.join(work, "check")
            os.makedirs(cdir, exist_ok=True)
            for s in ("pmb", "pd"):
                log = os.path.join(cdir, f"log.{s}")
                extra = common + ["-var", "dump", "1", "-var", "fine", "0",
                                  "-var", "coarse", str(args.steps),
                                  "-var", "track", str(track), "-var", "out", cdir]
                text, wall = lb.run_lmp(lmp_args(lmp, s, log, extra), cdir, log,
                                        f"{NAMES[s]} check run")
                check[s] = lb.parse_log(text)
                say(f"check run {NAMES[s]:20s}: {wall:6.2f} s wall (dumps at steps 0 and "
                    f"{args.steps}, positions every step to {track})")
        # ---------------------------------------------- timed runs
        for k in range(args.repeat):
            for s in ("pmb", "pd"):
                log = os.path.join(work, f"log.{s}.{k}")
                text, wall = lb.run_lmp(lmp_args(lmp, s, log, common + ["-var", "dump", "0"]),
                                        work, log, f"{NAMES[s]} timed run {k}")
                r = lb.parse_log(text)
                r["wall"], r["log"] = wall, log
                runs[s].append(r)
                say(f"timed run {k} {NAMES[s]:20s}: loop {r['loop']:8.3f} s "
                    f"({1e3 * r['loop'] / max(r['steps'], 1):7.3f} ms/step), {wall:6.2f} s wall, "
                    f"{cpu_use(r)} CPU use")
    except lb.RunFailed as e:
        return say.run_failed(e, lmp, build0, os.path.join(args.out, f"scene-{stamp}.txt"))
    say.runs_done()
    say()

    note = lb.rebuilt_note(lmp, build0)
    if note:
        failures.append(f"{note}; the runs mix builds, rerun")
    # ---------------------------------------------- sanity of the timed runs
    for s in ("pmb", "pd"):
        for k, r in enumerate(runs[s]):
            if r["steps"] != args.steps or r["procs"] != 1:
                failures.append(f"{NAMES[s]} run {k}: loop reports {r['steps']} steps on "
                                f"{r['procs']} procs")

    # ---------------------------------------------- timing summary
    best = {s: min(runs[s], key=lambda r: r["loop"]) for s in runs}
    natoms = best["pd"]["atoms"]
    say(f"timing (fastest of {args.repeat}; {natoms} nodes, {args.steps} steps):")
    say(f"  {'':20s} {'loop (s)':>10s} {'ms/step':>9s} {'Pair (s)':>10s} {'memory/rank (MB)':>17s}"
        f" {'neigh builds':>12s} {'all runs, ms/step':>s}")
    for s in ("pmb", "pd"):
        r = best[s]
        allr = " ".join(f"{1e3 * x['loop'] / args.steps:.3f}" for x in runs[s])
        mem = f"{r['mem'][2]:.2f}" if r["mem"] else "?"
        say(f"  {NAMES[s]:20s} {r['loop']:10.4f} {1e3 * r['loop'] / args.steps:9.4f} "
            f"{r['breakdown']['Pair'][1]:10.4f} {mem:>17s} {r['neigh_builds']!s:>12s} {allr}")
    for s in ("pmb", "pd"):
        say(f"  breakdown {NAMES[s]} ({cpu_use(best[s])} CPU use; log "
            f"{os.path.relpath(best[s]['log'], lb.REPO)}):")
        lb.fmt_breakdown(say, best[s]["breakdown"], best[s]["loop"], minmax=False)
    lp, ld = best["pmb"]["loop"], best["pd"]["loop"]
    pp, pd_ = best["pmb"]["breakdown"]["Pair"][1], best["pd"]["breakdown"]["Pair"][1]
    med = np.median([a["loop"] / b["loop"] for a, b in zip(runs["pmb"], runs["pd"])])
    say(f"  speed ratio peri/pmb / pd/bond (> 1: pd/bond faster): loop {lp / ld:.2f}x, "
        f"Pair only {pp / pd_:.2f}x (median of the interleaved run pairs, loop: {med:.2f}x)")
    say()

    # ---------------------------------------------- checks
    def final(r, col):
        rows = [t for t in r["thermo"] if int(t["Step"]) == args.steps]
        return rows[-1].get(col) if rows else None

    say("checks:")
    if check:
        cdir = os.path.join(work, "check")
        dumps = {s: pc.read_dump(os.path.join(cdir, f"dump.{s}.lammpstrj")) for s in check}
        x0 = dumps["pmb"][0][:, 1:4]
        if not np.array_equal(x0, dumps["pd"][0][:, 1:4]):
            failures.append("the two check runs do not start from the same nodes")
        fam = pc.Families(x0)
        dp, dd = dumps["pmb"][args.steps][:, 7], dumps["pd"][args.steps][:, 7]
        kp = dp * fam.N
        nk_pmb = int(np.round(kp).sum()) // 2
        kint = float(np.abs(kp - np.round(kp)).max())
        kd, amb, _ = fam.split_broken_weight(dd * fam.W)
        nk_pd_conv = int(kd.sum()) // 2
        nk_pd = final(check["pd"], "f_PD_FAMILY[2]")
        nk_pd = None if nk_pd is None else int(nk_pd)
        ok = nk_pd == nk_pmb and nk_pd_conv == nk_pmb and amb == 0 and kint < 1e-6
        say(f"  broken bonds at step {args.steps} ({fam.nbonds} bonds): peri/pmb {nk_pmb} "
            f"(from its damage), pd/bond {nk_pd} (f_PD_FAMILY[2]), {nk_pd_conv} (from its damage)"
            f"  {'OK' if ok else 'FAIL'}")
        if not ok:
            failures.append(f"broken bonds at step {args.steps}: peri/pmb {nk_pmb}, pd/bond "
                            f"{nk_pd} (f_PD_FAMILY[2]) / {nk_pd_conv} (damage; {amb} ambiguous "
                            f"splits; peri/pmb counts off integers by {kint:.2g})")
        nd = {s: int(np.count_nonzero(d > 1e-9)) for s, d in (("pmb", dp), ("pd", dd))}
        ok = nd["pmb"] == nd["pd"]
        say(f"  damaged nodes at step {args.steps}: peri/pmb {nd['pmb']}, pd/bond {nd['pd']}"
            f"  {'OK' if ok else 'FAIL'}")
        if not ok:
            failures.append(f"damaged nodes at step {args.steps}: {nd['pmb']} vs {nd['pd']}")
        fc = {}
        for s in ("pmb", "pd"):
            fc[s] = pc.first_contact(cdir, s, dumps[s], x0)   # (step, free until, closest, src)
        ok = fc["pmb"][0] == fc["pd"][0]
        desc = {s: (f"step {fc[s][0]}" if fc[s][0] is not None else
                    f"none up to step {fc[s][1]}") for s in fc}
        say(f"  first contact (r < min(0.9 r0, 1.35 a), positions every step to {track}): "
            f"peri/pmb {desc['pmb']}, pd/bond {desc['pd']}  {'OK' if ok else 'FAIL'}")
        if not ok:
            failures.append(f"first contact: peri/pmb {desc['pmb']}, pd/bond {desc['pd']}")
        if fc["pmb"][0] is None and fc["pd"][0] is None:
            say("    (no contact within the tracked steps; in the full scene it starts at step 273)")
        # timed runs = check runs (deterministic on one rank)
        bad = []
        for s in ("pmb", "pd"):
            ref = (final(check[s], "c_sum"), final(check[s], "f_PD_FAMILY[2]"))
            for k, r in enumerate(runs[s]):
                got = (final(r, "c_sum"), final(r, "f_PD_FAMILY[2]"))
                if got != ref:
                    bad.append(f"{NAMES[s]} run {k}: damaged nodes / broken bonds {got}, "
                               f"check run {ref}")
        say(f"  timed runs end like their check runs (damaged nodes, broken bonds): "
            f"{'OK' if not bad else 'FAIL'}")
        failures += bad
        if not args.keep and not failures:
            for s in ("pmb", "pd"):
                for f in (f"dump.{s}.lammpstrj", f"track.{s}.lammpstrj.gz"):
                    p = os.path.join(cdir, f)
                    if os.path.exists(p):
                        os.remove(p)
    else:
        # no dumps: compare what the thermo output has (damaged nodes c_sum)
        a, b = final(best["pmb"], "c_sum"), final(best["pd"], "c_sum")
        ok = a == b and a is not None
        say(f"  damaged nodes at step {args.steps} (thermo c_sum): peri/pmb {a}, pd/bond {b}"
            f"  {'OK' if ok else 'FAIL'}")
        say(f"  pd/bond broken bonds (f_PD_FAMILY[2]) {final(best['pd'], 'f_PD_FAMILY[2]')}; "
            f"broken bonds of peri/pmb and first contact not checked (--no-check-runs)")
        if not ok:
            failures.append(f"damaged nodes at step {args.steps}: {a} vs {b}")

    say()
    say.summary_head(l0, la0)
    say(f"  peri/pmb {1e3 * lp / args.steps:.3f} ms/step, pd/bond {1e3 * ld / args.steps:.3f} "
        f"ms/step ({args.steps} steps, fastest of {args.repeat}); ratio loop {lp / ld:.2f}x, "
        f"Pair {pp / pd_:.2f}x")
    mp, md = best["pmb"]["mem"], best["pd"]["mem"]
    if mp and md:
        say(f"  memory per rank (LAMMPS estimate, max over ranks): peri/pmb {mp[2]:.2f} MB, "
            f"pd/bond {md[2]:.2f} MB")
    say.data.update(steps=args.steps, repeat=args.repeat, nodes=natoms,
                    ms_per_step={s: 1e3 * best[s]["loop"] / args.steps for s in best},
                    pair_ms_per_step={s: 1e3 * best[s]["breakdown"]["Pair"][1] / args.steps
                                      for s in best},
                    ratio=lp / ld, ratio_pair=pp / pd_, ratio_median=float(med),
                    mem_mb={s: best[s]["mem"][2] if best[s]["mem"] else None for s in best})
    say.verdict(failures, "OK: all checks hold")
    res = os.path.join(args.out, f"scene-{stamp}.txt")
    say.write(res)
    print(f"results: {res} (logs in {work})")
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
