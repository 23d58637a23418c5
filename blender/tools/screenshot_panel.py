# The screenshot of the add-on's redo panel in the manual (doc/Quad_mesh_structure/fig/
# blender_panel.png), made by scripts/blender_panel_screenshot.sh under xvfb-run. It imports a
# mesh, runs the operator through the F3 search with simulated events (an operator called from
# Python gets no redo panel), expands the panel and saves the window.
#   blender START.blend --enable-event-simulate --python screenshot_panel.py -- \
#           MODULE_DIR ADDON_DIR MESH.obj OUT.png
import sys

import bpy

module_dir, addon_dir, mesh_path, out = sys.argv[sys.argv.index("--") + 1:][:4]
sys.path[:0] = [module_dir, addon_dir]
import quad_structure_addon as addon  # noqa: E402

addon.register()


def steps():
    bpy.ops.object.select_all(action='SELECT')
    bpy.ops.object.delete()
    bpy.ops.wm.obj_import(filepath=mesh_path, forward_axis='Y', up_axis='Z')
    bpy.context.view_layer.objects.active = bpy.context.selected_objects[0]
    win = bpy.context.window_manager.windows[0]
    area = next(a for a in win.screen.areas if a.type == 'VIEW_3D')
    region = next(r for r in area.regions if r.type == 'WINDOW')
    with bpy.context.temp_override(window=win, area=area, region=region):
        bpy.ops.view3d.view_selected()
    area.spaces[0].overlay.show_wireframes = True
    yield 0.5
    pos = {"x": region.x + region.width // 2, "y": region.y + region.height // 2}

    # Every simulated event carries the pointer position (0, 0 when not given, which is
    # outside the viewport).
    def key(t, ch=None):
        win.event_simulate(type=t, value='PRESS', **pos, **({"unicode": ch} if ch else {}))
        win.event_simulate(type=t, value='RELEASE', **pos)

    win.event_simulate(type='MOUSEMOVE', value='NOTHING', **pos)
    yield 0.3
    key('F3')
    yield 0.5
    for ch in "optimize quad":
        key('SPACE' if ch == ' ' else ch.upper(), ch)
        yield 0.05
    yield 1.0  # the search lists its matches on a redraw
    key('RET')
    yield 2.0
    # The redo panel starts collapsed at the viewport's bottom left: click its header.
    hud = next(r for r in area.regions if r.type == 'HUD')
    pos = {"x": hud.x + 60, "y": hud.y + hud.height - 12}
    win.event_simulate(type='MOUSEMOVE', value='NOTHING', **pos)
    yield 0.2
    key('LEFTMOUSE')
    yield 1.0
    pos = {"x": region.x + region.width - 100, "y": region.y + region.height // 2}
    win.event_simulate(type='MOUSEMOVE', value='NOTHING', **pos)
    yield 0.5
    with bpy.context.temp_override(window=win, area=area, region=region):
        bpy.ops.screen.screenshot(filepath=out)
    ok = [o.bl_idname for o in bpy.context.window_manager.operators] == ['OBJECT_OT_quad_structure_optimize']
    print(("screenshot: wrote " if ok else "screenshot: the operator did not run; wrote ") + out)
    bpy.ops.wm.quit_blender()
    yield None


gen = steps()
bpy.app.timers.register(lambda: next(gen), first_interval=1.0)
