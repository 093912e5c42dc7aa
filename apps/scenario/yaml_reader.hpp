/// @file
/// @brief What the readers of the scenario sections share (internal to the scenario reader): the
/// keys of every section, key paths, and detail::Reader, which reads typed values from YAML nodes
/// and throws a ScenarioError naming the key path and the line for every problem.
#pragma once

#include <set>
#include <string>
#include <utility>
#include <vector>

#include <yaml-cpp/yaml.h>

#include <vpc/core/types.hpp>

namespace vpc::app::detail {

/// The keys of every mapping of the format, by section (`arms[]` is any entry of `arms`).
const std::vector<std::pair<std::string, std::vector<std::string>>>& section_keys();

/// The keys of one section of section_keys().
const std::vector<std::string>& keys_of(const std::string& section);

/// The sections other than `allowed` where `key` is valid, as `controller` or `arms[]`
/// (at most two, comma separated); empty when there is none.
std::string sections_with(const std::string& key, const std::vector<std::string>& allowed);

/// Strips the "[vpc] where: " prefix of a library message.
std::string strip_vpc_prefix(const std::string& m);

/// `path.key`, or `key` at the top level.
std::string child_path(const std::string& path, const std::string& key);
/// `path[i]`.
std::string index_path(const std::string& path, std::size_t i);

/// What a node is, for a message ("a scalar", "a list", ...).
const char* node_kind(const YAML::Node& n);

/// `text` quoted, shortened to about 60 characters for a message.
std::string quote_text(const std::string& text);

/// A scalar quoted for a message, or what the node is.
std::string scalar_text(const YAML::Node& n);

/// map[key], or an undefined node when `map` is not a mapping or has no such key. Never throws,
/// unlike the type tests of a missing key's node (yaml-cpp throws InvalidNode for those).
YAML::Node lookup(const YAML::Node& map, const std::string& key);

/// Range predicates of the readers.
bool is_positive(double v);
bool is_non_negative(double v);

/// A range predicate of a number.
using Range = bool (*)(double);

/// What the readers share: the file name, for the messages, and the overridden key paths.
class Reader {
 public:
  /// @param[in] file      the scenario's name in messages (its path, for a file).
  /// @param[in] base_dir  the folder a relative model_file is resolved against.
  Reader(std::string file, std::string base_dir)
      : file_(std::move(file)), base_dir_(std::move(base_dir)) {}

  const std::string& file() const { return file_; }
  const std::string& base_dir() const { return base_dir_; }
  /// Messages about `path` and what is below it say "(set by --set)" instead of a line.
  void mark_overridden(const std::string& path) { overridden_.insert(path); }

  /// Throws ScenarioError for `path`, with the node's line when it has one.
  [[noreturn]] void fail(const std::string& path,
                         const YAML::Node& where,
                         const std::string& problem) const;

  /// Requires a mapping and rejects every key not in `allowed` (with a suggestion) and duplicates.
  void check_map(const YAML::Node& n,
                 const std::string& path,
                 const std::vector<std::string>& allowed) const;

  /// The value of a required key.
  YAML::Node required(const YAML::Node& map, const std::string& path, const std::string& key) const;

  /// A finite number or expression (`3*pi/8`).
  double number(const YAML::Node& n, const std::string& path) const;
  /// A number that must satisfy `ok`; `range` describes the valid range ("> 0").
  double number_in(const YAML::Node& n,
                   const std::string& path,
                   Range ok,
                   const std::string& range) const;
  /// map[key] (a number satisfying `ok`) if present, else `fallback`.
  double number_or(const YAML::Node& map,
                   const std::string& path,
                   const std::string& key,
                   double fallback,
                   Range ok,
                   const std::string& range) const;
  /// map[key] (a boolean) if present, else `fallback`.
  bool boolean_or(const YAML::Node& map,
                  const std::string& path,
                  const std::string& key,
                  bool fallback) const;
  /// An integer in lo .. hi; `why_max`, if given, explains the upper bound in the message.
  long long integer(const YAML::Node& n,
                    const std::string& path,
                    long long lo,
                    long long hi,
                    const std::string& why_max = "") const;
  bool boolean(const YAML::Node& n, const std::string& path) const;
  std::string string(const YAML::Node& n, const std::string& path) const;
  /// One of `choices`, with a suggestion when it is not.
  std::string choice(const YAML::Node& n,
                     const std::string& path,
                     const std::vector<std::string>& choices) const;
  /// A list of numbers; `size` < 0 accepts any non-empty size.
  VecX vector(const YAML::Node& n, const std::string& path, Index size = -1) const;
  Vec3 vec3(const YAML::Node& n, const std::string& path) const { return vector(n, path, 3); }

 private:
  std::string file_, base_dir_;
  std::set<std::string> overridden_;
};

}  // namespace vpc::app::detail
