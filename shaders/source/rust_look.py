"""The look of rust on steel as one node group, "Corrode Rust Look" (shaders/rust_look.json).

    /usr/bin/python3 shaders/source/rust_look.py > shaders/rust_look.json

The simulation's state comes in per point (the run's attributes, or its maps): the rust's own
colour from its phases (core/appearance/rust_state.h), the signed distance to the rust's front,
the rust layer's thickness and the metal lost, how far the metal is eaten through, pits, cracks,
blisters, deposits and when the rust formed. Out come base colour, roughness, metallic, height
and alpha over the steel. Everything this adds is drawn at lengths in metres (docs/look.md has
each property, where it comes from, and its reference value in shared rust-look.md):

- the front wanders by noise over 0.2-10 mm, with satellite spots in the band ahead of it;
- the layer is a tint where thin and a crust where thick (opacity by thickness);
- lightness and hue vary in blotches (5-30 mm), specks (0.3-2 mm) and gradients (10-50 cm);
- matte rust, roughness about 0.9 +- 0.05;
- the rust's top stands above the steel (thickness minus the metal lost); heavy rust is laminar
  scale, flakes 2-20 mm across whose edges lift, some fallen off to the dark inner layer;
- pits are craters 0.3-3 mm across with dark bottoms and red rims, cracks dark lines with rims;
- holes where the metal is eaten through, with a darker, flaking rim;
- Time plays the run back: young rust is a thin orange tint that darkens and thickens with age.

Core (core/appearance/look_graph.h) and Blender evaluate this same definition.
"""

import json
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from node_graph import COLOR, FLOAT, VECTOR, Graph, clamp01, maximum, minimum, mix, ramp, smoothstep  # noqa: E402

# Standard deviation of Blender's Noise Texture Fac (mean 0.5) by Detail, at Roughness 0.5
# (tests/python/test_rust_look.py checks these against the noise itself).
NOISE_DEVIATION = {0: 0.1323, 1: 0.0987, 2: 0.0867, 3: 0.0814}
FRONT_DEVIATION = 0.0694  # Detail 5, Roughness 0.6

# Colours, linear Rec.709 (Munsell renotation, illuminant C adapted to D65; rust-look.md).
FRESH = (0.4246, 0.1400, 0.0312)        # 5YR 5/8: fresh thin rust, ferrihydrite/lepidocrocite
INNER = (0.040, 0.026, 0.018)           # near 5YR 2/1: the dark, magnetite-rich inner layer and pit bottoms
HEMATITE_RED = (0.1724, 0.0356, 0.0221)  # 10R 3/6: pit rims
DEPOSIT = (0.30, 0.29, 0.26)            # calcareous seawater deposit, greyed by the rust it grows on
# Weathered steel, the inputs' defaults (the material links the object's own: look_settings.cpp).
WEATHERED_STEEL, WEATHERED_ROUGHNESS = (0.23, 0.215, 0.20), 0.55
# Principled specular: porous rust sends most of its specular energy into the diffuse.
RUST_SPECULAR, STEEL_SPECULAR = 0.15, 0.5


