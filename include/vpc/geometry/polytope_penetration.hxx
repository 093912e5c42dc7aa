/// @file
/// @brief The definitions of <vpc/geometry/polytope_penetration.hpp>, which includes this file
/// unless VPC_COMPILED is defined (vpc/core/compiled.hpp).
#pragma once

#include <vpc/geometry/polytope_penetration.hpp>

namespace vpc {

VPC_INLINE ConvexPolytope::ConvexPolytope(const ConvexHull& hull) : vertices_(hull.vertices) {
  double size = 0.0;
  for (const Vec3& v : vertices_) size = std::max(size, (v - vertices_.front()).norm());
  const double min_area2 = 1e-14 * size * size;
  std::vector<int> face_of(hull.triangles.size(), -1);
  for (std::size_t t = 0; t < hull.triangles.size(); ++t) {
    const auto& tri = hull.triangles[t];
    const Vec3& a = vertices_[static_cast<std::size_t>(tri[0])];
    const Vec3 n = (vertices_[static_cast<std::size_t>(tri[1])] - a)
                       .cross(vertices_[static_cast<std::size_t>(tri[2])] - a);
    if (!(n.norm() > min_area2)) continue;
    PolytopeFace face{n.normalized(), 0.0};
    face.offset = face.normal.dot(a);
    for (std::size_t f = 0; f < faces_.size() && face_of[t] < 0; ++f) {
      if (faces_[f].normal.dot(face.normal) > 1.0 - 1e-12) face_of[t] = static_cast<int>(f);
    }
    if (face_of[t] < 0) {
      face_of[t] = static_cast<int>(faces_.size());
      faces_.push_back(face);
    }
  }
  std::map<std::pair<int, int>, std::vector<int>> adjacent;  // edge -> faces (-1: degenerate)
  for (std::size_t t = 0; t < hull.triangles.size(); ++t) {
    for (std::size_t k = 0; k < 3; ++k) {
      const int i = hull.triangles[t][k], j = hull.triangles[t][(k + 1) % 3];
      adjacent[{std::min(i, j), std::max(i, j)}].push_back(face_of[t]);
    }
  }
  for (const auto& [ends, faces] : adjacent) {
    PolytopeEdge e;
    e.v0 = ends.first;
    e.v1 = ends.second;
    const bool known = faces.size() == 2 && faces[0] >= 0 && faces[1] >= 0;
    if (known && faces[0] == faces[1]) continue;  // flat: inside one face
    e.face0 = known ? faces[0] : -1;
    e.face1 = known ? faces[1] : -1;
    edges_.push_back(e);
  }
}

}  // namespace vpc

namespace vpc::detail {

VPC_INLINE void support_range(const std::vector<Vec3>& points,
                              const Vec3& u,
                              double* lo,
                              double* hi) {
  *lo = std::numeric_limits<double>::infinity();
  *hi = -*lo;
  for (const Vec3& v : points) {
    const double x = u.dot(v);
    *lo = std::min(*lo, x);
    *hi = std::max(*hi, x);
  }
}

VPC_INLINE void edge_axis(const Vec3& a0,
                          const Vec3& a1,
                          const Vec3& outward,
                          bool known,
                          const Vec3& b0,
                          const Vec3& b1,
                          const std::vector<Vec3>& va,
                          const std::vector<Vec3>& vb,
                          double* best,
                          Vec3* axis,
                          Vec3* p_a,
                          Vec3* p_b) {
  Vec3 u = (a1 - a0).cross(b1 - b0);
  const double norm = u.norm();
  if (!(norm > 1e-12 * (a1 - a0).norm() * (b1 - b0).norm())) return;  // parallel edges
  u /= norm;
  if (known && u.dot(outward) < 0.0) u = -u;
  const double quick = u.dot(b0 - a0);
  if (!(quick > *best) && !(!known && -quick > *best)) return;
  double lo_a = 0.0, hi_a = 0.0, lo_b = 0.0, hi_b = 0.0;
  support_range(va, u, &lo_a, &hi_a);
  support_range(vb, u, &lo_b, &hi_b);
  const double s_plus = lo_b - hi_a;
  const double s_minus = known ? -std::numeric_limits<double>::infinity() : lo_a - hi_b;
  const double s = std::max(s_plus, s_minus);
  if (s > *best) {
    *best = s;
    *axis = s_plus >= s_minus ? u : Vec3(-u);
    const SegmentDistance<double> closest = segment_segment_distance(a0, a1, b0, b1);
    *p_a = closest.closest_a;
    *p_b = closest.closest_b;
  }
}

}  // namespace vpc::detail

