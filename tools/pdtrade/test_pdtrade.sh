#!/bin/bash
# End-to-end test of tools/pdtrade on a tiny crack-branching scene (20 mm x 10 mm plate,
# 7 us, 420..1404 nodes): a 2 x 2 sweep of delta and m, checks of its sweep.csv and plots,
# resume after a real interruption (SIGINT), a run through mpirun -np 2, a timeout, a failing
# run (m = 0: LAMMPS stops with "Divide by 0") reported with its ERROR line and a non-zero exit
# status, the pd/cracktip profile variant on a synthetic thermo table, and a profile with its
# own metrics (examples/j-integral's PDTRADE lines), including a metric the scene never prints,
# and --sweep of another deck variable (G0) with its plot and resume.
# Exit status 0 only if every check holds. About 30-40 s on 2 cores.
# Environment: PYTHON (default /usr/bin/python3), LMP (LAMMPS binary), KEEP=1 keeps the output,
#              SCENE (default examples/crack-branching/in.crack-branching).
set -u
HERE=$(cd "$(dirname "$0")" && pwd)
PY=${PYTHON:-/usr/bin/python3}
SCENE=${SCENE:-$HERE/../../examples/crack-branching/in.crack-branching}
TOOL="$PY $HERE/pdtrade.py $SCENE"
OUT=$(mktemp -d /tmp/pdtrade-test.XXXXXX)
TINY="--var Lx=0.02 --var Ly=0.01 --var tend=7 --var sigma=4e6 --param branch_y=0.5e-3"
GRID="--mode grid --delta 2e-3,1.5e-3 --m 3,4"
FAIL=0
ok()  { echo "ok: $*"; }
bad() { echo "FAILED CHECK: $*"; FAIL=1; }
if [ "$(id -u)" = 0 ]; then export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1; fi
export OMP_NUM_THREADS=1 PYTHONDONTWRITEBYTECODE=1
t0=$(date +%s.%N)

# ---- 1. the sweep, 2 runs at once
echo "== 1. 2 x 2 grid sweep (--jobs 2) into $OUT/a"
$TOOL $GRID $TINY --jobs 2 --out "$OUT/a" --tolerance 0.1 > "$OUT/a.txt" 2>&1
rc=$?; cat "$OUT/a.txt"
[ $rc = 0 ] && ok "sweep exit status 0" || bad "sweep exit status $rc"

# checks of a sweep folder: rows, status, finite numbers, growth of nodes/bonds, files
check_sweep() {  # dir nrows
  "$PY" - "$1" "$2" "$HERE" <<'PYEOF'
import csv, math, os, sys
sys.path.insert(0, sys.argv[3])
import pdtrade
d, n = sys.argv[1], int(sys.argv[2])
rows = list(csv.DictReader(open(os.path.join(d, "sweep.csv"))))
bad = []
if len(rows) != n:
    bad.append(f"{len(rows)} rows, expected {n}")
if list(rows[0].keys()) != pdtrade.all_cols():
    bad.append("columns differ from pdtrade.all_cols()")
for r in rows:
    if r["status"] != "ok":
        bad.append(f"{r['run']} status {r['status']}: {r['error']}")
    # every number finite, except the branching columns of a run whose crack has not
    # branched by tend (branch_time nan: the documented meaning)
    unbranched = not math.isfinite(pdtrade.fnum(r["branch_time"]))
    skip = pdtrade.BRANCH + ["err_" + k for k in pdtrade.BRANCH] if unbranched else []
    for k in pdtrade.NUMERIC + ["err_" + k for k in pdtrade.METRICS]:
        v = pdtrade.fnum(r[k])
        if k not in skip and not math.isfinite(v):
            bad.append(f"{r['run']}: {k} = '{r[k]}' is not a finite number")
    for f in (f"history-{r['run']}.csv", f"path-{r['run']}.csv", r["log"]):
        if not os.path.isfile(os.path.join(d, f)):
            bad.append(f"missing {f}")
val = {(float(r["delta"]), float(r["m"])): r for r in rows}
for key in ("nodes", "bonds"):
    for (dl, m), r in val.items():
        for (dl2, m2), r2 in val.items():
            if (m2 == m and dl2 < dl) or (dl2 == dl and m2 > m):
                if not pdtrade.fnum(r2[key]) > pdtrade.fnum(r[key]):
                    bad.append(f"{key} does not grow from {r['run']} ({r[key]}) to "
                               f"{r2['run']} ({r2[key]})")
for f in ("metrics-vs-delta.png", "metrics-vs-m.png", "error-vs-cost.png", "histories.png"):
    p = os.path.join(d, f)
    if not (os.path.isfile(p) and os.path.getsize(p) > 1000):
        bad.append(f"plot {f} missing or empty")
for b in bad:
    print("   ", b)
sys.exit(1 if bad else 0)
PYEOF
}
check_sweep "$OUT/a" 4 && ok "sweep.csv: 4 rows, all ok, finite numbers, nodes and bonds grow, files and PNGs written" \
  || bad "sweep.csv checks (above)"
