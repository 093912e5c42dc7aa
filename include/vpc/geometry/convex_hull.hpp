/// @file
/// @brief The convex hull of a point set with qhull (reentrant C library, libqhull_r): one hull
/// per link is the collision model that encloses the link's shapes more tightly than capsules
/// (its distances need GJK, see fcl_shapes.hpp). This is the only header of vpc that includes
/// qhull.
///
/// qhull never prints nor exits the process here: its error stream is a memory stream whose text
/// goes into the exception, its output stream is /dev/null, and its error exits (longjmp inside
/// qh_new_qhull()) come back as a return code, turned into vpc::GeometryError.
///
/// Degenerate sets (fewer than 4 points, or all points on a plane or a line, or equal) are
/// THICKENED: along each principal axis whose extent is at most
/// ConvexHullOptions::flat_tolerance times the largest extent (or along every axis when all
/// points are equal), each point is duplicated at +-thickness. The hull then has a volume,
/// contains the points, and lies within `thickness` (1e-6 m by default) of their flat hull, so
/// it is a valid convex solid for GJK and for enclosure.
///
/// @note <libqhull_r/libqhull_r.h> defines macros without a prefix (True, False, boolT, realT,
/// coordT, pointT, flagT, ...): a translation unit that includes this header sees them.
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Eigenvalues>
#include <libqhull_r/libqhull_r.h>

#include <vpc/core/error.hpp>
#include <vpc/core/types.hpp>

namespace vpc {

/// @brief A convex polyhedron as a closed triangle mesh.
///
/// Invariant (convex_hull()): at least 4 vertices, not coplanar; every vertex a vertex of the
/// hull of the input; triangles index `vertices`, are counter-clockwise seen from outside
/// (outward normals (v1 - v0) x (v2 - v0)), and cover the boundary (coplanar facets are split
/// into triangles; a triangle of zero area is possible where qhull keeps a vertex on the edge of
/// a facet).
struct ConvexHull {
  std::vector<Vec3> vertices;                 ///< hull vertices, metres, the points' frame.
  std::vector<std::array<int, 3>> triangles;  ///< outward-oriented triangles.
};

/// Options of convex_hull().
struct ConvexHullOptions {
  /// A principal axis whose extent is at most this fraction of the largest extent is flat, and
  /// the set is thickened along it (in [0, 1)).
  double flat_tolerance = 1e-9;
  /// Half thickness added along flat axes, metres (finite, > 0).
  double thickness = 1e-6;
};

/// Volume enclosed by a closed, outward-oriented triangle mesh (divergence theorem about its
/// first vertex, which keeps the rounding relative to the hull's size), m^3.
inline double convex_hull_volume(const ConvexHull& hull) {
  if (hull.vertices.empty()) return 0.0;
  const Vec3 o = hull.vertices.front();
  double six_v = 0.0;
  for (const auto& t : hull.triangles) {
    const Vec3 a = hull.vertices[static_cast<std::size_t>(t[0])] - o;
    const Vec3 b = hull.vertices[static_cast<std::size_t>(t[1])] - o;
    const Vec3 c = hull.vertices[static_cast<std::size_t>(t[2])] - o;
    six_v += a.dot(b.cross(c));
  }
  return six_v / 6.0;
}

namespace detail {

/// RAII for the FILE streams given to qhull: an error stream in memory (its text is kept for
/// messages) and /dev/null for the output.
class QhullStreams {
 public:
  QhullStreams() {
    err_ = open_memstream(&err_text_, &err_size_);
    out_ = std::fopen("/dev/null", "w");
  }
  ~QhullStreams() {
    if (err_ != nullptr) std::fclose(err_);
    if (out_ != nullptr) std::fclose(out_);
    std::free(err_text_);
  }
  QhullStreams(const QhullStreams&) = delete;
  QhullStreams& operator=(const QhullStreams&) = delete;

  bool ok() const { return err_ != nullptr && out_ != nullptr; }
  FILE* err() const { return err_; }
  FILE* out() const { return out_; }
  /// The text qhull wrote to its error stream so far, trimmed.
  std::string error_text() {
    std::fflush(err_);
    std::string s = err_text_ != nullptr ? std::string(err_text_, err_size_) : std::string();
    while (!s.empty() && (s.back() == '\n' || s.back() == ' ')) s.pop_back();
    return s;
  }

 private:
  FILE* err_ = nullptr;
  FILE* out_ = nullptr;
  char* err_text_ = nullptr;
  std::size_t err_size_ = 0;
};

/// Owns a qhull instance: frees its memory whatever happens.
class QhullRun {
 public:
  explicit QhullRun(FILE* err) { qh_zero(&qh_, err); }
  ~QhullRun() {
    qh_freeqhull(&qh_, 0);  // !qh_ALL: frees the long memory
    int curlong = 0, totlong = 0;
    qh_memfreeshort(&qh_, &curlong, &totlong);
  }
  QhullRun(const QhullRun&) = delete;
  QhullRun& operator=(const QhullRun&) = delete;
  qhT* get() { return &qh_; }

