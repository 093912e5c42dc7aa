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

#include <vpc/core/compiled.hpp>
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
VPC_INLINE double convex_hull_volume(const ConvexHull& hull);

namespace detail {

/// RAII for the FILE streams given to qhull: an error stream in memory (its text is kept for
/// messages) and /dev/null for the output.
class QhullStreams {
 public:
  QhullStreams() {
    err_ = open_memstream(&err_text_, &err_size_);
    out_ = std::fopen("/dev/null", "w");
  }
  ~QhullStreams();
  QhullStreams(const QhullStreams&) = delete;
  QhullStreams& operator=(const QhullStreams&) = delete;

  bool ok() const { return err_ != nullptr && out_ != nullptr; }
  FILE* err() const { return err_; }
  FILE* out() const { return out_; }
  /// The text qhull wrote to its error stream so far, trimmed.
  std::string error_text();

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
  ~QhullRun();
  QhullRun(const QhullRun&) = delete;
  QhullRun& operator=(const QhullRun&) = delete;
  qhT* get() { return &qh_; }

 private:
  qhT qh_;
};

/// The points with flat principal directions thickened (see the file comment).
VPC_INLINE std::vector<double> qhull_coordinates(const std::vector<Vec3>& points,
                                                 const ConvexHullOptions& options);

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
VPC_INLINE ConvexHull convex_hull(const std::vector<Vec3>& points,
                                  const ConvexHullOptions& options = {});

}  // namespace vpc

#ifndef VPC_COMPILED
#include <vpc/geometry/convex_hull.hxx>
#endif
