// Reads a built-in robot's body mesh from skinbot's data directory and prints its size.
#include <cstdio>

#include "core/data_dir.h"
#include "io/mesh_io.h"

int main() {
  const auto path = skinbot::dataDir() / "robots" / "beetle" / "body.obj";
  const skinbot::TriMesh body = skinbot::io::readMesh(path);
  std::printf("body: %s: %d vertices, %d faces\n", path.c_str(), body.numVertices(),
              body.numFaces());
  std::printf("font: %s\n", skinbot::fontFile(skinbot::FontFace::kRegular).c_str());
  return body.numFaces() > 0 ? 0 : 1;
}
