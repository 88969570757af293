#!/usr/bin/python3
"""PDFRAC bench/run-all.sh's summary: the key numbers of one run of every benchmark as markdown
tables (for doc/performance.rst).

Reads the folder that bench/run-all.sh wrote: parts.tsv (one line per part: name, exit
status, wall seconds, load average before and after, the command) and each part's captured
output <part>.out, which names the part's result: the block, LPS, scene and MPI benchmarks' JSON
(next to their result .txt), bench/ideal's log, the growth benchmark's CSV.
Usage: bench/summary.py DIR OUT.md
"""

import csv
import json
import os
import platform
import re
import statistics
import subprocess
import sys

sys.dont_write_bytecode = True

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)
sys.path.insert(0, os.path.join(HERE, "growth"))
import lmpbench as lb  # noqa: E402
import growth as gr  # noqa: E402  (its fits, not its runs)


def fmt(v, f=".3g", none="-"):
    return none if v is None else format(v, f)


def table(head, rows):
    out = ["| " + " | ".join(head) + " |", "|" + "---|" * len(head)]
    out += ["| " + " | ".join(str(c) for c in r) + " |" for r in rows]
    return out + [""]


def result_of(out_text, pattern):
    m = re.findall(pattern, out_text, re.M)
    return m[-1] if m else None


def load_json(out_text):
    txt = result_of(out_text, r"^results: (\S+\.txt)")
    if not txt:
        return None, None
    path = os.path.splitext(txt)[0] + ".json"
    if not os.path.exists(path):
        return None, txt
    with open(path) as fh:
        return json.load(fh), txt


def rel(p):
    return os.path.relpath(p, lb.REPO) if p else "-"


def machine_lines():
    mem = "?"
    try:
        with open("/proc/meminfo") as fh:
            mem = f"{int(fh.readline().split()[1]) / 2**20:.0f} GiB"
    except (OSError, ValueError, IndexError):
        pass
    osname = "?"
    try:
        with open("/etc/os-release") as fh:
            osname = dict(l.rstrip("\n").split("=", 1) for l in fh if "=" in l).get(
                "PRETTY_NAME", "?").strip('"')
    except OSError:
        pass
    lmp = lb.default_lmp() or "lmp"
    comp = "?"
    try:
        h = subprocess.run([lmp, "-h"], stdout=subprocess.PIPE, stderr=subprocess.DEVNULL,
                           text=True, env=lb.lmp_env(), timeout=60).stdout
        m = re.search(r"^Compiler: (.*)$", h, re.M)
        comp = m.group(1) if m else "?"
        m = re.search(r"^Large-scale Atomic/Molecular Massively Parallel Simulator - (.*)$", h,
                      re.M)
        if m:
            comp = f"LAMMPS {m.group(1).strip()}, {comp}"
    except (OSError, subprocess.TimeoutExpired):
        pass
    try:
        rev = subprocess.run(["git", "-C", lb.REPO, "describe", "--always", "--dirty"],
                             stdout=subprocess.PIPE, stderr=subprocess.DEVNULL,
                             text=True).stdout.strip() or "?"
    except OSError:
        rev = "?"
    return [f"- machine: {lb.machine_line()}, {mem} memory, {osname}, kernel "
            f"{platform.release()}",
            f"- build: {lmp} ({lb.build_line(lb.build_stamp(lmp))}); {comp}",
            f"- source: git {rev}"]


