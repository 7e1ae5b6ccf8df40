#pragma once
// LDR-FLIP: P. Andersson, J. Nilsson, T. Akenine-Möller, M. Oskarsson, K. Åström and
// M. D. Fairchild, "FLIP: A Difference Evaluator for Alternating Images", Proc. ACM
// Comput. Graph. Interact. Tech. 3(2) (High Performance Graphics 2020). A per-pixel error
// in [0, 1] between two display images, for an observer at a given number of pixels per
// degree of visual angle: a colour difference of the images as the eye's contrast
// sensitivity blurs them, raised by how much their edges and points differ. Constants
// follow NVlabs/flip, the authors' implementation.
#include <array>
#include <numbers>
#include <vector>

#include "core/expected.hpp"
#include "image/display_transform.hpp"
#include "image/image.hpp"

namespace pem::api {

// A 0.7 m wide, 3840-pixel monitor seen from 0.7 m (the paper's default observer).
inline constexpr double kFlipDefaultPpd = 0.7 * (3840.0 / 0.7) * std::numbers::pi / 180.0;  // 67.0206
// Below 1 pixel per degree the feature detectors (sigma = 0.041 degrees) are narrower than
// a pixel and their weights underflow; above 1000 the filters grow past any display's need.
inline constexpr double kFlipMinPpd = 1.0;
inline constexpr double kFlipMaxPpd = 1000.0;

struct FlipOptions {
  DisplayOptions display;  // how linear frames are shown before FLIP compares them
  double ppd = kFlipDefaultPpd;
};

// One opponent channel's contrast-sensitivity filter as a sum of separable terms: the 2D
// kernel is sum_k terms[k](x) * terms[k](y) over offsets -radius..radius, and sums to 1.
struct FlipChannelFilter {
  std::vector<std::vector<double>> terms;
};

struct FlipSpatialFilters {
  int radius = 0;
  std::array<FlipChannelFilter, 3> channels;  // achromatic, red-green, blue-yellow
};

// The edge and point detectors, separable: d/dx is edge(x) * gaussian(y), d2/dx2 is
// point(x) * gaussian(y). gaussian sums to 1; edge and point have positive weights that
// sum to 1 and negative weights that sum to -1.
struct FlipFeatureFilters {
  int radius = 0;
  std::vector<double> gaussian, edge, point;
};

FlipSpatialFilters flip_spatial_filters(double ppd);
FlipFeatureFilters flip_feature_filters(double ppd);

// The per-pixel LDR-FLIP error (1 channel, in [0, 1]) between two display-encoded sRGB
// images (channels 0-2; values are clamped to [0, 1]). Filters replicate edge pixels.
// SizeMismatch when sizes differ; InvalidArgument when an image has fewer than 3
// channels or ppd is outside [kFlipMinPpd, kFlipMaxPpd].
Expected<Image> ldr_flip(const Image& test, const Image& reference, double ppd = kFlipDefaultPpd);

// LDR-FLIP of two linear frames as to_display(options.display) shows them.
Expected<Image> flip_error_map(const Image& test, const Image& reference, const FlipOptions& options = {});

}  // namespace pem::api
