# Headless test of the Blender add-on (registered with ctest when blender is found):
#   blender -b --factory-startup --python-exit-code 1 --python test_addon.py -- \
#           MODULE_DIR ADDON_DIR MESH.obj CLI
# Loads the add-on, imports MESH.obj, runs the operator, and checks its quad and patch counts
# against the CLI's on the same file (counts only: Blender keeps float32 positions), then the
# error paths: a triangle mesh and a non-manifold mesh are refused and left as they were.
import json
import os
import subprocess
import sys
import tempfile

import bpy

argv = sys.argv[sys.argv.index("--") + 1:]
module_dir, addon_dir, mesh_path, cli = argv
sys.path[:0] = [module_dir, addon_dir]

import quad_mesh_structure as q  # noqa: E402
import quad_structure_addon as addon  # noqa: E402

failures = []


def check(condition, what):
    print(("ok   " if condition else "FAIL ") + what)
    if not condition:
        failures.append(what)


addon.register()
check(hasattr(bpy.ops.object, "quad_structure_optimize"), "the operator is registered")
check(addon.menu_func in bpy.types.VIEW3D_MT_object._dyn_ui_initialize(), "the operator is in the Object menu")

# The CLI on the file, with the operator's default options and a few operators (short test).
with tempfile.TemporaryDirectory() as tmp:
    report_path = os.path.join(tmp, "r.json")
    subprocess.run([cli, "optimize", mesh_path, os.path.join(tmp, "o.off"), "--quiet", "--max-operations", "3",
                    "--json", report_path],
                   check=True)
    with open(report_path) as f:
        expected = json.load(f)

bpy.ops.object.select_all(action='SELECT')
bpy.ops.object.delete()
# Y forward, Z up: the file's coordinates as they are (no axis conversion).
bpy.ops.wm.obj_import(filepath=mesh_path, forward_axis='Y', up_axis='Z')
obj = bpy.context.selected_objects[0]
bpy.context.view_layer.objects.active = obj
V, F = addon.mesh_arrays(obj.data)
Vf, Ff = q.read_mesh(mesh_path)
check(len(F) == len(Ff) and len(V) == len(Vf), f"imported {len(F)} quads, {len(V)} vertices as in the file")
check(q.stats(V, F)["base_complex_patches"] == expected["input"]["base_complex_patches"],
      "the imported mesh has the file's patches")

result = bpy.ops.object.quad_structure_optimize(max_operations=3)
check(result == {'FINISHED'}, f"the operator finished ({result})")
V2, F2 = addon.mesh_arrays(obj.data)
got = q.stats(V2, F2)
print(f"     Blender: {len(F)} -> {len(F2)} quads, {expected['input']['base_complex_patches']} -> "
      f"{got['base_complex_patches']} patches; CLI: {expected['output']['faces']} quads, "
      f"{expected['output']['base_complex_patches']} patches")
check(isinstance(F2, type(Ff)) and F2.shape[1] == 4, "the result is all quads")
check(len(F2) == expected["output"]["faces"], "the result has the CLI's number of quads")
check(got["base_complex_patches"] == expected["output"]["base_complex_patches"],
      "the result has the CLI's number of patches")
check(addon.last_report["output"]["base_complex_patches"] == got["base_complex_patches"],
      "the report's patches are the mesh's")

# Redo with other options (what the redo panel does): fewer operators.
bpy.ops.ed.undo_push()
result = bpy.ops.object.quad_structure_optimize(max_operations=1, bounds='UNBOUNDED', seed=2)
check(result == {'FINISHED'} and addon.last_report["operations"] == 1 and addon.last_report["seed"] == 2,
      "options reach the optimizer")

result = bpy.ops.object.quad_structure_mark_separatrices()
seams = sum(e.use_seam for e in obj.data.edges)
check(result == {'FINISHED'} and seams == q.stats(*addon.mesh_arrays(obj.data))["separatrix_edges"],
      f"separatrices marked as seams ({seams})")


def refused(make, defect):
    bpy.ops.object.select_all(action='SELECT')
    bpy.ops.object.delete()
    make()
    obj = bpy.context.active_object
    before = (len(obj.data.vertices), len(obj.data.polygons), [tuple(v.co) for v in obj.data.vertices])
    try:
        result = bpy.ops.object.quad_structure_optimize()
        message = ""
    except RuntimeError as e:  # an operator's ERROR report, raised for a Python caller
        result, message = {'CANCELLED'}, str(e)
    after = (len(obj.data.vertices), len(obj.data.polygons), [tuple(v.co) for v in obj.data.vertices])
    check(result == {'CANCELLED'} and defect in message, f"{defect} refused: {message.strip()}")
    check(before == after, f"{defect}: the mesh is unchanged")


refused(lambda: bpy.ops.mesh.primitive_ico_sphere_add(subdivisions=2), "[non_quad_face]")


def three_quads_on_an_edge():
    me = bpy.data.meshes.new("fin")
    me.from_pydata([(0, 0, 0), (1, 0, 0), (1, 1, 0), (0, 1, 0), (1, -1, 0), (0, -1, 0), (1, 0, 1), (0, 0, 1)], [],
                   [(0, 1, 2, 3), (1, 0, 5, 4), (0, 1, 6, 7)])
    obj = bpy.data.objects.new("fin", me)
    bpy.context.collection.objects.link(obj)
    bpy.context.view_layer.objects.active = obj


refused(three_quads_on_an_edge, "[non_manifold_edge]")

addon.unregister()
if failures:
    print(f"{len(failures)} check(s) failed")
    sys.exit(1)
print("all checks passed")
