"""Run by Blender: ``blender --background --factory-startup --python blender_import.py -- FILE.glb OUT.json``.

Imports a glTF with Blender's own importer and writes what it made: the mesh objects (with
their materials), the armatures (with their bones) and the actions (with their frame range).
Blender 3.4's importer uses the alias ``numpy.bool`` that numpy removed; it is set first.
"""

import json
import sys

import numpy

numpy.bool = bool

import bpy  # noqa: E402

args = sys.argv[sys.argv.index("--") + 1:]
src, dst = args[0], args[1]
for obj in list(bpy.data.objects):
    bpy.data.objects.remove(obj, do_unlink=True)
bpy.ops.import_scene.gltf(filepath=src)
report = {
    "meshes": {o.name: {"materials": [s.material.name for s in o.material_slots if s.material],
                        "vertices": len(o.data.vertices)}
               for o in bpy.data.objects if o.type == "MESH"},
    "armatures": {o.name: len(o.data.bones) for o in bpy.data.objects if o.type == "ARMATURE"},
    "actions": {a.name: [float(a.frame_range[0]), float(a.frame_range[1]), len(a.fcurves)] for a in bpy.data.actions},
}
with open(dst, "w") as fh:
    json.dump(report, fh)
