// Mesh files (parsers/mesh_file.hpp): STL binary and ASCII, OBJ and COLLADA read with assimp into
// closed meshes, their scale, resolve_resource()'s names, and every error path.
#include <cmath>
#include <filesystem>
#include <initializer_list>
#include <limits>
#include <string>

#include <gtest/gtest.h>

#include <vpc/parsers/mesh_file.hpp>

#include "support/matrix_compare.hpp"
#include "support/mesh_files.hpp"

namespace {

using vpc::Vec3;
using vpc::test::TempDir;

// Runs `f`, expects a vpc::ModelError whose message contains every string of `needles`.
template <typename F>
void expect_mesh_error(F&& f, std::initializer_list<std::string> needles) {
  try {
    f();
    ADD_FAILURE() << "no vpc::ModelError thrown";
  } catch (const vpc::ModelError& e) {
    const std::string what = e.what();
    for (const std::string& n : needles) {
      EXPECT_NE(what.find(n), std::string::npos) << "'" << n << "' not in: " << what;
    }
  }
}

// The smallest and largest corner of the mesh's vertices.
std::pair<Vec3, Vec3> mesh_bounds(const vpc::TriangleMesh& m) {
  Vec3 lo = m.vertices.front(), hi = m.vertices.front();
  for (const Vec3& v : m.vertices) {
    lo = lo.cwiseMin(v);
    hi = hi.cwiseMax(v);
  }
  return {lo, hi};
}

TEST(MeshFile, BinaryStlBoxMergesItsCorners) {
  TempDir dir;
  const Vec3 h(0.1, 0.2, 0.3);
  vpc::test::write_binary_stl(dir.file("box.stl"), vpc::test::box_triangles(h));
  const vpc::TriangleMesh m = vpc::read_mesh_file(dir.file("box.stl"));
  EXPECT_EQ(m.source, dir.file("box.stl"));
  EXPECT_EQ(m.vertices.size(), 8u);  // 36 corners in the file, 8 distinct
  EXPECT_EQ(m.triangles.size(), 12u);
  EXPECT_MATRIX_NEAR(mesh_bounds(m).first, Vec3(-h), 1e-7);
  EXPECT_MATRIX_NEAR(mesh_bounds(m).second, h, 1e-7);
  for (const auto& t : m.triangles) {
    for (const int v : t) EXPECT_TRUE(v >= 0 && v < 8) << v;
  }
}

TEST(MeshFile, AsciiStlObjAndUppercaseExtension) {
  TempDir dir;
  const auto tet = vpc::test::tetrahedron_triangles(0.5);
  vpc::test::write_ascii_stl(dir.file("tet.stl"), tet);
  vpc::test::write_obj(dir.file("tet.obj"), tet);
  vpc::test::write_binary_stl(dir.file("TET.STL"), tet);
  for (const char* name : {"tet.stl", "tet.obj", "TET.STL"}) {
    const vpc::TriangleMesh m = vpc::read_mesh_file(dir.file(name));
    EXPECT_EQ(m.vertices.size(), 4u) << name;
    EXPECT_EQ(m.triangles.size(), 4u) << name;
    EXPECT_MATRIX_NEAR(mesh_bounds(m).second, Vec3(0.5, 0.5, 0.5), 1e-7);
  }
}

TEST(MeshFile, ObjQuadsAreTriangulated) {
  TempDir dir;
  vpc::test::write_text(dir.file("cube.obj"),
                        "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 1 1 0\nv 0 0 1\nv 1 0 1\nv 0 1 1\nv 1 1 1\n"
                        "f 1 3 4 2\nf 5 6 8 7\nf 1 2 6 5\nf 3 7 8 4\nf 1 5 7 3\nf 2 4 8 6\n");
  const vpc::TriangleMesh m = vpc::read_mesh_file(dir.file("cube.obj"));
  EXPECT_EQ(m.vertices.size(), 8u);
  EXPECT_EQ(m.triangles.size(), 12u);
}

TEST(MeshFile, ScaleMultipliesEachAxis) {
  TempDir dir;
  vpc::test::write_binary_stl(dir.file("box.stl"), vpc::test::box_triangles(Vec3(1, 1, 1)));
  const vpc::TriangleMesh m = vpc::read_mesh_file(dir.file("box.stl"), Vec3(0.5, 2, 3));
  EXPECT_MATRIX_NEAR(mesh_bounds(m).second, Vec3(0.5, 2, 3), 1e-7);
  EXPECT_MATRIX_NEAR(mesh_bounds(m).first, Vec3(-0.5, -2, -3), 1e-7);
}

// A tetrahedron in millimetres, in a Z_UP COLLADA file, under a node moved 10 mm along x.
std::string collada_tetrahedron() {
  return R"(<?xml version="1.0" encoding="utf-8"?>
<COLLADA xmlns="http://www.collada.org/2005/11/COLLADASchema" version="1.4.1">
  <asset><unit name="millimeter" meter="0.001"/><up_axis>Z_UP</up_axis></asset>
  <library_geometries><geometry id="tet" name="tet"><mesh>
    <source id="p"><float_array id="pa" count="12">0 0 0 100 0 0 0 200 0 0 0 300</float_array>
      <technique_common><accessor source="#pa" count="4" stride="3"><param name="X" type="float"/>
      <param name="Y" type="float"/><param name="Z" type="float"/></accessor></technique_common>
    </source>
    <vertices id="v"><input semantic="POSITION" source="#p"/></vertices>
    <triangles count="4"><input semantic="VERTEX" source="#v" offset="0"/>
      <p>0 2 1 0 1 3 0 3 2 1 2 3</p></triangles>
  </mesh></geometry></library_geometries>
  <library_visual_scenes><visual_scene id="s"><node id="n" name="n">
    <matrix>1 0 0 10 0 1 0 0 0 0 1 0 0 0 0 1</matrix><instance_geometry url="#tet"/>
  </node></visual_scene></library_visual_scenes>
  <scene><instance_visual_scene url="#s"/></scene>
</COLLADA>)";
}

