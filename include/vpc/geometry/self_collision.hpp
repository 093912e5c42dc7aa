/// @file
/// @brief The link pairs of one arm that are never checked for self-collision, computed from the
/// model as a robot setup assistant computes an SRDF's `disable_collisions` list: adjacent links,
/// and links whose capsules are within the clearance at every sampled configuration or at none.
#pragma once

#include <algorithm>
#include <random>
#include <string>
#include <tuple>
#include <utility>
#include <vector>

#include <vpc/core/error.hpp>
#include <vpc/core/shape.hpp>
#include <vpc/core/types.hpp>
#include <vpc/geometry/link_geometry.hpp>
#include <vpc/geometry/segment_distance.hpp>
#include <vpc/kinematics/arm_kinematics.hpp>

namespace vpc {

/// How disabled_self_pairs() samples the arm's configurations.
struct SelfCollisionSampling {
  int samples = 2000;  ///< configurations drawn uniformly inside the joint limits, >= 1.
  unsigned seed = 1;   ///< seed of the draw (the list is the same for the same model and seed).
  /// Range of a continuous joint (no limits), drawn in [-this, this], rad.
  double continuous_range = 3.14159265358979323846;
};

/// @brief The URDF link pairs of one arm that the self-collision rows leave out.
///
/// Only the links that carry fitted capsules (LinkSegment::start_joint < 0) take part: the
/// paper's segments have no volume to collide. A pair is disabled as
/// - "Adjacent": the parent and child links of one of the chain's joints, or two links on one body;
/// - "Always": its capsules are closer than `clearance` at every sampled configuration (they
///   overlap where the joint between them sits: no motion can separate them);
/// - "Never": they are at least `clearance` apart at every sample (no reachable configuration
///   brings them together, as far as the samples show).
/// The pairs left are those that meet at some samples and not at others: they get rows.
/// @param[in] model      the arm.
/// @param[in] links      its capsules (built for `model`).
/// @param[in] clearance  the self-collision clearance, metres (VpcOptions::self_d_min), >= 0.
/// @param[in] sampling   how many configurations, and the seed.
/// @return the disabled pairs, link1 < link2 by name, sorted, each with its reason.
/// @throws vpc::InvalidArgument for a geometry of another arm, a bad clearance or sampling.
inline std::vector<DisabledPair> disabled_self_pairs(const ArmModel<double>& model,
                                                     const LinkGeometry<double>& links,
                                                     double clearance,
                                                     const SelfCollisionSampling& sampling = {}) {
  const char* where = "disabled_self_pairs";
  VPC_CHECK_SIZE(where, "joints of the link geometry", model.dof(), links.dof());
  VPC_CHECK(std::isfinite(clearance) && clearance >= 0.0, where,
            "clearance = " + detail::to_text(clearance) + "; expected a finite value >= 0 m");
  VPC_CHECK(sampling.samples >= 1, where,
            "sampling.samples = " + std::to_string(sampling.samples) + "; expected >= 1");
  VPC_CHECK(std::isfinite(sampling.continuous_range) && sampling.continuous_range > 0.0, where,
            "sampling.continuous_range = " + detail::to_text(sampling.continuous_range) +
                "; expected a finite range > 0 rad");
  // The URDF links with capsules, each with its capsules and body.
  struct Link {
    std::string name;
    Index body = 0;
    std::vector<Index> capsules;
  };
  std::vector<Link> named;
  for (Index i = 0; i < links.size(); ++i) {
    const LinkSegment& l = links.links()[static_cast<std::size_t>(i)];
    if (l.start_joint >= 0) continue;
    auto it =
        std::find_if(named.begin(), named.end(), [&](const Link& x) { return x.name == l.link; });
    if (it == named.end()) {
      named.push_back({l.link, l.body, {}});
      it = named.end() - 1;
    }
    it->capsules.push_back(i);
  }
  const auto adjacent = [&](const Link& a, const Link& b) {
    if (a.body == b.body) return true;
    for (const ChainJoint& j : model.chain().joints) {
      if ((j.parent_link == a.name && j.child_link == b.name) ||
          (j.parent_link == b.name && j.child_link == a.name)) {
        return true;
      }
    }
    return false;
  };
  struct Candidate {
    std::size_t a, b;
    long near = 0;  // samples at which the two are closer than the clearance
  };
  std::vector<DisabledPair> out;
  std::vector<Candidate> sampled;
  for (std::size_t a = 0; a < named.size(); ++a) {
    for (std::size_t b = a + 1; b < named.size(); ++b) {
      if (adjacent(named[a], named[b])) {
        out.push_back({named[a].name, named[b].name, "Adjacent"});
      } else {
        sampled.push_back({a, b, 0});
      }
    }
  }
  if (!sampled.empty()) {
    std::mt19937 rng(sampling.seed);
    ArmData<double> data(model);
    VecX q(model.dof());
    for (int k = 0; k < sampling.samples; ++k) {
      for (Index i = 0; i < model.dof(); ++i) {
        const double lo =
            model.is_continuous(i) ? -sampling.continuous_range : model.lower_limits()(i);
        const double hi =
            model.is_continuous(i) ? sampling.continuous_range : model.upper_limits()(i);
        q(i) = std::uniform_real_distribution<double>(lo, hi)(rng);
      }
      forward_kinematics(model, q, data);
      for (Candidate& c : sampled) {
        bool near = false;
        for (const Index i : named[c.a].capsules) {
          for (const Index j : named[c.b].capsules) {
            const SegmentDistance<double> r = segment_segment_distance(
                links.start(data, i), links.end(data, i), links.start(data, j), links.end(data, j));
            const double d = r.distance - links.link(i).radius - links.link(j).radius;
            near = near || d < clearance;
          }
        }
        c.near += near ? 1 : 0;
      }
    }
    for (const Candidate& c : sampled) {
      if (c.near == sampling.samples) {
        out.push_back({named[c.a].name, named[c.b].name, "Always"});
      } else if (c.near == 0) {
        out.push_back({named[c.a].name, named[c.b].name, "Never"});
      }
    }
  }
  for (DisabledPair& p : out) {
    if (p.link2 < p.link1) std::swap(p.link1, p.link2);
  }
  std::sort(out.begin(), out.end(), [](const DisabledPair& x, const DisabledPair& y) {
    return std::tie(x.link1, x.link2) < std::tie(y.link1, y.link2);
  });
  return out;
}

}  // namespace vpc
