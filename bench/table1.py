#!/usr/bin/env python3
"""Reproduces Table 1 of the paper (protocol P1 of the specification, section 7) and writes it as markdown.

Runs `evenmesh remesh` on igea.ply for the 16 tuples (1.2, 1.8, 100, k, p), k = 1..4, p in {0, 10, 25, 50},
with the interval given relative to the input's mean edge (1.2/2.25 and 1.8/2.25: the paper's interval on a
mesh scaled to a mean edge of 2.25), reads each run's JSON report and writes our x, S, Oiter, Ocpp, Ofinal,
valence-6 % and time beside the paper's numbers. x and S are rescaled to the paper's units (mean input
edge 2.25), so they compare directly.

Usage: bench/table1.py [--evenmesh build/tools/evenmesh] [--input igea.ply] [--out docs/table1.md]
                       [--threads T] [--work DIR] [--only K,P]
Needs Python 3 (standard library only). Takes a few minutes per tuple on two cores.
"""
import argparse
import json
import os
import platform
import subprocess
import sys
import tempfile
import time

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(HERE)

# The paper's Table 1 (Egea), transcribed in the specification: (k, p) -> (x, S, Oiter, Ocpp, Ofinal, reg %, s)
PAPER = {
    (1, 0): (1.528363, 0.150698, 5568, 790, 3, 79.482452, 469.759777),
    (2, 0): (1.549898, 0.104768, 321, 13, 0, 89.262466, 229.957724),
    (3, 0): (1.558817, 0.111454, 803, 47, 0, 88.976165, 239.299956),
    (4, 0): (1.56931, 0.121848, 1229, 110, 2, 88.402027, 270.382254),
    (1, 10): (1.525323, 0.158969, 6119, 887, 4, 77.620942, 592.869659),
    (2, 10): (1.550390, 0.101163, 66, 0, 0, 90.076699, 302.429551),
    (3, 10): (1.558510, 0.10615, 199, 0, 0, 89.833185, 299.922871),
    (4, 10): (1.569758, 0.105946, 243, 10, 1, 90.880503, 312.314491),
    (1, 25): (1.524605, 0.155988, 5856, 753, 2, 78.148691, 561.070489),
    (2, 25): (1.550454, 0.100802, 91, 5, 0, 90.104096, 282.562190),
    (3, 25): (1.556311, 0.107920, 372, 18, 0, 89.789667, 288.441856),
    (4, 25): (1.573154, 0.108984, 595, 70, 0, 90.528588, 301.354567),
    (1, 50): (1.526876, 0.155968, 5966, 684, 0, 78.074253, 517.338868),
    (2, 50): (1.549427, 0.102719, 177, 2, 0, 89.747730, 266.794273),
    (3, 50): (1.559335, 0.109731, 508, 46, 0, 89.532036, 273.067145),
    (4, 50): (1.569257, 0.116656, 907, 102, 0, 89.014995, 298.019677),
}
PAPER_INPUT = (2.25, 0.702222, 33673, 76.87)
PAPER_MEAN = 2.25


def cpu_model():
    try:
        with open("/proc/cpuinfo") as f:
            for line in f:
                if line.startswith("model name"):
                    return line.split(":", 1)[1].strip()
    except OSError:
        pass
    return platform.processor() or "unknown CPU"


def run_tuple(args, k, p, work):
    stem = os.path.join(work, f"igea_k{k}_p{p}")
    if args.reuse and os.path.isfile(stem + ".json"):
        with open(stem + ".json") as f:
            return json.load(f), False
    cmd = [args.evenmesh, "remesh", args.input, "-o", stem + ".ply", "--relative-to", "mean-edge",
           "--emin", repr(1.2 / PAPER_MEAN), "--emax", repr(1.8 / PAPER_MEAN), "-n", "100", "-k", str(k),
           "-p", str(p), "-t", str(args.threads), "--report", stem + ".json", "-q"]
    status = subprocess.run(cmd).returncode
    if status not in (0, 3):  # 3: finished with edges outside the interval, still a result
        sys.exit(f"table1: {' '.join(cmd)} failed with exit status {status}")
    with open(stem + ".json") as f:
        return json.load(f), True


