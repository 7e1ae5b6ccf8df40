// A light's region as a cone in probe space; renderer/frame/light_culling.hpp mirrors it.
// Every lobe of the shading model lies in the hemisphere around its lookup direction, so
// a region gives energy to a lookup along a only where dot(a, toward_light) > min_dot.
struct LightCone {
  vec3 toward_light;  // unit
  float min_dot;      // -sin(the cone's half-angle), below -1 for a cone past the hemisphere
};