# ---------------------------------------------------------------- the parts
def block_section(d, txt):
    L = [f"## Block: periodic 16^3 sc block, peri/pmb vs pd/bond compat pmb", ""]
    if d is None:
        return L + no_result(txt)
    keys = d.get("order") or list(d["labels"])
    L.append(f"{d['nodes']} nodes, {d['bonds']} bonds (each counted once), {d['steps']} steps, "
             f"1 MPI rank, fastest of {d['repeat']} interleaved runs; result "
             f"`{rel(d['result'])}`.")
    L.append("")
    rows = [["time per step (ms)"] + [fmt(d["ms_per_step"][k], ".3f") for k in keys],
            ["Pair per step (ms)"] + [fmt(d["pair_ms_per_step"][k], ".3f") for k in keys],
            ["bond updates per second (M)"] + [fmt(d["bond_updates_per_s"][k] / 1e6, ".1f")
                                               for k in keys],
            ["memory per rank (MB, LAMMPS)"] + [fmt(d["mem_mb"][k], ".4g") for k in keys],
            ["bytes per bond (total)"] + [fmt(d["bytes_per_bond"][k], ".1f") for k in keys],
            [f"bytes per bond above the no-bond baseline ({d['mem_baseline_mb']:.4g} MB)"]
            + [fmt(d["bytes_per_bond_above_baseline"][k], ".1f") for k in keys]]
    L += table([""] + [d["labels"][k] for k in keys], rows)
    rows = [["speed ratio pd/bond vs peri/pmb (loop)", f"{d['ratio']:.2f}x "
             f"(median {d['ratio_median']:.2f}x)", ">= 10x"],
            ["speed ratio, Pair time only", f"{d['ratio_pair']:.2f}x", ""],
            ["bytes per bond above baseline, pd/bond",
             f"{d['bytes_per_bond_above_baseline']['pd']:.1f}", "<= 12"],
            ["worst force difference pd/bond vs peri/pmb", f"{d['force_diff']:.2e}", "<= 1e-8"]]
    if d.get("threads"):
        T = d["threads"]
        rows += [[f"speed-up {T} threads vs 1 thread (pd/bond/omp, loop)",
                  f"{d['thread_speedup']:.2f}x (median {d['thread_speedup_median']:.2f}x)",
                  ">= 1.8x" if T == 2 else ""],
                 ["speed-up, Pair time only", f"{d['thread_speedup_pair']:.2f}x", ""],
                 [f"thread efficiency (speed-up / {T})", f"{100 * d['thread_efficiency']:.1f} % "
                  f"(Pair {100 * d['thread_efficiency_pair']:.1f} %)", ""],
                 [f"LAMMPS's step without bonds, 1 / {T} threads; whole-step speed-up a {T}x "
                  "Pair would allow",
                  f"{d['zero_ms_1']:.3f} / {d['zero_ms_T']:.3f} ms; "
                  f"{d['thread_speedup_bound']:.2f}x" if "zero_ms_1" in d else "not measured",
                  ""],
                 [f"pd/bond on {T} MPI ranks vs 1 rank (loop; Pair of the slowest rank)",
                  f"{d['ranks_speedup']:.2f}x (median {statistics.median(d['ranks_rounds']):.2f}x; "
                  f"Pair {d['ranks_speedup_pair']:.2f}x)" if "ranks_speedup" in d
                  else "not measured", ""],
                 ["pd/bond/omp 1 thread vs pd/bond (overhead, loop)",
                  f"{100 * d['omp1_overhead']:+.1f} % (median {100 * d['omp1_overhead_median']:+.1f} "
                  f"%; Pair {100 * d['omp1_overhead_pair']:+.1f} %)", ""],
                 ["worst force difference pd/bond/omp vs pd/bond / vs peri/pmb",
                  "; ".join(f"{T if k != 'omp1' else 1} thread(s) {v[0]:.1e} / {v[1]:.1e}"
                            for k, v in sorted(d["force_diff_omp"].items(),
                                               key=lambda kv: kv[0] != "omp1")),
                  "<= 1e-8"]]
    L += table(["", "measured", "target"], rows)
    return L + checks_line(d)


