# Blender side of the interop test (tests/runtime/blender_interop_test.cpp), run as
#   blender -b --factory-startup --python blender_roundtrip.py -- DIR FPS FRAME_A FRAME_B
# DIR holds anim.obj (rest mesh), anim.pc2, anim.mdd and anim.glb written by boneless. For each
# cache the rest mesh is imported with no axis change and given a Mesh Cache modifier; the glTF
# is imported with Blender's own importer (its Y-up to Z-up conversion is undone here). For
# frames A and B the evaluated vertex positions (world space, the files' own Y-up axes) are
# written to DIR/blender_<format>.txt, one "x y z" line per vertex, frame A then frame B.
import sys
import bpy
import addon_utils
import numpy

# Debian's Blender 3.4 glTF importer still uses numpy.bool, which numpy 1.24 removed.
if not hasattr(numpy, "bool"):
    numpy.bool = bool

argv = sys.argv[sys.argv.index("--") + 1:]
folder, fps, frames = argv[0], float(argv[1]), [int(a) for a in argv[2:4]]


def reset():
    bpy.ops.wm.read_factory_settings(use_empty=True)
    bpy.context.scene.render.fps = int(round(fps))
    bpy.context.scene.render.fps_base = 1.0


def evaluated(obj, convert_from_z_up):
    deps = bpy.context.evaluated_depsgraph_get()
    ev = obj.evaluated_get(deps)
    mesh = ev.to_mesh()
    out = []
    for v in mesh.vertices:
        p = ev.matrix_world @ v.co
        out.append((p.x, p.z, -p.y) if convert_from_z_up else (p.x, p.y, p.z))
    ev.to_mesh_clear()
    return out


def dump(name, rows):
    with open(f"{folder}/blender_{name}.txt", "w") as f:
        for frame in rows:
            for p in frame:
                f.write(f"{p[0]:.9g} {p[1]:.9g} {p[2]:.9g}\n")


def mesh_cache(fmt, path):
    reset()
    bpy.ops.wm.obj_import(filepath=f"{folder}/anim.obj", forward_axis="Y", up_axis="Z")
    obj = bpy.context.selected_objects[0]
    mod = obj.modifiers.new("cache", "MESH_CACHE")
    mod.cache_format = fmt
    mod.filepath = path
    mod.frame_start = 0.0
    mod.time_mode = "FRAME"
    mod.play_mode = "SCENE"
    mod.forward_axis = "POS_Y"
    mod.up_axis = "POS_Z"
    rows = []
    for f in frames:
        bpy.context.scene.frame_set(f)
        rows.append(evaluated(obj, False))
    return rows


dump("pc2", mesh_cache("PC2", f"{folder}/anim.pc2"))
dump("mdd", mesh_cache("MDD", f"{folder}/anim.mdd"))

reset()
addon_utils.enable("io_scene_gltf2", default_set=True)
bpy.ops.import_scene.gltf(filepath=f"{folder}/anim.glb")
obj = [o for o in bpy.context.scene.objects if o.type == "MESH"][0]
rows = []
for f in frames:
    bpy.context.scene.frame_set(f)
    rows.append(evaluated(obj, True))
dump("glb", rows)
print("boneless-interop: done")
