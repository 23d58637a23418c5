# The Python module against the command-line tool, its error paths, meshio, determinism and the
# progress callback. The optimizer runs are kept short (small meshes or max_operations): the
# CLI and the module run the same code, so short runs already compare every option's path.
import ast
import os
import threading
import time

import numpy as np
import pytest

import quad_mesh_structure as q
from conftest import cli_json, mesh_path, run_cli

# Timings differ from run to run; everything else in a report must agree.
TIMING_KEYS = {"seconds", "seconds_by_phase"}


def without_timings(report):
    return {k: v for k, v in report.items() if k not in TIMING_KEYS}


def grid(n, m):
    """An open n x m grid of quads in the plane (a small mesh built here, not read)."""
    V = np.array([[i, j, 0.0] for j in range(m + 1) for i in range(n + 1)])
    F = np.array([[j * (n + 1) + i, j * (n + 1) + i + 1, (j + 1) * (n + 1) + i + 1, (j + 1) * (n + 1) + i]
                  for j in range(m) for i in range(n)])
    return V, F


# --- agreement with the CLI -------------------------------------------------------------------

def test_fertility_has_2271_patches(fertility):
    assert q.stats(*fertility)["base_complex_patches"] == 2271


@pytest.mark.parametrize("name,angle", [("fertility_3357q.off", None), ("botijo_miq_qex_1056q.obj", None),
                                        ("halftunnel_784q_bnd.off", None), ("fandisk_qex_897q.obj", 30.0)])
def test_stats_equal_the_cli_json(cli, tmp_path, name, angle):
    path = mesh_path(name)
    extra = ["--feature-angle", str(angle)] if angle else []
    expected = cli_json(cli, tmp_path, "stats", path, *extra)
    got = q.stats(*q.read_mesh(path), feature_angle=angle)
    assert got == expected
    if angle:
        assert got["base_complex_patches_with_features"] >= got["base_complex_patches"]


def test_q_helices_equal_the_cli_list(cli, tmp_path, botijo):
    expected = cli_json(cli, tmp_path, "stats", mesh_path("botijo_miq_qex_1056q.obj"),
                        "--helices", str(tmp_path / "h.polylines.txt"))["helices"]
    got = q.q_helices(*botijo)
    assert len(got) == len(expected) > 0
    for h, e in zip(got, expected):
        assert (h["pitch"], h["turn_length"], h["length"]) == (e["pitch"], e["turn_length"], e["length"])
        # The JSON has 10 significant digits, Python the double.
        assert h["winding_number"] == pytest.approx(e["winding_number"], rel=1e-9)
        assert h["winding_number"] == h["length"] / h["turn_length"]
    F = botijo[1]
    for h in got:
        assert len(h["faces"]) == h["length"]
        assert h["faces"].min() >= 0 and h["faces"].max() < len(F)
        # Consecutive faces of a helix share an edge.
        for a, b in zip(h["faces"][:-1], h["faces"][1:]):
            assert len(set(F[a]) & set(F[b])) >= 2


def test_base_complex_ids_are_the_patches_of_the_rows(fertility):
    V, F = fertility
    ids = q.base_complex(V, F)
    assert ids.shape == (len(F),)
    assert len(np.unique(ids)) == 2271 and ids.min() == 0 and ids.max() == 2270
    # Every patch is edge-connected through the rows of F, which it would not be if the ids
    # followed another face order; and the separatrix edges separate the patches.
    border = {tuple(sorted(e)) for e in q.separatrix_edges(V, F).tolist()}
    parent = list(range(len(F)))

    def find(i):
        while parent[i] != i:
            parent[i] = parent[parent[i]]
            i = parent[i]
        return i

    by_edge = {}
    for f, quad in enumerate(F.tolist()):
        for k in range(4):
            by_edge.setdefault(tuple(sorted((quad[k], quad[(k + 1) % 4]))), []).append(f)
    for e, fs in by_edge.items():
        if len(fs) == 2 and e not in border:
            assert ids[fs[0]] == ids[fs[1]]
            parent[find(fs[0])] = find(fs[1])
    assert len({find(f) for f in range(len(F))}) == 2271
    assert len(border) == q.stats(V, F)["separatrix_edges"]


