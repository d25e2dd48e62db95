#include "io/vtk_writer.h"

#include <charconv>
#include <string>

#include "core/error.h"

namespace skinbot::io {
namespace {

void appendDouble(std::string& s, double x) {
  char buf[32];
  const auto r = std::to_chars(buf, buf + sizeof(buf), x, std::chars_format::general, 17);
  s.append(buf, r.ptr);
}

void appendInt(std::string& s, long long x) {
  char buf[24];
  const auto r = std::to_chars(buf, buf + sizeof(buf), x);
  s.append(buf, r.ptr);
}

void checkName(const std::string& name, const char* what) {
  if (name.empty() || name.find_first_of(" \t\r\n") != std::string::npos)
    throwBadInput(std::string("tetMeshToVtk: ") + what + " array name '" + name +
                  "' must be non-empty and contain no white space");
}

}  // namespace

std::string tetMeshToVtk(const TetMesh& mesh, const VtkCellInts& cells,
                         const VtkPointDoubles& points, const std::string& title) {
  const Eigen::Index nv = mesh.V.rows(), nt = mesh.T.rows();
  for (const auto& [name, a] : cells) {
    checkName(name, "cell");
    if (a.size() != nt)
      throwBadInput("tetMeshToVtk: cell array '" + name + "' has " + std::to_string(a.size()) +
                    " values, expected " + std::to_string(nt) + " (one per tet)");
  }
  for (const auto& [name, a] : points) {
    checkName(name, "point");
    if (a.size() != nv)
      throwBadInput("tetMeshToVtk: point array '" + name + "' has " + std::to_string(a.size()) +
                    " values, expected " + std::to_string(nv) + " (one per vertex)");
  }
  if (nt > 0 && (mesh.T.minCoeff() < 0 || mesh.T.maxCoeff() >= nv))
    throwBadInput("tetMeshToVtk: tet vertex index out of range [0, " + std::to_string(nv) + ")");
  if (title.find('\n') != std::string::npos) throwBadInput("tetMeshToVtk: title must be one line");

  std::string s;
  s.reserve(static_cast<size_t>(nv) * 60 + static_cast<size_t>(nt) * 40 + 256);
  s += "# vtk DataFile Version 3.0\n";
  s += title.substr(0, 255);
  s += "\nASCII\nDATASET UNSTRUCTURED_GRID\nPOINTS ";
  appendInt(s, nv);
  s += " double\n";
  for (Eigen::Index v = 0; v < nv; ++v) {
    for (int c = 0; c < 3; ++c) {
      if (c) s += ' ';
      appendDouble(s, mesh.V(v, c));
    }
    s += '\n';
  }
  s += "CELLS ";
  appendInt(s, nt);
  s += ' ';
  appendInt(s, 5 * nt);
  s += '\n';
  for (Eigen::Index t = 0; t < nt; ++t) {
    s += '4';
    for (int c = 0; c < 4; ++c) {
      s += ' ';
      appendInt(s, mesh.T(t, c));
    }
    s += '\n';
  }
  s += "CELL_TYPES ";
  appendInt(s, nt);
  s += '\n';
  for (Eigen::Index t = 0; t < nt; ++t) s += "10\n";
  if (!cells.empty()) {
    s += "CELL_DATA ";
    appendInt(s, nt);
    s += '\n';
    for (const auto& [name, a] : cells) {
      s += "SCALARS " + name + " int 1\nLOOKUP_TABLE default\n";
      for (Eigen::Index t = 0; t < nt; ++t) {
        appendInt(s, a[t]);
        s += '\n';
      }
    }
  }
  if (!points.empty()) {
    s += "POINT_DATA ";
    appendInt(s, nv);
    s += '\n';
    for (const auto& [name, a] : points) {
      s += "SCALARS " + name + " double 1\nLOOKUP_TABLE default\n";
      for (Eigen::Index v = 0; v < nv; ++v) {
        appendDouble(s, a[v]);
        s += '\n';
      }
    }
  }
  return s;
}

}  // namespace skinbot::io