namespace vpc {

VPC_INLINE PolytopeSignedDistance polytope_signed_distance(const ConvexPolytope& a,
                                                           const Pose& world_T_a,
                                                           const ConvexPolytope& b,
                                                           const Pose& world_T_b) {
  const Pose a_T_b = world_T_a.inverse() * world_T_b;
  const Mat3 R = a_T_b.linear();
  std::vector<Vec3> vb(b.vertices().size());  // B's vertices in A's frame
  for (std::size_t i = 0; i < vb.size(); ++i) vb[i] = a_T_b * b.vertices()[i];
  const std::vector<Vec3>& va = a.vertices();
  double best = -std::numeric_limits<double>::infinity();
  Vec3 p_a = Vec3::Zero(), p_b = Vec3::Zero(), axis = Vec3::UnitX();  // A's frame
  for (const PolytopeFace& f : a.faces()) {  // u = n: A's face against B's deepest vertex
    std::size_t deepest = 0;
    double lo = std::numeric_limits<double>::infinity();
    for (std::size_t j = 0; j < vb.size(); ++j) {
      const double x = f.normal.dot(vb[j]);
      if (x < lo) {
        lo = x;
        deepest = j;
      }
    }
    if (lo - f.offset > best) {
      best = lo - f.offset;
      axis = f.normal;
      p_b = vb[deepest];
      p_a = p_b - best * f.normal;
    }
  }
  for (const PolytopeFace& g : b.faces()) {  // u = -m: B's face against A's deepest vertex
    const Vec3 m = R * g.normal;
    const double offset = g.offset + m.dot(a_T_b.translation());
    std::size_t deepest = 0;
    double lo = std::numeric_limits<double>::infinity();
    for (std::size_t i = 0; i < va.size(); ++i) {
      const double x = m.dot(va[i]);
      if (x < lo) {
        lo = x;
        deepest = i;
      }
    }
    if (lo - offset > best) {
      best = lo - offset;
      axis = -m;
      p_a = va[deepest];
      p_b = p_a - best * m;
    }
  }
  // Gauss-map arcs: an edge's two face normals and their cross product, B's in A's frame and
  // negated (the difference B - A), computed once per edge.
  struct Arc {
    Vec3 n0, n1, cross;
    bool known;
  };
  const auto arcs = [](const ConvexPolytope& p, const Mat3& rotation, double sign) {
    std::vector<Arc> out;
    out.reserve(p.edges().size());
    for (const PolytopeEdge& e : p.edges()) {
      Arc arc{Vec3::Zero(), Vec3::Zero(), Vec3::Zero(), e.face1 >= 0};
      if (arc.known) {
        arc.n0 = sign * (rotation * p.faces()[static_cast<std::size_t>(e.face0)].normal);
        arc.n1 = sign * (rotation * p.faces()[static_cast<std::size_t>(e.face1)].normal);
        arc.cross = arc.n1.cross(arc.n0);
      }
      out.push_back(arc);
    }
    return out;
  };
  const std::vector<Arc> arcs_a = arcs(a, Mat3::Identity(), 1.0), arcs_b = arcs(b, R, -1.0);
  for (std::size_t i = 0; i < a.edges().size(); ++i) {
    const PolytopeEdge& ea = a.edges()[i];
    const Arc& x = arcs_a[i];
    const Vec3& a0 = va[static_cast<std::size_t>(ea.v0)];
    const Vec3& a1 = va[static_cast<std::size_t>(ea.v1)];
    for (std::size_t j = 0; j < b.edges().size(); ++j) {
      const Arc& y = arcs_b[j];
      const bool known = x.known && y.known;
      if (known) {  // Gregorius: the arcs (x.n0, x.n1) and (y.n0, y.n1) cross
        const double cba = y.n0.dot(x.cross), dba = y.n1.dot(x.cross);
        if (!(cba * dba < 0.0)) continue;
        const double adc = x.n0.dot(y.cross), bdc = x.n1.dot(y.cross);
        if (!(adc * bdc < 0.0) || !(cba * bdc > 0.0)) continue;
      }
      const PolytopeEdge& eb = b.edges()[j];
      detail::edge_axis(a0, a1, x.n0 + x.n1, known, vb[static_cast<std::size_t>(eb.v0)],
                        vb[static_cast<std::size_t>(eb.v1)], va, vb, &best, &axis, &p_a, &p_b);
    }
  }
  PolytopeSignedDistance out;
  out.distance = best;
  out.point_a = world_T_a * p_a;
  out.point_b = world_T_a * p_b;
  out.normal = -(world_T_a.linear() * axis);
  return out;
}

VPC_INLINE PolytopeSignedDistance polytope_segment_signed_distance(const ConvexPolytope& a,
                                                                   const Pose& world_T_a,
                                                                   const Vec3& p0,
                                                                   const Vec3& p1) {
  const Pose a_T_world = world_T_a.inverse();
  const Vec3 q0 = a_T_world * p0, q1 = a_T_world * p1;
  const std::vector<Vec3>& va = a.vertices();
  double best = -std::numeric_limits<double>::infinity();
  Vec3 p_a = Vec3::Zero(), p_b = Vec3::Zero(), axis = Vec3::UnitX();
  for (const PolytopeFace& f : a.faces()) {
    const double x0 = f.normal.dot(q0), x1 = f.normal.dot(q1);
    const double s = std::min(x0, x1) - f.offset;
    if (s > best) {
      best = s;
      axis = f.normal;
      p_b = x0 <= x1 ? q0 : q1;
      p_a = p_b - s * f.normal;
    }
  }
  const Vec3 d = q1 - q0;
  const std::vector<Vec3> segment{q0, q1};
  for (const PolytopeEdge& e : a.edges()) {
    const bool known = e.face1 >= 0;
    const Vec3 n0 = known ? a.faces()[static_cast<std::size_t>(e.face0)].normal : Vec3::Zero();
    const Vec3 n1 = known ? a.faces()[static_cast<std::size_t>(e.face1)].normal : Vec3::Zero();
    // The edge supports an axis perpendicular to d iff its Gauss arc crosses that great circle.
    if (known && !(n0.dot(d) * n1.dot(d) < 0.0)) continue;
    const Vec3& a0 = va[static_cast<std::size_t>(e.v0)];
    const Vec3& a1 = va[static_cast<std::size_t>(e.v1)];
    detail::edge_axis(a0, a1, n0 + n1, known, q0, q1, va, segment, &best, &axis, &p_a, &p_b);
  }
  PolytopeSignedDistance out;
  out.distance = best;
  out.point_a = world_T_a * p_a;
  out.point_b = world_T_a * p_b;
  out.normal = -(world_T_a.linear() * axis);
  return out;
}

}  // namespace vpc