def lps_section(d, txt):
    head = ["## LPS: 16^3 sc block, peri/lps vs pd/lps compat lps", ""]
    if d is None:
        return head + no_result(txt)
    keys = d["order"]
    L = head + [f"{d['steps']} steps, 1 MPI rank, fastest of {d['repeat']} interleaved runs; "
                f"result `{rel(d['result'])}`.", ""]
    names = dict(p="periodic", s="free")
    for b in d["boundaries"]:
        x = d["blocks"][b]
        rows = [[f"{names[b]} block: {x['nodes']} nodes, {x['bonds']} bonds"] + [""] * len(keys),
                ["time per step (ms)"] + [fmt(x["ms_per_step"][k], ".3f") for k in keys],
                ["Pair per step (ms)"] + [fmt(x["pair_ms_per_step"][k], ".3f") for k in keys],
                ["speed ratio peri/lps / style, Pair (target >= "
                 f"{d['target']:g}x for compat lps)", ""]
                + [f"{x['ratio_pair'][k]:.2f}x" for k in keys[1:]],
                ["memory per rank (MB, LAMMPS)"] + [fmt(x["mem_mb"][k], ".4g") for k in keys]]
        L += table([""] + [d["labels"][k] for k in keys], rows)
        L.append(f"Forces of compat lps against peri/lps {x['force_diff']['pd']:.1e}, final PotEng "
                 f"{x['pe_diff']['pd']:.1e} (tolerance {d['tol']:g}); dilatation: "
                 f"{x['dilatation']}.")
        L.append("")
    return L + checks_line(d)


def no_result(txt):
    return [f"no result" + (f" (see `{rel(txt)}`)" if txt else " (the part printed no "
                            "'results:' line)"), ""]


def checks_line(d):
    if d.get("ok"):
        return ["Checks: all hold.", ""]
    return ["Checks FAILED: " + "; ".join(d.get("failures") or [d.get("run_failed", "?")]), ""]


def scene_section(d, txt):
    L = ["## Scene: LAMMPS's projectile-cylinder scene (examples/peri-compare)", ""]
    if d is None:
        return L + no_result(txt)
    L.append(f"{d['nodes']} nodes, {d['steps']} steps, 1 MPI rank, fastest of {d['repeat']}; "
             f"result `{rel(d['result'])}`.")
    L.append("")
    rows = [["time per step (ms)", fmt(d["ms_per_step"]["pmb"], ".3f"),
             fmt(d["ms_per_step"]["pd"], ".3f")],
            ["Pair per step (ms)", fmt(d["pair_ms_per_step"]["pmb"], ".3f"),
             fmt(d["pair_ms_per_step"]["pd"], ".3f")],
            ["memory per rank (MB, LAMMPS)", fmt(d["mem_mb"]["pmb"], ".4g"),
             fmt(d["mem_mb"]["pd"], ".4g")]]
    L += table(["", "peri/pmb", "pd/bond compat pmb"], rows)
    L += table(["", "measured", "target"],
               [["speed ratio pd/bond vs peri/pmb (loop)",
                 f"{d['ratio']:.2f}x (median {d['ratio_median']:.2f}x)", ">= 10x"],
                ["speed ratio, Pair time only", f"{d['ratio_pair']:.2f}x", ""]])
    return L + checks_line(d)


def mpi_section(d, txt):
    L = ["## MPI: examples/crack-branching on 1 and 2 ranks", ""]
    if d is None:
        return L + no_result(txt)
    n = d["np"]
    L.append(f"{d['nodes']} nodes, {d['steps']} steps (lmp {' '.join(d['lmp_vars'])}), "
             f"OMP_NUM_THREADS=1, fastest of {d['repeat']}; result `{rel(d['result'])}`.")
    L.append("")
    L += table(["ranks", "loop time (s)", "time per step (ms)", "memory per rank (MB)"],
               [[1, f"{d['loop_1']:.3f}", f"{d['ms_per_step_1']:.3f}",
                 fmt(d["mem_mb"].get("1"), ".4g")],
                [n, f"{d['loop_n']:.3f}", f"{d['ms_per_step_n']:.3f}",
                 fmt(d["mem_mb"].get(str(n)), ".4g")]])
    L += table(["", "measured", "target"],
               [[f"efficiency T1 / ({n} T{n}), loop", f"{100 * d['efficiency']:.1f} %",
                 ">= 85 %" if n == 2 else ""],
                ["efficiency, Pair time only", f"{100 * d['efficiency_pair']:.1f} %", ""],
                [f"speed-up on {n} ranks", f"{d['speedup']:.2f}x", ""],
                ["broken bonds at the end", fmt(d.get("broken"), "d"), "same on every run"]])
    return L + checks_line(d)