TEST(MeshFile, ColladaUnitAppliedUpAxisIgnored) {
  TempDir dir;
  vpc::test::write_text(dir.file("tet.dae"), collada_tetrahedron());
  const vpc::TriangleMesh m = vpc::read_mesh_file(dir.file("tet.dae"));
  ASSERT_EQ(m.vertices.size(), 4u);
  EXPECT_EQ(m.triangles.size(), 4u);
  // Metres, the node's 10 mm applied, z kept as z (no rotation to Y_UP).
  EXPECT_MATRIX_NEAR(mesh_bounds(m).first, Vec3(0.01, 0, 0), 1e-7);
  EXPECT_MATRIX_NEAR(mesh_bounds(m).second, Vec3(0.11, 0.2, 0.3), 1e-7);
}

// What assimp 5.2's COLLADA reader cannot be trusted with is refused before it reads the file
// (found by fuzzing: a stray byte in <p> made it allocate 12 GB).
TEST(MeshFile, ColladaThatAssimpCannotBeTrustedWith) {
  TempDir dir;
  const std::string good = collada_tetrahedron();
  const auto expect_refused = [&](const std::string& from, const std::string& to,
                                  std::initializer_list<std::string> needles) {
    std::string text = good;
    ASSERT_NE(text.find(from), std::string::npos) << from;
    text.replace(text.find(from), from.size(), to);
    vpc::test::write_text(dir.file("bad.dae"), text);
    expect_mesh_error([&] { vpc::read_mesh_file(dir.file("bad.dae")); }, needles);
  };
  expect_refused("0 1 3 0 3 2", "0 1 3 0 \x11 2", {"bad.dae", "<p>", "'\x11' is not an index"});
  expect_refused("0 1 3 0 3 2", "0 1 3 0 99999 2", {"'99999' is not an index"});
  expect_refused("<float_array id=\"pa\" count=\"12\">",
                 "<float_array id=\"pa\" count=\"4000000000\">",
                 {"<float_array>: count = '4000000000'", "at most the file's size"});
  expect_refused("0 0 0 100", "0 0 0 1x0", {"'1x0' is not a number"});
  expect_refused(
      "<instance_geometry url=\"#tet\"/>",
      "<instance_geometry url=\"#tet\"/><node id=\"m\"><instance_node url=\"#n\"/></node>",
      {"it instantiates itself"});
  vpc::test::write_text(dir.file("notxml.dae"), good.substr(0, good.size() / 2));
  expect_mesh_error([&] { vpc::read_mesh_file(dir.file("notxml.dae")); },
                    {"notxml.dae", "not well-formed XML"});
}

