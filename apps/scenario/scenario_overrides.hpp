/// @file
/// @brief The `--set key.path=value` overrides of vpc_run, applied to the YAML tree of a scenario
/// before it is resolved (internal to the scenario reader).
#pragma once

#include <string>
#include <vector>

#include <yaml-cpp/yaml.h>

namespace vpc::app::detail {

/// Splits `a.b[2].c` or `a.b.2.c` into {"a", "b", "2", "c"}; empty on a malformed path.
std::vector<std::string> split_key_path(const std::string& path);

/// @brief Applies one `key.path=value` override to the YAML tree `root` (a handle: the tree is
/// edited in place), creating the mappings on the way.
/// @param[in] file  the scenario's name in messages.
/// @return the key path set, as messages write it (`arms[0].q_init`).
/// @throws ScenarioError for a malformed override, a value that is not YAML, or a path that does
///         not fit the tree.
std::string apply_override(const std::string& file, YAML::Node& root, const std::string& text);

}  // namespace vpc::app::detail
