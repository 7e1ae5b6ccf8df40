#pragma once
// The built-in probe: a procedural clear sky with a sun, made in code so that the
// default render needs no files.
#include <cstdint>

#include "image/image.hpp"

namespace pem {

struct DefaultSkyParams {
  uint32_t height = 512;          // width is 2 x height
  double sun_elevation_deg = 35;  // above the horizon
  double sun_azimuth_deg = 60;    // measured from +X toward +Z, about +Y
  double sun_radius_deg = 0.53;   // angular radius of the disc (about the real sun's, doubled for stability)
  double sun_radiance = 2.0e4;    // disc radiance: the sun holds most of the power, as outdoors
};

Image make_default_sky(const DefaultSkyParams& params = {});

}  // namespace pem