// Levels of nodes, each instantiating the next twice: 10 levels expand to 2^11 - 1 nodes, within
// the bound; 14 levels to 2^15 - 1, beyond it.
TEST(MeshFile, ColladaNodeInstancesAreBounded) {
  TempDir dir;
  const auto with_levels = [&](int levels) {
    std::string library = "<library_nodes>";
    for (int k = 0; k < levels; ++k) {
      const std::string next = "#l" + std::to_string(k + 1);
      library += "<node id=\"l" + std::to_string(k) + "\"><instance_node url=\"" + next +
                 "\"/><instance_node url=\"" + next + "\"/></node>";
    }
    library += "<node id=\"l" + std::to_string(levels) + "\"/></library_nodes>";
    std::string text = collada_tetrahedron();
    text.replace(text.find("<library_visual_scenes>"), 0, library);
    text.replace(text.find("<instance_geometry"), 0, "<instance_node url=\"#l0\"/>");
    return text;
  };
  vpc::test::write_text(dir.file("ok.dae"), with_levels(10));
  EXPECT_EQ(vpc::read_mesh_file(dir.file("ok.dae")).triangles.size(), 4u);
  vpc::test::write_text(dir.file("many.dae"), with_levels(14));
  expect_mesh_error([&] { vpc::read_mesh_file(dir.file("many.dae")); },
                    {"many.dae", "expand to more than 10000 nodes"});
}

TEST(MeshFile, TriangleFlattenedByMergingIsDropped) {
  TempDir dir;
  vpc::test::Triangles t = vpc::test::box_triangles(Vec3(1, 1, 1));
  t.push_back({Vec3(1, 1, 1), Vec3(1, 1, 1 + 1e-9), Vec3(-1, -1, -1)});  // two corners coincide
  vpc::test::write_ascii_stl(dir.file("box.stl"), t);
  EXPECT_EQ(vpc::read_mesh_file(dir.file("box.stl")).triangles.size(), 12u);
}

TEST(MeshFile, MissingEmptyAndOversizedFiles) {
  TempDir dir;
  expect_mesh_error([&] { vpc::read_mesh_file(dir.file("none.stl")); },
                    {"none.stl", "no such file"});
  std::filesystem::create_directory(dir.file("folder.stl"));
  expect_mesh_error([&] { vpc::read_mesh_file(dir.file("folder.stl")); },
                    {"folder.stl", "not a regular file"});
  vpc::test::write_text(dir.file("zero.stl"), "");
  expect_mesh_error([&] { vpc::read_mesh_file(dir.file("zero.stl")); },
                    {"zero.stl", "empty (0 bytes)"});
  vpc::test::write_text(dir.file("nothing.stl"), "solid x\nendsolid x\n");
  expect_mesh_error([&] { vpc::read_mesh_file(dir.file("nothing.stl")); },
                    {"nothing.stl", "no triangles"});
  vpc::test::write_text(dir.file("big.stl"), "solid");
  std::filesystem::resize_file(dir.file("big.stl"), vpc::kMaxMeshFileBytes + 1);  // sparse
  expect_mesh_error([&] { vpc::read_mesh_file(dir.file("big.stl")); },
                    {"big.stl", "at most 67108864 bytes", "64 MiB"});
}

TEST(MeshFile, OpenAndNonManifoldMeshesAreRefused) {
  TempDir dir;
  vpc::test::Triangles t = vpc::test::box_triangles(Vec3(1, 1, 1));
  t.pop_back();
  vpc::test::write_binary_stl(dir.file("open.stl"), t);
  expect_mesh_error([&] { vpc::read_mesh_file(dir.file("open.stl")); },
                    {"open.stl", "3 edges bound one triangle only", "expected a closed mesh"});
  t = vpc::test::box_triangles(Vec3(1, 1, 1));
  const auto extra = vpc::test::box_triangles(Vec3(1, 1, 1), Vec3(2, 0, 0));
  t.insert(t.end(), extra.begin(), extra.end());  // two boxes sharing the face x = 1
  vpc::test::write_binary_stl(dir.file("shared.stl"), t);
  expect_mesh_error([&] { vpc::read_mesh_file(dir.file("shared.stl")); },
                    {"shared.stl", "edges are shared by more than two triangles"});
}

TEST(MeshFile, UnknownFormatsAndWrongContent) {
  TempDir dir;
  vpc::test::write_binary_stl(dir.file("box.ply"), vpc::test::box_triangles(Vec3(1, 1, 1)));
  expect_mesh_error([&] { vpc::read_mesh_file(dir.file("box.ply")); },
                    {"box.ply", "unknown mesh format", "'.ply'", ".stl, .obj or .dae"});
  expect_mesh_error([&] { vpc::read_mesh_file(dir.file("noextension")); }, {"unknown mesh format"});
  vpc::test::write_text(dir.file("junk.stl"), "this is not a mesh at all, just words");
  expect_mesh_error([&] { vpc::read_mesh_file(dir.file("junk.stl")); },
                    {"junk.stl", "not a valid STL", "assimp:"});
  vpc::test::write_text(dir.file("junk.dae"), "<notcollada/>");
  expect_mesh_error([&] { vpc::read_mesh_file(dir.file("junk.dae")); }, {"junk.dae", "COLLADA"});
}

