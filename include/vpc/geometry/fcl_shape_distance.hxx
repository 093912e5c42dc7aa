/// @file
/// @brief The definitions of <vpc/geometry/fcl_shape_distance.hpp>, which includes this file unless
/// VPC_COMPILED is defined (vpc/core/compiled.hpp).
#pragma once

#include <vpc/geometry/fcl_shape_distance.hpp>

namespace vpc::detail {

VPC_INLINE bool probe_inside(const FclShape& outer,
                             const Pose& world_T_outer,
                             const FclShape& inner,
                             const Pose& world_T_inner,
                             Vec3* where) {
  const Pose outer_T_inner = world_T_outer.inverse() * world_T_inner;
  for (const Vec3& probe : inner.probes) {
    const Vec3 p = outer_T_inner * probe;
    if ((p.array() < outer.mesh_lo.array()).any() || (p.array() > outer.mesh_hi.array()).any()) {
      continue;
    }
    if (point_in_closed_mesh(*outer.mesh, p)) {
      *where = world_T_inner * probe;
      return true;
    }
  }
  return false;
}

VPC_INLINE PolytopeSignedDistance sat_distance(const FclShape& hull,
                                               const Pose& world_T_hull,
                                               const FclShape& other,
                                               const Pose& world_T_other) {
  if (other.polytope != nullptr) {
    return polytope_signed_distance(*hull.polytope, world_T_hull, *other.polytope, world_T_other);
  }
  const Vec3 half(0.0, 0.0, 0.5 * other.core_length);
  PolytopeSignedDistance r = polytope_segment_signed_distance(
      *hull.polytope, world_T_hull, world_T_other * Vec3(-half), world_T_other * half);
  r.distance -= other.core_radius;
  r.point_b += other.core_radius * r.normal;
  return r;
}

VPC_INLINE double convex_bound(const FclShape& sa,
                               const Pose& wa,
                               const FclShape& sb,
                               const Pose& wb,
                               const FclShapesOptions& options) {
  const fcl::CollisionGeometryd* ca = sa.hull != nullptr ? sa.hull.get() : sa.geometry.get();
  const fcl::CollisionGeometryd* cb = sb.hull != nullptr ? sb.hull.get() : sb.geometry.get();
  fcl::DistanceRequestd request(false, false);
  request.gjk_solver_type = fcl::GST_LIBCCD;
  request.distance_tolerance = options.distance_tolerance;
  fcl::DistanceResultd result;
  const double d = fcl::distance(ca, fcl::Transform3d(wa.matrix()), cb,
                                 fcl::Transform3d(wb.matrix()), request, result);
  if (d > 0.0) return std::max(0.0, d - 1e3 * options.distance_tolerance);  // GJK's error
  const bool hull = sa.kind == FclShapeKind::Hull || sb.kind == FclShapeKind::Hull;
  return hull ? -std::numeric_limits<double>::infinity() : 0.0;
}

VPC_INLINE FclShapeDistance shape_pair_distance(const FclShape& sa,
                                                const Pose& world_T_a,
                                                const FclShape& sb,
                                                const Pose& world_T_b,
                                                const FclShapesOptions& options,
                                                double upper) {
  const Pose wa = world_T_a * sa.body_T_shape, wb = world_T_b * sb.body_T_shape;
  FclShapeDistance out;
  const bool mesh = sa.kind == FclShapeKind::Mesh || sb.kind == FclShapeKind::Mesh;
  if (mesh && std::isfinite(upper) && !(convex_bound(sa, wa, sb, wb, options) < upper)) return out;
  Vec3 inside = Vec3::Zero();
  if ((sa.kind == FclShapeKind::Mesh && probe_inside(sa, wa, sb, wb, &inside)) ||
      (sb.kind == FclShapeKind::Mesh && probe_inside(sb, wb, sa, wa, &inside))) {
    out.distance = 0.0;
    out.in_contact = true;
    out.point_a = out.point_b = inside;
    return out.distance < upper ? out : FclShapeDistance{};
  }
  fcl::DistanceRequestd request(true, false);
  request.gjk_solver_type = fcl::GST_LIBCCD;
  request.distance_tolerance = options.distance_tolerance;
  fcl::DistanceResultd result;
  if (std::isfinite(upper)) result.min_distance = upper;
  // FCL has mesh-shape but not shape-mesh distances (it swaps the objects, not the points).
  const bool swap = sb.kind == FclShapeKind::Mesh && sa.kind != FclShapeKind::Mesh;
  const fcl::Transform3d ta(wa.matrix()), tb(wb.matrix());
  const double d =
      swap ? fcl::distance(sb.geometry.get(), tb, sa.geometry.get(), ta, request, result)
           : fcl::distance(sa.geometry.get(), ta, sb.geometry.get(), tb, request, result);
  if (!(d < upper)) return out;
  const Vec3 pa = result.nearest_points[swap ? 1 : 0], pb = result.nearest_points[swap ? 0 : 1];
  if (d > 0.0) {
    out.distance = d;
    out.point_a = pa;
    out.point_b = pb;
    out.normal_defined = distance_normal(pa, pb, &out.normal);
    return out;
  }
  out.in_contact = true;
  const bool hull_a = sa.kind == FclShapeKind::Hull && sat_convex(sb);
  const bool hull_b = sb.kind == FclShapeKind::Hull && sat_convex(sa);
  if (!hull_a && !hull_b) {
    out.distance = 0.0;
    out.point_a = pa;
    out.point_b = pb;
    return out;
  }
  PolytopeSignedDistance r = hull_a ? sat_distance(sa, wa, sb, wb) : sat_distance(sb, wb, sa, wa);
  if (!hull_a) {  // measured from b: swap the witnesses, flip the gradient
    std::swap(r.point_a, r.point_b);
    r.normal = -r.normal;
  }
  out.distance = std::min(r.distance, 0.0);
  out.point_a = r.point_a;
  out.point_b = r.point_b;
  out.normal = r.normal;
  out.normal_defined = true;
  return out.distance < upper ? out : FclShapeDistance{};
}

}  // namespace vpc::detail

