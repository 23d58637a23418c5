#!/usr/bin/env python3
"""Time overhead of the Python module against the command-line tool on the same meshes and
options (doc/performance_history.md has the figures).

    /usr/bin/python3 scripts/python_overhead.py [--build build] [--runs 3] MESH...

For every mesh, alternately: the CLI as a process (`optimize IN OUT --quiet --json`: read,
optimize, write) and a Python process (import, read_mesh(), optimize()), each `--runs` times.
Prints medians over the runs: both processes' wall times, the optimize() call's wall time, the
optimizer's own `seconds` in each report, the binding's overhead (call - seconds in the same run:
array conversion, mesh building, report dict), that of the whole Python route (Python process
- CLI process of the same run), and the same outside the optimizer (each process's wall time
less its optimizer's seconds: the optimizer's own time varies from run to run on a busy machine).
"""
import argparse
import json
import os
import statistics
import subprocess
import sys
import tempfile
import time

PY_RUN = r"""
import json, sys, time
t0 = time.perf_counter()
import quad_mesh_structure as q
t1 = time.perf_counter()
V, F = q.read_mesh(sys.argv[1])
t2 = time.perf_counter()
V2, F2, report = q.optimize(V, F)
t3 = time.perf_counter()
print(json.dumps({"import": t1 - t0, "read": t2 - t1, "call": t3 - t2, "seconds": report["seconds"],
                  "faces": len(F2), "patches": report["output"]["base_complex_patches"]}))
"""


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--build", default=os.path.join(os.path.dirname(__file__), "..", "build"))
    ap.add_argument("--runs", type=int, default=3)
    ap.add_argument("meshes", nargs="+")
    a = ap.parse_args()
    cli = os.path.join(a.build, "bin", "quad_mesh_structure")
    env = dict(os.environ, PYTHONPATH=os.path.join(a.build, "python"))
    print("| mesh | CLI process (s) | CLI optimizer (s) | Python process (s) | optimize() call (s) | "
          "Python optimizer (s) | call - optimizer (s) | Python - CLI (s) | Python - CLI outside the optimizer (s) |")
    print("|---|---|---|---|---|---|---|---|---|")
    with tempfile.TemporaryDirectory() as tmp:
        for mesh in a.meshes:
            rows = {k: [] for k in ("cli", "cli_seconds", "py", "call", "py_seconds", "binding", "route", "rest")}
            results = set()
            for _ in range(a.runs):
                out, rep = os.path.join(tmp, "out.off"), os.path.join(tmp, "r.json")
                t = time.perf_counter()
                subprocess.run([cli, "optimize", mesh, out, "--quiet", "--json", rep], check=True,
                               stdout=subprocess.DEVNULL)
                rows["cli"].append(time.perf_counter() - t)
                with open(rep) as f:
                    r = json.load(f)
                rows["cli_seconds"].append(r["seconds"])
                results.add((r["output"]["faces"], r["output"]["base_complex_patches"]))
                t = time.perf_counter()
                p = subprocess.run([sys.executable, "-c", PY_RUN, mesh], check=True, env=env,
                                   capture_output=True, text=True)
                rows["py"].append(time.perf_counter() - t)
                r = json.loads(p.stdout)
                rows["call"].append(r["call"])
                rows["py_seconds"].append(r["seconds"])
                results.add((r["faces"], r["patches"]))
                rows["binding"].append(r["call"] - r["seconds"])
                rows["route"].append(rows["py"][-1] - rows["cli"][-1])
                # Outside the optimizer: Python's import, read and conversions against the CLI's
                # start, read and write (the optimizer's own time varies from run to run).
                rows["rest"].append((rows["py"][-1] - r["seconds"]) - (rows["cli"][-1] - rows["cli_seconds"][-1]))
            m = {k: statistics.median(v) for k, v in rows.items()}
            same = "" if len(results) == 1 else f" (results differ: {sorted(results)})"
            print(f"| {os.path.basename(mesh)} | {m['cli']:.3f} | {m['cli_seconds']:.3f} | {m['py']:.3f} | "
                  f"{m['call']:.3f} | {m['py_seconds']:.3f} | {m['binding']:.3f} | {m['route']:+.3f} | {m['rest']:+.3f} |{same}")
            sys.stdout.flush()


if __name__ == "__main__":
    main()
