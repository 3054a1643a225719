# Renders a glTF scene written by `glassbench scene export-gltf` with Blender Cycles: the path-traced
# reference of glassbench's light transport (docs/pathtrace.md). Blender's own Python runs it:
#
#   blender -b --factory-startup -P scripts/pathtrace_check.py -- SCENE.gltf OUT_DIR \
#       [--spp 64] [--seed 0] [--threads 2] [--light-radius 0.01] [--diffuse-bounces 1] \
#       [--filter box|blackman-harris] [--brdf lambert|principled] [--crop X0 Y0 X1 Y1]
#
# Writes OUT_DIR/cycles.png (the beauty image, 8-bit sRGB, glassbench's exposure), OUT_DIR/glass.png
# (the glass objects' silhouette: 255 where a camera ray's first hit is glass, anti-aliased),
# OUT_DIR/shadow_free.png and shadow_cast.png (the point lights alone on white surfaces, without
# the glass objects and with them as opaque shadow casters invisible to the camera: where the first
# is lit and the second not is the straight-line shadow of the glass) and OUT_DIR/cycles.json with
# the settings. scripts/pathtrace_compare.py compares them with a
# glassbench image.
#
# What the import cannot carry and this script sets (docs/pathtrace.md, "What differs"):
# - the camera: the importer sets only a vertical field of view; the exact fx, fy, cx, cy and the
#   image size are in the camera's extras and become lens, sensor and shift here;
# - glass: Principled BSDF with transmission becomes a sharp Glass BSDF of the same IOR; the
#   importer's Volume Absorption (density 1 / attenuationDistance, colour attenuationColor c) has
#   absorption density * (1 - c), not glTF's Beer law -ln(c) / d: the colour is set to 1 + ln(c)
#   (>= 0 for the exporter's c >= 1/e), so that Cycles absorbs exactly glassbench's coefficient;
# - point lights: the importer's radius of 0.25 m would soften every shadow; `--light-radius`
#   (default 1 cm: caustics need a light a BSDF-sampled ray can hit);
# - the environment: rays leaving the scene see the sky colour, while diffuse surfaces are lit by
#   a world of radiance `ambient` (glassbench's constant fill term albedo * ambient is what a
#   uniform world of that radiance gives an unoccluded Lambertian surface);
# - opaque surfaces: a Lambertian Diffuse BSDF of the same base colour (`--brdf`);
# - view transform Standard (sRGB), exposure log2(exposure) stops, no denoising, no adaptive
#   sampling, no clamping, no glossy filter (they bias caustics), a fixed seed.
import argparse
import json
import math
import os
import sys
import time

import bpy
import numpy

# Debian 12's Blender 3.4 glTF importer still uses numpy.bool, which numpy 1.24 (Debian's) removed:
# the alias it meant.
if "bool" not in numpy.__dict__:
    numpy.bool = bool


def parse_args():
    argv = sys.argv[sys.argv.index("--") + 1:] if "--" in sys.argv else []
    p = argparse.ArgumentParser(prog="blender -b -P pathtrace_check.py --",
                                description="Render a glassbench glTF scene with Cycles.")
    p.add_argument("gltf")
    p.add_argument("out_dir")
    p.add_argument("--spp", type=int, default=64, help="Cycles samples per pixel (default 64)")
    p.add_argument("--seed", type=int, default=0)
    p.add_argument("--threads", type=int, default=2)
    p.add_argument("--light-radius", type=float, default=0.01,
                   help="point light radius, metres (default 0.01)")
    p.add_argument("--diffuse-bounces", type=int, default=1,
                   help="Cycles max diffuse bounces (1: caustics onto diffuse surfaces and one "
                        "bounce of indirect light; 0: direct light only, no caustics)")
    p.add_argument("--max-bounces", type=int, default=24,
                   help="Cycles max (and glossy, transmission) bounces (default 24; glassbench's "
                        "RgbOptions::max_bounces is 8)")
    p.add_argument("--filter", choices=["box", "blackman-harris"], default="box",
                   help="pixel filter: box 1 px (glassbench's) or Cycles' default "
                        "Blackman-Harris 1.5 px")
    p.add_argument("--brdf", choices=["lambert", "principled"], default="lambert",
                   help="opaque surfaces: Lambertian (glassbench's, default) or the importer's "
                        "Principled BSDF")
    p.add_argument("--crop", type=int, nargs=4, metavar=("X0", "Y0", "X1", "Y1"),
                   help="render only this pixel rectangle (top-left origin, exclusive end); "
                        "the rest of the image stays black")
    p.add_argument("--masks-only", action="store_true", help="only glass.png and shadow.png")
    a = p.parse_args(argv)
    if a.spp < 1:
        p.error("--spp must be >= 1 (got %d)" % a.spp)
    return a