grep -Eq "(cheapest run|no run other than the reference is) within 0.1 " "$OUT/a.txt" && ok "tolerance line printed" || bad "no tolerance line"

# ---- 2. the same command again: nothing new runs
echo "== 2. same sweep again (resume: nothing to run)"
cp "$OUT/a/sweep.csv" "$OUT/a-first.csv"
$TOOL $GRID $TINY --jobs 2 --out "$OUT/a" --no-plots > "$OUT/a2.txt" 2>&1
rc=$?; grep -E "runs in the sweep" "$OUT/a2.txt"
"$PY" -c "import json,sys; s=json.load(open('$OUT/a/summary.json')); sys.exit(0 if s['ran']==[] and len(s['skipped'])==4 else 1)" \
  && [ $rc = 0 ] && ok "second invocation ran nothing (4 skipped), exit 0" || bad "second invocation ran runs or failed (rc $rc)"
cut -d, -f1-15 "$OUT/a-first.csv" > "$OUT/x1"; cut -d, -f1-15 "$OUT/a/sweep.csv" > "$OUT/x2"
cmp -s "$OUT/x1" "$OUT/x2" && ok "rows unchanged" || bad "rows changed on a resume with nothing to do"

# ---- 3. a real interruption (SIGINT after the first finished run), then resume
echo "== 3. interrupt (SIGINT) and resume into $OUT/b"
$TOOL $GRID $TINY --out "$OUT/b" --no-plots > "$OUT/b1.txt" 2>&1 &
pid=$!
for _ in $(seq 1 600); do
  n=$( [ -f "$OUT/b/sweep.csv" ] && tail -n +2 "$OUT/b/sweep.csv" | grep -c . || echo 0)
  [ "$n" -ge 1 ] && break
  kill -0 $pid 2>/dev/null || break
  sleep 0.05
done
kill -INT $pid 2>/dev/null
wait $pid; rc=$?
n=$(tail -n +2 "$OUT/b/sweep.csv" | grep -c .)
echo "   interrupted run: exit $rc, $n rows"
if [ "$n" -ge 4 ]; then
  echo "   (all runs finished before the interrupt: removing the last row to simulate one)"
  head -n 4 "$OUT/b/sweep.csv" > "$OUT/b/t" && mv "$OUT/b/t" "$OUT/b/sweep.csv"; n=3
else
  [ $rc = 130 ] && ok "interrupted sweep exits 130" || bad "interrupted sweep exit status $rc (expected 130)"
  grep -q "interrupted after" "$OUT/b1.txt" && ok "interruption reported" || bad "interruption not reported"
fi
$TOOL $GRID $TINY --out "$OUT/b" > "$OUT/b2.txt" 2>&1
rc=$?; grep -E "runs in the sweep" "$OUT/b2.txt"
"$PY" -c "import json,sys; s=json.load(open('$OUT/b/summary.json')); sys.exit(0 if len(s['ran'])==4-$n and len(s['skipped'])==$n else 1)" \
  && [ $rc = 0 ] && ok "resume ran only the $((4 - n)) missing runs" || bad "resume ran the wrong runs (rc $rc)"
check_sweep "$OUT/b" 4 && ok "resumed sweep.csv complete and valid" || bad "resumed sweep.csv checks (above)"

# ---- 4. mpirun -np 2 (delta mode, one run) and a timeout
echo "== 4. --np 2, --timeout"
$TOOL --mode delta --delta 2e-3 --m 3 $TINY --np 2 --out "$OUT/c" --no-plots > "$OUT/c.txt" 2>&1
rc=$?
"$PY" -c "import csv,sys; r=list(csv.DictReader(open('$OUT/c/sweep.csv'))); sys.exit(0 if len(r)==1 and r[0]['status']=='ok' and r[0]['np']=='2' else 1)" \
  && grep -q "2 MPI tasks" "$OUT/c/runs/d0.002-m3/log.lammps" && [ $rc = 0 ] \
  && ok "run through mpirun -np 2 ok" || { tail -5 "$OUT/c.txt"; bad "mpirun -np 2 run (rc $rc)"; }
