# Imports a .glb/.gltf in Blender (background mode) and prints what a user would see: armatures, bones, meshes,
# actions and their frame ranges at 30 fps. Run: blender -b --factory-startup --python-exit-code 1 --python blender_check.py -- file.glb [frames]
import sys
import bpy
import numpy

# Debian 12's Blender 3.4.1 glTF importer uses numpy.bool, which Debian's numpy 1.24 removed: a plain import fails
# with "module 'numpy' has no attribute 'bool'" whatever the file. Restore the alias (it was the builtin bool).
if not hasattr(numpy, "bool"):
    numpy.bool = bool

args = sys.argv[sys.argv.index("--") + 1:]
path = args[0]
expected_frames = int(args[1]) if len(args) > 1 else None
bpy.ops.wm.read_factory_settings(use_empty=True)
bpy.context.scene.render.fps = 30
bpy.ops.import_scene.gltf(filepath=path)
armatures = [o for o in bpy.data.objects if o.type == "ARMATURE"]
meshes = [o for o in bpy.data.objects if o.type == "MESH"]
print("BLENDER version", bpy.app.version_string)
print("BLENDER armatures", len(armatures), [a.name for a in armatures])
for a in armatures:
    print("BLENDER bones", len(a.data.bones), sorted(b.name for b in a.data.bones))
print("BLENDER meshes", len(meshes), [m.name for m in meshes], "skinned:",
      [m.name for m in meshes if any(mod.type == "ARMATURE" for mod in m.modifiers)])
for action in bpy.data.actions:
    print("BLENDER action", action.name, "frame_range", tuple(action.frame_range), "fcurves", len(action.fcurves))
ok = len(armatures) == 1 and len(armatures[0].data.bones) >= 13 and len(bpy.data.actions) >= 1
if ok and expected_frames is not None:
    arm_actions = [a.animation_data.action for a in armatures if a.animation_data and a.animation_data.action]
    ok = bool(arm_actions)
    for action in arm_actions:
        first, last = action.frame_range
        length = last - first + 1
        print("BLENDER armature action", action.name, "frames", length, "expected", expected_frames)
        ok = ok and abs(length - expected_frames) <= 1
    # Pose check: the left wrist bone's head at the last frame, in world space.
    scene = bpy.context.scene
    scene.frame_set(int(arm_actions[0].frame_range[1]) if arm_actions else 1)
    arm = armatures[0]
    for name in ("left_wrist", "right_wrist", "nose"):
        pb = arm.pose.bones.get(name)
        marker = bpy.data.objects.get("marker_" + name)
        if pb:
            joint = arm.matrix_world @ pb.head
            line = "BLENDER pose frame %d %s at %s" % (scene.frame_current, name, tuple(round(v, 4) for v in joint))
            if marker:
                line += ", marker at %s, distance %.2g m" % (tuple(round(v, 4) for v in marker.matrix_world.translation),
                                                           (marker.matrix_world.translation - joint).length)
            print(line)
print("BLENDER RESULT", "OK" if ok else "FAIL")
sys.exit(0 if ok else 1)
