#include "report/render/render_geometry.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <numbers>

namespace skinbot::report::render {
namespace {

constexpr double kTwoPi = 2.0 * std::numbers::pi;

/// A unit vector perpendicular to unit vector t (deterministic choice).
Vec3 anyPerpendicular(const Vec3& t) {
  const Vec3 axis = std::abs(t.x()) < 0.6 ? Vec3::UnitX() : Vec3::UnitY();
  return (axis - axis.dot(t) * t).normalized();
}

}  // namespace

std::uint32_t GeometryBuffer::addVertex(const Vec3& p, const Vec3& n, double scalar) {
  const std::uint32_t index = numVertices();
  vertices.insert(vertices.end(),
                  {static_cast<float>(p.x()), static_cast<float>(p.y()), static_cast<float>(p.z()),
                   static_cast<float>(n.x()), static_cast<float>(n.y()), static_cast<float>(n.z()),
                   static_cast<float>(scalar)});
  return index;
}

GeometryBuffer unitSphere(int slices, int stacks) {
  GeometryBuffer g;
  for (int i = 0; i <= stacks; ++i) {
    const double theta = std::numbers::pi * i / stacks;  // from +z down to -z
    for (int j = 0; j <= slices; ++j) {
      const double phi = kTwoPi * j / slices;
      const Vec3 n(std::sin(theta) * std::cos(phi), std::sin(theta) * std::sin(phi),
                   std::cos(theta));
      g.addVertex(n, n);
    }
  }
  const auto idx = [slices](int i, int j) {
    return static_cast<std::uint32_t>(i * (slices + 1) + j);
  };
  for (int i = 0; i < stacks; ++i)
    for (int j = 0; j < slices; ++j) {
      if (i > 0) g.addTriangle(idx(i, j), idx(i + 1, j), idx(i, j + 1));
      if (i + 1 < stacks) g.addTriangle(idx(i, j + 1), idx(i + 1, j), idx(i + 1, j + 1));
    }
  return g;
}

namespace {
/// Adds a disk of radius 1 at height z facing `normal_z` (+1 or -1).
void addDisk(int slices, double z, double normal_z, GeometryBuffer* g) {
  const Vec3 n(0, 0, normal_z);
  const std::uint32_t c = g->addVertex(Vec3(0, 0, z), n);
  const std::uint32_t first = g->numVertices();
  for (int j = 0; j < slices; ++j) {
    const double phi = kTwoPi * j / slices;
    g->addVertex(Vec3(std::cos(phi), std::sin(phi), z), n);
  }
  for (int j = 0; j < slices; ++j) {
    const std::uint32_t a = first + j, b = first + (j + 1) % slices;
    if (normal_z > 0)
      g->addTriangle(c, a, b);
    else
      g->addTriangle(c, b, a);
  }
}
}  // namespace

GeometryBuffer unitCylinder(int slices) {
  GeometryBuffer g;
  for (int j = 0; j <= slices; ++j) {
    const double phi = kTwoPi * j / slices;
    const Vec3 n(std::cos(phi), std::sin(phi), 0.0);
    g.addVertex(n, n);
    g.addVertex(n + Vec3::UnitZ(), n);
  }
  for (int j = 0; j < slices; ++j) {
    const std::uint32_t a = 2 * j, b = 2 * j + 1, c = 2 * j + 2, d = 2 * j + 3;
    g.addTriangle(a, c, b);
    g.addTriangle(b, c, d);
  }
  addDisk(slices, 0.0, -1.0, &g);
  addDisk(slices, 1.0, 1.0, &g);
  return g;
}

GeometryBuffer unitCone(int slices) {
  GeometryBuffer g;
  // Side normal of a cone with base radius 1 and height 1: (cos, sin, 1) / sqrt(2).
  for (int j = 0; j <= slices; ++j) {
    const double phi = kTwoPi * j / slices;
    const double phi_mid = kTwoPi * (j + 0.5) / slices;
    const Vec3 n(std::cos(phi), std::sin(phi), 1.0);
    const Vec3 n_apex(std::cos(phi_mid), std::sin(phi_mid), 1.0);
    g.addVertex(Vec3(std::cos(phi), std::sin(phi), 0.0), n.normalized());
    g.addVertex(Vec3::UnitZ(), n_apex.normalized());
  }
  for (int j = 0; j < slices; ++j) g.addTriangle(2 * j, 2 * j + 2, 2 * j + 1);
  addDisk(slices, 0.0, -1.0, &g);
  return g;
}

void appendSmoothMesh(const TriMesh& mesh, const VecX& vertex_scalar, GeometryBuffer* out) {
  const int nv = mesh.numVertices();
  MatX3 N = MatX3::Zero(nv, 3);
  for (int f = 0; f < mesh.numFaces(); ++f) {
    const int a = mesh.F(f, 0), b = mesh.F(f, 1), c = mesh.F(f, 2);
    const Vec3 pa = mesh.V.row(a), pb = mesh.V.row(b), pc = mesh.V.row(c);
    const Vec3 area_n = (pb - pa).cross(pc - pa);  // length = twice the area
    N.row(a) += area_n.transpose();
    N.row(b) += area_n.transpose();
    N.row(c) += area_n.transpose();
  }
  const std::uint32_t base = out->numVertices();
  out->vertices.reserve(out->vertices.size() + static_cast<size_t>(nv) * 7);
  for (int i = 0; i < nv; ++i) {
    const Vec3 n = N.row(i).transpose();
    const double len = n.norm();
    const double s = vertex_scalar.size() == nv ? vertex_scalar[i] : 0.0;
    out->addVertex(mesh.V.row(i).transpose(), len > 0.0 ? Vec3(n / len) : Vec3::UnitZ(), s);
  }
  out->indices.reserve(out->indices.size() + static_cast<size_t>(mesh.numFaces()) * 3);
  for (int f = 0; f < mesh.numFaces(); ++f)
    out->addTriangle(base + mesh.F(f, 0), base + mesh.F(f, 1), base + mesh.F(f, 2));
}

void appendTube(const MatX3& points, double radius_m, bool closed, int sides, GeometryBuffer* out) {
  std::vector<Vec3> p;
  for (Eigen::Index i = 0; i < points.rows(); ++i) {
    const Vec3 q = points.row(i).transpose();
    if (p.empty() || (q - p.back()).norm() > 1e-9) p.push_back(q);
  }
  if (closed && p.size() > 2 && (p.front() - p.back()).norm() <= 1e-9) p.pop_back();
  if (p.size() < 2) return;
  if (closed && p.size() < 3) closed = false;
  if (closed) p.push_back(p.front());  // the seam ring repeats the first point
  const size_t n = p.size();

  // Unit direction of segment i (from p[i] to p[i+1]).
  std::vector<Vec3> d(n - 1);
  for (size_t i = 0; i + 1 < n; ++i) d[i] = (p[i + 1] - p[i]).normalized();

  Vec3 normal = Vec3::UnitX();  // parallel-transported ring frame
  Vec3 t_prev = Vec3::UnitZ();
  for (size_t i = 0; i < n; ++i) {
    // Incoming and outgoing directions at point i (wrapping around for closed tubes).
    Vec3 din, dout;
    if (i == 0) {
      dout = d[0];
      din = closed ? d[n - 2] : d[0];
    } else if (i == n - 1) {
      din = d[n - 2];
      dout = closed ? d[0] : d[n - 2];
    } else {
      din = d[i - 1];
      dout = d[i];
    }
    Vec3 t = din + dout;
    if (t.norm() < 1e-9) t = dout;  // a full reversal: no sensible mitre
    t.normalize();
    if (i == 0) {
      normal = anyPerpendicular(t);
    } else {
      // Parallel transport: rotate the frame by the rotation taking the previous tangent to t
      // (projecting instead breaks down at right-angle turns).
      const Vec3 axis = t_prev.cross(t);
      const double s = axis.norm(), c = t_prev.dot(t);
      if (s > 1e-12) {
        const Vec3 k = axis / s;
        normal = normal * c + k.cross(normal) * s + k * k.dot(normal) * (1.0 - c);
      }
      normal -= normal.dot(t) * t;  // remove round-off drift
      if (normal.norm() < 1e-9) normal = anyPerpendicular(t);
      normal.normalize();
    }
    t_prev = t;
    const Vec3 binormal = t.cross(normal);
    // Mitre: stretch the ring along the bend direction by 1 / cos(turn / 2).
    const double cos_half = std::clamp(0.5 * (din + dout).norm(), 1.0 / 3.0, 1.0);
    Vec3 bend = dout - din;
    bend -= bend.dot(t) * t;
    const bool bent = bend.norm() > 1e-9;
    if (bent) bend.normalize();
    for (int k = 0; k < sides; ++k) {
      const double a = kTwoPi * k / sides;
      const Vec3 dir = std::cos(a) * normal + std::sin(a) * binormal;
      Vec3 offset = radius_m * dir;
      if (bent) offset += (1.0 / cos_half - 1.0) * offset.dot(bend) * bend;
      out->addVertex(p[i] + offset, dir);
    }
  }
  const std::uint32_t base = out->numVertices() - static_cast<std::uint32_t>(n * sides);
  for (size_t i = 0; i + 1 < n; ++i)
    for (int k = 0; k < sides; ++k) {
      const std::uint32_t a = base + static_cast<std::uint32_t>(i * sides + k);
      const std::uint32_t b = base + static_cast<std::uint32_t>(i * sides + (k + 1) % sides);
      const std::uint32_t c = a + sides, e = b + sides;
      out->addTriangle(a, b, e);
      out->addTriangle(a, e, c);
    }
}

void appendPolygonFan(const MatX3& points, double lift_m, GeometryBuffer* out) {
  const Eigen::Index n = points.rows();
  if (n < 3) return;
  const Vec3 lift(0.0, 0.0, lift_m);
  Vec3 centroid = points.colwise().mean().transpose();
  Vec3 normal = Vec3::Zero();  // Newell's method
  for (Eigen::Index i = 0; i < n; ++i) {
    const Vec3 a = points.row(i), b = points.row((i + 1) % n);
    normal += Vec3((a.y() - b.y()) * (a.z() + b.z()), (a.z() - b.z()) * (a.x() + b.x()),
                   (a.x() - b.x()) * (a.y() + b.y()));
  }
  normal = normal.norm() > 0.0 ? Vec3(normal.normalized()) : Vec3::UnitZ();
  const std::uint32_t c = out->addVertex(centroid + lift, normal);
  const std::uint32_t first = out->numVertices();
  for (Eigen::Index i = 0; i < n; ++i) out->addVertex(points.row(i).transpose() + lift, normal);
  for (Eigen::Index i = 0; i < n; ++i)
    out->addTriangle(c, first + static_cast<std::uint32_t>(i),
                     first + static_cast<std::uint32_t>((i + 1) % n));
}

Mat4 segmentTransform(const Vec3& p0, const Vec3& p1, double radius) {
  const Vec3 axis = p1 - p0;
  const Vec3 z = axis.normalized();
  const Vec3 x = anyPerpendicular(z);
  const Vec3 y = z.cross(x);
  Mat4 M = Mat4::Identity();
  M.block<3, 1>(0, 0) = radius * x;
  M.block<3, 1>(0, 1) = radius * y;
  M.block<3, 1>(0, 2) = axis;
  M.block<3, 1>(0, 3) = p0;
  return M;
}

Mat4 sphereTransform(const Vec3& center, double radius) {
  Mat4 M = Mat4::Identity();
  M.topLeftCorner<3, 3>() *= radius;
  M.block<3, 1>(0, 3) = center;
  return M;
}

}  // namespace skinbot::report::render