namespace vpc {

VPC_INLINE FclShapeDistance fcl_link_distance(const FclLinkShapes& a,
                                              const Pose& world_T_a,
                                              const FclLinkShapes& b,
                                              const Pose& world_T_b,
                                              const FclShapesOptions& options,
                                              double upper_bound) {
  FclShapeDistance best;
  best.distance = upper_bound;
  const auto measure = [&](std::size_t i, std::size_t j) {
    FclShapeDistance r = detail::shape_pair_distance(a.shapes()[i], world_T_a, b.shapes()[j],
                                                     world_T_b, options, best.distance);
    if (r.distance < best.distance) {
      r.shape_a = static_cast<Index>(i);
      r.shape_b = static_cast<Index>(j);
      best = r;
    }
  };
  if (a.shapes().size() == 1 && b.shapes().size() == 1) {
    measure(0, 0);
  } else {
    std::vector<std::pair<double, std::pair<std::size_t, std::size_t>>> order;
    for (std::size_t i = 0; i < a.shapes().size(); ++i) {
      for (std::size_t j = 0; j < b.shapes().size(); ++j) {
        const FclShape& sa = a.shapes()[i];
        const FclShape& sb = b.shapes()[j];
        order.push_back(
            {detail::sphere_bound(world_T_a, sa.center, sa.radius, world_T_b, sb.center, sb.radius),
             {i, j}});
      }
    }
    std::stable_sort(order.begin(), order.end(),
                     [](const auto& x, const auto& y) { return x.first < y.first; });
    const bool can_penetrate = a.has_hull() || b.has_hull();
    for (const auto& [bound, pair] : order) {
      if (!(bound < best.distance)) break;
      if (best.distance <= 0.0 && !can_penetrate) break;  // 0 is the least exact distance
      measure(pair.first, pair.second);
    }
  }
  if (best.shape_a < 0) best.distance = std::numeric_limits<double>::infinity();
  return best;
}

VPC_INLINE double fcl_convex_lower_bound(const FclLinkShapes& a,
                                         const Pose& world_T_a,
                                         const FclLinkShapes& b,
                                         const Pose& world_T_b,
                                         const FclShapesOptions& options) {
  double bound = std::numeric_limits<double>::infinity();
  for (const FclShape& sa : a.shapes()) {
    for (const FclShape& sb : b.shapes()) {
      const double sphere =
          detail::sphere_bound(world_T_a, sa.center, sa.radius, world_T_b, sb.center, sb.radius);
      const double convex = detail::convex_bound(sa, world_T_a * sa.body_T_shape, sb,
                                                 world_T_b * sb.body_T_shape, options);
      bound = std::min(bound, std::max(sphere, convex));
    }
  }
  return bound;
}

VPC_INLINE FclMinimumDistance fcl_minimum_distance(const std::vector<FclLinkPair>& pairs,
                                                   const FclShapesOptions& options) {
  struct Entry {
    double bound;
    std::size_t pair;
    bool refined;
    bool operator<(const Entry& o) const {  // std::priority_queue pops the largest
      return bound != o.bound ? bound > o.bound : pair > o.pair;
    }
  };
  std::vector<Entry> heap;
  heap.reserve(pairs.size());
  bool can_penetrate = false;
  for (std::size_t k = 0; k < pairs.size(); ++k) {
    const FclLinkPair& p = pairs[k];
    VPC_CHECK(p.a != nullptr && p.b != nullptr, "fcl_minimum_distance",
              "pairs[" + std::to_string(k) + "] has a null link; expected two FclLinkShapes");
    heap.push_back({fcl_lower_bound(*p.a, p.world_T_a, *p.b, p.world_T_b), k, false});
    can_penetrate = can_penetrate || p.a->has_hull() || p.b->has_hull();
  }
  std::make_heap(heap.begin(), heap.end());
  const auto has_mesh = [](const FclLinkShapes& l) {
    for (const FclShape& s : l.shapes()) {
      if (s.kind == FclShapeKind::Mesh) return true;
    }
    return false;
  };
  FclMinimumDistance out;
  while (!heap.empty()) {
    std::pop_heap(heap.begin(), heap.end());
    Entry e = heap.back();
    heap.pop_back();
    if (!(e.bound < out.closest.distance)) break;
    if (out.closest.distance <= 0.0 && !can_penetrate) break;
    const FclLinkPair& p = pairs[e.pair];
    if (!e.refined && (has_mesh(*p.a) || has_mesh(*p.b))) {
      ++out.pairs_bounded;
      e.bound =
          std::max(e.bound, fcl_convex_lower_bound(*p.a, p.world_T_a, *p.b, p.world_T_b, options));
      e.refined = true;
      heap.push_back(e);
      std::push_heap(heap.begin(), heap.end());
      continue;
    }
    ++out.pairs_measured;
    const FclShapeDistance r =
        fcl_link_distance(*p.a, p.world_T_a, *p.b, p.world_T_b, options, out.closest.distance);
    if (r.distance < out.closest.distance) {
      out.closest = r;
      out.pair = static_cast<Index>(e.pair);
    }
  }
  return out;
}

}  // namespace vpc
