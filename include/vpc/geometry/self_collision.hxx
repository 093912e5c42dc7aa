/// @file
/// @brief The definitions of <vpc/geometry/self_collision.hpp>, which includes this file unless
/// VPC_COMPILED is defined (vpc/core/compiled.hpp).
#pragma once

#include <vpc/geometry/self_collision.hpp>

namespace vpc {

VPC_INLINE std::vector<DisabledPair> disabled_self_pairs(const ArmModel<double>& model,
                                                         const LinkGeometry<double>& links,
                                                         double clearance,
                                                         const SelfCollisionSampling& sampling) {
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
