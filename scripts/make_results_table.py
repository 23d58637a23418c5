#!/usr/bin/env python3
"""Reproduce the layout of Table 1 of Bommes, Lempfer, Kobbelt 2011 on every shared mesh.

Runs the CLI's `stats --json -` and `optimize --json FILE` on every mesh of the shared mesh
folder and on generated cubes (side band glued with a shift of 1..4 quads), and writes a
Markdown report (default doc/results.md): #Hel, #F, #F in BC for input and output, the paper's
figures where the model is the same, time, relative Hausdorff distance, scaled Jacobian,
whether the singular valences were kept, and for FERTILITY the trajectory point closest to
the paper's output and (--fertility-seeds N) how both its results spread over seeds 0..N-1.
Python 3 standard library only.

Usage:
  scripts/make_results_table.py [--cli PATH] [--out PATH] [--max-seconds S]
                                [--meshes NAME ...] [--meshes-dir DIR] [--cube-tool PATH]
                                [--repeat K] [--fertility-seeds N] [--probe PATH]
"""

import argparse
import datetime
import json
import os
import platform
import shlex
import signal
import statistics
import subprocess
import sys
import tempfile
import time

REPO = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))

# The paper's Table 1, only for models that are the same as a shared mesh.
# (#Hel, #F, #F in BC) input and output; None = not the same mesh / not known.
PAPER = {
    "fertility_3357q.off": {"model": "FERTILITY", "input": (46, 3357, 2271), "output": (1, 2387, 526),
                            "note": "same mesh as the paper's input (3357 quads, base complex 2271)"},
    "drillhole_1948q.off": {"model": "DRILLHOLE", "input": (24, 3077, 1368), "output": (7, 1948, 216),
                            "note": "our input has the paper's OUTPUT figures (1948 quads, 216 patches): "
                                    "an already optimized mesh; the paper's input is not available"},
}
# Rows of the paper's Table 1 whose meshes we do not have (shown for reference only).
PAPER_OTHER = [
    ("FANDISK", (19, 764, 408), (5, 506, 144), "our fandisk_qex_897q is a different quadrangulation"),
    ("ROCKERARM", (17, 3180, 1226), (3, 1678, 178), ""),
    ("BOTIJO", (42, 8395, 4957), (7, 5472, 1034), "our botijo_miq_qex_1056q is a different, coarser mesh"),
    ("LEVER", (49, 7886, 5578), (10, 5850, 907), ""),
    ("JET", (52, 36472, 23303), (23, 31296, 1492), ""),
]
FERTILITY_PAPER_FACES = 2387
MESH_EXTENSIONS = (".off", ".obj", ".ply", ".stl")


def run(cmd, timeout, cwd=None):
    """Runs cmd; returns (returncode or 'timeout', stdout, stderr, wall seconds)."""
    start = time.monotonic()
    p = subprocess.Popen(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, cwd=cwd,
                         start_new_session=True, universal_newlines=True)
    try:
        out, err = p.communicate(timeout=timeout)
        return p.returncode, out, err, time.monotonic() - start
    except subprocess.TimeoutExpired:
        try:
            os.killpg(p.pid, signal.SIGKILL)  # only the process group we started
        except ProcessLookupError:
            pass
        out, err = p.communicate()
        return "timeout", out, err, time.monotonic() - start


def optimize(cli, mesh, out_mesh, out_json, args, timeout):
    """Runs the CLI's optimize; returns (returncode or 'timeout', stderr, wall seconds, its --json report or None)."""
    rc, out, err, wall = run([cli, "optimize", mesh, out_mesh, "--json", out_json, "--quiet"] + args, timeout)
    if rc != 0:
        return rc, err, wall, None
    with open(out_json) as f:
        return rc, err, wall, json.load(f)


def machine():
    model = platform.processor() or "unknown"
    try:
        with open("/proc/cpuinfo") as f:
            for line in f:
                if line.startswith("model name"):
                    model = line.split(":", 1)[1].strip()
                    break
    except OSError:
        pass
    ram = "unknown"
    try:
        with open("/proc/meminfo") as f:
            for line in f:
                if line.startswith("MemTotal:"):
                    ram = "%.1f GiB" % (int(line.split()[1]) / 1024.0 / 1024.0)
                    break
    except OSError:
        pass
    nproc = len(os.sched_getaffinity(0)) if hasattr(os, "sched_getaffinity") else os.cpu_count()
    return nproc, model, ram