def check_optimize_equals_cli(cli, tmp_path, name, cli_args, kwargs):
    path = mesh_path(name)
    out = tmp_path / "out.off"
    expected = cli_json(cli, tmp_path, "optimize", path, str(out), "--quiet", *cli_args)
    V, F = q.read_mesh(path)
    V2, F2, report = q.optimize(V, F, **kwargs)
    Vc, Fc = q.read_mesh(str(out))
    # The CLI writes 17 significant digits: its doubles read back exactly.
    assert np.array_equal(F2, Fc)
    assert np.array_equal(V2, Vc)
    assert without_timings(report) == without_timings(expected)
    assert report["output"]["faces"] == len(F2)
    return report


def test_optimize_equals_the_cli_on_duck_unbounded(cli, tmp_path):
    # A whole run (with the bounds, duck keeps its structure: every candidate is refused).
    report = check_optimize_equals_cli(cli, tmp_path, "duck_miq8_qex_267q.obj", ["--unbounded", "--threads", "2"],
                                       {"unbounded": True, "threads": 2})
    assert report["stopped_by"] == "no_improving_operator"
    assert report["output"]["base_complex_patches"] < report["input"]["base_complex_patches"]


def test_optimize_equals_the_cli_on_fertility(cli, tmp_path):
    # The default bounds, on the mesh; a few operators keep the test short.
    report = check_optimize_equals_cli(cli, tmp_path, "fertility_3357q.off", ["--max-operations", "3"],
                                       {"max_operations": 3})
    assert report["input"]["base_complex_patches"] == 2271
    assert report["operations"] == 3 and report["output"]["base_complex_patches"] < 2271


def test_optimize_equals_the_cli_with_options(cli, tmp_path):
    # Several options at once, each away from its default.
    report = check_optimize_equals_cli(
        cli, tmp_path, "botijo_miq_qex_1056q.obj",
        ["--seed", "3", "--max-operations", "4", "--feature-angle", "40", "--smoothing-iterations", "1",
         "--min-face-ratio", "0.8", "--max-size-growth", "3", "--max-hausdorff", "0.02", "--threads", "1",
         "--allow-singularity-merges", "--face-loss-weight", "0.5"],
        dict(seed=3, max_operations=4, feature_angle=40.0, smoothing_iterations=1, min_face_ratio=0.8,
             max_size_growth=3.0, max_hausdorff=0.02, threads=1, allow_singularity_merges=True,
             face_loss_weight=0.5))
    assert report["operations"] == 4
    assert "feature_edges" in report["output"]


def test_optimize_equals_the_cli_unbounded_min_faces(cli, tmp_path):
    report = check_optimize_equals_cli(
        cli, tmp_path, "botijo_miq_qex_1056q.obj",
        ["--unbounded", "--min-faces", "900", "--max-operations", "3", "--no-coarsening", "--starts", "2"],
        dict(unbounded=True, min_faces=900, max_operations=3, no_coarsening=True, starts=2))
    assert report["starts"] == 2


def test_every_cli_option_is_a_keyword_and_in_the_stubs(cli, tmp_path):
    import subprocess
    assert set(q.OPTIMIZE_OPTIONS) >= {"seed", "threads", "max_operations", "feature_angle", "repair"}
    assert not set(q.OPTIMIZE_OPTIONS) & {"json", "quiet"}
    # The CLI knows each name with '-': it parses the options before it reads the (missing)
    # input, so a known option ends with exit 2 (unreadable file), an unknown one with 64.
    flags = {"repair", "allow_singularity_merges", "collapse_quad_loops", "no_coarsening", "unbounded"}
    for name in q.OPTIMIZE_OPTIONS:
        arg = ["--" + name.replace("_", "-")] + ([] if name in flags else ["1"])
        r = subprocess.run([cli, "optimize", str(tmp_path / "missing.off"), str(tmp_path / "o.off"), *arg],
                           capture_output=True, text=True)
        assert r.returncode == 2 and "cannot open" in r.stderr, (name, r.stderr)
    stub = ast.parse(open(os.path.join(os.path.dirname(q.__file__), "quad_mesh_structure.pyi")).read())
    opt = next(n for n in stub.body if isinstance(n, ast.FunctionDef) and n.name == "optimize")
    assert [a.arg for a in opt.args.kwonlyargs] == ["progress", *q.OPTIMIZE_OPTIONS]
    doc = q.optimize.__doc__
    for name in q.OPTIMIZE_OPTIONS:
        assert name in doc


