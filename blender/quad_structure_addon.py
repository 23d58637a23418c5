# Blender add-on: optimizes the base complex of the active quad mesh with the Python module
# quad_mesh_structure (python/), which must be importable by Blender's Python (Debian's
# blender 3.4 runs /usr/bin/python3's 3.11 and its dist-packages: `cmake --install` puts the
# module there). Install this file with Edit > Preferences > Add-ons > Install.
bl_info = {
    "name": "Quad Mesh Structure",
    "author": "Quad_mesh_structure contributors",
    "version": (0, 1, 0),
    "blender": (3, 4, 0),
    "location": "View3D > Object > Optimize Quad Structure",
    "description": "Removes q-helices from an all-quad mesh with GP-operators (fewer base-complex patches)",
    "category": "Mesh",
}

import math

import bpy
import numpy as np
from bpy.props import BoolProperty, EnumProperty, FloatProperty, IntProperty

# The last optimizer report (the dict of `quad_mesh_structure optimize --json`), for scripts.
last_report = None


def _module():
    try:
        import quad_mesh_structure
    except ImportError as e:
        raise ValueError("the Python module quad_mesh_structure is not installed for Blender's Python "
                         f"(build the project and run cmake --install): {e}") from None
    return quad_mesh_structure


def mesh_arrays(me):
    """(V, F) of a Blender mesh: V (n, 3) float32 as Blender keeps it, F an (m, 4) array when
    every face is a quad, else a list of index lists that the module's check reports."""
    V = np.empty(len(me.vertices) * 3, dtype=np.float32)
    me.vertices.foreach_get("co", V)
    totals = np.empty(len(me.polygons), dtype=np.int64)
    me.polygons.foreach_get("loop_total", totals)
    corners = np.empty(len(me.loops), dtype=np.int64)
    me.loops.foreach_get("vertex_index", corners)
    if len(totals) and np.all(totals == 4):
        starts = np.empty(len(me.polygons), dtype=np.int64)
        me.polygons.foreach_get("loop_start", starts)
        F = corners[starts[:, None] + np.arange(4)]
    else:
        F = [list(p.vertices) for p in me.polygons]
    return V.reshape(-1, 3), F


def set_mesh(me, V, F):
    """Replaces the geometry of `me` (UV maps and other face data do not survive a change of
    connectivity)."""
    me.clear_geometry()
    me.from_pydata(V.tolist(), [], F.tolist())
    me.update(calc_edges=True)


def _active_mesh(context):
    obj = context.active_object
    return obj if context.mode == 'OBJECT' and obj is not None and obj.type == 'MESH' else None


class OBJECT_OT_quad_structure_optimize(bpy.types.Operator):
    """Optimize the global structure of the active all-quad mesh: remove q-helices with
    GP-operators so that its base complex has fewer patches"""
    bl_idname = "object.quad_structure_optimize"
    bl_label = "Optimize Quad Structure"
    bl_options = {'REGISTER', 'UNDO'}

    seed: IntProperty(name="Seed", description="Random seed of the optimizer", default=0, min=0)
    min_face_ratio: FloatProperty(name="Min Face Ratio", description="Keep at least this fraction of the quads",
                                  default=0.7, min=0.0, max=1.0)
    bounds: EnumProperty(
        name="Bounds",
        description="Fidelity bounds every applied operator must keep",
        items=[('BOUNDED', "Bounded", "Size growth and distance to the input are bounded"),
               ('UNBOUNDED', "Unbounded", "No fidelity bound (the quad floor still holds)")],
        default='BOUNDED')
    max_size_growth: FloatProperty(name="Max Size Growth", description="Largest growth of a quad's size",
                                   default=4.0, min=1.0, soft_max=16.0)
    max_hausdorff: FloatProperty(name="Max Hausdorff", description="Largest distance to the input, "
                                 "a fraction of its bounding-box diagonal", default=0.01, min=0.0, max=1.0,
                                 precision=4, step=0.1)
    allow_singularity_merges: BoolProperty(name="Singularity Merges", default=False,
                                           description="Let operators merge singular vertices")
    use_features: BoolProperty(name="Features", default=False,
                               description="Keep sharp edges (above the feature angle) as patch borders")
    feature_angle: FloatProperty(name="Feature Angle", subtype='ANGLE', default=math.radians(30.0),
                                 min=math.radians(0.1), max=math.radians(179.9),
                                 description="Edges whose dihedral angle exceeds this are features")
    max_operations: IntProperty(name="Max Operations", description="Stop after this many GP-operators (0: no limit)",
                                default=0, min=0)

    @classmethod
    def poll(cls, context):
        return _active_mesh(context) is not None

    def draw(self, context):
        layout = self.layout
        layout.use_property_split = True
        layout.prop(self, "seed")
        layout.prop(self, "min_face_ratio")
        layout.prop(self, "bounds")
        col = layout.column()
        col.enabled = self.bounds == 'BOUNDED'
        col.prop(self, "max_size_growth")
        col.prop(self, "max_hausdorff")
        layout.prop(self, "allow_singularity_merges")
        row = layout.row(heading="Features")
        row.prop(self, "use_features", text="")
        sub = row.row()
        sub.enabled = self.use_features
        sub.prop(self, "feature_angle", text="")
        layout.prop(self, "max_operations")

    def optimizer_options(self):
        o = dict(seed=self.seed, min_face_ratio=self.min_face_ratio,
                 allow_singularity_merges=self.allow_singularity_merges)
        if self.bounds == 'UNBOUNDED':
            o["unbounded"] = True
        else:
            o.update(max_size_growth=self.max_size_growth, max_hausdorff=self.max_hausdorff)
        if self.use_features:
            o["feature_angle"] = math.degrees(self.feature_angle)
        if self.max_operations:
            o["max_operations"] = self.max_operations
        return o

    def execute(self, context):
        global last_report
        obj = _active_mesh(context)
        wm = context.window_manager
        try:
            q = _module()
            V, F = mesh_arrays(obj.data)
            before = q.stats(V, F)["base_complex_patches"]  # also checks the mesh before any change
            wm.progress_begin(0, max(before, 1))

            # Progress: patches removed so far, out of the input's patches.
            def progress(operations, faces, patches):
                wm.progress_update(max(0, before - patches))
                return True

            try:
                V2, F2, report = q.optimize(V, F, progress=progress, **self.optimizer_options())
            finally:
                wm.progress_end()
        except (ValueError, RuntimeError) as e:  # a mesh defect, or the optimizer failed
            self.report({'ERROR'}, f"Optimize Quad Structure: {e}")
            return {'CANCELLED'}
        set_mesh(obj.data, V2, F2)
        last_report = report
        after = report["output"]["base_complex_patches"]
        self.report({'INFO'}, f"Quad structure: patches {report['input']['base_complex_patches']} \u2192 {after}, "
                              f"quads {report['input']['faces']} \u2192 {report['output']['faces']}, "
                              f"{report['operations']} operators ({report['stopped_by']})")
        return {'FINISHED'}


