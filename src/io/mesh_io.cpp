#include "io/mesh_io.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <array>
#include <bit>
#include <cctype>
#include <charconv>
#include <cmath>
#include <cstring>
#include <map>
#include <sstream>
#include <unordered_map>
#include <vector>

#include "core/error.h"
#include "io/atomic_file.h"
#include "io/input_limits.h"

namespace skinbot::io {
namespace fs = std::filesystem;

namespace {

std::string lower(std::string s) {
  for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

struct Builder {
  std::vector<std::array<double, 3>> v;
  std::vector<std::array<int, 3>> f;
  void checkFinite(const fs::path& path) const {
    for (size_t i = 0; i < v.size(); ++i)
      for (int k = 0; k < 3; ++k)
        if (!std::isfinite(v[i][k]))
          throwBadInput("mesh '" + path.string() + "': vertex " + std::to_string(i) +
                        " has a non-finite coordinate");
  }
  TriMesh finish(const fs::path& path, double scale) const {
    if (v.empty()) throwBadInput("mesh '" + path.string() + "' has no vertices");
    if (f.empty()) throwBadInput("mesh '" + path.string() + "' has no faces");
    checkLimit(kMaxMeshElements, v.size(), "mesh '" + path.string() + "' vertices");
    checkLimit(kMaxMeshElements, f.size(), "mesh '" + path.string() + "' faces");
    checkFinite(path);
    TriMesh m;
    m.V.resize(static_cast<Eigen::Index>(v.size()), 3);
    for (size_t i = 0; i < v.size(); ++i)
      for (int k = 0; k < 3; ++k) m.V(static_cast<Eigen::Index>(i), k) = v[i][k] * scale;
    m.F.resize(static_cast<Eigen::Index>(f.size()), 3);
    for (size_t i = 0; i < f.size(); ++i)
      for (int k = 0; k < 3; ++k) {
        if (f[i][k] < 0 || f[i][k] >= static_cast<int>(v.size()))
          throwBadInput("mesh '" + path.string() + "': face " + std::to_string(i) +
                        " references vertex " + std::to_string(f[i][k]) + " but there are " +
                        std::to_string(v.size()) + " vertices");
        m.F(static_cast<Eigen::Index>(i), k) = f[i][k];
      }
    return m;
  }
  void addPolygon(const std::vector<int>& poly, const fs::path& path, size_t where) {
    if (poly.size() < 3)
      throwBadInput("mesh '" + path.string() + "': face at " + std::to_string(where) +
                    " has fewer than 3 vertices");
    for (size_t k = 1; k + 1 < poly.size(); ++k) f.push_back({poly[0], poly[k], poly[k + 1]});
  }
};

double parseDouble(std::string_view s, const fs::path& path, size_t line) {
  double x = 0;
  const auto r = std::from_chars(s.data(), s.data() + s.size(), x);
  if (r.ec != std::errc() || r.ptr != s.data() + s.size())
    throwBadInput("mesh '" + path.string() + "' line " + std::to_string(line) +
                  ": expected a number, got '" + std::string(s) + "'");
  return x;
}

std::vector<std::string_view> splitWs(std::string_view s) {
  std::vector<std::string_view> out;
  size_t i = 0;
  while (i < s.size()) {
    while (i < s.size() && std::isspace(static_cast<unsigned char>(s[i]))) ++i;
    size_t j = i;
    while (j < s.size() && !std::isspace(static_cast<unsigned char>(s[j]))) ++j;
    if (j > i) out.push_back(s.substr(i, j - i));
    i = j;
  }
  return out;
}

template <typename Fn>
void forEachLine(const std::string& text, Fn fn) {
  size_t start = 0, line = 1;
  while (start <= text.size()) {
    size_t end = text.find('\n', start);
    if (end == std::string::npos) end = text.size();
    std::string_view l(text.data() + start, end - start);
    if (!l.empty() && l.back() == '\r') l.remove_suffix(1);
    fn(l, line);
    if (end == text.size()) break;
    start = end + 1;
    ++line;
  }
}

TriMesh readObj(const fs::path& path, const std::string& text, double scale) {
  Builder b;
  forEachLine(text, [&](std::string_view l, size_t line) {
    const auto tok = splitWs(l);
    if (tok.empty() || tok[0][0] == '#') return;
    if (tok[0] == "v") {
      if (tok.size() < 4)
        throwBadInput("mesh '" + path.string() + "' line " + std::to_string(line) +
                      ": vertex needs 3 coordinates");
      b.v.push_back({parseDouble(tok[1], path, line), parseDouble(tok[2], path, line),
                     parseDouble(tok[3], path, line)});
    } else if (tok[0] == "f") {
      std::vector<int> poly;
      for (size_t k = 1; k < tok.size(); ++k) {
        std::string_view t = tok[k].substr(0, tok[k].find('/'));
        int idx = 0;
        const auto r = std::from_chars(t.data(), t.data() + t.size(), idx);
        if (r.ec != std::errc() || idx == 0)
          throwBadInput("mesh '" + path.string() + "' line " + std::to_string(line) +
                        ": bad face index '" + std::string(tok[k]) + "'");
        poly.push_back(idx > 0 ? idx - 1 : static_cast<int>(b.v.size()) + idx);
      }
      b.addPolygon(poly, path, line);
    }
  });
  return b.finish(path, scale);
}

TriMesh readOff(const fs::path& path, const std::string& text, double scale) {
  std::vector<std::pair<std::string_view, size_t>> tokens;
  forEachLine(text, [&](std::string_view l, size_t line) {
    const size_t hash = l.find('#');
    if (hash != std::string_view::npos) l = l.substr(0, hash);
    for (auto t : splitWs(l)) tokens.emplace_back(t, line);
  });
  size_t i = 0;
  auto next = [&]() -> std::pair<std::string_view, size_t> {
    if (i >= tokens.size()) throwBadInput("mesh '" + path.string() + "': unexpected end of file");
    return tokens[i++];
  };
  auto header = next();
  if (header.first != "OFF") throwBadInput("mesh '" + path.string() + "': missing 'OFF' header");
  auto num = [&]() {
    auto [t, line] = next();
    return parseDouble(t, path, line);
  };
  // A count or index: an integer in [0, max], read as an integer (not through a double).
  auto count = [&](const char* what, size_t max) -> size_t {
    auto [t, line] = next();
    size_t n = 0;
    const auto r = std::from_chars(t.data(), t.data() + t.size(), n);
    if (r.ec != std::errc() || r.ptr != t.data() + t.size() || n > max)
      throwBadInput("mesh '" + path.string() + "' line " + std::to_string(line) + ": " + what +
                    " must be an integer in [0, " + std::to_string(max) + "], got '" +
                    std::string(t) + "'");
    return n;
  };
  const size_t left = tokens.size() - i;
  const size_t nv = count("vertex count", left / 3), nf = count("face count", left / 4);
  checkLimit(kMaxMeshElements, nv, "mesh '" + path.string() + "' declares vertices");
  checkLimit(kMaxMeshElements, nf, "mesh '" + path.string() + "' declares faces");
  (void)num();
  if (3 * nv + 4 * nf > tokens.size() - i)
    throwBadInput("mesh '" + path.string() + "': the header declares " + std::to_string(nv) +
                  " vertices and " + std::to_string(nf) + " faces but the file has only " +
                  std::to_string(tokens.size() - i) + " numbers after it");
  Builder b;
  b.v.reserve(nv);
  for (size_t k = 0; k < nv; ++k) b.v.push_back({num(), num(), num()});
  std::vector<int> poly;
  for (size_t k = 0; k < nf; ++k) {
    poly.resize(count("face vertex count", tokens.size() - i));
    for (int& p : poly) p = static_cast<int>(count("vertex index", INT32_MAX));
    b.addPolygon(poly, path, k);
  }
  return b.finish(path, scale);
}

/// Welds exactly coincident vertices (STL stores each triangle's corners separately).
void weld(Builder& b) {
  std::map<std::array<double, 3>, int> index;
  std::vector<std::array<double, 3>> v;
  std::vector<int> remap(b.v.size());
  for (size_t k = 0; k < b.v.size(); ++k) {
    auto [it, inserted] = index.emplace(b.v[k], static_cast<int>(v.size()));
    if (inserted) v.push_back(b.v[k]);
    remap[k] = it->second;
  }
  for (auto& f : b.f)
    for (int& c : f) c = remap[static_cast<size_t>(c)];
  b.v = std::move(v);
}

TriMesh readStl(const fs::path& path, const std::string& text, double scale) {
  Builder b;
  const bool ascii_header = text.size() >= 5 && lower(text.substr(0, 5)) == "solid";
  bool binary = !ascii_header;
  if (text.size() >= 84) {
    uint32_t n = 0;
    std::memcpy(&n, text.data() + 80, 4);
    if (84 + 50ull * n == text.size()) binary = true;
  }
  if (binary) {
    if (text.size() < 84)
      throwBadInput("mesh '" + path.string() + "': binary STL shorter than its header");
    uint32_t n = 0;
    std::memcpy(&n, text.data() + 80, 4);
    if (84 + 50ull * n != text.size())
      throwBadInput("mesh '" + path.string() + "': binary STL says " + std::to_string(n) +
                    " triangles but the file size does not match");
    checkLimit(kMaxMeshElements, n, "mesh '" + path.string() + "' declares triangles");
    b.v.reserve(3ull * n);
    b.f.reserve(n);
    for (uint32_t t = 0; t < n; ++t) {
      const char* p = text.data() + 84 + 50ull * t + 12;
      std::array<int, 3> f{};
      for (int c = 0; c < 3; ++c) {
        float xyz[3];
        std::memcpy(xyz, p + 12 * c, 12);
        f[c] = static_cast<int>(b.v.size());
        b.v.push_back({xyz[0], xyz[1], xyz[2]});
      }
      b.f.push_back(f);
    }
  } else {
    std::vector<int> corners;
    forEachLine(text, [&](std::string_view l, size_t line) {
      const auto tok = splitWs(l);
      if (tok.empty()) return;
      if (tok[0] == "vertex") {
        if (tok.size() < 4)
          throwBadInput("mesh '" + path.string() + "' line " + std::to_string(line) +
                        ": vertex needs 3 coordinates");
        corners.push_back(static_cast<int>(b.v.size()));
        b.v.push_back({parseDouble(tok[1], path, line), parseDouble(tok[2], path, line),
                       parseDouble(tok[3], path, line)});
      } else if (tok[0] == "endloop") {
        b.addPolygon(corners, path, line);
        corners.clear();
      }
    });
  }
  b.checkFinite(path);  // NaN keys would break the weld's ordering
  weld(b);
  return b.finish(path, scale);
}

TriMesh readPly(const fs::path& path, const std::string& text, double scale) {
  const size_t end = text.find("end_header");
  if (text.rfind("ply", 0) != 0 || end == std::string::npos)
    throwBadInput("mesh '" + path.string() + "': not a PLY file (missing 'ply' or 'end_header')");
  const size_t eol = text.find('\n', end);
  const size_t body = eol == std::string::npos ? text.size() : eol + 1;
  std::istringstream hs(text.substr(0, end));
  std::string format;
  struct Prop {
    std::string name, type, list_count_type;
    bool list = false;
  };
  struct Element {
    std::string name;
    size_t count = 0;
    std::vector<Prop> props;
  };
  std::vector<Element> elems;
  std::string line;
  while (std::getline(hs, line)) {
    std::istringstream ls(line);
    std::string kw;
    ls >> kw;
    if (kw == "format")
      ls >> format;
    else if (kw == "element") {
      Element e;
      std::string count;
      ls >> e.name >> count;
      const auto r = std::from_chars(count.data(), count.data() + count.size(), e.count);
      if (e.name.empty() || r.ec != std::errc() || r.ptr != count.data() + count.size())
        throwBadInput("mesh '" + path.string() + "': PLY element '" + e.name +
                      "' needs a count (a non-negative integer), got '" + count + "'");
      checkLimit(kMaxMeshElements, e.count,
                 "mesh '" + path.string() + "' declares PLY elements '" + e.name + "'");
      elems.push_back(e);
    } else if (kw == "property") {
      if (elems.empty())
        throwBadInput("mesh '" + path.string() + "': PLY property before any element");
      Prop p;
      ls >> p.type;
      if (p.type == "list") {
        p.list = true;
        ls >> p.list_count_type >> p.type;
      }
      ls >> p.name;
      elems.back().props.push_back(p);
    }
  }
  const bool ascii = format == "ascii";
  const bool big = format == "binary_big_endian";
  if (!ascii && format != "binary_little_endian" && !big)
    throwBadInput("mesh '" + path.string() + "': unknown PLY format '" + format + "'");
  size_t pos = body;
  std::istringstream as(ascii ? text.substr(body) : std::string());
  auto typeSize = [&](const std::string& t) -> size_t {
    if (t == "char" || t == "uchar" || t == "int8" || t == "uint8") return 1;
    if (t == "short" || t == "ushort" || t == "int16" || t == "uint16") return 2;
    if (t == "int" || t == "uint" || t == "float" || t == "int32" || t == "uint32" ||
        t == "float32")
      return 4;
    if (t == "double" || t == "float64") return 8;
    throwBadInput("mesh '" + path.string() + "': unknown PLY type '" + t + "'");
  };
  auto readValue = [&](const std::string& t) -> double {
    if (ascii) {
      double x;
      if (!(as >> x)) throwBadInput("mesh '" + path.string() + "': PLY data ends early");
      return x;
    }
    const size_t n = typeSize(t);
    if (pos + n > text.size()) throwBadInput("mesh '" + path.string() + "': PLY data ends early");
    unsigned char buf[8];
    std::memcpy(buf, text.data() + pos, n);
    pos += n;
    if (big != (std::endian::native == std::endian::big)) std::reverse(buf, buf + n);
    if (t == "char" || t == "int8") return static_cast<int8_t>(buf[0]);
    if (t == "uchar" || t == "uint8") return buf[0];
    if (t == "short" || t == "int16") {
      int16_t x;
      std::memcpy(&x, buf, 2);
      return x;
    }
    if (t == "ushort" || t == "uint16") {
      uint16_t x;
      std::memcpy(&x, buf, 2);
      return x;
    }
    if (t == "int" || t == "int32") {
      int32_t x;
      std::memcpy(&x, buf, 4);
      return x;
    }
    if (t == "uint" || t == "uint32") {
      uint32_t x;
      std::memcpy(&x, buf, 4);
      return x;
    }
    if (t == "float" || t == "float32") {
      float x;
      std::memcpy(&x, buf, 4);
      return x;
    }
    double x;
    std::memcpy(&x, buf, 8);
    return x;
  };
  // Each element takes at least one byte per property (and one if it has none) (binary: its size;
  // ASCII: a digit or separator), so a header declaring more elements than the data can hold is
  // refused before any is read (e.g. 10^8 faces in a 1 kB file).
  {
    const size_t data_bytes = text.size() - body;
    unsigned long long need = 0;
    for (const Element& e : elems) {
      size_t per = 0;
      for (const Prop& p : e.props)
        per += ascii ? 1 : typeSize(p.list ? p.list_count_type : p.type);
      need += static_cast<unsigned long long>(std::max<size_t>(per, 1)) * e.count;
    }
    if (need > data_bytes)
      throwBadInput("mesh '" + path.string() +
                    "': the PLY header declares elements needing at "
                    "least " +
                    std::to_string(need) + " bytes but the data has " + std::to_string(data_bytes));
  }
  // A list count or vertex index read as a double: an integer in [0, max].
  auto asIndex = [&](double x, double max, const char* what, const Element& e, size_t k) {
    if (!(x >= 0 && x <= max) || x != std::floor(x))
      throwBadInput("mesh '" + path.string() + "': PLY " + e.name + " " + std::to_string(k) + ": " +
                    what + " " + std::to_string(x) + " is not an integer in [0, " +
                    std::to_string(static_cast<long long>(max)) + "]");
    return static_cast<int>(x);
  };
  Builder b;
  for (const Element& e : elems) {
    for (size_t k = 0; k < e.count; ++k) {
      std::array<double, 3> xyz{0, 0, 0};
      for (const Prop& p : e.props) {
        if (p.list) {
          const size_t left = ascii ? text.size() - body : text.size() - pos;
          const int n =
              asIndex(readValue(p.list_count_type),
                      static_cast<double>(std::min<size_t>(left, INT32_MAX)), "list length", e, k);
          const bool indices =
              e.name == "face" && (p.name == "vertex_indices" || p.name == "vertex_index");
          std::vector<int> poly(indices ? static_cast<size_t>(n) : 0);
          if (indices) {
            for (int& c : poly) c = asIndex(readValue(p.type), INT32_MAX, "vertex index", e, k);
            b.addPolygon(poly, path, k);
          } else {
            for (int c = 0; c < n; ++c) (void)readValue(p.type);
          }
        } else {
          const double x = readValue(p.type);
          if (e.name == "vertex") {
            if (p.name == "x")
              xyz[0] = x;
            else if (p.name == "y")
              xyz[1] = x;
            else if (p.name == "z")
              xyz[2] = x;
          }
        }
      }
      if (e.name == "vertex") b.v.push_back(xyz);
    }
  }
  return b.finish(path, scale);
}

}  // namespace

TriMesh readMesh(const fs::path& path, double scale) {
  if (!(scale > 0) || !std::isfinite(scale))
    throwBadInput("mesh '" + path.string() + "': scale must be a positive number, got " +
                  std::to_string(scale));
  if (!fs::exists(path)) throwBadInput("mesh file '" + path.string() + "' does not exist");
  return parseMesh(readFileWithin(path, kMaxInputBytes), path.extension().string(), path, scale);
}

TriMesh parseMesh(const std::string& text, const std::string& extension, const fs::path& path,
                  double scale) {
  if (!(scale > 0) || !std::isfinite(scale))
    throwBadInput("mesh '" + path.string() + "': scale must be a positive number, got " +
                  std::to_string(scale));
  const std::string ext = lower(extension);
  if (ext == ".obj") return readObj(path, text, scale);
  if (ext == ".off") return readOff(path, text, scale);
  if (ext == ".stl") return readStl(path, text, scale);
  if (ext == ".ply") return readPly(path, text, scale);
  throwBadInput("mesh '" + path.string() + "': unsupported extension '" + ext +
                "' (expected .obj, .stl, .ply or .off)");
}

std::string meshToObj(const TriMesh& m) {
  std::string out = "# skinbot mesh\n";
  char buf[128];
  for (int i = 0; i < m.numVertices(); ++i) {
    std::snprintf(buf, sizeof buf, "v %.7g %.7g %.7g\n", m.V(i, 0), m.V(i, 1), m.V(i, 2));
    out += buf;
  }
  for (int i = 0; i < m.numFaces(); ++i) {
    std::snprintf(buf, sizeof buf, "f %d %d %d\n", m.F(i, 0) + 1, m.F(i, 1) + 1, m.F(i, 2) + 1);
    out += buf;
  }
  return out;
}

std::string meshToBinaryStl(const TriMesh& m, const std::string& header) {
  std::string out(84 + 50ull * static_cast<size_t>(m.numFaces()), '\0');
  std::memcpy(out.data(), header.data(), std::min<size_t>(header.size(), 80));
  const uint32_t n = static_cast<uint32_t>(m.numFaces());
  std::memcpy(out.data() + 80, &n, 4);
  for (int t = 0; t < m.numFaces(); ++t) {
    const Vec3 a = m.V.row(m.F(t, 0)), b = m.V.row(m.F(t, 1)), c = m.V.row(m.F(t, 2));
    Vec3 nrm = (b - a).cross(c - a);
    if (nrm.norm() > 0) nrm.normalize();
    float buf[12];
    for (int k = 0; k < 3; ++k) {
      buf[k] = static_cast<float>(nrm[k]);
      buf[3 + k] = static_cast<float>(a[k]);
      buf[6 + k] = static_cast<float>(b[k]);
      buf[9 + k] = static_cast<float>(c[k]);
    }
    std::memcpy(out.data() + 84 + 50ull * t, buf, 48);
  }
  return out;
}

void writeMesh(const fs::path& path, const TriMesh& mesh) {
  const std::string ext = lower(path.extension().string());
  if (ext == ".obj")
    writeFileAtomic(path, meshToObj(mesh));
  else if (ext == ".stl")
    writeFileAtomic(path, meshToBinaryStl(mesh));
  else
    throwBadInput("cannot write mesh '" + path.string() + "': use .obj or .stl");
}

}  // namespace skinbot::io