def test_cli_rejects_what_python_rejects(cli, tmp_path):
    # The same table checks both: the CLI's message names the flag, Python's the keyword.
    import subprocess
    r = subprocess.run([cli, "optimize", mesh_path("duck_miq8_qex_267q.obj"), str(tmp_path / "o.off"),
                        "--min-face-ratio", "2"], capture_output=True, text=True)
    assert r.returncode == 64 and "--min-face-ratio takes a number in [0, 1]" in r.stderr
    V, F = grid(2, 2)
    with pytest.raises(ValueError, match=r"^min_face_ratio takes a number in \[0, 1\]$"):
        q.optimize(V, F, min_face_ratio=2.0)


# --- bad input --------------------------------------------------------------------------------

def test_non_quad_faces():
    V = np.array([[0, 0, 0], [1, 0, 0], [0, 1, 0], [1, 1, 0]], dtype=float)
    with pytest.raises(ValueError, match=r"not quads.*\[non_quad_face\]"):
        q.stats(V, np.array([[0, 1, 2], [1, 3, 2]]))
    with pytest.raises(ValueError, match=r"\[non_quad_face\]"):
        q.optimize(V, [[0, 1, 3, 2], [1, 3, 2]])  # a list of index lists of mixed lengths


def test_non_manifold_edge():
    # Three quads around the edge 0-1.
    V = np.array([[0, 0, 0], [1, 0, 0], [1, 1, 0], [0, 1, 0], [1, -1, 0], [0, -1, 0], [1, 0, 1], [0, 0, 1]],
                 dtype=float)
    F = np.array([[0, 1, 2, 3], [1, 0, 5, 4], [0, 1, 6, 7]])
    with pytest.raises(ValueError, match=r"\[non_manifold_edge\]"):
        q.base_complex(V, F)


def test_non_manifold_vertex():
    # Two quads sharing only vertex 0.
    V = np.array([[0, 0, 0], [1, 0, 0], [1, 1, 0], [0, 1, 0], [-1, 0, 0], [-1, -1, 0], [0, -1, 0]], dtype=float)
    F = np.array([[0, 1, 2, 3], [0, 4, 5, 6]])
    with pytest.raises(ValueError, match=r"\[non_manifold_vertex\]"):
        q.q_helices(V, F)


def test_nan_and_indices():
    V, F = grid(2, 2)
    W = V.copy()
    W[4, 1] = np.nan
    with pytest.raises(ValueError, match=r"vertex 4 has a non-finite coordinate \[non_finite_coordinate\]"):
        q.optimize(W, F)
    G = F.copy()
    G[1, 2] = 99
    with pytest.raises(ValueError, match=r"face 1 uses vertex 99.*\[index_out_of_range\]"):
        q.stats(V, G)
    G[1, 2] = -1
    with pytest.raises(ValueError, match=r"negative.*\[index_out_of_range\]"):
        q.stats(V, G)
    with pytest.raises(ValueError, match=r"\[empty_mesh\]"):
        q.stats(np.zeros((0, 3)), np.zeros((0, 4), dtype=np.int64))


def test_wrong_shapes_and_dtypes():
    V, F = grid(2, 2)
    with pytest.raises(ValueError, match=r"V must have shape \(n, 3\), got \(9, 2\)"):
        q.stats(V[:, :2], F)
    with pytest.raises(ValueError, match=r"V must hold floating-point coordinates, got dtype int64"):
        q.stats(V.astype(np.int64), F)
    with pytest.raises(ValueError, match=r"F must hold integer vertex indices, got dtype float64"):
        q.stats(V, F.astype(float))
    with pytest.raises(ValueError, match=r"F must have shape \(m, 4\), got \(16,\)"):
        q.stats(V, F.ravel())
    with pytest.raises(ValueError):
        q.stats(V, "not faces")
    # float32 positions (Blender's) are accepted.
    assert q.stats(V.astype(np.float32), F)["faces"] == 4


