// libFuzzer target of the mesh reader (parsers/mesh_file.hpp, assimp): the input bytes are written
// to a temporary file and read with read_mesh_file(). The file's extension follows the content, as
// the seeds have it: .dae for XML, .stl for "solid ..." or binary bytes (also read with a scale),
// .obj for other text. (One format per input: assimp's OBJ reader takes milliseconds even on a
// tiny file, and reading every input as all three formats would slow the search threefold.)
//
// The expected outcomes are a mesh that keeps TriangleMesh's invariants (triangles, indices in
// range, finite vertices, closed) or one vpc::ModelError whose message starts with "[vpc] " and
// names the file. A finding is anything else: a sanitizer report, another exception, a hang (the
// fuzzer's -timeout), or an accepted mesh that breaks them.
#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <string>
#include <utility>
#include <vector>

#include <vpc/parsers/mesh_file.hpp>

namespace {

std::string folder;  // the fuzzer's own temporary folder

[[noreturn]] void finding(const std::string& what) {
  std::fprintf(stderr, "fuzz_mesh: %s\n", what.c_str());
  std::abort();
}

void check(const vpc::TriangleMesh& m) {
  if (m.triangles.empty()) finding("accepted mesh without triangles");
  const int n = static_cast<int>(m.vertices.size());
  std::map<std::pair<int, int>, int> edges;
  std::vector<char> used(m.vertices.size(), 0);
  for (const auto& t : m.triangles) {
    for (int k = 0; k < 3; ++k) {
      const int a = t[static_cast<std::size_t>(k)], b = t[static_cast<std::size_t>((k + 1) % 3)];
      if (a < 0 || a >= n || a == b) finding("accepted mesh with a bad triangle");
      used[static_cast<std::size_t>(a)] = 1;
      ++edges[{std::min(a, b), std::max(a, b)}];
    }
  }
  for (const auto& e : edges) {
    if (e.second != 2) finding("accepted open mesh");
  }
  for (std::size_t v = 0; v < m.vertices.size(); ++v) {
    if (!m.vertices[v].allFinite()) finding("accepted non-finite vertex");
    if (!used[v]) finding("accepted unused vertex");
  }
}

void read(const std::string& path, const vpc::Vec3& scale) {
  try {
    check(vpc::read_mesh_file(path, scale));
  } catch (const vpc::ModelError& e) {
    const std::string what = e.what();
    if (what.rfind("[vpc] ", 0) != 0) finding("message without the [vpc] prefix: " + what);
    if (what.find(path) == std::string::npos) finding("message does not name the file: " + what);
  }
}

}  // namespace

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  std::string pattern = (std::filesystem::temp_directory_path() / "vpc_fuzz_mesh_XXXXXX").string();
  if (mkdtemp(pattern.data()) == nullptr) finding("mkdtemp failed");
  folder = pattern;
  std::atexit([] {
    std::error_code ec;
    std::filesystem::remove_all(folder, ec);
  });
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  const std::string head = text.substr(0, 256);
  bool printable = true;
  for (const char c : head) {
    const auto u = static_cast<unsigned char>(c);
    printable = printable && (u >= 0x20 || c == '\n' || c == '\r' || c == '\t') && u < 0x7f;
  }
  const char* ext = head.find('<') != std::string::npos         ? ".dae"
                    : head.rfind("solid", 0) == 0 || !printable ? ".stl"
                                                                : ".obj";
  const std::string path = folder + "/input" + ext;
  {
    std::ofstream f(path, std::ios::binary | std::ios::trunc);
    f.write(text.data(), static_cast<std::streamsize>(size));
  }
  read(path, vpc::Vec3::Ones());
  if (ext[1] == 's') read(path, vpc::Vec3(1e-3, 2.0, 1e30));
  return 0;
}
