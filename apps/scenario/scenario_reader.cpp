#include "scenario_reader.hpp"

#include <algorithm>
#include <exception>
#include <filesystem>
#include <sstream>

#include <yaml-cpp/depthguard.h>
#include <yaml-cpp/eventhandler.h>
#include <yaml-cpp/yaml.h>

#include "model_file.hpp"
#include "scenario_overrides.hpp"
#include "scenario_resolver.hpp"
#include "yaml_reader.hpp"

namespace vpc::app {

namespace {

/// Records where each YAML document starts, and nothing else.
class DocumentStarts : public YAML::EventHandler {
 public:
  std::vector<YAML::Mark> marks;

  void OnDocumentStart(const YAML::Mark& mark) override { marks.push_back(mark); }
  void OnDocumentEnd() override {}
  void OnNull(const YAML::Mark&, YAML::anchor_t) override {}
  void OnAlias(const YAML::Mark&, YAML::anchor_t) override {}
  void OnScalar(const YAML::Mark&,
                const std::string&,
                YAML::anchor_t,
                const std::string&) override {}
  void OnSequenceStart(const YAML::Mark&,
                       const std::string&,
                       YAML::anchor_t,
                       YAML::EmitterStyle::value) override {}
  void OnSequenceEnd() override {}
  void OnMapStart(const YAML::Mark&,
                  const std::string&,
                  YAML::anchor_t,
                  YAML::EmitterStyle::value) override {}
  void OnMapEnd() override {}
};

/// @brief Parses the one YAML document of `text`.
/// Not YAML::LoadAll(): on a document that starts with a token it cannot use (a lone ',')
/// yaml-cpp 0.7 makes no progress and LoadAll() loops for ever, adding empty documents. So the
/// first two documents are scanned with a parser, a second start at the same place is a syntax
/// error, and only then is the text loaded.
/// @throws ScenarioError for more than one document or a stuck parser; YAML::ParserException.
YAML::Node load_one_document(const std::string& text, const std::string& name) {
  {
    std::istringstream in(text);
    YAML::Parser parser(in);
    DocumentStarts starts;
    while (starts.marks.size() < 2 && parser.HandleNextDocument(starts)) {
    }
    if (starts.marks.size() == 2) {
      const YAML::Mark& m = starts.marks[1];
      if (m.pos == starts.marks[0].pos) {
        const std::size_t at = static_cast<std::size_t>(std::max(m.pos, 0));
        throw ScenarioError::syntax(name, m.line + 1, m.column + 1,
                                    at < text.size()
                                        ? "unexpected " + detail::quote_text(text.substr(at, 1))
                                        : std::string("unexpected token"));
      }
      throw ScenarioError(name, "",
                          "the file holds several YAML documents (a second one starts at line " +
                              std::to_string(m.line + 1) + "); a scenario is one");
    }
  }
  return YAML::Load(text);
}

}  // namespace

Scenario load_scenario_string(const std::string& text,
                              const std::string& name,
                              const std::string& base_dir,
                              const std::vector<std::string>& overrides) {
  detail::Reader r(name, base_dir);
  try {
    if (text.size() > kMaxScenarioBytes) {
      throw ScenarioError(name, "",
                          "the file is " + std::to_string(text.size()) +
                              " bytes; a scenario file is at most " +
                              std::to_string(kMaxScenarioBytes) + " bytes (1 MiB)");
    }
    YAML::Node root;
    try {
      root = load_one_document(text, name);
    } catch (const YAML::DeepRecursion& e) {
      throw ScenarioError::syntax(
          name, e.mark.line + 1, e.mark.column + 1,
          "the document is nested more than " + std::to_string(e.depth() - 1) + " levels deep");
    } catch (const YAML::ParserException& e) {
      throw ScenarioError::syntax(name, e.mark.line + 1, e.mark.column + 1, e.msg);
    }
    Scenario sc;
    sc.source_file = name;
    for (const std::string& o : overrides) {
      r.mark_overridden(detail::apply_override(name, root, o));
      sc.overrides.push_back(o);
    }
    const YAML::Node& top = root;  // const from here on: reading never inserts keys.
    return detail::resolve(r, top, std::move(sc));
  } catch (const ScenarioError&) {
    throw;
  } catch (const vpc::Error& e) {
    throw ScenarioError::internal(name, detail::strip_vpc_prefix(e.what()));
  } catch (const std::exception& e) {
    throw ScenarioError::internal(name, e.what());
  } catch (...) {
    throw ScenarioError::internal(name, "unknown exception");
  }
}

Scenario load_scenario(const std::string& path, const std::vector<std::string>& overrides) {
  detail::FileText file;
  try {
    file = detail::read_bounded_file(path, kMaxScenarioBytes, false);
  } catch (const std::exception& e) {
    throw ScenarioError::internal(path, e.what());
  }
  if (!file.error.empty()) throw ScenarioError(path, "", "the scenario file " + file.error);
  return load_scenario_string(file.text, path, std::filesystem::path(path).parent_path().string(),
                              overrides);
}

}  // namespace vpc::app