def ideal_section(out_text):
    L = ["## Ideal loop: package bond-update rate / standalone ideal loop (bench/ideal)", ""]
    log = result_of(out_text, r"^log: (\S+)")
    if not log or not os.path.exists(log):
        return L + ["no log found", ""]
    text = open(log, errors="replace").read()
    L.append(f"Log `{rel(log)}`.")
    L.append("")
    m = re.search(r"^package \(LAMMPS.*?\): ([\d.]+) M bond updates/s per timestep \(([\d.]+) "
                  r"ms/step\), ([\d.]+) M/s in Pair alone", text, re.M)
    rows = []
    if m:
        rows.append(["package (LAMMPS pd/bond compat pmb, 1 rank)", f"{m.group(1)} M/s per step "
                     f"({m.group(2)} ms/step), {m.group(3)} M/s in Pair"])
    m = re.search(r"^package with contact none: ([\d.]+) M/s in Pair alone", text, re.M)
    if m:
        rows.append(["package, contact none", f"{m.group(1)} M/s in Pair"])
    L += table(["", "rate"], rows) if rows else []
    rows = []
    for m in re.finditer(r"^  vs (\S+)\s+\[(\S+)\s*\]\s+([\d.]+) M/s step,\s+([\d.]+) M/s loop: "
                         r"package/ideal = ([\d.]+%) \(step\) ([\d.]+%) \(Pair vs loop\)\s+(.*)$",
                         text, re.M):
        rows.append([f"{m.group(1)} [{m.group(2)}]", m.group(7), m.group(3), m.group(4),
                     m.group(5), m.group(6)])
    if rows:
        L += table(["ideal variant [build]", "what", "ideal M/s (step)", "ideal M/s (loop)",
                    "package / ideal (step)", "package / ideal (Pair vs loop)"], rows)
        L.append("Target: package / ideal >= 50 %.")
        L.append("")
    return L


def growth_section(out_text):
    L = ["## Growth: pd/bond model 3d, periodic n^3 block, time per step and memory vs bonds",
         ""]
    path = result_of(out_text, r"^csv: (\S+) \(\d+ rows\)")
    if not path or not os.path.exists(path):
        return L + ["no CSV found", ""]
    rows = [r for r in gr.read_csv(path)]
    ok = [r for r in rows if r["status"] == "ok"]
    L.append(f"CSV `{rel(path)}`, plot `{rel(os.path.splitext(path)[0] + '.png')}`; "
             f"{len(ok)} of {len(rows)} runs ok.")
    L.append("")
    tab = []
    for r in sorted(rows, key=lambda r: (float(r["m"]), int(r["nodes"]))):
        if r["status"] != "ok":
            tab.append([r["nodes"], r["m"], "-", r["steps"], r["status"], "", "", "", ""])
            continue
        tab.append([r["nodes"], r["m"], r["bonds"], r["steps"],
                    f"{float(r['ms_per_step']):.4g}", f"{float(r['ns_per_bond']):.3g}",
                    f"{float(r['mem_max_mb']):.5g}", f"{float(r['bytes_per_bond']):.3g}",
                    r.get("run_rss_bytes_per_bond") or "-"])
    L += table(["nodes", "m", "bonds", "steps", "ms/step", "ns/bond", "LAMMPS MB",
                "bytes/bond (LAMMPS, total)", "bytes/bond (RSS in the run)"], tab)
    b = [int(r["bonds"]) for r in ok]
    if len(set(b)) >= 2:
        t = [float(r["ms_per_step"]) * 1e-3 for r in ok]
        t0, k, res = gr.fit_linear_rel(b, t)
        mem = [float(r["mem_avg_mb"]) * int(r["np"]) * 2**20 for r in ok]
        m0, bb, _ = gr.fit_linear_abs(b, mem)
        fits = [["t_step = t0 + k bonds", f"k = {1e9 * k:.4g} ns/bond, t0 = {1e3 * t0:.4g} ms "
                 f"(residuals {100 * min(res):+.1f} .. {100 * max(res):+.1f} %, log-log slope "
                 f"{gr.fit_power(b, t):.3f})"],
                ["LAMMPS memory = M0 + b bonds", f"b = {bb:.4g} bytes/bond, M0 = "
                 f"{m0 / 2**20:.4g} MB"]]
        okr = [r for r in ok if r.get("run_rss_mb")]
        if len({int(r["bonds"]) for r in okr}) >= 2:
            r0, rb, _ = gr.fit_linear_abs([int(r["bonds"]) for r in okr],
                                          [float(r["run_rss_mb"]) * 2**20 for r in okr])
            fits.append(["RSS during the timed run = R0 + b bonds",
                         f"b = {rb:.4g} bytes/bond, R0 = {r0 / 2**20:.4g} MB"])
        L += table(["fit", "result"], fits)
    loads = [float(r["load1"]) for r in ok if r.get("load1")]
    if loads:
        L += [f"1-minute load before the runs: {min(loads):.2f} .. {max(loads):.2f}.", ""]
    return L