def test_bad_options():
    V, F = grid(2, 2)
    with pytest.raises(TypeError, match="unexpected keyword argument 'sed'"):
        q.optimize(V, F, sed=1)
    with pytest.raises(TypeError):
        q.optimize(V, F, seed="1")
    with pytest.raises(TypeError):
        q.optimize(V, F, unbounded=1)
    with pytest.raises(ValueError, match="^threads takes a positive number$"):
        q.optimize(V, F, threads=0)
    with pytest.raises(ValueError, match="seed must be a non-negative integer, got -1"):
        q.optimize(V, F, seed=-1)
    with pytest.raises(ValueError, match="max_hausdorff must be a number, got nan"):
        q.optimize(V, F, max_hausdorff=float("nan"))
    with pytest.raises(ValueError, match=r"feature_angle must lie in \(0, 180\)"):
        q.stats(V, F, feature_angle=200)
    with pytest.raises(TypeError, match="progress must be callable"):
        q.optimize(V, F, progress=3)


@pytest.mark.parametrize("V,F", [
    (None, None), ("abc", [[0, 1, 2, 3]]), (np.zeros((3, 3, 3)), [[0, 1, 2]]),
    (np.zeros((4, 3), dtype=complex), [[0, 1, 2, 3]]), (np.zeros((4, 3)), np.ones((1, 4), dtype=bool)),
    (np.zeros((4, 3)), [[0, 1, "a", 3]]), (np.zeros((4, 3)), [[0, 1, 2, 3], [0, "a"]]),
    (np.zeros((4, 3)), [[[0, 1], [2, 3]]]), (np.zeros((4, 3)), np.array([[0, 1, 2, 2**63 + 5]], dtype=np.uint64)),
    (np.full((4, 3), np.inf), [[0, 1, 2, 3]]), (np.zeros((4, 3)), [[0, 1, 2, 3, 3]]),
])
def test_garbage_raises_and_never_crashes(V, F):
    for call in (q.stats, q.base_complex, q.separatrix_edges, q.q_helices, q.optimize):
        with pytest.raises((ValueError, TypeError)):
            call(V, F)


def test_huge_option_values():
    V, F = grid(2, 2)
    with pytest.raises(ValueError, match="seed is too large"):
        q.optimize(V, F, seed=2**70)


def test_read_mesh_errors(tmp_path):
    with pytest.raises(ValueError, match=r"^/nonexistent/x\.off: cannot open '/nonexistent/x\.off' \[unreadable_file\]$"):
        q.read_mesh("/nonexistent/x.off")
    tri = tmp_path / "tri.off"
    tri.write_text("OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n")
    with pytest.raises(ValueError, match=r"tri\.off: .*\[non_quad_face\]"):
        q.read_mesh(str(tri))


def test_inputs_are_not_modified(botijo):
    V, F = (a.copy() for a in botijo)
    V.setflags(write=False)
    F.setflags(write=False)
    V2, F2, _ = q.optimize(V, F, max_operations=2, threads=1)
    assert np.array_equal(V, botijo[0]) and np.array_equal(F, botijo[1])
    assert V2.flags.writeable and F2.flags.writeable
    assert not np.shares_memory(V2, V)


def test_repair_orients_a_flipped_face():
    V, F = grid(3, 3)
    F = F.copy()
    F[4] = F[4][::-1]
    with pytest.raises(ValueError, match=r"\[inconsistent_orientation\]"):
        q.optimize(V, F)
    V2, F2, report = q.optimize(V, F, repair=True, max_operations=0)
    assert report["input"]["faces"] == 9 and len(F2) == 9


# --- meshio, determinism, progress, the GIL -----------------------------------------------------

def test_meshio_round_trip(tmp_path, botijo):
    import meshio  # python3-meshio (scripts/setup.sh): a missing package fails the test
    m = meshio.read(mesh_path("botijo_miq_qex_1056q.obj"))
    F = m.get_cells_type("quad")
    assert np.array_equal(F, botijo[1]) and np.allclose(m.points, botijo[0])
    V2, F2, report = q.optimize(m.points, F, max_operations=3, threads=1)
    out = tmp_path / "botijo_optimized.vtu"
    meshio.write(out, meshio.Mesh(V2, [("quad", F2)]))
    back = meshio.read(out)
    assert np.array_equal(back.points, V2) and np.array_equal(back.get_cells_type("quad"), F2)
    # The report's output figures are those of the returned arrays.
    s = q.stats(back.points, back.get_cells_type("quad"))
    assert {k: s[k] for k in report["output"]} == report["output"]


