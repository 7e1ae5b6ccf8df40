# Renders one case of ../shared/reference/cases with Blender Cycles, the way the reference
# images were made (../shared/reference/README.md, spec/conventions.md): CPU, direct
# lighting only, a 0.01 px Gaussian pixel filter (pixel-centre sampling), linear radiance
# to a 32-bit float RGBA EXR, the material override, the probe as an equirectangular world.
#
#   blender -b --factory-startup -noaudio -P render_case.py -- CASE.json OUT.exr SAMPLES [SEED]
#
# SEED (default 7919, not the seeds of the reference's two halves) lets two renders be
# independent, to measure their noise. Add --python-exit-code 1 for a failure to exit non-zero.
# Debian 12's blender (3.4.1, the reference's version): apt-get install blender.
# Stage times go to stdout as one line, "render_case: times: import ..., textures ..., ...".
import json
import math
import os
import sys
import time

import bpy
from mathutils import Matrix, Vector

try:
    import numpy as np  # the glTF importer needs it too
except ImportError:
    sys.exit(f"render_case: no numpy in Blender's Python ({sys.prefix}): Debian's blender takes "
             "its Python from the first python3.11 on PATH; put /usr/bin first (python3-numpy)")

# Debian 12's numpy (1.24) no longer has np.bool, which the glTF importer of Debian's
# blender 3.4.1 still uses for smooth-shading flags.
if "bool" not in vars(np):  # vars(), not hasattr: no FutureWarning
    np.bool = bool


def gltf_to_blender(v):
    # The importer's axis conversion (glTF +Y up to Blender +Z up): (x, y, z) -> (x, -z, y).
    # A proper rotation, so conventions.md's mapping lands on Cycles' own equirectangular
    # mapping, u = 0.5 - atan2(y, x)/2pi, v from the top = acos(z)/pi, with no extra turn.
    return Vector((v[0], -v[2], v[1]))


def srgb_decoded_copy(image):
    # Cycles filters 8-bit sRGB textures before decoding them; the conventions decode each
    # texel first (the reference images were re-made that way), so hand Cycles a float copy
    # that holds the decoded texels and let it filter those.
    w, h = image.size
    pixels = np.empty(w * h * 4, dtype=np.float32)
    image.pixels.foreach_get(pixels)  # a byte image's stored values / 255, not decoded
    c = np.arange(256, dtype=np.float64) / 255.0
    lut = np.where(c <= 0.04045, c / 12.92, ((c + 0.055) / 1.055) ** 2.4).astype(np.float32)
    linear = lut[np.rint(pixels * 255.0).astype(np.int32)]
    linear[3::4] = 1.0  # alpha is ignored (opaque)
    copy = bpy.data.images.new(image.name + ".decoded", w, h, alpha=True, float_buffer=True)
    copy.colorspace_settings.name = "Linear"
    copy.alpha_mode = "CHANNEL_PACKED"
    copy.pixels.foreach_set(linear)
    copy.pack()  # Cycles reads packed or file images; a bare generated one would be blank
    return copy


def upstream_nodes(socket, seen):
    for link in socket.links:
        node = link.from_node
        if node.name not in seen:
            seen[node.name] = node
            for s in node.inputs:
                upstream_nodes(s, seen)
    return seen


def override(material, kind, decoded):
    """Rewires one imported material to the override: 'lambert' keeps the importer's base
    colour (baseColorFactor x baseColorTexture x COLOR_0, as the glTF says) and feeds it to a
    Lambertian BSDF; everything else (normal maps, emission, metal, alpha) is dropped."""
    nodes, links = material.node_tree.nodes, material.node_tree.links
    source = next((n for n in nodes if n.bl_idname == "ShaderNodeBsdfPrincipled"), None)
    base = source.inputs["Base Color"] if source else None
    for n in [n for n in nodes if n.bl_idname == "ShaderNodeOutputMaterial"]:
        nodes.remove(n)
    out = nodes.new("ShaderNodeOutputMaterial")
    out.target = "ALL"
    if kind == "mirror":
        bsdf = nodes.new("ShaderNodeBsdfGlossy")
        bsdf.distribution = "SHARP"
        bsdf.inputs["Color"].default_value = (1, 1, 1, 1)
    else:
        bsdf = nodes.new("ShaderNodeBsdfDiffuse")
        bsdf.inputs["Roughness"].default_value = 0.0  # 0 is Lambert; >0 is Oren-Nayar
        bsdf.inputs["Color"].default_value = tuple(base.default_value) if base else (1, 1, 1, 1)
        if base is not None and base.is_linked:
            links.new(base.links[0].from_socket, bsdf.inputs["Color"])
            for n in upstream_nodes(base, {}).values():
                if n.bl_idname == "ShaderNodeTexImage" and n.image and not n.image.is_float:
                    if n.image.name not in decoded:
                        decoded[n.image.name] = srgb_decoded_copy(n.image)
                    n.image = decoded[n.image.name]
    links.new(bsdf.outputs["BSDF"], out.inputs["Surface"])
    material.cycles.displacement_method = "BUMP"