class OBJECT_OT_quad_structure_mark_separatrices(bpy.types.Operator):
    """Mark the base complex's patch borders (separatrix edges) of the active all-quad mesh as
    seams, so that the patch layout shows"""
    bl_idname = "object.quad_structure_mark_separatrices"
    bl_label = "Mark Quad Structure Separatrices"
    bl_options = {'REGISTER', 'UNDO'}

    clear: BoolProperty(name="Clear Other Seams", default=True, description="Unmark the other edges")
    sharp: BoolProperty(name="Also Sharp", default=False, description="Mark the separatrices sharp as well")

    @classmethod
    def poll(cls, context):
        return _active_mesh(context) is not None

    def execute(self, context):
        me = _active_mesh(context).data
        try:
            q = _module()
            V, F = mesh_arrays(me)
            border = q.separatrix_edges(V, F)
        except ValueError as e:
            self.report({'ERROR'}, f"Mark Quad Structure Separatrices: {e}")
            return {'CANCELLED'}
        ends = np.empty(len(me.edges) * 2, dtype=np.int64)
        me.edges.foreach_get("vertices", ends)
        index = {tuple(sorted(e)): i for i, e in enumerate(ends.reshape(-1, 2).tolist())}
        marked = np.zeros(len(me.edges), dtype=bool)
        for e in border.tolist():
            marked[index[tuple(sorted(e))]] = True
        if not self.clear:
            old = np.empty(len(me.edges), dtype=bool)
            me.edges.foreach_get("use_seam", old)
            marked |= old
        me.edges.foreach_set("use_seam", marked)
        if self.sharp:
            sharp = np.empty(len(me.edges), dtype=bool)
            me.edges.foreach_get("use_edge_sharp", sharp)
            me.edges.foreach_set("use_edge_sharp", sharp | marked)
        me.update()
        self.report({'INFO'}, f"Quad structure: {len(border)} separatrix edges marked as seams")
        return {'FINISHED'}


def menu_func(self, context):
    self.layout.separator()
    self.layout.operator(OBJECT_OT_quad_structure_optimize.bl_idname)
    self.layout.operator(OBJECT_OT_quad_structure_mark_separatrices.bl_idname)


classes = (OBJECT_OT_quad_structure_optimize, OBJECT_OT_quad_structure_mark_separatrices)


def register():
    for c in classes:
        bpy.utils.register_class(c)
    bpy.types.VIEW3D_MT_object.append(menu_func)


def unregister():
    bpy.types.VIEW3D_MT_object.remove(menu_func)
    for c in reversed(classes):
        bpy.utils.unregister_class(c)


if __name__ == "__main__":
    register()
