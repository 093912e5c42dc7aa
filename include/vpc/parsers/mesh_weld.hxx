/// @file
/// @brief The definitions of <vpc/parsers/mesh_weld.hpp>, which includes this file unless
/// VPC_COMPILED is defined (vpc/core/compiled.hpp).
#pragma once

#include <vpc/parsers/mesh_weld.hpp>

namespace vpc::detail {

VPC_INLINE TriangleMesh weld_triangles(const std::string& source,
                                       const std::vector<Vec3>& corners) {
  const char* where = "read_mesh_file";
  const std::string in = "mesh file '" + source + "'";
  TriangleMesh mesh;
  mesh.source = source;
  if (corners.empty()) {
    raise<ModelError>(where, in + ": no triangles (the file holds no mesh, or only points and "
                                  "lines); expected a closed triangle mesh");
  }
  Vec3 lo = corners.front(), hi = corners.front();
  for (const Vec3& p : corners) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  const double diagonal = (hi - lo).norm();
  if (!std::isfinite(diagonal)) {
    raise<ModelError>(where,
                      in + ": the vertices span " + vector_text(hi - lo) +
                          " m, beyond the range of a double; expected a mesh of finite size");
  }
  const double cell = kWeldRelativeTolerance * diagonal;
  const bool one_point = !(cell >= std::numeric_limits<double>::min());

  // Coincident vertices: a hash grid of cell size `cell` over the bounding box; a corner joins the
  // first vertex within `cell` in its own or a neighbouring grid cell. Grid coordinates are in
  // [0, 1e6] (the box over the cell size), so 21 bits each pack into one key.
  constexpr std::int64_t kMaxCell = (std::int64_t{1} << 21) - 2;
  const auto grid = [&](const Vec3& p) {
    std::array<std::int64_t, 3> g{};
    for (int k = 0; k < 3; ++k) {
      const double c = std::floor((p(k) - lo(k)) / cell) + 1.0;  // >= 1: room for the -1 below
      g[static_cast<std::size_t>(k)] =
          static_cast<std::int64_t>(std::clamp(c, 1.0, 1.0 * kMaxCell));
    }
    return g;
  };
  const auto key = [](std::int64_t x, std::int64_t y, std::int64_t z) {
    return static_cast<std::uint64_t>(x) << 42 | static_cast<std::uint64_t>(y) << 21 |
           static_cast<std::uint64_t>(z);
  };
  std::unordered_map<std::uint64_t, std::vector<int>> cells;
  std::vector<int> index_of(corners.size(), 0);
  for (std::size_t c = 0; c < corners.size(); ++c) {
    const Vec3& p = corners[c];
    int found = -1;
    if (one_point) {
      found = mesh.vertices.empty() ? -1 : 0;
    } else {
      const std::array<std::int64_t, 3> g = grid(p);
      for (std::int64_t dx = -1; dx <= 1 && found < 0; ++dx) {
        for (std::int64_t dy = -1; dy <= 1 && found < 0; ++dy) {
          for (std::int64_t dz = -1; dz <= 1 && found < 0; ++dz) {
            const auto it = cells.find(key(g[0] + dx, g[1] + dy, g[2] + dz));
            if (it == cells.end()) continue;
            for (const int v : it->second) {
              if ((mesh.vertices[static_cast<std::size_t>(v)] - p).norm() <= cell) {
                found = v;
                break;
              }
            }
          }
        }
      }
    }
    if (found < 0) {
      found = static_cast<int>(mesh.vertices.size());
      mesh.vertices.push_back(p);
      if (!one_point) {
        const std::array<std::int64_t, 3> g = grid(p);
        cells[key(g[0], g[1], g[2])].push_back(found);
      }
    }
    index_of[c] = found;
  }

  // Triangles whose corners merged bound nothing: drop them (their neighbours then share the
  // edge they separated).
  std::vector<char> used(mesh.vertices.size(), 0);
  for (std::size_t t = 0; t + 2 < corners.size(); t += 3) {
    const std::array<int, 3> tri{index_of[t], index_of[t + 1], index_of[t + 2]};
    if (tri[0] == tri[1] || tri[1] == tri[2] || tri[2] == tri[0]) continue;
    mesh.triangles.push_back(tri);
    for (const int v : tri) used[static_cast<std::size_t>(v)] = 1;
  }
  if (mesh.triangles.empty()) {
    raise<ModelError>(where, in + ": all " + std::to_string(corners.size() / 3) +
                                 " triangles are degenerate (their corners coincide); expected a "
                                 "closed triangle mesh");
  }
  // Vertices only the dropped triangles used: remove them, so that every vertex is used.
  std::vector<int> renumber(mesh.vertices.size(), -1);
  std::vector<Vec3> kept;
  kept.reserve(mesh.vertices.size());
  for (std::size_t v = 0; v < mesh.vertices.size(); ++v) {
    if (!used[v]) continue;
    renumber[v] = static_cast<int>(kept.size());
    kept.push_back(mesh.vertices[v]);
  }
  mesh.vertices = std::move(kept);
  for (std::array<int, 3>& tri : mesh.triangles) {
    for (int& v : tri) v = renumber[static_cast<std::size_t>(v)];
  }

  // Closed: every (undirected) edge bounds exactly two triangles.
  std::unordered_map<std::uint64_t, int> edges;
  edges.reserve(mesh.triangles.size() * 3);
  for (const std::array<int, 3>& tri : mesh.triangles) {
    for (int k = 0; k < 3; ++k) {
      const auto a = static_cast<std::uint64_t>(std::min(tri[k], tri[(k + 1) % 3]));
      const auto b = static_cast<std::uint64_t>(std::max(tri[k], tri[(k + 1) % 3]));
      ++edges[a << 32 | b];
    }
  }
  std::size_t open = 0, shared = 0;
  for (const auto& e : edges) {
    open += e.second == 1 ? 1 : 0;
    shared += e.second > 2 ? 1 : 0;
  }
  if (open > 0 || shared > 0) {
    std::string what;
    if (open > 0) what = std::to_string(open) + " edges bound one triangle only";
    if (shared > 0) {
      what += (open > 0 ? " and " : "") + std::to_string(shared) +
              " edges are shared by more than two triangles";
    }
    raise<ModelError>(where, in + " (" + std::to_string(mesh.triangles.size()) +
                                 " triangles): " + what +
                                 "; expected a closed mesh (every edge shared by two triangles), "
                                 "which bounds a volume");
  }
  return mesh;
}

}  // namespace vpc::detail
