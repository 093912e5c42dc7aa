/// @file
/// @brief The definitions of <vpc/geometry/shape_points.hpp>, which includes this file unless
/// VPC_COMPILED is defined (vpc/core/compiled.hpp).
#pragma once

#include <vpc/geometry/shape_points.hpp>

namespace vpc {

VPC_INLINE void PointSet::add_to_piece(const Vec3& p, double radius, int piece) {
  own_pieces();
  points.push_back(p);
  radii.push_back(radius);
  pieces.push_back(piece);
}

VPC_INLINE int PointSet::new_piece() {
  own_pieces();
  int next = 0;
  for (const int k : pieces) next = std::max(next, k + 1);
  return next;
}

VPC_INLINE void PointSet::append(const PointSet& other) {
  const int offset = new_piece();
  for (std::size_t i = 0; i < other.size(); ++i) {
    add_to_piece(other.points[i], other.radii[i], offset + other.piece(i));
  }
}

VPC_INLINE void validate_point_set(const char* where, const PointSet& set) {
  VPC_CHECK(!set.points.empty(), where, "points is empty; expected at least one point");
  VPC_CHECK_SIZE(where, "radii", static_cast<long>(set.points.size()),
                 static_cast<long>(set.radii.size()));
  VPC_CHECK(set.pieces.empty() || set.pieces.size() == set.points.size(), where,
            "pieces has " + std::to_string(set.pieces.size()) + " entries; expected none or one " +
                "per point (" + std::to_string(set.points.size()) + ")");
  for (std::size_t i = 0; i < set.points.size(); ++i) {
    VPC_CHECK(set.points[i].allFinite(), where,
              "points[" + std::to_string(i) + "] = " + detail::vector_text(set.points[i]) +
                  "; expected finite coordinates in metres");
    VPC_CHECK(std::isfinite(set.radii[i]) && set.radii[i] >= 0.0, where,
              "radii[" + std::to_string(i) + "] = " + detail::to_text(set.radii[i]) +
                  "; expected a finite radius >= 0 m");
  }
}

}  // namespace vpc

namespace vpc::detail {

VPC_INLINE void check_collision_shape(const char* where,
                                      const std::string& name,
                                      const CollisionShape& s) {
  const std::string prefix = name + " (" + to_string(s.kind) + "): ";
  VPC_CHECK(s.link_T_shape.matrix().allFinite(), where,
            prefix + "link_T_shape is not finite; expected a finite rigid transform");
  const auto positive = [&](const char* field, double v) {
    VPC_CHECK(std::isfinite(v) && v > 0.0, where,
              prefix + field + " = " + to_text(v) + "; expected a finite value > 0 m");
  };
  switch (s.kind) {
    case ShapeKind::Box:
      positive("half_extents.x", s.half_extents.x());
      positive("half_extents.y", s.half_extents.y());
      positive("half_extents.z", s.half_extents.z());
      break;
    case ShapeKind::Cylinder:
      positive("radius", s.radius);
      positive("length", s.length);
      break;
    case ShapeKind::Sphere:
      positive("radius", s.radius);
      break;
    case ShapeKind::Mesh: {
      VPC_CHECK(s.mesh != nullptr, where, prefix + "mesh is null; expected a loaded mesh");
      const TriangleMesh& m = *s.mesh;
      VPC_CHECK(!m.vertices.empty() && !m.triangles.empty(), where,
                prefix + "mesh '" + m.source + "' has " + std::to_string(m.vertices.size()) +
                    " vertices and " + std::to_string(m.triangles.size()) +
                    " triangles; expected at least one triangle");
      const int n = static_cast<int>(m.vertices.size());
      for (std::size_t t = 0; t < m.triangles.size(); ++t) {
        for (int k = 0; k < 3; ++k) {
          const int v = m.triangles[t][static_cast<std::size_t>(k)];
          VPC_CHECK(v >= 0 && v < n, where,
                    prefix + "mesh '" + m.source + "': triangles[" + std::to_string(t) + "][" +
                        std::to_string(k) + "] = " + std::to_string(v) +
                        "; expected an index in [0, " + std::to_string(n) + ")");
        }
      }
      for (std::size_t v = 0; v < m.vertices.size(); ++v) {
        VPC_CHECK(m.vertices[v].allFinite(), where,
                  prefix + "mesh '" + m.source + "': vertices[" + std::to_string(v) +
                      "] = " + vector_text(m.vertices[v]) + "; expected finite coordinates");
      }
      break;
    }
  }
}

VPC_INLINE GeodesicSphere make_geodesic_sphere() {
  GeodesicSphere g;
  const double phi = 0.5 * (1.0 + std::sqrt(5.0));
  for (const double a : {-1.0, 1.0}) {
    for (const double b : {-phi, phi}) {
      g.directions.push_back(Vec3(0.0, a, b).normalized());
      g.directions.push_back(Vec3(a, b, 0.0).normalized());
      g.directions.push_back(Vec3(b, 0.0, a).normalized());
    }
  }
  // The icosahedron's faces: triples at mutual edge distance (the shortest vertex distance).
  const double edge = (g.directions[0] - g.directions[1]).norm();
  double shortest = edge;
  for (std::size_t i = 1; i < 12; ++i)
    shortest = std::min(shortest, (g.directions[0] - g.directions[i]).norm());
  const auto adjacent = [&](std::size_t i, std::size_t j) {
    return std::abs((g.directions[i] - g.directions[j]).norm() - shortest) < 1e-9;
  };
  std::vector<std::array<int, 3>> faces;
  for (std::size_t i = 0; i < 12; ++i) {
    for (std::size_t j = i + 1; j < 12; ++j) {
      for (std::size_t k = j + 1; k < 12; ++k) {
        if (!adjacent(i, j) || !adjacent(j, k) || !adjacent(i, k)) continue;
        const Vec3& a = g.directions[i];
        const bool ccw = (g.directions[j] - a).cross(g.directions[k] - a).dot(a) > 0.0;
        faces.push_back(
            ccw ? std::array<int, 3>{static_cast<int>(i), static_cast<int>(j), static_cast<int>(k)}
                : std::array<int, 3>{static_cast<int>(i), static_cast<int>(k),
                                     static_cast<int>(j)});
      }
    }
  }
  // Split each face in four at its edges' midpoints (projected onto the sphere), shared by the
  // two faces of an edge.
  std::vector<std::pair<std::pair<int, int>, int>> midpoints;
  const auto midpoint = [&](int i, int j) {
    const std::pair<int, int> key(std::min(i, j), std::max(i, j));
    for (const auto& m : midpoints) {
      if (m.first == key) return m.second;
    }
    g.directions.push_back(
        (g.directions[static_cast<std::size_t>(i)] + g.directions[static_cast<std::size_t>(j)])
            .normalized());
    const int index = static_cast<int>(g.directions.size()) - 1;
    midpoints.emplace_back(key, index);
    return index;
  };
  for (const auto& f : faces) {
    const int ab = midpoint(f[0], f[1]), bc = midpoint(f[1], f[2]), ca = midpoint(f[2], f[0]);
    g.triangles.push_back({f[0], ab, ca});
    g.triangles.push_back({ab, f[1], bc});
    g.triangles.push_back({ca, bc, f[2]});
    g.triangles.push_back({ab, bc, ca});
  }
  g.inradius = 1.0;
  for (const auto& t : g.triangles) {
    const Vec3& a = g.directions[static_cast<std::size_t>(t[0])];
    const Vec3 n = (g.directions[static_cast<std::size_t>(t[1])] - a)
                       .cross(g.directions[static_cast<std::size_t>(t[2])] - a)
                       .normalized();
    g.inradius = std::min(g.inradius, n.dot(a));
  }
  return g;
}

}  // namespace vpc::detail

