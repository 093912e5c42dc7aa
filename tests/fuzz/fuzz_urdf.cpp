// libFuzzer target of the URDF reader with its collision shapes (parsers/urdf.hpp,
// parsers/urdf_collision.hpp, parsers/mesh_file.hpp): the input bytes are a URDF, read as the
// chain base -> tip with its shapes, relative mesh names resolved in tests/fuzz/seeds_mesh and the
// package `meshes` mapped to it; then built into an ArmModel with CameraAxes::XForward.
//
// The expected outcomes are a chain that keeps ChainDescription's, LinkCollision's,
// CollisionShape's and TriangleMesh's invariants, or one vpc::Error whose message starts with
// "[vpc] ". A finding is anything else: a sanitizer report, another exception, or an accepted chain
// that breaks them.
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <map>
#include <string>
#include <utility>

#include <console_bridge/console.h>

#include <vpc/kinematics/arm_kinematics.hpp>
#include <vpc/kinematics/camera_axes.hpp>
#include <vpc/parsers/urdf.hpp>

namespace {

[[noreturn]] void finding(const std::string& what) {
  std::fprintf(stderr, "fuzz_urdf: %s\n", what.c_str());
  std::abort();
}

/// TriangleMesh's invariants: triangles, indices in range, finite vertices, every edge shared by
/// exactly two triangles.
void check_mesh(const vpc::TriangleMesh& m) {
  if (m.triangles.empty()) finding("accepted mesh without triangles: " + m.source);
  const int n = static_cast<int>(m.vertices.size());
  std::map<std::pair<int, int>, int> edges;
  for (const auto& t : m.triangles) {
    for (int k = 0; k < 3; ++k) {
      const int a = t[static_cast<std::size_t>(k)], b = t[static_cast<std::size_t>((k + 1) % 3)];
      if (a < 0 || a >= n || a == b) finding("accepted mesh with a bad triangle: " + m.source);
      ++edges[{std::min(a, b), std::max(a, b)}];
    }
  }
  for (const auto& e : edges) {
    if (e.second != 2) finding("accepted open mesh: " + m.source);
  }
  for (const vpc::Vec3& v : m.vertices) {
    if (!v.allFinite()) finding("accepted non-finite vertex: " + m.source);
  }
}

bool positive(double x) { return std::isfinite(x) && x > 0.0; }

void check(const vpc::ChainDescription& c) {
  const auto dof = static_cast<vpc::Index>(c.joints.size());
  if (c.links.empty() || c.links.front().link != c.base_link) finding("links do not start at base");
  for (const vpc::LinkCollision& l : c.links) {
    if (l.body < -1 || l.body >= dof) finding("link body out of range: " + l.link);
    if (!l.body_T_link.matrix().allFinite()) finding("non-finite body_T_link: " + l.link);
    for (const vpc::CollisionShape& s : l.shapes) {
      if (!s.link_T_shape.matrix().allFinite()) finding("non-finite link_T_shape: " + l.link);
      switch (s.kind) {
        case vpc::ShapeKind::Box:
          if (!positive(s.half_extents.minCoeff()) || !s.half_extents.allFinite()) {
            finding("accepted box: " + l.link);
          }
          break;
        case vpc::ShapeKind::Cylinder:
          if (!positive(s.radius) || !positive(s.length)) finding("accepted cylinder: " + l.link);
          break;
        case vpc::ShapeKind::Sphere:
          if (!positive(s.radius)) finding("accepted sphere: " + l.link);
          break;
        case vpc::ShapeKind::Mesh:
          if (!s.mesh) finding("mesh shape without a mesh: " + l.link);
          check_mesh(*s.mesh);
          break;
      }
    }
  }
}

void expect_vpc_message(const vpc::Error& e) {
  const std::string what = e.what();
  if (what.rfind("[vpc] ", 0) != 0) finding("message without the [vpc] prefix: " + what);
}

}  // namespace

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  console_bridge::setLogLevel(console_bridge::CONSOLE_BRIDGE_LOG_NONE);  // urdfdom's reports
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  vpc::UrdfOptions options;
  options.base_dir = VPC_FUZZ_MESH_DIR;
  options.packages["meshes"] = VPC_FUZZ_MESH_DIR;
  options.camera_axes = vpc::CameraAxes::XForward;
  try {
    const vpc::ChainDescription chain =
        vpc::parse_urdf_chain_string(text, "base", "tip", options, "fuzz.urdf");
    check(chain);
    const vpc::ArmModel<double> model(vpc::apply_camera_axes(chain, options.camera_axes));
    if (model.dof() != static_cast<vpc::Index>(chain.joints.size())) finding("model dof");
  } catch (const vpc::Error& e) {
    expect_vpc_message(e);
  }
  return 0;
}