 private:
  qhT qh_;
};

/// The points with flat principal directions thickened (see the file comment).
inline std::vector<double> qhull_coordinates(const std::vector<Vec3>& points,
                                             const ConvexHullOptions& options) {
  const double n = static_cast<double>(points.size());
  Vec3 centroid = Vec3::Zero();
  for (const Vec3& p : points) centroid += p / n;
  Mat3 cov = Mat3::Zero();
  for (const Vec3& p : points) cov += (p - centroid) * (p - centroid).transpose();
  const Eigen::SelfAdjointEigenSolver<Mat3> es(cov);
  Vec3 extent = Vec3::Zero();
  for (Index k = 0; k < 3; ++k) {
    double lo = 0.0, hi = 0.0;
    for (const Vec3& p : points) {
      const double t = (p - centroid).dot(es.eigenvectors().col(k));
      lo = std::min(lo, t);
      hi = std::max(hi, t);
    }
    extent(k) = hi - lo;
  }
  std::vector<Vec3> offsets{Vec3::Zero()};
  const bool four = points.size() >= 4;
  for (Index k = 0; k < 3; ++k) {
    if (four && extent(k) > options.flat_tolerance * extent.maxCoeff()) continue;
    std::vector<Vec3> grown;
    for (const Vec3& o : offsets) {
      grown.push_back(o + options.thickness * es.eigenvectors().col(k));
      grown.push_back(o - options.thickness * es.eigenvectors().col(k));
    }
    offsets = grown;
  }
  std::vector<double> coordinates;
  coordinates.reserve(3 * points.size() * offsets.size());
  for (const Vec3& p : points) {
    for (const Vec3& o : offsets) {
      for (Index k = 0; k < 3; ++k) coordinates.push_back(p(k) + o(k));
    }
  }
  return coordinates;
}

}  // namespace detail

/// @brief The convex hull of a point set, by qhull ("qhull Qt": merged coplanar facets,
/// triangulated).
/// @param[in] points   the points, any frame, metres (at least one; degenerate sets are
///                     thickened, see the file comment).
/// @param[in] options  thickening of degenerate sets.
/// @return the hull: its vertices (a subset of the points, or of the thickened points) and
///         outward triangles. Every point is inside it, up to qhull's merging tolerance (about
///         1e-15 of the coordinates' size).
/// @throws vpc::InvalidArgument if `points` is empty, a coordinate is not finite ("points[3] =
///         (nan, 0, 0)"), or an option is out of range.
/// @throws vpc::GeometryError with qhull's message if qhull fails (it should not after the
///         thickening) or cannot be given its streams.
inline ConvexHull convex_hull(const std::vector<Vec3>& points,
                              const ConvexHullOptions& options = {}) {
  constexpr const char* kWhere = "convex_hull";
  VPC_CHECK(!points.empty(), kWhere, "points is empty; expected at least one point");
  for (std::size_t i = 0; i < points.size(); ++i) {
    VPC_CHECK(points[i].allFinite(), kWhere,
              "points[" + std::to_string(i) + "] = " + detail::vector_text(points[i]) +
                  "; expected finite coordinates in metres");
  }
  VPC_CHECK(options.flat_tolerance >= 0.0 && options.flat_tolerance < 1.0, kWhere,
            "options.flat_tolerance = " + detail::to_text(options.flat_tolerance) +
                "; expected a fraction in [0, 1)");
  VPC_CHECK(std::isfinite(options.thickness) && options.thickness > 0.0, kWhere,
            "options.thickness = " + detail::to_text(options.thickness) +
                "; expected a finite value > 0 m");
  std::vector<double> coordinates = detail::qhull_coordinates(points, options);
  const int count = static_cast<int>(coordinates.size() / 3);

  detail::QhullStreams streams;
  if (!streams.ok()) {
    detail::raise<GeometryError>(kWhere, "cannot open the streams qhull writes to");
  }
  detail::QhullRun run(streams.err());
  qhT* qh = run.get();
  char command[] = "qhull Qt";
  const int code =
      qh_new_qhull(qh, 3, count, coordinates.data(), 0, command, streams.out(), streams.err());
  if (code != 0) {
    detail::raise<GeometryError>(kWhere, "qhull failed on " + std::to_string(points.size()) +
                                             " points (exit code " + std::to_string(code) +
                                             "): " + streams.error_text());
  }
  ConvexHull hull;
  std::vector<int> index(static_cast<std::size_t>(count), -1);  // qhull point id -> vertex
  for (facetT* facet = qh->facet_list; facet != nullptr && facet->next != nullptr;
       facet = facet->next) {
    const int size = qh_setsize(qh, facet->vertices);
    if (size != 3) {
      detail::raise<GeometryError>(kWhere, "qhull returned a facet with " + std::to_string(size) +
                                               " vertices; expected triangles (option Qt)");
    }
    std::array<int, 3> t{};
    for (int k = 0; k < 3; ++k) {
      const vertexT* v = static_cast<const vertexT*>(facet->vertices->e[k].p);
      const int id = qh_pointid(qh, v->point);
      int& slot = index[static_cast<std::size_t>(id)];
      if (slot < 0) {
        slot = static_cast<int>(hull.vertices.size());
        hull.vertices.emplace_back(v->point[0], v->point[1], v->point[2]);
      }
      t[static_cast<std::size_t>(k)] = slot;
    }
    const Vec3& a = hull.vertices[static_cast<std::size_t>(t[0])];
    const Vec3 cross = (hull.vertices[static_cast<std::size_t>(t[1])] - a)
                           .cross(hull.vertices[static_cast<std::size_t>(t[2])] - a);
    const Vec3 normal(facet->normal[0], facet->normal[1], facet->normal[2]);  // outward
    if (cross.dot(normal) < 0.0) std::swap(t[1], t[2]);
    hull.triangles.push_back(t);
  }
  return hull;
}

}  // namespace vpc
