/// @file
/// @brief Checks a COLLADA file before assimp reads it (internal): assimp 5.2's COLLADA reader
/// trusts the file's numbers, and a 1 kB file can make it allocate without bound.
///
/// Found by fuzzing (tests/fuzz/fuzz_mesh.cpp): a stray character in a `<p>` index list makes its
/// number loop push zeros until memory runs out (12 GB, 90 s, then std::bad_alloc); a `count`
/// attribute sizes arrays before anything is read; an `<instance_node>` that instantiates its own
/// ancestor recurses without end. The checks below refuse each of these, with rules that every
/// well-formed file meets: the numeric lists hold numbers only, no count and no index exceeds the
/// file's size in bytes (each item needs at least one byte), and node instances form a tree of
/// bounded size.
#pragma once

#include <algorithm>
#include <cstddef>
#include <cstring>
#include <initializer_list>
#include <string>
#include <unordered_map>
#include <utility>
#include <vector>

#include <tinyxml2.h>

#include <vpc/core/compiled.hpp>
#include <vpc/core/error.hpp>

namespace vpc::detail {

/// Most nodes a COLLADA scene may expand to, counting each `<instance_node>` copy.
inline constexpr std::size_t kMaxColladaNodes = 10000;

/// @brief Refuses a COLLADA text that assimp's reader cannot be trusted with.
/// @param[in] bytes  the file's content.
/// @param[in] in     "mesh file '<path>'", for messages.
/// @throws vpc::ModelError naming the file, the element and its line: XML that does not parse or
///         whose root is not `<COLLADA>`; a count, stride, offset or set attribute that is not a
///         whole number up to the file's size; a character other than a number's in a numeric list
///         (float_array, matrix, ..., and p, vcount, v, h, int_array, whose integers must not
///         exceed the file's size either); node instances that form a cycle or expand to more than
///         kMaxColladaNodes nodes.
VPC_INLINE void check_collada(const std::string& bytes, const std::string& in);

}  // namespace vpc::detail

#ifndef VPC_COMPILED
#include <vpc/parsers/collada_check.hxx>
#endif