def fail(message):
    sys.stderr.write("pathtrace_check.py: error: %s\n" % message)
    sys.exit(2)


def node_tree_of(material):
    material.use_nodes = True
    return material.node_tree


def is_glass(material):
    if material is None or not material.use_nodes:
        return False
    for node in material.node_tree.nodes:
        if node.type == "BSDF_PRINCIPLED" and node.inputs["Transmission"].default_value > 0.5:
            return True
        if node.type == "BSDF_GLASS":
            return True
    return False


def make_glass_sharp(material):
    tree = node_tree_of(material)
    principled = next(n for n in tree.nodes if n.type == "BSDF_PRINCIPLED")
    output = next(n for n in tree.nodes if n.type == "OUTPUT_MATERIAL")
    glass = tree.nodes.new("ShaderNodeBsdfGlass")
    glass.distribution = "SHARP"
    glass.inputs["IOR"].default_value = principled.inputs["IOR"].default_value
    glass.inputs["Color"].default_value = (1.0, 1.0, 1.0, 1.0)
    tree.links.new(glass.outputs["BSDF"], output.inputs["Surface"])
    for node in tree.nodes:
        if node.type == "VOLUME_ABSORPTION":
            c = list(node.inputs["Color"].default_value)
            node.inputs["Color"].default_value = tuple(
                [max(0.0, 1.0 + math.log(max(v, 1e-12))) for v in c[:3]] + [1.0])


def make_lambertian(material):
    """glassbench's opaque surfaces are Lambertian (plus a faint Phong lobe); the importer's
    Principled BSDF adds a Fresnel specular layer and Disney's retro-reflective diffuse, several per
    cent brighter at the grazing views of the table. A Diffuse BSDF fed by the same base colour
    (texture or factor); emission, where there is one, stays."""
    tree = node_tree_of(material)
    principled = next((n for n in tree.nodes if n.type == "BSDF_PRINCIPLED"), None)
    output = next((n for n in tree.nodes if n.type == "OUTPUT_MATERIAL"), None)
    if principled is None or output is None:
        return
    if principled.inputs["Emission Strength"].default_value > 0.0 and \
            max(principled.inputs["Emission"].default_value[:3]) > 0.0:
        return
    diffuse = tree.nodes.new("ShaderNodeBsdfDiffuse")
    base = principled.inputs["Base Color"]
    if base.is_linked:
        tree.links.new(base.links[0].from_socket, diffuse.inputs["Color"])
    else:
        diffuse.inputs["Color"].default_value = base.default_value
    tree.links.new(diffuse.outputs["BSDF"], output.inputs["Surface"])


def emission_material(name, strength, color=(1.0, 1.0, 1.0)):
    m = bpy.data.materials.new(name)
    tree = node_tree_of(m)
    tree.nodes.clear()
    out = tree.nodes.new("ShaderNodeOutputMaterial")
    e = tree.nodes.new("ShaderNodeEmission")
    e.inputs["Color"].default_value = tuple(color) + (1.0,)
    e.inputs["Strength"].default_value = strength
    tree.links.new(e.outputs["Emission"], out.inputs["Surface"])
    return m


def diffuse_material(name, albedo):
    m = bpy.data.materials.new(name)
    tree = node_tree_of(m)
    tree.nodes.clear()
    out = tree.nodes.new("ShaderNodeOutputMaterial")
    d = tree.nodes.new("ShaderNodeBsdfDiffuse")
    d.inputs["Color"].default_value = (albedo, albedo, albedo, 1.0)
    tree.links.new(d.outputs["BSDF"], out.inputs["Surface"])
    return m


