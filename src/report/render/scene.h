#pragma once
/// What the off-screen renderer draws: plain data (Eigen only, no OpenGL), filled in by report
/// code each frame. World frame: z up, robot forward +x, left +y; lengths in metres.
/// Colours are sRGB components in [0, 1]; opacity is in [0, 1] (1 = opaque).
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "core/types.h"
#include "mesh/tri_mesh.h"
#include "report/render/camera.h"
#include "report/render/colormap.h"

namespace skinbot::report::render {

/// A square ground plane at z = 0 with grid lines, fading into the background at its rim.
struct GroundGrid {
  bool enabled = true;
  Vec2 center_m = Vec2::Zero();  ///< xy centre of the square (m)
  double half_size_m = 3.0;      ///< half the side length (m), > 0
  double spacing_m = 0.1;        ///< distance between minor grid lines (m), > 0
  int major_every = 10;          ///< every n-th line is drawn darker (>= 1)
  Vec3 color = Vec3(0.93, 0.93, 0.92);
  Vec3 line_color = Vec3(0.62, 0.64, 0.67);
};

/// A triangle mesh with optional per-vertex scalar colouring. Smooth (area-weighted vertex)
/// normals are computed from the mesh. The renderer caches uploaded geometry by content, so a
/// mesh that does not change between frames is uploaded once; move rigid parts with T_WM.
struct SceneMesh {
  std::shared_ptr<const TriMesh> mesh;  ///< required; V in the mesh frame M (m)
  Mat4 T_WM = Mat4::Identity();         ///< mesh frame to world (rigid or affine)
  Vec3 color = Vec3(0.78, 0.80, 0.84);  ///< used when vertex_scalar is empty
  double opacity = 1.0;                 ///< < 1: alpha-blended after all opaque geometry
  bool lit = true;                      ///< false: flat colour, no lighting (exact map colours)
  /// Closed, outward-oriented mesh (TriMesh's convention): back faces are culled, which halves
  /// the rasterization cost. Set false for open or inconsistently oriented meshes; then both
  /// sides are drawn and lit.
  bool closed = true;
  /// Per-vertex scalar (#V, any unit) mapped through color_map over [scalar_min, scalar_max];
  /// values outside the range clamp to the end colours. Empty: use `color`.
  VecX vertex_scalar;
  double scalar_min = 0.0;
  double scalar_max = 1.0;  ///< > scalar_min
  ColorMap color_map = ColorMap::kViridis;
};

/// A skeleton link: a cylinder between two points, with hemispherical ends when capped.
struct Capsule {
  Vec3 p0_W = Vec3::Zero();
  Vec3 p1_W = Vec3::UnitZ();
  double radius_m = 0.01;  ///< > 0
  Vec3 color = Vec3(0.36, 0.42, 0.52);
  double opacity = 1.0;
  bool capped = true;  ///< false: flat ends (a plain cylinder)
};

/// A sphere (joints, contact points, markers).
struct Sphere {
  Vec3 center_W = Vec3::Zero();
  double radius_m = 0.01;  ///< > 0
  Vec3 color = Vec3(0.93, 0.60, 0.30);
  double opacity = 1.0;
};

/// A polyline (trajectory) drawn as a lit tube of constant radius, with round ends.
struct Polyline {
  MatX3 points_W;           ///< #P by 3 vertices in order (m); P >= 2 to draw anything
  double radius_m = 0.004;  ///< tube radius (m), > 0
  Vec3 color = Vec3(0.20, 0.45, 0.75);
  double opacity = 1.0;
  bool closed = false;  ///< connect the last point back to the first
};

/// A filled planar polygon (support polygon, footprint), drawn as a triangle fan around its
/// centroid: it must be convex or star-shaped with respect to its vertex centroid.
struct FilledPolygon {
  MatX3 points_W;  ///< #P by 3 vertices in order (m), P >= 3, (nearly) planar
  Vec3 color = Vec3(0.30, 0.65, 0.45);
  double opacity = 0.35;
  double lift_m = 0.002;          ///< raised by this much in +z (keeps it above the ground)
  double outline_radius_m = 0.0;  ///< > 0: also draw the boundary as a tube of this radius
  Vec3 outline_color = Vec3(0.18, 0.45, 0.30);
};

/// A force (or velocity) vector drawn as a shaft with a conical head.
struct Arrow {
  Vec3 start_W = Vec3::Zero();
  Vec3 vector = Vec3::UnitZ();  ///< in any unit (e.g. N); drawn length = |vector| * scale (m)
  double scale = 1.0;           ///< metres per unit of `vector`, e.g. 0.002 m/N
  double radius_m = 0.005;      ///< shaft radius (m); the head is 2.2x wider, up to 5x as long
  Vec3 color = Vec3(0.85, 0.25, 0.22);
  double opacity = 1.0;
};

/// A vertical colour gradient strip drawn in screen space, with tick marks and numbers to its
/// left and the caption "quantity (unit)" above it (render/color_bar_labels.h). The pixel
/// rectangle is given as fractions of the image size, measured from the top-left corner.
struct ColorBar {
  bool enabled = false;
  /// true: take map and range from the first scene mesh that has vertex_scalar (if any).
  bool range_from_mesh = true;
  ColorMap color_map = ColorMap::kViridis;
  double min = 0.0;  ///< value at the bottom of the strip (in `unit`)
  double max = 1.0;  ///< value at the top of the strip (in `unit`)
  /// What the colours show, e.g. "von Mises stress" (ASCII reads best: the font is ASCII).
  std::string quantity;
  /// SI unit of min/max, e.g. "Pa"; the labels take one SI prefix for the range ("kPa"), as
  /// formatQuantity writes it. "" for a dimensionless quantity (plain numbers).
  std::string unit;
  double x_frac = 0.935, y_frac = 0.15, width_frac = 0.018, height_frac = 0.70;
};

/// Everything to draw in one frame.
struct Scene {
  GroundGrid ground;
  std::vector<SceneMesh> meshes;
  std::vector<Capsule> links;  ///< skeleton links
  std::vector<Sphere> joints;  ///< skeleton joints
  std::vector<Sphere> points;  ///< other points (contacts, markers)
  std::vector<Polyline> polylines;
  std::vector<FilledPolygon> polygons;
  std::vector<Arrow> arrows;
  ColorBar color_bar;
};

/// The colour bar as it will be drawn: map, value range and pixel rectangle (x0, y0 inclusive;
/// x1, y1 exclusive; y down), so a report can state the range in a caption or place labels.
struct ColorBarLegend {
  ColorMap color_map = ColorMap::kViridis;
  double min = 0.0;      ///< value at the bottom edge
  double max = 1.0;      ///< value at the top edge
  std::string quantity;  ///< ColorBar::quantity
  std::string unit;      ///< ColorBar::unit
  int x0 = 0, y0 = 0, x1 = 0, y1 = 0;
};

/// The colour bar of `scene` in a width x height image, or nullopt when it is disabled.
std::optional<ColorBarLegend> colorBarLegend(const Scene& scene, int width, int height);

/// World-space bounds of the drawn geometry (m). The ground square is included only when
/// include_ground is true. Empty when there is nothing to draw.
Box3 sceneBounds(const Scene& scene, bool include_ground = false);

/// Checks sizes and ranges (mesh present, scalar count = #V, face indices in range, radii > 0,
/// opacities in [0, 1], finite positions, scalar_min < scalar_max, grid parameters > 0).
/// Throws Error(kBadInput) naming the element, e.g. "scene.meshes[2].vertex_scalar".
void validateScene(const Scene& scene);

}  // namespace skinbot::report::render