def findings(rows):
    """The claims of the specification's section 6 ("qualitative claims to check"), each evaluated on our runs."""
    by = {(k, p): r for k, p, r in rows}
    ks = sorted({k for k, _, _ in rows})
    ps = sorted({p for _, p, _ in rows})
    if len(ks) < 2:
        return ["(only one tuple was run)"]
    oiter = lambda k, p: by[(k, p)]["o_iter"]
    val6 = lambda k, p: by[(k, p)]["output"]["valence6_percent"]
    cpu = lambda k, p: by[(k, p)]["time_seconds"]["cpu"]
    mean = lambda k, p: by[(k, p)]["output"]["edge_length"]["mean"]
    yes = lambda ok: "**holds**" if ok else "**differs**"
    out = []
    best_k = {p: min(ks, key=lambda k: oiter(k, p)) for p in ps}
    ok = all(b == 2 for b in best_k.values())
    out.append(f"k = 2 is best (fewest Oiter for every p): {yes(ok)}; best k per p: "
               + ", ".join(f"p = {p}: k = {best_k[p]}" for p in ps) + ".")
    if 1 in ks:
        worse = all(oiter(1, p) > 5 * oiter(2, p) for p in ps)
        out.append(f"k = 1 is clearly worse: {yes(worse)}; Oiter "
                   + ", ".join(f"{oiter(1, p):,}" for p in ps) + " against "
                   + ", ".join(f"{oiter(2, p):,}" for p in ps)
                   + f" for k = 2; valence-6 {min(val6(1, p) for p in ps):.1f}–{max(val6(1, p) for p in ps):.1f} % "
                   f"(paper 77.6–79.5 %); CPU time {min(cpu(1, p) for p in ps):.0f}–{max(cpu(1, p) for p in ps):.0f} s "
                   f"against {min(cpu(2, p) for p in ps):.0f}–{max(cpu(2, p) for p in ps):.0f} s for k = 2.")
    grows = all(mean(a, p) < mean(b, p) for p in ps for a, b in zip(ks, ks[1:]))
    out.append(f"x grows with k: {yes(grows)}.")
    if 0 in ps:
        faster = [k for k in ks if k >= 2 and min(oiter(k, p) for p in ps if p > 0) < oiter(k, 0)]
        p10 = [k for k in ks if k >= 2 and 10 in ps and oiter(k, 10) == min(oiter(k, p) for p in ps)]
        out.append(f"p > 0 speeds convergence (some p > 0 beats p = 0 on Oiter) for k ≥ 2: "
                   f"{yes(len(faster) == len([k for k in ks if k >= 2]))} (k = {', '.join(map(str, faster)) or 'none'}); "
                   f"p = 10 gives the lowest Oiter for k = {', '.join(map(str, p10)) or 'none'}.")
    if 2 in ks:
        v2 = [val6(2, p) for p in ps]
        others = [val6(k, p) for k in ks if k >= 3 for p in ps]
        out.append(f"Valence-6 at 89–91 % for k = 2 (the specification's suggested criterion; paper 89.3–90.1 %): "
                   f"{yes(min(v2) >= 89)}; {min(v2):.2f}–{max(v2):.2f} % here"
                   + (f"; k ≥ 3 gives {min(others):.1f}–{max(others):.1f} % (paper 88.4–90.9 %)" if others else "")
                   + ("." if min(v2) >= 89 else
                      ". The public igea starts far less regular than the paper's input (65.8 % valence-6 against "
                      "76.9 %) and is about 9 times denser, so the k-ring filter spans a smaller part of the surface."))
    finals = [r["o_final"] for _, _, r in rows]
    cpp_ratio = [r["o_cpp"] / r["o_iter"] for _, _, r in rows if r["o_iter"] > 0]
    out.append(f"Post-processing removes (almost) all remaining bad edges: {yes(max(finals) <= 4)}; Ofinal is "
               f"{min(finals)}–{max(finals)}. The paper's tangent pass alone (Ocpp) keeps "
               f"{100 * min(cpp_ratio):.0f}–{100 * max(cpp_ratio):.0f} % of Oiter here (the paper: 0–14 %); "
               "evenmesh's interval enforcement removes the rest (see the README, 'The method as implemented').")
    return out


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--evenmesh", default=os.path.join(ROOT, "build", "tools", "evenmesh"))
    parser.add_argument("--input", default=os.path.join(os.environ.get("EVENMESH_BENCH_DATA", ""), "igea.ply"))
    parser.add_argument("--out", default=os.path.join(ROOT, "docs", "table1.md"))
    parser.add_argument("--threads", type=int, default=0, help="worker threads (0: all cores)")
    parser.add_argument("--work", default=None, help="folder for the meshes and reports (default: a temporary one)")
    parser.add_argument("--only", default=None, help="run one tuple K,P (for trying the script)")
    parser.add_argument("--reuse", action="store_true",
                        help="take a tuple's report from --work when it is already there instead of running it")
    args = parser.parse_args()
    if not os.path.isfile(args.input):
        sys.exit(f"table1: {args.input} not found (igea.ply of common-3d-test-models; pass --input)")
    if not os.access(args.evenmesh, os.X_OK):
        sys.exit(f"table1: {args.evenmesh} is not an executable (build first, or pass --evenmesh)")
    work = args.work or tempfile.mkdtemp(prefix="evenmesh-table1-")
    os.makedirs(work, exist_ok=True)

    tuples = [(k, p) for p in (0, 10, 25, 50) for k in (1, 2, 3, 4)]
    if args.only:
        k, p = (int(v) for v in args.only.split(","))
        tuples = [(k, p)]

    rows = []
    loads = []  # 1-minute load average after each run: the machine may be shared
    started = time.time()
    for k, p in tuples:
        print(f"table1: (1.2, 1.8, 100, {k}, {p}) ...", file=sys.stderr, flush=True)
        report, ran = run_tuple(args, k, p, work)
        rows.append((k, p, report))
        if ran:
            loads.append(os.getloadavg()[0])

    # Run facts (total time, load averages) are kept next to the reports, so --reuse can restate them.
    facts_path = os.path.join(work, "table1-run.json")
    if loads:
        facts = {"seconds": time.time() - started, "load_min": min(loads), "load_max": max(loads)}
        if len(loads) == len(rows):
            with open(facts_path, "w") as f:
                json.dump(facts, f)
    elif os.path.isfile(facts_path):
        with open(facts_path) as f:
            facts = json.load(f)
    else:
        facts = None

    first = rows[0][2]
    scale = PAPER_MEAN / first["input"]["edge_length"]["mean"]
    inp = first["input"]
    lines = []
    out = lines.append
    out("# Table 1 of the paper, reproduced (protocol P1)")
    out("")
    out("Generated by `bench/table1.py` (do not edit by hand). Input: the public igea.ply "
        f"({inp['vertices']:,} vertices, {inp['faces']:,} faces), interval [1.2, 1.8] after scaling the mean input "
        f"edge to 2.25 (factor {scale:.2f}); x and S are in those units. The public mesh is about 9 times denser "
        "than the paper's, so absolute counts (Oiter, Ocpp, Ofinal) and times are larger; compare Oiter/E, x, S "
        "and valence-6 %.")
    out("")
    out(f"Machine: {cpu_model()}, {os.cpu_count()} logical CPUs, threads requested {args.threads or 'all'}; "
        f"evenmesh {first.get('evenmesh_version', '?')}. The paper: Intel Xeon E3-1220 (2011), one thread."
        + (f" Total run time {facts['seconds']:.0f} s; load average after the runs {facts['load_min']:.1f} to "
           f"{facts['load_max']:.1f} (above the thread count means the machine was shared and wall times are "
           "inflated; CPU time is the steadier figure)." if facts else ""))
    out("")
    out("| (emin,emax,n,k,p) | x | S | Oiter | Oiter/E | Ocpp | Ofinal | valence-6 % | time (s) | CPU (s) | Hausdorff (% diag) "
        "| paper x | paper S | paper Oiter | paper Ocpp | paper Ofinal | paper valence-6 % | paper time (s) |")
    out("|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|")
    in_len = inp["edge_length"]
    out(f"| input model | {in_len['mean'] * scale:.4f} | {in_len['std'] * scale:.4f} | – | "
        f"{inp['out_of_interval_edges'] / inp['edges']:.3f} | – | {inp['out_of_interval_edges']:,} | – | – | – | – "
        f"| {PAPER_INPUT[0]} | {PAPER_INPUT[1]} | – | – | {PAPER_INPUT[2]:,} | {PAPER_INPUT[3]} | – |")
    for k, p, r in rows:
        o = r["output"]
        e = o["edge_length"]
        px = PAPER[(k, p)]
        hd = r.get("distance", {}).get("hausdorff_relative")
        hd_text = f"{100 * hd:.2f}" if hd is not None else "–"
        out(f"| (1.2,1.8,100,{k},{p}) | {e['mean'] * scale:.4f} | {e['std'] * scale:.4f} | {r['o_iter']:,} | "
            f"{r['o_iter'] / o['edges']:.1e} | {r['o_cpp']:,} | {r['o_final']:,} | {o['valence6_percent']:.2f} | "
            f"{r['time_seconds']['total']:.1f} | {r['time_seconds']['cpu']:.1f} | {hd_text} | {px[0]} | {px[1]} | {px[2]:,} | {px[3]:,} | {px[4]} | "
            f"{px[5]:.2f} | {px[6]:.0f} |")
    out("")
    out("## The paper's qualitative findings, checked on these numbers")
    out("")
    for line in findings(rows):
        out(f"- {line}")
    out("")
    out("Reproduce: `bench/table1.py --evenmesh build/tools/evenmesh --input PATH/TO/igea.ply`.")
    out("")
    os.makedirs(os.path.dirname(os.path.abspath(args.out)), exist_ok=True)
    with open(args.out, "w") as f:
        f.write("\n".join(lines))
    print(f"table1: wrote {args.out} (meshes and reports in {work})", file=sys.stderr)


if __name__ == "__main__":
    main()