TEST(MeshFile, NonFiniteCoordinatesAndBadScales) {
  TempDir dir;
  vpc::test::Triangles t = vpc::test::tetrahedron_triangles(1.0);
  t[3][2].x() = std::numeric_limits<double>::infinity();
  vpc::test::write_binary_stl(dir.file("inf.stl"), t);
  expect_mesh_error([&] { vpc::read_mesh_file(dir.file("inf.stl")); },
                    {"inf.stl", "expected finite coordinates"});
  vpc::test::write_binary_stl(dir.file("tet.stl"), vpc::test::tetrahedron_triangles(1.0));
  for (const Vec3& s : {Vec3(1, 0, 1), Vec3(-1, 1, 1), Vec3(1, 1, std::nan(""))}) {
    expect_mesh_error([&] { vpc::read_mesh_file(dir.file("tet.stl"), s); },
                      {"tet.stl", "scale = ", "expected finite factors > 0"});
  }
  // Finite in the file, beyond a double once scaled.
  vpc::test::write_binary_stl(dir.file("large.stl"), vpc::test::tetrahedron_triangles(3e38));
  expect_mesh_error([&] { vpc::read_mesh_file(dir.file("large.stl"), Vec3(1e300, 1, 1)); },
                    {"large.stl", "once transformed and scaled"});
}

TEST(ResolveResource, EveryFormOfName) {
  const vpc::PackageMap packages{{"ur_description", "/opt/ur"}, {"gripper", "rel/grip"}};
  EXPECT_EQ(vpc::resolve_resource("meshes/a.stl", "/robots/arm", packages),
            "/robots/arm/meshes/a.stl");
  EXPECT_EQ(vpc::resolve_resource("/abs/a.stl", "/robots/arm", packages), "/abs/a.stl");
  EXPECT_EQ(vpc::resolve_resource("/abs/a.stl", "", packages), "/abs/a.stl");
  EXPECT_EQ(vpc::resolve_resource("file:///abs/b.dae", "", packages), "/abs/b.dae");
  EXPECT_EQ(vpc::resolve_resource("package://ur_description/meshes/ur5/base.stl", "", packages),
            "/opt/ur/meshes/ur5/base.stl");
  EXPECT_EQ(vpc::resolve_resource("package://gripper/palm.obj", "", packages), "rel/grip/palm.obj");
  EXPECT_EQ(vpc::resolve_resource("package://gripper//palm.obj", "", packages),
            "rel/grip//palm.obj");  // inside the package's folder, not /palm.obj
}

TEST(ResolveResource, ErrorsNameTheFileAndTheFix) {
  const vpc::PackageMap packages{{"ur_description", "/opt/ur"}, {"gripper", "/opt/g"}};
  expect_mesh_error([&] { vpc::resolve_resource("", "/base", packages); },
                    {"empty mesh file name"});
  expect_mesh_error([&] { vpc::resolve_resource("package://pr2_description/a.stl", "", packages); },
                    {"'package://pr2_description/a.stl'", "package 'pr2_description'",
                     "'gripper', 'ur_description'", "UrdfOptions::packages"});
  expect_mesh_error([&] { vpc::resolve_resource("package://x/a.stl", "", {}); },
                    {"the map is empty"});
  expect_mesh_error([&] { vpc::resolve_resource("package://gripper", "", packages); },
                    {"no package name or no path"});
  expect_mesh_error([&] { vpc::resolve_resource("package:///a.stl", "", packages); },
                    {"no package name or no path"});
  expect_mesh_error([&] { vpc::resolve_resource("http://example.com/a.stl", "/b", packages); },
                    {"'http://example.com/a.stl'", "URI scheme 'http://' is not supported"});
  expect_mesh_error([&] { vpc::resolve_resource("file://relative/a.stl", "/b", packages); },
                    {"file:///path"});
  expect_mesh_error([&] { vpc::resolve_resource("meshes/a.stl", "", packages); },
                    {"'meshes/a.stl' is relative", "UrdfOptions::base_dir"});
}

}  // namespace