SECTIONS = dict(block=block_section, lps=lps_section, scene=scene_section, mpi=mpi_section,
                ideal=ideal_section, growth=growth_section)


# ---------------------------------------------------------------- main
def main():
    if len(sys.argv) != 3:
        sys.exit(__doc__.strip().splitlines()[-1])
    folder, out = sys.argv[1], sys.argv[2]
    parts = []
    with open(os.path.join(folder, "parts.tsv")) as fh:
        for r in csv.reader(fh, delimiter="\t"):
            parts.append(dict(name=r[0], rc=int(r[1]), wall=float(r[2]), load0=r[3], load1=r[4],
                              cmd=r[5]))
    failed = [p["name"] for p in parts if p["rc"] != 0]
    bad = []
    stamp = os.path.basename(os.path.normpath(folder)).replace("all-", "")
    L = [f"# PDFRAC benchmarks {stamp}", ""]
    L += machine_lines()
    L.append(f"- outputs: `{rel(folder)}/`")
    L.append("- " + ("all parts passed their checks" if not failed else
                     "FAILED: " + ", ".join(failed)))
    L.append("")
    L += table(["part", "command", "status", "wall (s)", "load before (1/5/15 min)",
                "load after"],
               [[p["name"], f"`{p['cmd']}`", "ok" if p["rc"] == 0 else f"FAILED (exit {p['rc']})",
                 f"{p['wall']:.0f}", p["load0"], p["load1"]] for p in parts])
    if any(float(p["load0"].split()[0]) > 0.5 for p in parts):
        L += ["Timings are provisional: the 1-minute load was above 0.5 before some parts "
              "(2 shared cores).", ""]
    for p in parts:
        path = os.path.join(folder, f"{p['name']}.out")
        text = open(path, errors="replace").read() if os.path.exists(path) else ""
        try:
            if p["name"] in ("block", "lps", "scene", "mpi"):
                L += SECTIONS[p["name"]](*load_json(text))
            else:
                L += SECTIONS[p["name"]](text)
        except (KeyError, TypeError, ValueError, IndexError, OSError) as e:
            L += [f"## {p['name']}", "", f"its results could not be read ({e!r}); output "
                  f"`{rel(path)}`", ""]
            bad.append(p["name"])
        if p["rc"] != 0:
            err = [l for l in text.splitlines() if re.search(r"ERROR|FAIL", l)]
            L += [f"**{p['name']} FAILED (exit {p['rc']})**; output `{rel(path)}`:", "",
                  "```"] + err[-10:] + ["```", ""]
    with open(out, "w") as fh:
        fh.write("\n".join(L))
    print(f"summary: {out}")
    if bad:
        print(f"ERROR: the results of {', '.join(bad)} could not be read")
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main())
