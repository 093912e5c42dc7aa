/// @file
/// @brief A link's collision shapes (core/shape.hpp) as a set of points with a radius each, in
/// the link's body frame: the one enumeration from which both the enclosing capsules
/// (capsule_fit.hpp) and the convex hulls (convex_hull.hpp) are built.
///
/// The enumeration is exact for enclosure by a convex set K (a capsule, a hull): K contains the
/// shape if it contains every ball B(points[i], radii[i]) of the set.
/// - mesh → its vertices (radius 0): a convex set contains a mesh iff it contains its vertices;
/// - box → its 8 corners (radius 0);
/// - sphere → its centre with the sphere's radius;
/// - cylinder → the vertices of the two regular N-gons CIRCUMSCRIBED about its rim circles
///   (vertex radius r / cos(pi / N)): the prism they span contains the cylinder, so a convex set
///   containing them contains the cylinder. N = ShapePointOptions::cylinder_sides; the prism is
///   r (1 / cos(pi / N) - 1) wider than the cylinder at most (0.48 % of r for N = 32).
///
/// polyhedral_points() replaces each ball by the vertices of a polyhedron circumscribed about it
/// (a geodesic sphere), for the hull, which takes points only.
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <string>
#include <utility>
#include <vector>

#include <vpc/core/error.hpp>
#include <vpc/core/shape.hpp>
#include <vpc/core/types.hpp>

namespace vpc {

/// @brief A union of balls: points[i] with radius radii[i] (0: the point itself), one frame.
///
/// Invariant (checked by validate_point_set()): points.size() == radii.size(); every coordinate
/// finite; every radius finite and >= 0.
struct PointSet {
  std::vector<Vec3> points;   ///< centres, metres.
  std::vector<double> radii;  ///< radius of each point, metres (0 for vertices).
  /// Per point, the shape it comes from: fit_capsules() never splits one shape between two
  /// capsules, since a capsule that encloses a solid's vertices encloses the solid, but two that
  /// share them need not (a cylinder's rims in two capsules leave its middle out). Empty: each
  /// point is a piece of its own.
  std::vector<int> pieces;

  /// Appends point p with radius `radius` (0 by default), a piece of its own.
  void add(const Vec3& p, double radius = 0.0) { add_to_piece(p, radius, new_piece()); }
  /// Appends point p with radius `radius` to piece `piece` (an id from new_piece()).
  void add_to_piece(const Vec3& p, double radius, int piece) {
    own_pieces();
    points.push_back(p);
    radii.push_back(radius);
    pieces.push_back(piece);
  }
  /// A new piece id.
  int new_piece() {
    own_pieces();
    int next = 0;
    for (const int k : pieces) next = std::max(next, k + 1);
    return next;
  }
  /// The piece of point i.
  int piece(std::size_t i) const { return pieces.empty() ? static_cast<int>(i) : pieces[i]; }
  /// Appends every ball of `other`, its pieces kept apart from this set's.
  void append(const PointSet& other) {
    const int offset = new_piece();
    for (std::size_t i = 0; i < other.size(); ++i) {
      add_to_piece(other.points[i], other.radii[i], offset + other.piece(i));
    }
  }
  /// Number of balls.
  std::size_t size() const { return points.size(); }
  /// True when there is no ball.
  bool empty() const { return points.empty(); }

 private:
  // Gives every point a piece id where none was given (points and radii filled by hand).
  void own_pieces() {
    for (std::size_t i = pieces.size(); i < points.size(); ++i)
      pieces.push_back(static_cast<int>(i));
  }
};

/// Options of the enumeration.
struct ShapePointOptions {
  /// Sides N of the polygon circumscribed about each rim circle of a cylinder (>= 3).
  int cylinder_sides = 32;
};

/// @brief Checks the invariant of PointSet, and that it is not empty.
/// @param[in] where  the public function, for the message.
/// @param[in] set    the set.
/// @throws vpc::InvalidArgument naming the first bad element ("points[3] = (nan, 0, 0)",
///         "radii[2] = -1"), or a size mismatch, or an empty set.
inline void validate_point_set(const char* where, const PointSet& set) {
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

namespace detail {

/// Checks one collision shape (the reader guarantees this; shapes may also be filled by hand).
inline void check_collision_shape(const char* where,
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

/// Unit directions of the frequency-2 geodesic sphere (the icosahedron with each face split in
/// four, 42 vertices), and its 80 triangles, counter-clockwise seen from outside.
struct GeodesicSphere {
  std::vector<Vec3> directions;
  std::vector<std::array<int, 3>> triangles;
  double inradius = 0.0;  ///< smallest distance from the centre to a triangle's plane.
};

inline GeodesicSphere make_geodesic_sphere() {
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

}  // namespace detail

/// @brief The frequency-2 geodesic sphere of unit circumradius (42 directions, 80 triangles),
/// built once; polyhedral_points() scales it by 1 / inradius to circumscribe a ball.
inline const detail::GeodesicSphere& geodesic_sphere() {
  static const detail::GeodesicSphere g = detail::make_geodesic_sphere();
  return g;
}

/// @brief Appends the point set of one collision shape, expressed in a frame F.
/// @param[in]  shape           the shape (its dimensions are checked).
/// @param[in]  frame_T_shape   pose of the shape frame in F (e.g. body_T_link * link_T_shape).
/// @param[in]  name            label of the shape for messages ("link 'forearm': shapes[0]").
/// @param[out] out             the set the balls are appended to.
/// @param[in]  options         enumeration options.
/// @throws vpc::InvalidArgument if a dimension of the shape is out of range, its mesh is null or
///         empty or has a bad index or a non-finite vertex, or options.cylinder_sides < 3.
inline void append_shape_points(const CollisionShape& shape,
                                const Pose& frame_T_shape,
                                const std::string& name,
                                PointSet& out,
                                const ShapePointOptions& options = {}) {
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
      const double pi = 3.14159265358979323846;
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

/// @brief Appends the point set of every shape of a link, in the link's body frame (the frame of
/// joint `link.body`, or the base): body_T_link * link_T_shape maps each shape.
/// @param[in]  link     the link and its shapes (a link without shapes appends nothing).
/// @param[out] out      the set the balls are appended to.
/// @param[in]  options  enumeration options.
/// @throws vpc::InvalidArgument as append_shape_points(), naming the link and the shape index,
///         or if body_T_link is not finite.
inline void append_link_points(const LinkCollision& link,
                               PointSet& out,
                               const ShapePointOptions& options = {}) {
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

/// @brief The point set of a link's shapes in its body frame (see append_link_points()).
/// @param[in] link     the link.
/// @param[in] options  enumeration options.
/// @return the balls; empty for a link without shapes.
inline PointSet link_points(const LinkCollision& link, const ShapePointOptions& options = {}) {
  PointSet out;
  append_link_points(link, out, options);
  return out;
}

/// @brief Points whose convex hull contains every ball of `set`: the points of radius 0 as they
/// are, each ball of radius r > 0 replaced by the 42 vertices of a geodesic sphere scaled to
/// circumradius r / geodesic_sphere().inradius, whose hull contains the ball (and lies within
/// r (1 / inradius - 1) = 7.05 % of r of it).
/// @param[in] set  the balls (validated).
/// @return the points, same frame.
/// @throws vpc::InvalidArgument as validate_point_set().
inline std::vector<Vec3> polyhedral_points(const PointSet& set) {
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
