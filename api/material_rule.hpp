#pragma once
// How a request's materials are shaded, decided once for the PEM render and the
// reference tracer so the two compare pixel for pixel.
#include "core/units.hpp"
#include "render_request.hpp"

namespace pem::api {

enum class MaterialRule {
  Model,    // the glTF metallic-roughness materials
  Lambert,  // albedo × the diffuse term
  Uniform,  // albedo × the lobe at the request's glossiness
  Mirror,   // a white mirror (g = 1)
};

struct MaterialShading {
  MaterialRule rule = MaterialRule::Model;
  Glossiness glossiness{0.0};  // the uniform g of Lambert (0), Uniform and Mirror (1)
};

// The mirror override wins, then a request's glossiness, then the Lambert override;
// otherwise the glTF model (spec/conventions.md, material overrides).
MaterialShading material_shading(const RenderRequest& request);

}  // namespace pem::api
