#pragma once
// The split-sum weights of glTF's metallic-roughness BRDF, made by
// scripts/make_split_sum_table.py (the shading pass reads them from a buffer, in this layout):
// GGX's directional albedo at 32 × 32 nodes, a surface's specular albedo being
// F0 · scale + bias, and the share of a dielectric's diffuse under its specular layer.
namespace pem {

struct SplitSumEntry {
  float scale, bias;
};

inline constexpr int kSplitSumNodes = 32;

// [roughness j / 31][n·v i / 31]
extern const SplitSumEntry kSplitSumTable[kSplitSumNodes][kSplitSumNodes];
// [n·v i / 31]
extern const float kDiffuseUnderFresnel[kSplitSumNodes];

}  // namespace pem
