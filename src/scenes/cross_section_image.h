#pragma once
/// A skin cross-section drawn as a 2D figure: every cut tetrahedron filled with the colour
/// of its shell thickness, the outer and inner outlines, a scale bar and a colour bar.
#include <string>

#include "design/skin_cross_section.h"
#include "report/image.h"

namespace skinbot::scenes {

struct CrossSectionImageOptions {
  int width = 1200, height = 800;  ///< pixels (> 64 each)
  double thickness_min_m = 0.0;    ///< colour bar range (m), min < max
  double thickness_max_m = 0.010;
  std::string title;  ///< drawn at the top left (ASCII)
};

/// Draws `cut` fitted into the image with a margin (equal scale on both axes; plane axis u to
/// the right, v up). Deterministic. Throws Error(kBadInput) for an empty cut or bad options.
report::Image drawCrossSection(const design::CrossSection& cut,
                               const CrossSectionImageOptions& options);

}  // namespace skinbot::scenes
