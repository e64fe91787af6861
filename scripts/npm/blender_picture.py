# Renders an exported conductor .glb as Blender imports it: frames side by side in one PNG (Cycles on the CPU, so it
# runs headless). Run: blender -b --factory-startup --python blender_picture.py -- file.glb out.png [frame ...]
# (scripts/gltf-picture.sh runs it on the example piece; the picture is docs/gltf-blender.png).
import os
import sys
import tempfile
import bpy
import numpy

if not hasattr(numpy, "bool"):  # Debian 12's Blender 3.4 importer and numpy 1.24 (see blender_check.py)
    numpy.bool = bool

args = sys.argv[sys.argv.index("--") + 1:]
path, out = args[0], args[1]
frames = [int(f) for f in args[2:]] or [30, 90, 150, 210]
bpy.ops.wm.read_factory_settings(use_empty=True)
scene = bpy.context.scene
scene.render.fps = 30
bpy.ops.import_scene.gltf(filepath=path)
arm = [o for o in bpy.data.objects if o.type == "ARMATURE"][0]
arm.show_in_front = True
arm.data.display_type = "STICK"
camera = bpy.data.objects.new("camera", bpy.data.cameras.new("camera"))
scene.collection.objects.link(camera)
camera.data.type = "ORTHO"  # framed on the joints' extent over the frames shown, as a front view
xs, zs = [], []
for f in frames:
    scene.frame_set(f)
    for bone in arm.pose.bones:
        p = arm.matrix_world @ bone.head
        xs.append(p.x), zs.append(p.z)
camera.data.ortho_scale = 1.35 * max(max(xs) - min(xs), max(zs) - min(zs), 0.5)
camera.location = ((max(xs) + min(xs)) / 2, -4.0, (max(zs) + min(zs)) / 2)  # glTF +Z, the figure's front, is -Y
camera.rotation_euler = (1.5708, 0.0, 0.0)
scene.camera = camera
light = bpy.data.objects.new("light", bpy.data.lights.new("light", "SUN"))
light.rotation_euler = (1.2, 0.0, 0.3)
scene.collection.objects.link(light)
world = bpy.data.worlds.new("world")
world.color = (0.9, 0.9, 0.9)
scene.world = world
scene.render.engine = "CYCLES"
scene.cycles.samples = 32
scene.cycles.use_denoising = False  # Debian's Blender is built without OpenImageDenoise
scene.cycles.device = "CPU"
scene.render.resolution_x, scene.render.resolution_y = 300, 330
scene.render.film_transparent = False
tiles = []
for f in frames:
    scene.frame_set(f)
    scene.render.filepath = os.path.join(tempfile.mkdtemp(), "frame.png")
    bpy.ops.render.render(write_still=True)
    image = bpy.data.images.load(scene.render.filepath)
    w, h = image.size
    tiles.append(numpy.array(image.pixels[:], dtype=numpy.float32).reshape(h, w, 4))
    os.remove(scene.render.filepath)
strip = numpy.concatenate(tiles, axis=1)
result = bpy.data.images.new("strip", strip.shape[1], strip.shape[0], alpha=False)
result.pixels = strip.ravel()
result.filepath_raw = out
result.file_format = "PNG"
result.save()
print("BLENDER picture", out, "frames", frames)
