/// @file
/// @brief Mesh files written by the tests themselves (binary STL, ASCII STL, OBJ) into a
/// temporary folder that is removed afterwards: no binary fixture is committed.
#pragma once

#include <array>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <vpc/core/types.hpp>

namespace vpc::test {

/// A triangle soup: three corners per triangle, counter-clockwise seen from outside.
using Triangles = std::vector<std::array<Vec3, 3>>;

/// A fresh folder under the system's temporary folder, removed with everything in it.
class TempDir {
 public:
  TempDir() {
    std::string pattern = (std::filesystem::temp_directory_path() / "vpc_test_XXXXXX").string();
    if (mkdtemp(pattern.data()) == nullptr) throw std::runtime_error("TempDir: mkdtemp failed");
    path_ = pattern;
  }
  ~TempDir() {
    std::error_code ec;
    std::filesystem::remove_all(path_, ec);
  }
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;
  /// The folder.
  const std::string& path() const { return path_; }
  /// `name` inside the folder.
  std::string file(const std::string& name) const { return path_ + "/" + name; }

 private:
  std::string path_;
};

/// The 12 triangles of the box [-h, h] centred at `c`, outward-facing.
inline Triangles box_triangles(const Vec3& h, const Vec3& c = Vec3::Zero()) {
  const auto v = [&](int i) {
    return Vec3(c.x() + ((i & 1) ? h.x() : -h.x()), c.y() + ((i & 2) ? h.y() : -h.y()),
                c.z() + ((i & 4) ? h.z() : -h.z()));
  };
  // Each face as a quad of corner indices (bit 0: +x, bit 1: +y, bit 2: +z), counter-clockwise
  // seen from outside.
  const int quads[6][4] = {{0, 2, 3, 1}, {4, 5, 7, 6}, {0, 1, 5, 4},
                           {2, 6, 7, 3}, {0, 4, 6, 2}, {1, 3, 7, 5}};
  Triangles t;
  for (const auto& q : quads) {
    t.push_back({v(q[0]), v(q[1]), v(q[2])});
    t.push_back({v(q[0]), v(q[2]), v(q[3])});
  }
  return t;
}

/// The 4 triangles of the tetrahedron (0, 0, 0), (a, 0, 0), (0, a, 0), (0, 0, a).
inline Triangles tetrahedron_triangles(double a) {
  const Vec3 o(0, 0, 0), x(a, 0, 0), y(0, a, 0), z(0, 0, a);
  return {{o, y, x}, {o, x, z}, {o, z, y}, {x, y, z}};
}

/// Writes `t` as a binary STL file (80-byte header, count, 50 bytes per triangle).
inline void write_binary_stl(const std::string& path, const Triangles& t) {
  std::ofstream f(path, std::ios::binary);
  const std::string header(80, ' ');
  f.write(header.data(), 80);
  const auto n = static_cast<std::uint32_t>(t.size());
  f.write(reinterpret_cast<const char*>(&n), 4);
  for (const auto& tri : t) {
    float data[12] = {0, 0, 0};
    for (int k = 0; k < 3; ++k) {
      for (int j = 0; j < 3; ++j) data[3 + 3 * k + j] = static_cast<float>(tri[k](j));
    }
    f.write(reinterpret_cast<const char*>(data), sizeof(data));
    const std::uint16_t attributes = 0;
    f.write(reinterpret_cast<const char*>(&attributes), 2);
  }
}

/// Writes `t` as an ASCII STL file.
inline void write_ascii_stl(const std::string& path, const Triangles& t) {
  std::ofstream f(path);
  f.precision(17);
  f << "solid test\n";
  for (const auto& tri : t) {
    f << "  facet normal 0 0 0\n    outer loop\n";
    for (const Vec3& p : tri) f << "      vertex " << p.x() << " " << p.y() << " " << p.z() << "\n";
    f << "    endloop\n  endfacet\n";
  }
  f << "endsolid test\n";
}

/// Writes `t` as an OBJ file with shared vertices (one `v` line per distinct corner).
inline void write_obj(const std::string& path, const Triangles& t) {
  std::vector<Vec3> vertices;
  std::ofstream f(path);
  f.precision(17);
  std::string faces;
  for (const auto& tri : t) {
    faces += "f";
    for (const Vec3& p : tri) {
      std::size_t i = 0;
      while (i < vertices.size() && vertices[i] != p) ++i;
      if (i == vertices.size()) vertices.push_back(p);
      faces += " " + std::to_string(i + 1);
    }
    faces += "\n";
  }
  for (const Vec3& p : vertices) f << "v " << p.x() << " " << p.y() << " " << p.z() << "\n";
  f << faces;
}

/// Writes `text` to `path` as it is.
inline void write_text(const std::string& path, const std::string& text) {
  std::ofstream(path, std::ios::binary) << text;
}

}  // namespace vpc::test