$TOOL --mode m --delta 1e-3 --m 4 $TINY --var tend=1000 --timeout 1 --out "$OUT/t" --no-plots > "$OUT/t.txt" 2>&1
rc=$?
"$PY" -c "import csv,sys; r=list(csv.DictReader(open('$OUT/t/sweep.csv'))); sys.exit(0 if r[0]['status']=='timeout' else 1)" \
  && [ $rc = 1 ] && ok "timeout reported (status timeout, exit 1)" || bad "timeout not reported (rc $rc)"

# ---- 5. a failing run is reported, the others still run
echo "== 5. failing run (m = 0) into $OUT/f"
$TOOL --mode m --delta 2e-3 --m 0,3 $TINY --out "$OUT/f" > "$OUT/f.txt" 2>&1
rc=$?; sed -n '/^FAILED/,$p' "$OUT/f.txt" | sed 's/^/   (expected) /'
[ $rc = 1 ] && ok "exit status 1 with a failed run" || bad "exit status $rc with a failed run (expected 1)"
grep -q "d0.002-m0: failed: .*ERROR.*Divide by 0" "$OUT/f.txt" && grep -q "^FAILED: 1 run" "$OUT/f.txt" \
  && ok "failed run reported with its ERROR line" || bad "failed run not reported with its ERROR line"
"$PY" -c "
import csv,sys
r={x['run']:x for x in csv.DictReader(open('$OUT/f/sweep.csv'))}
sys.exit(0 if r['d0.002-m0']['status']=='failed' and 'ERROR' in r['d0.002-m0']['error'] and r['d0.002-m3']['status']=='ok' else 1)" \
  && ok "sweep.csv: failed row with the ERROR line, the other run ok" || bad "sweep.csv rows of the failing sweep"
$TOOL --mode m --delta 2e-3 --m 0,3 $TINY --out "$OUT/f" --no-plots > "$OUT/f2.txt" 2>&1
rc=$?
"$PY" -c "import json,sys; s=json.load(open('$OUT/f/summary.json')); sys.exit(0 if s['ran']==['d0.002-m0'] and s['failed']==['d0.002-m0'] else 1)" \
  && [ $rc = 1 ] && ok "second invocation retries only the failed run, still exit 1" || bad "retry of the failed run (rc $rc)"

# ---- 6. the pd/cracktip variant on a synthetic thermo table (no LAMMPS run)
echo "== 6. cracktip profile variant (synthetic thermo)"
"$PY" - "$HERE" <<'PYEOF' && ok "cracktip variant: auto-selected, metrics as given by the columns" || bad "cracktip variant"
import json, math, sys
import numpy as np
sys.path.insert(0, sys.argv[1])
import pdtrade as P
prof = json.load(open(sys.argv[1] + "/profiles/crack-branching.json"))
t = np.linspace(0, 40e-6, 41)
x = np.maximum(0, (t - 5e-6) * 1500.0)
v = np.where(t > 5e-6, 1500.0, 0.0)
bt = np.where(t >= 20e-6, 20e-6, 0.0)
th = {"Step": np.arange(41.0), "v_tus": t * 1e6, "_t": t, "c_tips[1]": 1 + (t >= 20e-6),
      "c_tips[2]": x, "c_tips[3]": x, "c_tips[4]": 0 * t, "c_tips[5]": v,
      "c_tips[6]": np.maximum.accumulate(v), "c_tips[7]": bt, "c_tips[8]": np.where(bt > 0, 0.0225, 0),
      "c_tips[9]": 0 * t, "c_tips[10]": np.where(bt > 0, 30.0, 0), "c_red[2]": x, "c_red[3]": 0 * t}
name, var, tab, src = P.pick_variant(prof, th, None)
ns = dict(delta=1e-3, m=4, dx=2.5e-4, Lx=0.1, dthr=0.35)
prm = {k: P.evaluate(e, ns) for k, e in prof["params"].items()}
met, hist = P.crack_metrics(th, var, name, ns, prm)
exp = dict(tip_speed_max=1500.0, branch_time=20e-6, branch_x=0.0225, branch_angle=30.0,
           crack_length=x[-1], tip_x_final=x[-1])
errs = [f"{k} = {met[k]} (expected {e})" for k, e in exp.items() if not math.isclose(met[k], e, rel_tol=1e-9)]
if name != "cracktip":
    errs.append(f"variant {name}")
if not (1400 < met["tip_speed_mean"] <= 1500.0 * (1 + 1e-9)):
    errs.append(f"tip_speed_mean {met['tip_speed_mean']}")
print("   ", name, {k: round(v, 9) for k, v in met.items()})
for e in errs:
    print("    ", e)
sys.exit(1 if errs else 0)
PYEOF

