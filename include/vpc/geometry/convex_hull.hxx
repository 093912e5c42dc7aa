/// @file
/// @brief The definitions of <vpc/geometry/convex_hull.hpp>, which includes this file unless
/// VPC_COMPILED is defined (vpc/core/compiled.hpp).
#pragma once

#include <vpc/geometry/convex_hull.hpp>

namespace vpc::detail {

VPC_INLINE QhullStreams::~QhullStreams() {
  if (err_ != nullptr) std::fclose(err_);
  if (out_ != nullptr) std::fclose(out_);
  std::free(err_text_);
}

VPC_INLINE std::string QhullStreams::error_text() {
  std::fflush(err_);
  std::string s = err_text_ != nullptr ? std::string(err_text_, err_size_) : std::string();
  while (!s.empty() && (s.back() == '\n' || s.back() == ' ')) s.pop_back();
  return s;
}

VPC_INLINE QhullRun::~QhullRun() {
  qh_freeqhull(&qh_, 0);  // !qh_ALL: frees the long memory
  int curlong = 0, totlong = 0;
  qh_memfreeshort(&qh_, &curlong, &totlong);
}

}  // namespace vpc::detail

namespace vpc {

VPC_INLINE double convex_hull_volume(const ConvexHull& hull) {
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

}  // namespace vpc

namespace vpc::detail {

VPC_INLINE std::vector<double> qhull_coordinates(const std::vector<Vec3>& points,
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

}  // namespace vpc::detail

namespace vpc {

VPC_INLINE ConvexHull convex_hull(const std::vector<Vec3>& points,
                                  const ConvexHullOptions& options) {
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
