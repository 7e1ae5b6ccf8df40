#include "material_rule.hpp"

namespace pem::api {

MaterialShading material_shading(const RenderRequest& r) {
  if (r.material_override == MaterialOverride::Mirror) return {MaterialRule::Mirror, Glossiness{1.0}};
  if (r.glossiness) return {MaterialRule::Uniform, Glossiness{*r.glossiness}};
  if (r.material_override == MaterialOverride::Lambert) return {MaterialRule::Lambert, Glossiness{0.0}};
  return {MaterialRule::Model, Glossiness{0.0}};
}

}  // namespace pem::api