def memory_latency(probe):
    """{bytes: ns per step} from bench_memory_latency, or None if it is missing or fails."""
    if not os.access(probe, os.X_OK):
        return None
    rc, out, err, _ = run([probe, "--benchmark_filter=BM_PointerChase/", "--benchmark_format=json"], 120)
    if rc != 0:
        return None
    return {int(b["name"].split("/")[1]): b["ns_per_step"] for b in json.loads(out)["benchmarks"]}


def size_text(n):
    return "%d MiB" % (n >> 20) if n >= 1 << 20 else "%d KiB" % (n >> 10)


def git(*args):
    try:
        return subprocess.run(["git", "-C", REPO] + list(args), stdout=subprocess.PIPE,
                              stderr=subprocess.DEVNULL, universal_newlines=True, check=True).stdout.rstrip("\n")
    except (OSError, subprocess.CalledProcessError):
        return ""


def singular_part(hist, regular):
    return {int(k): v for k, v in hist.items() if int(k) != regular}


def hist_text(hist):
    return " ".join("v%d:%d" % (k, hist[k]) for k in sorted(hist)) or "-"


def fmt(x, digits=3):
    if x is None:
        return "–"
    if isinstance(x, float):
        return ("%." + str(digits) + "g") % x
    return str(x)


def triple(t):
    return " / ".join(fmt(v) for v in t) if t else "–"


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--cli", default=os.path.join(REPO, "build", "bin", "quad_mesh_structure"))
    ap.add_argument("--cube-tool", default=None,
                    help="tool_make_cubes executable (default: next to --cli); without it only the "
                         "shift-1 cube of the CLI's demo is used")
    ap.add_argument("--out", default=os.path.join(REPO, "doc", "results.md"))
    ap.add_argument("--meshes-dir", default=os.path.normpath(os.path.join(REPO, "..", "shared", "meshes")))
    ap.add_argument("--max-seconds", type=float, default=600.0, help="timeout per mesh and command")
    ap.add_argument("--meshes", nargs="*", default=None,
                    help="subset: file names or prefixes (e.g. fertility cube_shift2)")
    ap.add_argument("--source-note", default="",
                    help="what the CLI binary was built from (e.g. 'commit abc1234, clean'); the script "
                         "only sees the repository's state when it writes the table")
    ap.add_argument("--extra-optimize-args", default="", help="passed to every optimize call")
    ap.add_argument("--repeat", type=int, default=1,
                    help="optimize every mesh this many times and report the fastest run; the output "
                         "meshes must be byte-identical (this machine's times vary by up to 40 %% from "
                         "one minute to the next)")
    ap.add_argument("--fertility-seeds", type=int, default=0,
                    help="also optimize FERTILITY with seeds 0..N-1, with and without --min-faces %d, and "
                         "report how the results spread (the greedy is chaotic: one seed says little)"
                         % FERTILITY_PAPER_FACES)
    ap.add_argument("--probe", default=None,
                    help="bench_memory_latency executable (default: next to --cli), run before and after the "
                         "timed runs: the times are read against the memory latency of the moment")
    ap.add_argument("--allow-stale-cli", action="store_true",
                    help="run even if a header or the tool's source is newer than the CLI binary")
    args = ap.parse_args()

    cli = os.path.abspath(args.cli)
    if not os.access(cli, os.X_OK):
        sys.exit("not an executable: %s (build the quad_mesh_structure target or pass --cli)" % cli)
    # A table must describe the sources it names: the doc/results.md written at f8c3bae came from a
    # binary with the previous commit's results. Refuse a CLI older than the headers and the tool.
    built = os.path.getmtime(cli)
    newer = []
    for top in ("include", "tools"):
        for d, _, files in os.walk(os.path.join(REPO, top)):
            newer += [os.path.join(d, f) for f in files
                      if f.endswith((".h", ".cpp")) and os.path.getmtime(os.path.join(d, f)) > built]
    if newer and not args.allow_stale_cli:
        sys.exit("the CLI %s is older than %d source file(s), e.g. %s: rebuild it (or pass --allow-stale-cli)"
                 % (cli, len(newer), os.path.relpath(newer[0], REPO)))
    cube_tool = args.cube_tool or os.path.join(os.path.dirname(cli), "tool_make_cubes")

    work = tempfile.mkdtemp(prefix="qms_results_")
    meshes = []  # (name, path)
    for f in sorted(os.listdir(args.meshes_dir)):
        if f.endswith(MESH_EXTENSIONS):
            meshes.append((f, os.path.join(args.meshes_dir, f)))
    cube_source = None
    if os.access(cube_tool, os.X_OK):
        rc, out, err, _ = run([cube_tool, work], 60)
        if rc == 0:
            cube_source = "tool_make_cubes (make_quad_cube(8, m, shift))"
            for s in range(1, 5):
                meshes.append(("cube_shift%d.off" % s, os.path.join(work, "cube_shift%d.off" % s)))
    if cube_source is None:
        rc, out, err, _ = run([cli, "demo", "--output-dir", work], args.max_seconds)
        if rc == 0:
            cube_source = "the CLI's demo (shift 1 only; build tool_make_cubes for shifts 2-4)"
            meshes.append(("cube_shift1.off", os.path.join(work, "demo_cube_shift1.off")))
    if args.meshes:
        meshes = [(n, p) for (n, p) in meshes if any(n.startswith(s) for s in args.meshes)]

    probe = os.path.abspath(args.probe) if args.probe else os.path.join(os.path.dirname(cli), "bench_memory_latency")
    latency = [memory_latency(probe)]

    extra = shlex.split(args.extra_optimize_args)
    rows = []
    for name, path in meshes:
        print("%-32s" % name, end=" ", flush=True)
        row = {"name": name, "stats": None, "opt": None, "status": "ok", "wall": None}
        rc, out, err, wall = run([cli, "stats", path, "--json", "-", "--helices", os.path.join(work, name + ".helices")],
                                 args.max_seconds)
        if rc == 0:
            row["stats"] = json.loads(out)
        else:
            row["status"] = "stats timeout" if rc == "timeout" else "stats failed (%s): %s" % (rc, err.strip()[-200:])
        first_mesh = None
        for k in range(max(1, args.repeat)):
            out_mesh = os.path.join(work, "opt_%s_%d.off" % (os.path.splitext(name)[0], k))
            out_json = os.path.join(work, "%s_%d.json" % (name, k))
            rc, err, wall, o = optimize(cli, path, out_mesh, out_json, extra, args.max_seconds)
            if rc != 0:
                row["wall"] = wall
                row["status"] = ("timeout (> %g s)" % args.max_seconds if rc == "timeout"
                                 else "optimize failed (%s): %s" % (rc, err.strip()[-200:]))
                break
            with open(out_mesh, "rb") as f:
                data = f.read()
            if first_mesh is None:
                first_mesh = data
            elif data != first_mesh:
                row["status"] = "NOT DETERMINISTIC: run %d wrote another mesh than run 0" % k
            if row["opt"] is None or o["seconds"] < row["opt"]["seconds"]:
                row["opt"], row["wall"] = o, wall
        print("%s, %.1f s wall" % (row["status"], row["wall"]), flush=True)
        rows.append(row)

    # FERTILITY once more with the paper's output size as a floor: the comparison of issue 5.
    fert_min = None
    fert_path = next((path for name, path in meshes if name == "fertility_3357q.off"), None)
    if fert_path:
        print("%-32s" % ("fertility --min-faces %d" % FERTILITY_PAPER_FACES), end=" ", flush=True)
        rc, err, wall, fert_min = optimize(cli, fert_path, os.path.join(work, "fertility_min.off"),
                                           os.path.join(work, "fertility_min.json"),
                                           ["--min-faces", str(FERTILITY_PAPER_FACES)] + extra, args.max_seconds)
        if fert_min:
            fert_min["wall"] = wall
        print("%s, %.1f s wall" % ("ok" if rc == 0 else rc, wall), flush=True)

    # FERTILITY over seeds: the final result and the one with the paper's output size as a floor.
    seed_runs = []  # (final (faces, patches), floored (faces, patches, singular vertices in, out))
    if fert_path and args.fertility_seeds > 0:
        print("%-32s" % ("fertility seeds 0-%d" % (args.fertility_seeds - 1)), end=" ", flush=True)
        start = time.time()
        for seed in range(args.fertility_seeds):
            got = []
            for floor in ([], ["--min-faces", str(FERTILITY_PAPER_FACES)]):
                rc, err, wall, d = optimize(cli, fert_path, os.path.join(work, "fertility_seed.off"),
                                            os.path.join(work, "fertility_seed.json"),
                                            ["--seed", str(seed)] + floor + extra, args.max_seconds)
                if rc != 0:
                    sys.exit("fertility seed %d %s failed (%s): %s" % (seed, " ".join(floor), rc, err.strip()[-200:]))
                o = d["output"]
                got.append((o["faces"], o["base_complex_patches"], d["input"]["singular_vertices"], o["singular_vertices"]))
            seed_runs.append((got[0][:2], got[1]))
        print("ok, %.1f s wall" % (time.time() - start), flush=True)

    latency.append(memory_latency(probe))
    nproc, cpu, ram = machine()
    commit = git("rev-parse", "HEAD")
    subject = git("log", "-1", "--format=%s")
    dirty = git("status", "--porcelain", "--untracked-files=no", "--", "include", "tools")
    cmd = "python3 scripts/make_results_table.py " + " ".join(shlex.quote(a) for a in sys.argv[1:])
    now = datetime.datetime.now(datetime.timezone.utc).strftime("%Y-%m-%d %H:%M UTC")

    L = []
    L.append("# Results: the paper's Table 1 on the shared meshes")
    L.append("")
    L.append("Generated by `scripts/make_results_table.py`; do not edit by hand. Regenerate with")
    L.append("")
    L.append("    " + cmd.strip())
    L.append("")
    if args.source_note:
        L.append("- CLI built from: " + args.source_note)
    L.append("- repository HEAD when written: `%s` (%s)%s" % (commit, subject,
             "" if not dirty else ", **with uncommitted changes to**: " +
             ", ".join("`%s`" % l[3:] for l in dirty.splitlines() if l.strip())))
    L.append("- CLI: `%s` (binary built %s); date: %s" % (
        os.path.relpath(cli, REPO),
        datetime.datetime.fromtimestamp(os.path.getmtime(cli), datetime.timezone.utc).strftime("%Y-%m-%d %H:%M UTC"),
        now))
    load = os.getloadavg() if hasattr(os, "getloadavg") else None
    L.append("- machine: %s cores (nproc), %s, %s RAM; load average at the end %s (times are inflated "
             "when the machine is shared)" % (nproc, cpu, ram, "%.1f / %.1f / %.1f" % load if load else "unknown"))
    if latency[0] and latency[1]:
        L.append("- memory latency before / after the runs (pointer chase over a random cycle of cache lines, ns per "
                 "step, `%s`): %s. The searches wait on cache misses, and the part of the last-level cache "
                 "this machine leaves to a process changes with its other tenants (README, Speed)" % (
                     os.path.relpath(probe, REPO),
                     ", ".join("%s %.1f / %.1f" % (size_text(k), latency[0][k], latency[1][k])
                               for k in sorted(latency[0]) if k in latency[1])))
    else:
        L.append("- memory latency: not measured (`%s` is missing or failed: build the bench_memory_latency target "
                 "or pass --probe)" % os.path.relpath(probe, REPO))
    L.append("- meshes: `%s` (see its README for provenance); cubes generated by %s" %
             (os.path.relpath(args.meshes_dir, REPO), cube_source or "nothing (generation failed)"))
    L.append("- optimizer: CLI defaults (seed 0, no feature edges, no singularity merges, `--threads` = the %s "
             "cores; the results do not depend on the thread count)%s; timeout %g s per mesh%s" %
             (nproc, (", extra arguments `%s`" % args.extra_optimize_args) if extra else "", args.max_seconds,
              ("; every mesh optimized %d times, the fastest run reported, the output meshes "
               "byte-identical (else the row says so)" % args.repeat) if args.repeat > 1 else ""))
    L.append("")
    L.append("## Table 1 layout")
    L.append("")
    L.append("#Hel = minimal q-helices, #F = quads, #F in BC = base-complex patches. "
             "Paper figures only where the model is the same mesh.")
    L.append("")
    L.append("| mesh | in #Hel | in #F | in #F in BC | out #Hel | out #F | out #F in BC | paper in (#Hel / #F / #BC) | paper out (#Hel / #F / #BC) |")
    L.append("|---|--:|--:|--:|--:|--:|--:|---|---|")
    for r in rows:
        s, o = r["stats"], r["opt"]
        inp = o["input"] if o else s
        outp = o["output"] if o else None
        hel_in = inp.get("q_helices") if inp else None
        p = PAPER.get(r["name"])
        L.append("| %s | %s | %s | %s | %s | %s | %s | %s | %s |" % (
            r["name"] + ("" if r["status"] == "ok" else " (%s)" % r["status"].split(":")[0]),
            fmt(hel_in), fmt(inp["faces"]) if inp else "–", fmt(inp["base_complex_patches"]) if inp else "–",
            fmt(outp.get("q_helices")) if outp else "–", fmt(outp["faces"]) if outp else "–",
            fmt(outp["base_complex_patches"]) if outp else "–",
            ("%s %s" % (p["model"], triple(p["input"]))) if p else "",
            ("%s %s" % (p["model"], triple(p["output"]))) if p else ""))
    L.append("")
    for n, p in PAPER.items():
        L.append("- %s (`%s`): %s." % (p["model"], n, p["note"]))
    L.append("- Paper rows without a shared mesh: " + "; ".join(
        "%s %s → %s%s" % (m, triple(i), triple(o), (" (" + note + ")") if note else "")
        for m, i, o, note in PAPER_OTHER) + ".")
    L.append("")
    L.append("## Time and quality")
    L.append("")
    L.append("time = optimizer seconds reported by the CLI (`seconds`); wall = whole CLI run (reading, "
             "statistics, Hausdorff, writing). Hausdorff is relative to the input's bounding-box diagonal. "
             "Singular valences kept = the interior valence histogram without valence 4 and the boundary "
             "histogram without valence 3 are identical in input and output.")
    L.append("")
    L.append("| mesh | operations | time (s) | wall (s) | detect / search / eval / smooth (s) | Hausdorff | min SJ | mean SJ | inverted | singular valences kept | interior valences in → out |")
    L.append("|---|--:|--:|--:|---|--:|--:|--:|--:|---|---|")
    for r in rows:
        o = r["opt"]
        if not o:
            L.append("| %s | %s | | %s | | | | | | | |" % (r["name"], r["status"], fmt(r["wall"])))
            continue
        hi, ho = o["input"]["valence_histogram"], o["output"]["valence_histogram"]
        bi = o["input"].get("boundary_valence_histogram", {})
        bo = o["output"].get("boundary_valence_histogram", {})
        kept = singular_part(hi, 4) == singular_part(ho, 4) and singular_part(bi, 3) == singular_part(bo, 3)
        ph = o.get("seconds_by_phase", {})
        L.append("| %s | %s%s | %s | %s | %s | %s | %s | %s | %s | %s | %s → %s |" % (
            r["name"], o["operations"], " (cap)" if o.get("reached_maximum_number_of_operations") else "",
            fmt(o["seconds"]), fmt(r["wall"]),
            " / ".join(fmt(ph.get(k)) for k in ("detection", "search", "evaluation", "smoothing")),
            fmt(o["hausdorff_relative"]), fmt(o["min_scaled_jacobian"]), fmt(o["mean_scaled_jacobian"]),
            fmt(o.get("inverted_quads")), "yes" if kept else "**no**",
            hist_text(singular_part(hi, 4)), hist_text(singular_part(ho, 4))))
    L.append("")

    fert = next((r for r in rows if r["name"] == "fertility_3357q.off" and r["opt"]), None)
    L.append("## FERTILITY: the trajectory point of the paper's output")
    L.append("")
    if fert:
        traj = fert["opt"].get("trajectory", [])
        cands = [t for t in traj if t["faces"] >= FERTILITY_PAPER_FACES]
        if cands:
            best = min(cands, key=lambda t: (t["patches"], -t["faces"]))
            L.append("Among the %d trajectory points (one per applied operator, starting with the input), "
                     "those with at least %d quads (the paper's output size) reach at best **%d patches** "
                     "with %d quads after %d operations (paper: 2387 quads, 526 patches). The final output "
                     "has %d quads and %d patches." % (
                         len(traj), FERTILITY_PAPER_FACES, best["patches"], best["faces"], best["operations"],
                         fert["opt"]["output"]["faces"], fert["opt"]["output"]["base_complex_patches"]))
        else:
            L.append("No trajectory point has at least %d quads." % FERTILITY_PAPER_FACES)
        L.append("")
        step = max(1, len(traj) // 12)
        shown = traj[::step] + ([traj[-1]] if traj and traj[-1] is not traj[::step][-1] else [])
        L.append("| operations | quads | patches |")
        L.append("|--:|--:|--:|")
        for t in shown:
            L.append("| %d | %d | %d |" % (t["operations"], t["faces"], t["patches"]))
    else:
        L.append("FERTILITY was not optimized in this run.")
    L.append("")
    if fert_min:
        o = fert_min["output"]
        L.append("With `--min-faces %d` (no operator may leave fewer quads): **%d quads, %d patches**, "
                 "%d singular vertices (input %d), %d operations, %.1f s wall, Hausdorff %s of the diagonal, "
                 "scaled Jacobian min %s (paper: 2387 quads, 526 patches)." % (
                     FERTILITY_PAPER_FACES, o["faces"], o["base_complex_patches"], o["singular_vertices"],
                     fert_min["input"]["singular_vertices"], fert_min["operations"], fert_min["wall"],
                     fmt(fert_min["hausdorff_relative"]), fmt(fert_min["min_scaled_jacobian"])))
        L.append("")

    if seed_runs:
        n = len(seed_runs)
        paper_patches = PAPER["fertility_3357q.off"]["output"][2]

        def spread(values):
            return "%.1f | %g | %d | %d" % (statistics.mean(values), statistics.median(values), min(values), max(values))
        floored = [p for _, (f, p, si, so) in seed_runs]
        L.append("## FERTILITY over seeds %d–%d" % (0, n - 1))
        L.append("")
        L.append("The greedy is chaotic: the seed (the order in which a helix's correction columns are tried) "
                 "moves the result more than any setting measured, so one seed says little. The same runs as "
                 "above with `--seed 0` … `--seed %d`:" % (n - 1))
        L.append("")
        L.append("| run | mean | median | min | max |")
        L.append("|---|--:|--:|--:|--:|")
        L.append("| default: patches | %s |" % spread([p for (f, p), _ in seed_runs]))
        L.append("| default: quads | %s |" % spread([f for (f, p), _ in seed_runs]))
        L.append("| `--min-faces %d`: patches (paper: %d) | %s |" % (FERTILITY_PAPER_FACES, paper_patches, spread(floored)))
        L.append("")
        first = floored[:5]
        sv_in = seed_runs[0][1][2]
        kept = all(f >= FERTILITY_PAPER_FACES and so == si for _, (f, p, si, so) in seed_runs)
        L.append("With `--min-faces %d`, **%d of the %d seeds end at or below the paper's %d patches**%s. %s "
                 "Patches by seed: %s." % (
                     FERTILITY_PAPER_FACES, sum(1 for p in floored if p <= paper_patches), n, paper_patches,
                     (" (the best of seeds 0–4, which the test `FertilityBeatsThePapersPointOnBothAxes` "
                      "checks: %d)" % min(first)) if len(first) == 5 else "",
                     ("Every run kept at least %d quads and the input's %d singular vertices." % (
                         FERTILITY_PAPER_FACES, sv_in)) if kept else
                     "**Not every run kept %d quads and the input's singular vertices.**" % FERTILITY_PAPER_FACES,
                     ", ".join("%d" % p for p in floored)))
        L.append("")

    os.makedirs(os.path.dirname(os.path.abspath(args.out)), exist_ok=True)
    with open(args.out, "w") as f:
        f.write("\n".join(L))
    print("wrote", args.out)


if __name__ == "__main__":
    main()