@pytest.mark.parametrize("options", [dict(unbounded=True, seed=1), dict(max_operations=3)])
def test_deterministic_and_independent_of_threads(botijo, options):
    runs = [q.optimize(*botijo, threads=t, **options) for t in (1, 2, 1)]
    assert runs[0][2]["operations"] > 0
    for V2, F2, report in runs[1:]:
        assert np.array_equal(V2, runs[0][0]) and np.array_equal(F2, runs[0][1])
        assert without_timings(report) == without_timings(runs[0][2])


@pytest.mark.parametrize("options", [dict(max_operations=3), dict(unbounded=True)])
def test_progress_follows_the_trajectory(botijo, options):
    calls = []

    def progress(operations, faces, patches):
        assert threading.current_thread() is threading.main_thread()
        calls.append((operations, faces, patches))

    _, F2, report = q.optimize(*botijo, threads=2, progress=progress, **options)
    assert len(calls) == report["operations"] >= 3
    assert calls == [(t["operations"], t["faces"], t["patches"]) for t in report["trajectory"][1:]]
    assert calls[-1][1] == len(F2)


def test_progress_exception_propagates(botijo):
    class Stop(Exception):
        pass

    def progress(operations, faces, patches):
        if operations == 2:
            raise Stop("from the callback")

    with pytest.raises(Stop, match="from the callback"):
        q.optimize(*botijo, max_operations=5, threads=1, progress=progress)


def test_progress_false_stops_with_the_best_state(botijo):
    def progress(operations, faces, patches):
        return operations < 2  # False after the second operator

    V2, F2, report = q.optimize(*botijo, threads=2, progress=progress)
    assert report["operations"] == 2 and report["stopped_by"] == "visitor"
    # The run stopped after two operators is the run limited to two operators.
    V3, F3, limited = q.optimize(*botijo, threads=2, max_operations=2)
    assert np.array_equal(F2, F3) and np.array_equal(V2, V3)
    assert report["output"] == limited["output"]
    # None and True go on.
    _, _, full = q.optimize(*botijo, threads=2, max_operations=3, progress=lambda *a: None)
    assert full["operations"] == 3


def test_time_limit_zero_applies_nothing(cli, tmp_path, botijo):
    V2, F2, report = q.optimize(*botijo, time_limit=0.0)
    assert report["operations"] == 0 and report["stopped_by"] == "time_limit"
    assert np.array_equal(F2, botijo[1])
    check_optimize_equals_cli(cli, tmp_path, "botijo_miq_qex_1056q.obj", ["--time-limit", "0"], {"time_limit": 0})
    with pytest.raises(ValueError, match="time_limit takes a number of seconds >= 0"):
        q.optimize(*botijo, time_limit=-1)


def test_ctrl_c_interrupts_a_run(fertility):
    import signal
    # A whole fertility run takes seconds; SIGINT arrives 0.3 s in, while the GIL is released.
    timer = threading.Timer(0.3, os.kill, (os.getpid(), signal.SIGINT))
    timer.start()
    try:
        with pytest.raises(KeyboardInterrupt):
            q.optimize(*fertility, threads=2)
    finally:
        timer.cancel()


def test_gil_is_released_while_optimizing(botijo):
    ticks = [0]
    done = threading.Event()

    def count():
        while not done.is_set():
            ticks[0] += 1
            time.sleep(0.001)

    t = threading.Thread(target=count)
    t.start()
    time.sleep(0.01)
    before = ticks[0]
    start = time.time()
    q.optimize(*botijo, max_operations=2, threads=1)
    elapsed = time.time() - start
    after = ticks[0]
    done.set()
    t.join()
    # With the GIL held for the whole call the other thread could not tick at all.
    assert elapsed > 0.05, "the run is too short to tell"
    assert after - before >= 10


def test_help_is_useful():
    assert "q-helices" in q.__doc__
    assert "progress(operations, faces, patches)" in q.optimize.__doc__
    assert "[defect]" in q.read_mesh.__doc__
    assert "patch of every face" in q.base_complex.__doc__