namespace vpc {

VPC_INLINE void append_shape_points(const CollisionShape& shape,
                                    const Pose& frame_T_shape,
                                    const std::string& name,
                                    PointSet& out,
                                    const ShapePointOptions& options) {
  constexpr const char* kWhere = "append_shape_points";
  detail::check_collision_shape(kWhere, name, shape);
  VPC_CHECK(options.cylinder_sides >= 3, kWhere,
            "options.cylinder_sides = " + std::to_string(options.cylinder_sides) +
                "; expected at least 3");
  VPC_CHECK(frame_T_shape.matrix().allFinite(), kWhere,
            name + ": frame_T_shape is not finite; expected a finite rigid transform");
  const int piece = out.new_piece();  // a shape's points are never split (see PointSet)
  switch (shape.kind) {
    case ShapeKind::Box:
      for (int c = 0; c < 8; ++c) {
        const Vec3 corner((c & 1) ? 1.0 : -1.0, (c & 2) ? 1.0 : -1.0, (c & 4) ? 1.0 : -1.0);
        out.add_to_piece(frame_T_shape * corner.cwiseProduct(shape.half_extents), 0.0, piece);
      }
      break;
    case ShapeKind::Sphere:
      out.add_to_piece(frame_T_shape.translation(), shape.radius, piece);
      break;
    case ShapeKind::Cylinder: {
      const int n = options.cylinder_sides;
      const double pi = kPi;
      const double vertex_radius = shape.radius / std::cos(pi / n);
      for (const double z : {-0.5 * shape.length, 0.5 * shape.length}) {
        for (int k = 0; k < n; ++k) {
          const double angle = 2.0 * pi * k / n;
          out.add_to_piece(frame_T_shape * Vec3(vertex_radius * std::cos(angle),
                                                vertex_radius * std::sin(angle), z),
                           0.0, piece);
        }
      }
      break;
    }
    case ShapeKind::Mesh:
      for (const Vec3& v : shape.mesh->vertices) out.add_to_piece(frame_T_shape * v, 0.0, piece);
      break;
  }
}

VPC_INLINE void append_link_points(const LinkCollision& link,
                                   PointSet& out,
                                   const ShapePointOptions& options) {
  VPC_CHECK(link.body_T_link.matrix().allFinite(), "append_link_points",
            "link '" + link.link +
                "': body_T_link is not finite; expected a finite rigid "
                "transform");
  for (std::size_t i = 0; i < link.shapes.size(); ++i) {
    append_shape_points(link.shapes[i], link.body_T_link * link.shapes[i].link_T_shape,
                        "link '" + link.link + "': shapes[" + std::to_string(i) + "]", out,
                        options);
  }
}

VPC_INLINE PointSet link_points(const LinkCollision& link, const ShapePointOptions& options) {
  PointSet out;
  append_link_points(link, out, options);
  return out;
}

VPC_INLINE std::vector<Vec3> polyhedral_points(const PointSet& set) {
  validate_point_set("polyhedral_points", set);
  const detail::GeodesicSphere& g = geodesic_sphere();
  std::vector<Vec3> out;
  out.reserve(set.size());
  for (std::size_t i = 0; i < set.size(); ++i) {
    if (set.radii[i] == 0.0) {
      out.push_back(set.points[i]);
      continue;
    }
    const double scale = set.radii[i] / g.inradius;
    for (const Vec3& u : g.directions) out.push_back(set.points[i] + scale * u);
  }
  return out;
}

}  // namespace vpc
