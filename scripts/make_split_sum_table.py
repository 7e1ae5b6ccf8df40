#!/usr/bin/python3
"""Writes the split-sum tables of glTF's metallic-roughness BRDF, the renderer's weights of
its two lookups (renderer/shading/material_model.hpp), as C++:

    renderer/shading/split_sum_table.cpp   the CPU's and the tracer's "pem" model; the shading
                                           pass has the same numbers in a buffer

scale = ∫ D V (1 − Fc) cos dl and bias = ∫ D V Fc cos dl, Fc = (1 − v·h)⁵, GGX with
α = roughness², V the height-correlated Smith visibility: the directional albedo of the
BRDF the glTF specification defines, single scattering (so it loses energy at high
roughness, as that BRDF does). 32 × 32 nodes, n·v = i/31 (the first column at 1e-3) and
roughness = j/31; each node a 256 × 256 midpoint quadrature of GGX's visible normals with
the first uniform as 1 − (1 − u)³, which resolves the long tail (within 1e-4 of converged).

diffuse = ∫ (1 − F(v·h)) cos/π dl, F = 0.04 + 0.96 (1 − v·h)⁵: the share of a dielectric's
diffuse that fresnel_mix leaves under its specular layer, at the same 32 n·v; a 400 × 400
midpoint sum in (cos θ, φ) of a smooth integrand.
Checked in tests/test_gltf_brdf_tables.cpp against Blender Cycles' table_ggx_E, three.js's
DFG LUT and the tracer's own quadrature.

    scripts/make_split_sum_table.py        (Debian's python3-numpy)
"""
import os

import numpy as np

REPO = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
NODES, STRATA, LEAST_N_DOT_V, LEAST_ALPHA = 32, 256, 1e-3, 1e-4


def split_sum(n_dot_v, roughness):
    a = max(roughness * roughness, LEAST_ALPHA)
    v = np.array([np.sqrt(1.0 - n_dot_v * n_dot_v), 0.0, n_dot_v])
    u = (np.arange(STRATA) + 0.5) / STRATA
    u1, x2 = (g.ravel() for g in np.meshgrid(u, u))
    x1, jacobian = 1.0 - (1.0 - u1) ** 3, 3.0 * (1.0 - u1) ** 2
    # Heitz 2018: the view stretched to unit roughness, a point on the projected disk, back.
    vh = np.array([a * v[0], a * v[1], v[2]])
    vh /= np.linalg.norm(vh)
    t1 = np.array([-vh[1], vh[0], 0.0]) / np.hypot(vh[0], vh[1]) if vh[0] or vh[1] else np.array([1.0, 0, 0])
    t2 = np.cross(vh, t1)
    r, phi = np.sqrt(x1), 2.0 * np.pi * x2
    p1 = r * np.cos(phi)
    s = 0.5 * (1.0 + vh[2])
    p2 = (1.0 - s) * np.sqrt(np.maximum(0.0, 1.0 - p1 * p1)) + s * r * np.sin(phi)
    nh = p1[:, None] * t1 + p2[:, None] * t2 + np.sqrt(np.maximum(0.0, 1.0 - p1 * p1 - p2 * p2))[:, None] * vh
    h = np.stack([a * nh[:, 0], a * nh[:, 1], np.maximum(0.0, nh[:, 2])], axis=1)
    h /= np.linalg.norm(h, axis=1)[:, None]
    v_dot_h = h @ v
    n_dot_l = 2.0 * v_dot_h * h[:, 2] - v[2]
    lam = lambda c: 0.5 * (np.sqrt(1.0 + a * a * (1.0 - c * c) / (c * c)) - 1.0)
    # f cos / pdf without Fresnel is G₂(v, l) / G₁(v) for visible-normal samples.
    above = n_dot_l > 0.0
    c = np.where(above, n_dot_l, 1.0)
    w = np.where(above, (1.0 + lam(n_dot_v)) / (1.0 + lam(n_dot_v) + lam(c)), 0.0) * jacobian
    fc = np.clip(1.0 - v_dot_h, 0.0, 1.0) ** 5
    return float(np.mean(w * (1.0 - fc))), float(np.mean(w * fc))


def diffuse_under_fresnel(n_dot_v):
    v = np.array([np.sqrt(1.0 - n_dot_v * n_dot_v), 0.0, n_dot_v])
    u = (np.arange(400) + 0.5) / 400
    c, phi = (g.ravel() for g in np.meshgrid(u, 2.0 * np.pi * u))
    s = np.sqrt(1.0 - c * c)
    l = np.stack([s * np.cos(phi), s * np.sin(phi), c], axis=1)
    v_dot_h = np.sqrt(np.clip(0.5 * (1.0 + l @ v), 0.0, 1.0))
    f = 0.04 + 0.96 * (1.0 - v_dot_h) ** 5
    return float(np.mean((1.0 - f) * c / np.pi) * 2.0 * np.pi)


def main():
    table = [[split_sum(max(i / (NODES - 1), LEAST_N_DOT_V), j / (NODES - 1)) for i in range(NODES)]
             for j in range(NODES)]
    diffuse = [diffuse_under_fresnel(max(i / (NODES - 1), LEAST_N_DOT_V)) for i in range(NODES)]
    rows = [", ".join(f"{{{a:.6f}f, {b:.6f}f}}" for a, b in row) for row in table]
    header = ("// Written by scripts/make_split_sum_table.py (its docstring says how); do not edit.\n"
              f"// kSplitSumTable [roughness j/{NODES - 1}][n·v i/{NODES - 1}]: (scale, bias) of F0 · scale + bias;\n"
              f"// kDiffuseUnderFresnel [n·v i/{NODES - 1}]: the dielectric diffuse's share under its specular layer.\n")
    with open(os.path.join(REPO, "renderer", "shading", "split_sum_table.cpp"), "w") as f:
        f.write(header + '#include "shading/split_sum_table.hpp"\n\nnamespace pem {\n\n'
                "const SplitSumEntry kSplitSumTable[kSplitSumNodes][kSplitSumNodes] = {\n")
        f.writelines(f"    {{{row}}},\n" for row in rows)
        f.write("};\n\nconst float kDiffuseUnderFresnel[kSplitSumNodes] = {\n")
        f.write("    " + ", ".join(f"{d:.6f}f" for d in diffuse) + "};\n\n}  // namespace pem\n")


if __name__ == "__main__":
    main()