def set_world(sky, ambient):
    world = bpy.data.worlds.new("glassbench") if bpy.context.scene.world is None \
        else bpy.context.scene.world
    bpy.context.scene.world = world
    tree = node_tree_of(world)
    tree.nodes.clear()
    out = tree.nodes.new("ShaderNodeOutputWorld")
    sky_bg = tree.nodes.new("ShaderNodeBackground")
    sky_bg.inputs["Color"].default_value = tuple(sky) + (1.0,)
    amb_bg = tree.nodes.new("ShaderNodeBackground")
    amb_bg.inputs["Color"].default_value = tuple(ambient) + (1.0,)
    path = tree.nodes.new("ShaderNodeLightPath")
    # ambient where the world lights a diffuse surface (its shadow rays and diffuse bounces),
    # the sky on every other ray (camera, glossy, transmission).
    either = tree.nodes.new("ShaderNodeMath")
    either.operation = "MAXIMUM"
    tree.links.new(path.outputs["Is Shadow Ray"], either.inputs[0])
    tree.links.new(path.outputs["Is Diffuse Ray"], either.inputs[1])
    mix = tree.nodes.new("ShaderNodeMixShader")
    tree.links.new(either.outputs[0], mix.inputs["Fac"])
    tree.links.new(sky_bg.outputs["Background"], mix.inputs[1])
    tree.links.new(amb_bg.outputs["Background"], mix.inputs[2])
    tree.links.new(mix.outputs["Shader"], out.inputs["Surface"])


def render(path, spp):
    scene = bpy.context.scene
    scene.cycles.samples = spp
    scene.render.filepath = path
    t0 = time.time()
    bpy.ops.render.render(write_still=True)
    return time.time() - t0


