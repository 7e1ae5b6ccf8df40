#pragma once
// The built-in scene, made in code, for renders that name no glTF file: a 12 × 12 m ground
// plane at y = 0 (grey dielectric, roughness 0.9); a front row of five spheres of radius
// 0.5 resting on it along x at z = 0, the same white-ish dielectric with roughness 1.0,
// 0.6, 0.35, 0.15, 0.0 from left (−x) to right; and behind them (z = −1.5) a gold metal
// sphere (left) and a red dielectric sphere (right). The camera looks from the +Z side,
// slightly from above, framing all of it at a square aspect.
#include "scene/scene.hpp"

namespace pem {

inline constexpr float kDefaultSphereRadius = 0.5f;
inline constexpr float kDefaultRowRoughness[5] = {1.0f, 0.6f, 0.35f, 0.15f, 0.0f};

// Materials, in order: ground, the five row spheres (left to right), gold, red. One
// primitive per object in the same order, each with its own material.
Scene make_default_scene();

}  // namespace pem
