#pragma once
/// Anti-aliasing detection for image diffs, after the idea described for pixelmatch
/// (Mapbox) and in Vysniauskas, "Anti-aliased pixel and intensity slope detector" (2009).
#include "report/image.h"

namespace skinbot::report {

/// Luma (the Y of NTSC YIQ) of the RGB pixel p[0..2], in [0, 255].
double yiqLuma(const std::uint8_t* p);

/// Perceptual colour distance between RGB pixels a and b: the weighted squared YIQ
/// difference 0.5053 dY^2 + 0.299 dI^2 + 0.1957 dQ^2 (Kotsarenko & Ramos 2010).
/// Range [0, 35215]: 35215 is the largest distance between any two 8-bit colours
/// (black against white gives 0.5053 * 255^2 = 32857).
double yiqDistance(const std::uint8_t* a, const std::uint8_t* b);

/// True when pixel (x, y) of `image` looks like an anti-aliased edge pixel, judged with
/// the help of `other` (the image it is being compared with, same size):
///  - at most 2 of its (up to 8) neighbours have exactly its colour (it is not inside a
///    flat region),
///  - it has both a strictly darker and a strictly brighter neighbour (by luma), i.e. it
///    lies on a slope between two regions,
///  - its luma in `other` lies between the lumas of those darkest and brightest
///    neighbours (2 levels of slack): still a blend of the same two sides, and
///  - its darkest or its brightest neighbour has the same colour in both images and sits
///    inside a flat region (at least 3 of that neighbour's own neighbours share its exact
///    colour) in BOTH images, so the edge it belongs to exists in both and only the
///    coverage of this pixel changed. (Stricter than pixelmatch, which does not ask for the
///    same colour: there, a pixel next to a new solid mark over a flat background counted
///    as anti-aliasing and the mark's border was lost.)
/// Preconditions: 0 <= x < width, 0 <= y < height, `other` has the same size.
bool isAntialiasedPixel(const Image& image, const Image& other, int x, int y);

}  // namespace skinbot::report