def camera_matrix(cam):
    p, t, up = (gltf_to_blender(cam[k]) for k in ("position", "target", "up"))
    forward = (t - p).normalized()
    right = forward.cross(up).normalized()
    true_up = right.cross(forward)
    m = Matrix.Identity(4)
    for i in range(3):  # Blender cameras look down their -Z with +Y up
        m[i][0], m[i][1], m[i][2], m[i][3] = right[i], true_up[i], -forward[i], p[i]
    return m, (t - p).length


def main():
    argv = sys.argv[sys.argv.index("--") + 1:] if "--" in sys.argv else []
    if len(argv) not in (3, 4):
        sys.exit("usage: blender -b --factory-startup -noaudio -P render_case.py -- CASE.json OUT.exr SAMPLES [SEED]")
    case_path, out_path, samples = os.path.abspath(argv[0]), os.path.abspath(argv[1]), int(argv[2])
    seed = int(argv[3]) if len(argv) == 4 else 7919
    case = json.load(open(case_path))
    # Scene and probe paths are relative to the folder that holds assets/ (the parent of
    # reference/, two levels above the case file).
    root = os.path.dirname(os.path.dirname(os.path.dirname(case_path)))
    kind = case["material_override"]
    bounces = case.get("reference", {}).get("bounces", 1 if kind == "mirror" else 0)
    times = {}
    t0 = time.perf_counter()

    bpy.ops.wm.read_factory_settings(use_empty=True)  # no default cube, light or camera
    scene = bpy.context.scene
    bpy.ops.import_scene.gltf(filepath=os.path.join(root, case["scene"]))
    for ob in [o for o in scene.objects if o.type in ("LIGHT", "CAMERA")]:
        bpy.data.objects.remove(ob)  # the case's camera and probe light it, nothing else
    times["import"] = time.perf_counter() - t0

    t1 = time.perf_counter()
    decoded = {}
    for m in list(bpy.data.materials):
        if m.use_nodes:
            override(m, kind, decoded)
    # A primitive without a material takes glTF's default material (white), not Cycles'
    # default surface (grey 0.8).
    default = bpy.data.materials.new("gltf_default")
    default.use_nodes = True  # a Principled BSDF of base colour 0.8: make it glTF's 1.0
    default.node_tree.nodes["Principled BSDF"].inputs["Base Color"].default_value = (1, 1, 1, 1)
    override(default, kind, decoded)
    for ob in scene.objects:
        if ob.type != "MESH":
            continue
        if not ob.material_slots:
            ob.data.materials.append(default)
        for slot in ob.material_slots:
            if slot.material is None:
                slot.material = default
        # Shadow rays start on the triangle itself (no terminator offset).
        ob.cycles.shadow_terminator_offset = 0.0
        ob.cycles.shadow_terminator_geometry_offset = 0.0
    times["textures"] = time.perf_counter() - t1

    # The probe: an equirectangular world, used as-is (linear, no colour transform), bilinear.
    world = bpy.data.worlds.new("probe")
    scene.world = world
    world.use_nodes = True
    wn, wl = world.node_tree.nodes, world.node_tree.links
    wn.clear()
    probe = bpy.data.images.load(os.path.join(root, case["probe"]))
    probe.colorspace_settings.name = "Linear"
    probe.alpha_mode = "CHANNEL_PACKED"
    env = wn.new("ShaderNodeTexEnvironment")
    env.image, env.interpolation, env.projection = probe, "Linear", "EQUIRECTANGULAR"
    # probe_rotation_deg turns the environment about glTF +Y (Blender +Z), right-handed:
    # look the direction up turned back by the same angle.
    coords = wn.new("ShaderNodeTexCoord")
    turn = wn.new("ShaderNodeMapping")
    turn.vector_type = "POINT"
    turn.inputs["Rotation"].default_value = (0, 0, -math.radians(case.get("probe_rotation_deg", 0)))
    wl.new(coords.outputs["Generated"], turn.inputs["Vector"])  # in a world: the ray direction
    wl.new(turn.outputs["Vector"], env.inputs["Vector"])
    bg = wn.new("ShaderNodeBackground")
    bg.inputs["Strength"].default_value = 1.0
    wl.new(env.outputs["Color"], bg.inputs["Color"])
    wo = wn.new("ShaderNodeOutputWorld")
    wl.new(bg.outputs["Background"], wo.inputs["Surface"])

    # The pinhole camera: glTF position/target/up, vertical field of view, aspect = w/h.
    cam_data = bpy.data.cameras.new("case")
    cam_data.sensor_fit = "VERTICAL"
    cam_data.angle_y = math.radians(case["camera"]["yfov_deg"])
    cam = bpy.data.objects.new("case", cam_data)
    scene.collection.objects.link(cam)
    cam.matrix_world, distance = camera_matrix(case["camera"])
    # Blender's 0.1 m near plane would cut the 1 cm spheres scene: scale it by the distance.
    cam_data.clip_start = max(1e-6, distance * 1e-3)
    cam_data.clip_end = distance * 1e4
    scene.camera = cam

    r = scene.render
    r.engine = "CYCLES"
    r.resolution_x, r.resolution_y, r.resolution_percentage = case["width"], case["height"], 100
    r.pixel_aspect_x = r.pixel_aspect_y = 1.0
    r.film_transparent = True  # alpha = coverage; a "probe" background is put back below
    c = scene.cycles
    c.device = "CPU"
    c.samples = samples
    c.use_adaptive_sampling = False  # every pixel gets exactly SAMPLES camera samples
    c.use_denoising = False
    c.seed = seed
    c.max_bounces = c.diffuse_bounces = c.glossy_bounces = bounces
    c.transmission_bounces = c.volume_bounces = c.transparent_max_bounces = 0
    c.sample_clamp_direct = c.sample_clamp_indirect = 0.0
    c.pixel_filter_type, c.filter_width = "GAUSSIAN", 0.01
    scene.view_settings.view_transform = "Standard"
    scene.view_settings.look = "None"
    scene.view_settings.exposure, scene.view_settings.gamma = 0.0, 1.0
    f = r.image_settings
    f.file_format, f.color_mode, f.color_depth, f.exr_codec = "OPEN_EXR", "RGBA", "32", "ZIP"

    if case.get("background", "probe") == "probe":
        # Camera rays that miss show the probe, and alpha stays coverage: the environment
        # pass under the transparent render, then alpha set back to the render's.
        scene.view_layers[0].use_pass_environment = True
        scene.use_nodes = True
        cn, cl = scene.node_tree.nodes, scene.node_tree.links
        cn.clear()
        layers = cn.new("CompositorNodeRLayers")
        over = cn.new("CompositorNodeAlphaOver")
        cl.new(layers.outputs["Env"], over.inputs[1])
        cl.new(layers.outputs["Image"], over.inputs[2])
        keep = cn.new("CompositorNodeSetAlpha")
        keep.mode = "REPLACE_ALPHA"
        cl.new(over.outputs["Image"], keep.inputs["Image"])
        cl.new(layers.outputs["Alpha"], keep.inputs["Alpha"])
        comp = cn.new("CompositorNodeComposite")
        cl.new(keep.outputs["Image"], comp.inputs["Image"])

    r.filepath = out_path
    r.use_file_extension = False
    t2 = time.perf_counter()
    bpy.ops.render.render(write_still=True)
    times["render"] = time.perf_counter() - t2
    times["total"] = time.perf_counter() - t0
    print("render_case: times: " + ", ".join(f"{k} {v:.2f} s" for k, v in times.items()), flush=True)


main()