def build():
    g = Graph("Corrode Rust Look", "Rust on steel from the simulation's state (docs/look.md): base colour, "
              "roughness, metallic, height (m) and alpha, with detail drawn at physical lengths.", version=1)
    # --- state per point ---
    position = g.input("Position", VECTOR, (0.0, 0.0, 0.0), description="metres: Object coordinates x Metres Per Unit")
    rust_color = g.input("Rust Color", COLOR, FRESH, description="the rust's own colour (its phases, age, shelter)")
    front_in = g.input("Front", FLOAT, -1.0, description="m, signed distance to the rust's front, > 0 inside")
    thickness_in = g.input("Thickness", FLOAT, 0.0, 0.0, description="m, rust layer at the end of the run")
    loss_in = g.input("Loss", FLOAT, 0.0, 0.0, description="m, metal lost at the end of the run")
    through_in = g.input("Through", FLOAT, 0.0, 0.0, 1.0, description="share of the metal eaten through (1: a hole)")
    pit_in = g.input("Pit", FLOAT, 0.0, 0.0, 1.0, description="pit density, 0..1")
    crack_in = g.input("Crack", FLOAT, 0.0, 0.0, 1.0, description="crack density, 0..1")
    blister_in = g.input("Blister", FLOAT, 0.0, description="m, blister height")
    deposit_in = g.input("Deposit", FLOAT, 0.0, 0.0, 1.0, description="deposit density, 0..1")
    onset_in = g.input("Onset", FLOAT, 0.0, description="when the rust formed here (the run's time unit)")
    # --- settings ---
    time = g.input("Time", FLOAT, 1.0e6, description="the run's time shown; at End or later, the end state")
    end = g.input("End", FLOAT, 1.0, description="the run's end (iterations or years)")
    exponent = g.input("Growth Exponent", FLOAT, 0.5, 0.0, 2.0, description="layer thickness grows as age^n")
    threshold = g.input("Through Threshold", FLOAT, 0.5, 0.0, 1.0, description="Through at which a hole opens")
    through_noise = g.input("Through Noise", FLOAT, 0.3, 0.0, 1.0, description="raggedness of hole edges, in Through")
    steel_color = g.input("Steel Color", COLOR, WEATHERED_STEEL, description="bare steel's base colour")
    steel_roughness = g.input("Steel Roughness", FLOAT, WEATHERED_ROUGHNESS, 0.0, 1.0)
    steel_metallic = g.input("Steel Metallic", FLOAT, 1.0, 0.0, 1.0)
    relief = g.input("Relief", FLOAT, 1.0, 0.0, 4.0, description="scales the rust's relief")
    feature_scale = g.input("Feature Scale", FLOAT, 1.0, 0.05, 20.0, description="scales every feature length")
    tone = g.input("Tone", FLOAT, 0.0, -1.0, 1.0, description="-1 fresher, +1 older and darker")

    inverse_scale = 1.0 / maximum(feature_scale, 0.05)

    def field(length, detail, offset, label, roughness=0.5, deviation=None):
        """Noise of features about `length` metres across, as a z-score (mean 0, deviation 1)."""
        at = position + offset
        fac = g.noise(at, inverse_scale * (1.0 / length), detail, roughness, label=label)
        sd = deviation or NOISE_DEVIATION[detail]
        return g.math("MULTIPLY_ADD", fac, 1.0 / sd, -0.5 / sd, label=label + " z")

    front_z = field(0.010, 5, (0.0, 0.0, 0.0), "front", 0.6, FRONT_DEVIATION)
    blotch_z = field(0.022, 3, (3.1, -7.4, 1.9), "blotch")
    hue_z = field(0.012, 2, (-5.3, 2.2, 8.6), "hue")
    speck_z = field(0.0014, 1, (7.7, 4.1, -2.8), "speck")
    gradient_z = field(0.30, 1, (-1.6, -9.2, 4.4), "gradient")
    plate_z = field(0.011, 2, (9.4, 6.3, -6.1), "plate")
    spall_z = field(0.016, 1, (-8.2, 5.5, 3.3), "spall")
    pit_z = field(0.0022, 0, (2.6, -3.9, -8.8), "pit")
    crack_z = field(0.006, 2, (-4.4, -6.6, 6.9), "crack line")
    grain_z = field(0.004, 1, (6.1, 8.8, 2.7), "grain")
    nodule_z = field(0.0005, 2, (-2.3, 7.9, -5.4), "nodule")
    lump_z = field(0.0035, 2, (4.8, -1.1, 9.7), "lump")
    swell_z = field(0.018, 2, (-9.6, 1.8, 5.2), "swell")

    # --- time: the share of its final age the rust has reached ---
    onset = maximum(onset_in, 0.0)
    # Shown once formed (the front of the past wanders too); at End and after, the end state.
    at_end = 1.0 - (time < end)
    formed = time > onset + g.math("ABSOLUTE", front_z) * (end * 0.02)
    visible = maximum(formed, at_end)
    age_share = maximum(clamp01((time - onset) / maximum(end - onset, 1e-6)), at_end)
    growth = g.math("POWER", age_share, exponent, label="growth")

    # --- the front: noisy at 0.2-10 mm, satellite spots up to 8 mm ahead of it ---
    length_scale = maximum(feature_scale, 0.05)
    front = front_in + front_z * (length_scale * 0.0015)
    core = front > 0.0
    ahead = ramp(-0.008, 0.0, front / length_scale)
    satellite = (speck_z > 2.6 - 1.0 * ahead) * (front > length_scale * -0.008)
    rust = maximum(core, satellite) * visible

    # --- the layer: thickness varies in blotches and gradients, thinner at the front ---
    variation = maximum(1.0 + blotch_z * 0.28, 0.2) * maximum(1.0 + gradient_z * 0.15, 0.3)
    edge_taper = ramp(0.0, 0.010, front / length_scale)
    young = maximum(thickness_in, 2.0e-5) * growth * 0.4
    plain = mix(young, thickness_in * growth * edge_taper, core)   # the layer without its variation
    thickness = mix(young, thickness_in * growth * edge_taper * variation, core)
    # A rust layer hides the metal below it by its thickness: 8 um hides about 63 %.
    cover = (1.0 - g.math("EXPONENT", thickness * (-1.0 / 8.0e-6))) * rust
    # Ahead of the front the steel is stained by a thin film, fading over 20 mm: the rust's edge
    # is a gradient, not the edge of a coat of paint.
    halo = ramp(-0.020, 0.0, front / length_scale)
    film = halo * halo * maximum(0.55 + blotch_z * 0.3 + speck_z * 0.1, 0.0) * (1.0 - core) * visible
    cover = maximum(cover, film * 0.6)

    # --- colour ---
    color = mix(FRESH, rust_color, g.math("SQRT", age_share))          # young rust is fresh orange
    color = mix(color, FRESH, (1.0 - core) * 0.25)                     # satellites are younger rust
    color = mix(color, FRESH, maximum(tone * -1.0, 0.0))
    color = color * (1.0 - maximum(tone, 0.0) * 0.45)
    # Hue: orange and darker brown patches, the mixture of phases varying over millimetres.
    color = mix(color, color * (1.35, 1.08, 0.72), ramp(0.3, 1.8, hue_z) * 0.7)
    color = mix(color, color * (1.2, 1.05, 0.85), ramp(0.0, 2.0, gradient_z) * 0.5)   # ochre over decimetres
    color = mix(color, color * (0.72, 0.64, 0.6), ramp(-0.4, -1.9, hue_z) * 0.5)
    # Lightness at three scales: 15-35 % of its mean over 10 cm (rust-look.md).
    lightness = maximum(1.0 + blotch_z * -0.14, 0.4) * maximum(1.0 + speck_z * 0.10, 0.4) * \
        maximum(1.0 + gradient_z * 0.12, 0.4)
    color = color * lightness
    # Thick crust darker than a thin layer (cemented, the inner layer showing).
    color = color * (1.0 - smoothstep(5.0e-5, 6.0e-4, thickness) * 0.15)
    # Deposits (seawater): a whitish scale over the oxide.
    color = mix(color, DEPOSIT, clamp01(deposit_in * (0.7 + blotch_z * 0.25)))

    # --- heavy rust: laminar scale, flakes 2-20 mm that lift at their edges and fall off ---
    through = clamp01(through_in)
    rim = smoothstep(threshold * 0.55, threshold, through)             # thinned metal round a hole
    heavy = maximum(smoothstep(8.0e-5, 4.0e-4, thickness), rim) * core
    flake = smoothstep(0.45, 0.75, plate_z) * heavy                     # where the top layer still lies
    lifted = smoothstep(0.3, 0.55, plate_z) * (1.0 - smoothstep(0.55, 1.1, plate_z)) * heavy  # its edges curl up
    spall = smoothstep(1.8, 2.1, spall_z) * heavy                       # fallen off: the dark inner layer
    lift = minimum(thickness * 1.2, 1.0e-3) * relief
    color = color * (1.0 + flake * 0.1) * (1.0 - heavy * (1.0 - flake) * 0.12)
    color = mix(color, INNER, spall * 0.6)

    # --- pits: craters, dark at the bottom, a red rim (pit density from the simulation) ---
    pit = clamp01(pit_in)
    pit_threshold = 3.2 - smoothstep(0.0, 0.6, pit) * 2.0              # sites: share of area grows with density
    crater = smoothstep(pit_threshold, pit_threshold + 0.45, pit_z) * core
    pit_rim = smoothstep(pit_threshold - 0.3, pit_threshold, pit_z) * (1.0 - crater) * core
    pit_depth = (pit * 1.2e-3 + 3.0e-4) * relief * length_scale
    color = mix(color, INNER, crater * 0.85)
    color = mix(color, HEMATITE_RED, pit_rim * 0.35)

    # --- cracks: dark lines with raised rims (crack density from the simulation) ---
    crack_mask = ramp(0.0, 0.4, crack_in) * core
    crack_ridge = 1.0 - g.math("ABSOLUTE", crack_z) * (1.0 / 3.0)
    crack_line = smoothstep(0.975, 0.995, crack_ridge) * crack_mask
    crack_rim = smoothstep(0.93, 0.975, crack_ridge) * (1.0 - crack_line) * crack_mask
    color = mix(color, INNER, crack_line * 0.9)

    # --- holes: where the metal is eaten through, ragged, with a darker rim ---
    hole = (through + front_z * (through_noise * 0.1)) > threshold
    color = mix(color * (1.0 - rim * 0.35), INNER, rim * 0.3)

    # --- over the steel ---
    # Weathered steel is tarnished unevenly: a little lighter and darker over centimetres.
    steel_grain = maximum(1.0 + grain_z * 0.015 + blotch_z * 0.06 + gradient_z * 0.06, 0.5)
    base_color = mix(steel_color * steel_grain, color, cover)
    rust_roughness = clamp01(0.9 + grain_z * 0.035 + speck_z * 0.015 + spall * 0.04 + rim * 0.04)
    steel_rough = clamp01(steel_roughness + grain_z * 0.02 + blotch_z * 0.03 + gradient_z * 0.03)
    roughness = mix(steel_rough, rust_roughness, cover)
    metallic = steel_metallic * (1.0 - cover)
    # Porous rust sends most of its specular energy into the diffuse (seed 001 sect. 3.2): its
    # dielectric specular is well under a smooth surface's, and dry rust shows no sheen.
    specular = mix(STEEL_SPECULAR, RUST_SPECULAR - clamp01(spall + crater) * 0.07, cover)

    # The rust's top over the original surface; Relief scales all but its mean.
    top = plain - loss_in * growth + (thickness - plain) * relief
    plates = flake * thickness * 0.4 * relief + lifted * lift * 0.6 - spall * thickness * 0.6 * relief
    # A crust is lumpy: nodules of 0.3-1 mm, lumps of a few mm and swells of centimetres, by its thickness.
    grain = (nodule_z * 0.06 + lump_z * 0.1 + swell_z * 0.2) * minimum(thickness, 1.5e-3) * relief
    pits = crater * pit_depth * -1.0 + pit_rim * pit_depth * 0.15
    cracks = crack_line * (thickness * 0.5 + 3.0e-4 * relief) * -1.0 + crack_rim * 1.0e-4 * relief
    # Bare steel is not smooth either: micrometres of pitting and grain.
    steel_relief = (nodule_z * 0.6 + speck_z * 0.4) * 6.0e-6 * relief
    height = (top + plates + grain + pits + cracks + blister_in) * rust + steel_relief * (1.0 - rust)

    g.output("Base Color", COLOR, base_color)
    g.output("Roughness", FLOAT, roughness)
    g.output("Metallic", FLOAT, metallic)
    g.output("Specular", FLOAT, specular, description="Principled Specular (IOR level): lower on porous rust")
    g.output("Height", FLOAT, height, description="m along the normal, from the original surface")
    g.output("Alpha", FLOAT, 1.0 - hole * rust, description="0 where rusted through")
    g.output("Rust", FLOAT, rust, description="1 where rust shows")
    return g


def definition():
    return build().definition()


if __name__ == "__main__":
    json.dump(definition(), sys.stdout, indent=1)
    sys.stdout.write("\n")