# ---- 7. a profile with its own metrics: the J-integral scene prints PDTRADE lines
echo "== 7. scalar metrics (examples/j-integral, profile j-integral.json) into $OUT/j"
JPROF="$HERE/profiles/j-integral.json"
$PY "$HERE/pdtrade.py" --profile "$JPROF" --mode delta --delta 6e-3 --m 3 --reference J_ratio=1 \
  --out "$OUT/j" --no-plots > "$OUT/j.txt" 2>&1
rc=$?
"$PY" -c "
import csv, math, sys  # the CSV keeps 6 significant digits
r = list(csv.DictReader(open('$OUT/j/sweep.csv')))
j = [float(r[0][k]) for k in ('J1', 'J2', 'J3', 'J_mean')]
ratio, err = float(r[0]['J_ratio']), float(r[0]['err_J_ratio'])
ok = (len(r) == 1 and r[0]['status'] == 'ok' and all(v > 0 for v in j)
      and abs(j[3] - sum(j[:3]) / 3) < 1e-5 * j[3] and 1.0 < ratio < 1.2
      and math.isclose(err, abs(ratio - 1.0), rel_tol=1e-4))
sys.exit(0 if ok else 1)" && [ $rc = 0 ] \
  && ok "scalar metrics read from the PDTRADE lines, error against the given reference" \
  || { tail -5 "$OUT/j.txt"; bad "scalar metrics (rc $rc)"; }
# a metric the scene does not print fails the run with that message
"$PY" -c "
import json; p = json.load(open('$JPROF')); p['scalars']['J_missing'] = ''
json.dump(p, open('$OUT/jmissing.json', 'w'))"
$PY "$HERE/pdtrade.py" --profile "$OUT/jmissing.json" --mode delta --delta 6e-3 --m 3 \
  --out "$OUT/jm" --no-plots > "$OUT/jm.txt" 2>&1
rc=$?
grep -q "did not print PDTRADE lines for J_missing" "$OUT/jm.txt" && [ $rc = 1 ] \
  && ok "a metric the scene does not print: the run fails and says which" \
  || { tail -5 "$OUT/jm.txt"; bad "missing scalar metric (rc $rc)"; }

# ---- 8. --sweep: a deck variable other than delta and m
echo "== 8. --sweep G0=3.8,7.6 (delta 2 mm, m 3) into $OUT/s"
SW="--mode delta --delta 2e-3 --m 3 $TINY --sweep G0=3.8,7.6"
$TOOL $SW --out "$OUT/s" > "$OUT/s.txt" 2>&1
rc=$?
"$PY" -c "
import csv, sys
r = {x['run']: x for x in csv.DictReader(open('$OUT/s/sweep.csv'))}
a, b = r.get('d0.002-m3-G03.8'), r.get('d0.002-m3-G07.6')
ok = (len(r) == 2 and a and b and a['status'] == b['status'] == 'ok'
      and 'G0=3.8' in a['vars'].split() and 'G0=7.6' in b['vars'].split()
      and a['nodes'] == b['nodes'] and 'G0 7.6' in open('$OUT/s/runs/d0.002-m3-G07.6/command.txt').read())
sys.exit(0 if ok else 1)" && [ $rc = 0 ] && [ -s "$OUT/s/metrics-vs-G0.png" ] && [ ! -e "$OUT/s/metrics-vs-delta.png" ] \
  && ok "--sweep: one run per value, named and passed as -var, metrics-vs-G0.png" \
  || { tail -5 "$OUT/s.txt"; bad "--sweep runs (rc $rc)"; }
$TOOL $SW --out "$OUT/s" --no-plots > "$OUT/s2.txt" 2>&1
rc=$?
"$PY" -c "import json,sys; s=json.load(open('$OUT/s/summary.json')); sys.exit(0 if s['ran']==[] and len(s['skipped'])==2 else 1)" \
  && [ $rc = 0 ] && ok "--sweep: the same command again runs nothing" || bad "--sweep resume (rc $rc)"
$TOOL $SW --var G0=3.8 --out "$OUT/s" --dry-run > "$OUT/s3.txt" 2>&1
rc=$?
[ $rc = 2 ] && grep -q "both given" "$OUT/s3.txt" && ok "--sweep and --var of one name: usage error" \
  || bad "--sweep with --var of the same name (rc $rc)"

t1=$(date +%s.%N)
echo "test_pdtrade: $(awk -v a="$t0" -v b="$t1" "BEGIN { print b - a }") s wall; output in $OUT"
if [ $FAIL = 0 ]; then
  echo "test_pdtrade: all checks passed"
  [ "${KEEP:-0}" = 1 ] || rm -rf "$OUT"
  exit 0
fi
echo "test_pdtrade: FAILED (output kept in $OUT)"
exit 1
