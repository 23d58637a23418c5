#!/usr/bin/env python3
"""The faithful optimizer's figures (issue 26): the default run on every shared mesh and
FERTILITY at the paper's quad budget (--min-faces 2387) over seeds, with the bounds each
output is held to, as Markdown on stdout.

For every run: quads and patches before and after, the output's Hausdorff distance (of the
input's diagonal), largest size growth, folded quads (input -> output), whether the singular
valences were kept, what stopped the search, and the CLI's wall time. With --audit it also runs
the independent ../shared/tools/fidelity.py on each output and prints its Hausdorff distance
and size growth beside ours. Python 3 standard library only (fidelity.py needs numpy, scipy).

Usage:
  scripts/fidelity_benchmark.py [--cli PATH] [--meshes-dir DIR] [--seeds N] [--audit] [--threads T]
"""

import argparse
import json
import os
import statistics
import subprocess
import sys
import tempfile
import time

REPO = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


def optimize(cli, mesh, out, args, threads):
    js = out + ".json"
    cmd = [cli, "optimize", mesh, out, "--json", js, "--quiet", "--threads", str(threads)] + args
    start = time.monotonic()
    p = subprocess.run(cmd, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, universal_newlines=True)
    wall = time.monotonic() - start
    if p.returncode != 0:
        sys.exit("fidelity_benchmark: %s failed (%d): %s" % (" ".join(cmd), p.returncode, p.stderr.strip()))
    with open(js) as f:
        return json.load(f), wall


def audit(mesh, out):
    tool = os.path.join(REPO, "..", "shared", "tools", "fidelity.py")
    p = subprocess.run(["/usr/bin/python3", tool, mesh, out, "--json"], stdout=subprocess.PIPE,
                       stderr=subprocess.PIPE, universal_newlines=True)
    return json.loads(p.stdout) if p.returncode == 0 else None


def row(name, r, wall, a):
    i, o = r["input"], r["output"]
    fo, fi = r["fidelity"]["output"], r["fidelity"]["input"]
    kept = i["valence_histogram"].keys() == o["valence_histogram"].keys() and all(
        i["valence_histogram"][k] == o["valence_histogram"][k] for k in i["valence_histogram"] if k != "4")
    cells = [name, "%d -> %d" % (i["faces"], o["faces"]), "%.0f %%" % (100.0 * o["faces"] / i["faces"]),
             "%d -> %d" % (i["base_complex_patches"], o["base_complex_patches"]),
             "%.2f x" % (i["base_complex_patches"] / max(1, o["base_complex_patches"])),
             "%.4f" % fo["hausdorff_relative"], "%.2f" % fo["size_growth_max"],
             "%d -> %d" % (fi["folded_quads"], fo["folded_quads"]), "yes" if kept else "NO",
             r["stopped_by"], "%.2f" % wall]
    if a is not None:
        cells += ["%.4f" % a["hausdorff"], "%.2f" % a["growth_max"], "%d -> %d" % (a["folded_in"], a["folded_out"])]
    return "| " + " | ".join(cells) + " |"


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--cli", default=os.path.join(REPO, "build", "bin", "quad_mesh_structure"))
    ap.add_argument("--meshes-dir", default=os.path.join(REPO, "..", "shared", "meshes"))
    ap.add_argument("--seeds", type=int, default=10)
    ap.add_argument("--threads", type=int, default=2)
    ap.add_argument("--audit", action="store_true")
    args = ap.parse_args()
    meshes = sorted(f for f in os.listdir(args.meshes_dir) if f.endswith((".off", ".obj", ".ply")))
    head = ["mesh", "quads", "kept", "patches", "reduction", "Hausdorff", "growth max", "folded",
            "valences kept", "stopped by", "seconds"]
    if args.audit:
        head += ["fidelity.py Hausdorff", "fidelity.py growth", "fidelity.py folded"]
    tmp = tempfile.mkdtemp(prefix="qms_fidelity_")
    print("## Default run (no flags), %d threads\n" % args.threads)
    print("| " + " | ".join(head) + " |\n|" + "---|" * len(head))
    reductions = []
    for m in meshes:
        path = os.path.join(args.meshes_dir, m)
        out = os.path.join(tmp, m.rsplit(".", 1)[0] + "_out.off")
        r, wall = optimize(args.cli, path, out, [], args.threads)
        reductions.append(r["input"]["base_complex_patches"] / max(1, r["output"]["base_complex_patches"]))
        print(row(m, r, wall, audit(path, out) if args.audit else None), flush=True)
    print("\nmedian base-complex reduction: %.2f x\n" % statistics.median(reductions))
    fert = os.path.join(args.meshes_dir, "fertility_3357q.off")
    print("## fertility_3357q --min-faces 2387, seeds 0-%d\n" % (args.seeds - 1))
    print("| " + " | ".join(["seed"] + head[1:]) + " |\n|" + "---|" * len(head))
    patches = []
    for s in range(args.seeds):
        out = os.path.join(tmp, "fertility_seed%d.off" % s)
        r, wall = optimize(args.cli, fert, out, ["--min-faces", "2387", "--seed", str(s)], args.threads)
        patches.append(r["output"]["base_complex_patches"])
        print(row(str(s), r, wall, audit(fert, out) if args.audit else None), flush=True)
    print("\npatches: median %s, min %d, max %d, at most 526 (the paper): %d of %d" % (
        statistics.median(patches), min(patches), max(patches), sum(p <= 526 for p in patches), len(patches)))


if __name__ == "__main__":
    main()
