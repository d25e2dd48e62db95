#pragma once
// Small fixtures shared by the renderer tests.
#include <cmath>
#include <cstdint>
#include <memory>
#include <stdexcept>
#include <string>

#include "mesh/tri_mesh.h"
#include "report/image.h"
#include "report/render/scene.h"

namespace skinbot::report::render::testing {

/// An n x n vertex grid over [x0, x1] x [y0, y1] in the plane z = z0 (normals +z).
inline std::shared_ptr<TriMesh> gridMesh(int n, double x0, double x1, double y0, double y1,
                                         double z0) {
  auto m = std::make_shared<TriMesh>();
  m->V.resize(n * n, 3);
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i)
      m->V.row(j * n + i) << x0 + (x1 - x0) * i / (n - 1), y0 + (y1 - y0) * j / (n - 1), z0;
  m->F.resize(2 * (n - 1) * (n - 1), 3);
  int f = 0;
  for (int j = 0; j + 1 < n; ++j)
    for (int i = 0; i + 1 < n; ++i) {
      const int a = j * n + i, b = a + 1, c = a + n, d = c + 1;
      m->F.row(f++) << a, b, d;
      m->F.row(f++) << a, d, c;
    }
  return m;
}

/// A closed UV sphere mesh of radius r at c with `slices` x `stacks` quads (2 triangles each,
/// minus the pole fans), optionally with a bumpy radius so normals vary.
inline std::shared_ptr<TriMesh> sphereMesh(const Vec3& c, double r, int slices, int stacks,
                                           double bump = 0.0) {
  auto m = std::make_shared<TriMesh>();
  const int nv = (stacks - 1) * slices + 2;
  m->V.resize(nv, 3);
  m->V.row(0) = (c + Vec3(0, 0, r)).transpose();
  m->V.row(nv - 1) = (c - Vec3(0, 0, r)).transpose();
  for (int i = 1; i < stacks; ++i)
    for (int j = 0; j < slices; ++j) {
      const double th = M_PI * i / stacks, ph = 2 * M_PI * j / slices;
      const double rr = r * (1.0 + bump * std::sin(5 * ph) * std::sin(4 * th));
      m->V.row(1 + (i - 1) * slices + j) =
          (c + rr * Vec3(std::sin(th) * std::cos(ph), std::sin(th) * std::sin(ph), std::cos(th)))
              .transpose();
    }
  const auto ring = [slices](int i, int j) { return 1 + (i - 1) * slices + (j % slices); };
  m->F.resize(2 * slices * (stacks - 1), 3);
  int f = 0;
  for (int j = 0; j < slices; ++j) {
    m->F.row(f++) << 0, ring(1, j), ring(1, j + 1);
    m->F.row(f++) << nv - 1, ring(stacks - 1, j + 1), ring(stacks - 1, j);
  }
  for (int i = 1; i + 1 < stacks; ++i)
    for (int j = 0; j < slices; ++j) {
      m->F.row(f++) << ring(i, j), ring(i + 1, j), ring(i + 1, j + 1);
      m->F.row(f++) << ring(i, j), ring(i + 1, j + 1), ring(i, j + 1);
    }
  return m;
}

/// Pixel (x, y), throwing std::out_of_range (a test failure) outside the image.
inline const std::uint8_t* checkedAt(const Image& img, int x, int y) {
  if (x < 0 || y < 0 || x >= img.width || y >= img.height)
    throw std::out_of_range("pixel (" + std::to_string(x) + ", " + std::to_string(y) +
                            ") is outside the " + std::to_string(img.width) + "x" +
                            std::to_string(img.height) + " image");
  return img.at(x, y);
}

/// Largest per-channel difference between pixel (x, y) and an sRGB colour in [0, 1].
inline int colorDistance(const Image& img, int x, int y, const Vec3& rgb) {
  const std::uint8_t* p = checkedAt(img, x, y);
  int d = 0;
  for (int k = 0; k < 3; ++k)
    d = std::max(d, std::abs(static_cast<int>(p[k]) - static_cast<int>(std::lround(255 * rgb[k]))));
  return d;
}

}  // namespace skinbot::report::render::testing