def main():
    a = parse_args()
    if not os.path.isfile(a.gltf):
        fail("%s: no such file" % a.gltf)
    with open(a.gltf, "r", encoding="utf-8") as f:
        gltf = json.load(f)
    try:
        own = gltf["scenes"][gltf.get("scene", 0)]["extras"]["glassbench"]
        cam = gltf["cameras"][0]["extras"]["glassbench"]
    except (KeyError, IndexError):
        fail("%s: not a scene of `glassbench scene export-gltf` (no glassbench extras on the "
             "scene and camera)" % a.gltf)
    os.makedirs(a.out_dir, exist_ok=True)

    bpy.ops.wm.read_factory_settings(use_empty=True)
    bpy.ops.import_scene.gltf(filepath=os.path.abspath(a.gltf))
    scene = bpy.context.scene

    # Camera: exact intrinsics. Blender's image plane has pixel i's centre at i + 0.5 and y up;
    # OpenCV's has it at i and y down.
    cams = [o for o in scene.objects if o.type == "CAMERA"]
    if not cams:
        fail("%s: the import made no camera" % a.gltf)
    scene.camera = cams[0]
    w, h = int(cam["width"]), int(cam["height"])
    fx, fy, cx, cy = cam["fx"], cam["fy"], cam["cx"], cam["cy"]
    if abs(fx - fy) > 1e-6 * fx:
        fail("fx != fy (%g, %g): Blender's pixels would need an aspect ratio" % (fx, fy))
    data = cams[0].data
    data.lens_unit = "MILLIMETERS"
    data.sensor_fit = "HORIZONTAL" if w >= h else "VERTICAL"
    size = max(w, h)
    data.sensor_width = data.sensor_height = 36.0
    data.lens = fx * 36.0 / size
    data.shift_x = (0.5 * w - (cx + 0.5)) / size
    data.shift_y = ((cy + 0.5) - 0.5 * h) / size
    data.clip_start, data.clip_end = 0.01, 100.0
    scene.render.resolution_x, scene.render.resolution_y = w, h
    scene.render.resolution_percentage = 100
    scene.render.pixel_aspect_x = scene.render.pixel_aspect_y = 1.0

    for o in scene.objects:
        if o.type == "LIGHT" and o.data.type == "POINT":
            o.data.shadow_soft_size = a.light_radius
    glass_objects, other_objects = [], []
    for o in scene.objects:
        if o.type != "MESH":
            continue
        mats = [s.material for s in o.material_slots]
        if any(is_glass(m) for m in mats):
            glass_objects.append(o)
            for m in mats:
                if is_glass(m):
                    make_glass_sharp(m)
        else:
            other_objects.append(o)
            if a.brdf == "lambert":
                for m in mats:
                    if m is not None:
                        make_lambertian(m)
    set_world(own["sky_color"], own["ambient"])

    scene.render.engine = "CYCLES"
    c = scene.cycles
    c.device = "CPU"
    c.seed = a.seed
    c.use_animated_seed = False
    c.use_adaptive_sampling = False
    c.use_denoising = False
    c.sample_clamp_direct = 0.0
    c.sample_clamp_indirect = 0.0
    c.blur_glossy = 0.0
    c.caustics_reflective = True
    c.caustics_refractive = True
    c.max_bounces = a.max_bounces
    c.diffuse_bounces = a.diffuse_bounces
    c.glossy_bounces = min(16, a.max_bounces)
    c.transmission_bounces = a.max_bounces
    c.transparent_max_bounces = 8
    c.volume_bounces = 0
    c.pixel_filter_type = "BOX" if a.filter == "box" else "BLACKMAN_HARRIS"
    c.filter_width = 1.0 if a.filter == "box" else 1.5
    scene.render.threads_mode = "FIXED"
    scene.render.threads = a.threads
    scene.render.film_transparent = False
    scene.view_settings.view_transform = "Standard"
    scene.view_settings.look = "None"
    scene.view_settings.exposure = math.log2(own.get("exposure", 1.0))
    scene.view_settings.gamma = 1.0
    scene.display_settings.display_device = "sRGB"
    scene.sequencer_colorspace_settings.name = "sRGB"
    scene.render.image_settings.file_format = "PNG"
    scene.render.image_settings.color_mode = "RGB"
    scene.render.image_settings.color_depth = "8"
    scene.render.dither_intensity = 0.0
    if a.crop:
        x0, y0, x1, y1 = a.crop
        scene.render.use_border = True
        scene.render.use_crop_to_border = False
        scene.render.border_min_x, scene.render.border_max_x = x0 / w, x1 / w
        scene.render.border_min_y, scene.render.border_max_y = 1.0 - y1 / h, 1.0 - y0 / h

    info = {"gltf": os.path.basename(a.gltf), "spp": a.spp, "seed": a.seed, "threads": a.threads,
            "light_radius_m": a.light_radius, "diffuse_bounces": a.diffuse_bounces,
            "max_bounces": a.max_bounces,
            "filter": a.filter, "brdf": a.brdf, "crop": a.crop, "blender": bpy.app.version_string,
            "glass_objects": sorted(o.name for o in glass_objects)}
    if not a.masks_only:
        info["seconds"] = render(os.path.join(os.path.abspath(a.out_dir), "cycles.png"), a.spp)

    # Masks: no lights but emission, direct paths only.
    c.max_bounces = c.diffuse_bounces = c.glossy_bounces = c.transmission_bounces = 0
    c.transparent_max_bounces = 0
    scene.view_settings.exposure = 0.0
    lights = [o for o in scene.objects if o.type == "LIGHT"]
    white, black = emission_material("gb_white", 1.0), emission_material("gb_black", 0.0)
    for o in scene.objects:
        if o.type == "MESH":
            for s in o.material_slots:
                s.material = white if o in glass_objects else black
    for o in lights:
        o.hide_render = True
    set_world((0.0, 0.0, 0.0), (0.0, 0.0, 0.0))
    render(os.path.join(os.path.abspath(a.out_dir), "glass.png"), 16)

    # The straight-line shadow of the glass: the point lights alone on white diffuse surfaces,
    # once with the glass objects as opaque shadow casters invisible to the camera, once without.
    c.max_bounces = 1
    c.diffuse_bounces = 0
    lit = diffuse_material("gb_lit", 0.8)
    for o in scene.objects:
        if o.type == "MESH":
            for s in o.material_slots:
                s.material = lit
    for o in lights:
        o.hide_render = not (o.data.type == "POINT")
        if o.data.type == "POINT":
            o.data.shadow_soft_size = 0.0
    for o in other_objects:
        if o.name.startswith("area_light"):
            o.hide_render = True
    for o in glass_objects:
        o.visible_camera = False
    render(os.path.join(os.path.abspath(a.out_dir), "shadow_cast.png"), 4)
    for o in glass_objects:
        o.hide_render = True
    render(os.path.join(os.path.abspath(a.out_dir), "shadow_free.png"), 4)
    with open(os.path.join(a.out_dir, "cycles.json"), "w", encoding="utf-8") as f:
        json.dump(info, f, indent=1)
    print("pathtrace_check.py: wrote %s (%s)" % (a.out_dir, json.dumps(info)))


if __name__ == "__main__":
    main()
