/// @file
/// @brief The pairs of links a robot's SRDF (MoveIt's semantic description) exempts from
/// collision checking, read and written with tinyxml2 (urdfdom has no SRDF parser).
///
/// Only `<robot><disable_collisions link1=".." link2=".." reason=".."/>` is read; the other SRDF
/// elements (group, group_state, end_effector, virtual_joint, passive_joint, ...) are ignored.
/// write_srdf() writes such a file, so that a computed list of pairs can be written out, edited by
/// hand and read back, as MoveIt's setup assistant does. urdf_link_names() lists the links of the
/// robot's URDF, the names an SRDF of it may use.
#pragma once

#include <algorithm>
#include <cstddef>
#include <string>
#include <vector>

#include <tinyxml2.h>

#include <vpc/core/compiled.hpp>
#include <vpc/core/error.hpp>
#include <vpc/core/shape.hpp>
#include <vpc/parsers/file_read.hpp>

namespace vpc {

namespace detail {

/// Edit distance between two names (insertions, deletions, substitutions), for "did you mean".
VPC_INLINE std::size_t edit_distance(const std::string& a, const std::string& b);

/// "the N known links are 'a', 'b', 'c', ...; the nearest is 'x'" for an unknown `name`.
VPC_INLINE std::string known_links_text(const std::string& name,
                                        const std::vector<std::string>& known);

}  // namespace detail

namespace detail {

/// Parses `xml` into `doc` and returns its `<robot>` root. `where` and `in` name the caller and
/// the source in the message, `kind` the format expected ("SRDF", "URDF").
/// @throws vpc::ModelError if the XML does not parse (with tinyxml2's line and reason) or its
///         root is not `<robot>`.
VPC_INLINE const tinyxml2::XMLElement* parse_robot_xml(tinyxml2::XMLDocument& doc,
                                                       const std::string& xml,
                                                       const char* where,
                                                       const std::string& in,
                                                       const char* kind);

}  // namespace detail

/// @brief The `<disable_collisions>` pairs of an SRDF held in memory, in file order.
/// @param[in] xml          SRDF text.
/// @param[in] known_links  the robot's link names (e.g. every `<link>` of its URDF); each pair's
///                         two names must be among them.
/// @param[in] source_name  name used in error messages.
/// @throws vpc::ModelError naming the source if the XML does not parse (with tinyxml2's line and
///         reason), its root is not `<robot>`, or a `<disable_collisions>` (named by its line)
///         lacks link1 or link2 or names a link not in known_links (the message lists a few known
///         links and the nearest name).
VPC_INLINE std::vector<DisabledPair> read_srdf_disabled_pairs_string(
    const std::string& xml,
    const std::vector<std::string>& known_links,
    const std::string& source_name = "<string>");

/// @brief The `<disable_collisions>` pairs of an SRDF file, in file order.
/// @throws vpc::ModelError if the file is missing, unreadable or over 64 MiB, and as
///         read_srdf_disabled_pairs_string().
inline std::vector<DisabledPair> read_srdf_disabled_pairs(
    const std::string& path, const std::vector<std::string>& known_links) {
  return read_srdf_disabled_pairs_string(detail::read_file_bounded(path, "srdf", "SRDF"),
                                         known_links, path);
}

/// @brief The names of every `<link>` of a URDF held in memory, in file order: the known links
/// read_srdf_disabled_pairs_string() checks an SRDF of that robot against.
/// @param[in] xml          URDF text.
/// @param[in] source_name  name used in error messages.
/// @throws vpc::ModelError naming the source if the XML does not parse (with tinyxml2's line and
///         reason), its root is not `<robot>`, or a `<link>` (named by its line) has no name.
VPC_INLINE std::vector<std::string> urdf_link_names_string(
    const std::string& xml, const std::string& source_name = "<string>");

/// @brief The names of every `<link>` of a URDF file, in file order (urdf_link_names_string()).
/// @throws vpc::ModelError if the file is missing, unreadable or over 64 MiB, and as
///         urdf_link_names_string().
inline std::vector<std::string> urdf_link_names(const std::string& path) {
  return urdf_link_names_string(detail::read_file_bounded(path, "urdf_link_names", "URDF"), path);
}

/// @brief An SRDF holding `pairs` as `<disable_collisions>` elements, each with its reason, under
/// `<robot name="robot_name">`; names are XML-escaped. read_srdf_disabled_pairs_string() reads it
/// back to the same pairs.
/// @throws vpc::InvalidArgument if robot_name or a link name is empty, or a name or reason holds a
///         control character, which XML cannot carry.
VPC_INLINE std::string write_srdf(const std::string& robot_name,
                                  const std::vector<DisabledPair>& pairs);

}  // namespace vpc

#ifndef VPC_COMPILED
#include <vpc/parsers/srdf.hxx>
#endif
