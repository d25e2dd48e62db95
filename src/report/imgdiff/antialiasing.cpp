#include "report/imgdiff/antialiasing.h"

#include <cstring>

namespace skinbot::report {
namespace {

// NTSC YIQ rows (RGB in 0..255 -> Y, I, Q), as used by Kotsarenko & Ramos.
constexpr double kY[3] = {0.29889531, 0.58662247, 0.11448223};
constexpr double kI[3] = {0.59597799, -0.27417610, -0.32180189};
constexpr double kQ[3] = {0.21147017, -0.52261711, 0.31114694};

// Luma levels by which a blend in the other image may fall outside the two sides' range.
constexpr double kBlendSlack = 2.0;

bool sameColour(const std::uint8_t* a, const std::uint8_t* b) { return std::memcmp(a, b, 3) == 0; }

// Number of the (up to 8) neighbours of (x, y) whose colour equals that of (x, y).
int identicalNeighbours(const Image& image, int x, int y) {
  const std::uint8_t* c = image.at(x, y);
  int n = 0;
  for (int ny = y - 1; ny <= y + 1; ++ny) {
    if (ny < 0 || ny >= image.height) continue;
    for (int nx = x - 1; nx <= x + 1; ++nx) {
      if (nx < 0 || nx >= image.width || (nx == x && ny == y)) continue;
      if (sameColour(c, image.at(nx, ny))) ++n;
    }
  }
  return n;
}

// (x, y) sits inside a flat region of `image`: at least 3 neighbours share its colour.
bool insideFlatRegion(const Image& image, int x, int y) {
  return identicalNeighbours(image, x, y) >= 3;
}

// (x, y) is a side of an edge that exists in both images: flat in each and of one colour in
// both (a region that changed colour, e.g. a new mark, is no edge of the old picture).
bool unchangedFlatSide(const Image& image, const Image& other, int x, int y) {
  return sameColour(image.at(x, y), other.at(x, y)) && insideFlatRegion(image, x, y) &&
         insideFlatRegion(other, x, y);
}

}  // namespace

double yiqLuma(const std::uint8_t* p) { return kY[0] * p[0] + kY[1] * p[1] + kY[2] * p[2]; }

double yiqDistance(const std::uint8_t* a, const std::uint8_t* b) {
  const double dr = double(a[0]) - b[0], dg = double(a[1]) - b[1], db = double(a[2]) - b[2];
  const double y = kY[0] * dr + kY[1] * dg + kY[2] * db;
  const double i = kI[0] * dr + kI[1] * dg + kI[2] * db;
  const double q = kQ[0] * dr + kQ[1] * dg + kQ[2] * db;
  return 0.5053 * y * y + 0.299 * i * i + 0.1957 * q * q;
}

bool isAntialiasedPixel(const Image& image, const Image& other, int x, int y) {
  const std::uint8_t* centre = image.at(x, y);
  const double centre_luma = yiqLuma(centre);
  int identical = 0;
  double darkest = 0, brightest = 0;  // luma of neighbour minus luma of centre
  int dark_x = -1, dark_y = -1, bright_x = -1, bright_y = -1;
  for (int ny = y - 1; ny <= y + 1; ++ny) {
    if (ny < 0 || ny >= image.height) continue;
    for (int nx = x - 1; nx <= x + 1; ++nx) {
      if (nx < 0 || nx >= image.width || (nx == x && ny == y)) continue;
      const std::uint8_t* n = image.at(nx, ny);
      if (sameColour(centre, n)) {
        if (++identical > 2) return false;  // part of a flat region, not an edge pixel
        continue;
      }
      const double d = yiqLuma(n) - centre_luma;
      if (d < darkest) {
        darkest = d;
        dark_x = nx;
        dark_y = ny;
      } else if (d > brightest) {
        brightest = d;
        bright_x = nx;
        bright_y = ny;
      }
    }
  }
  // An anti-aliased pixel blends two sides, so it needs a darker and a brighter neighbour.
  if (dark_x < 0 || bright_x < 0) return false;
  // A coverage change keeps the pixel a blend of the same two sides: in `other` its luma
  // still lies between them (a new mark's colour usually does not).
  const double other_luma = yiqLuma(other.at(x, y));
  if (other_luma < centre_luma + darkest - kBlendSlack ||
      other_luma > centre_luma + brightest + kBlendSlack)
    return false;
  // The edge exists in both images when one of its sides is the same flat region in both.
  return unchangedFlatSide(image, other, dark_x, dark_y) ||
         unchangedFlatSide(image, other, bright_x, bright_y);
}

}  // namespace skinbot::report
