#pragma once
/// Surface mesh reading and writing.
///   read:  OBJ (v/f, polygons fan-triangulated), STL (ASCII and binary; coincident
///          vertices welded), PLY (ASCII and binary little/big endian; vertex x y z and
///          face vertex_indices lists), OFF
///   write: OBJ, STL (binary)
/// Positions are multiplied by `scale` on read (metres per file unit).
#include <filesystem>

#include "mesh/tri_mesh.h"

namespace skinbot::io {

/// Reads a triangle mesh; format chosen by extension (.obj .stl .ply .off, any case).
/// Throws Error(kBadInput) naming the file and line/element on malformed content,
/// Error(kIo) when the file cannot be read. scale > 0.
TriMesh readMesh(const std::filesystem::path& path, double scale = 1.0);

/// Parses the bytes of a mesh file; `ext` (".obj" .stl .ply .off, any case) picks the format
/// and `name` is the file named in messages. Same checks and errors as readMesh.
TriMesh parseMesh(const std::string& bytes, const std::string& ext,
                  const std::filesystem::path& name, double scale = 1.0);

/// Writes OBJ or STL by extension, atomically.
void writeMesh(const std::filesystem::path& path, const TriMesh& mesh);

/// Serialises to text / bytes (used by writeMesh and tests).
std::string meshToObj(const TriMesh& mesh);
std::string meshToBinaryStl(const TriMesh& mesh, const std::string& header = "skinbot");

}  // namespace skinbot::io
