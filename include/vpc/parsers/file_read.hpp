/// @file
/// @brief Reading a whole model file (URDF, SRDF, mesh) into memory, bounded in size (internal).
///
/// Only regular files are read: a FIFO, a device (/dev/zero) or a folder given as a model file is
/// refused instead of blocking or reading without end.
#pragma once

#include <cstdint>
#include <filesystem>
#include <fstream>
#include <string>
#include <system_error>

#include <vpc/core/compiled.hpp>
#include <vpc/core/error.hpp>

namespace vpc::detail {

/// Largest model or mesh file vpc reads: 64 MiB.
inline constexpr std::uintmax_t kMaxModelFileBytes = std::uintmax_t{64} << 20;

/// @brief The bytes of the regular file `path`, at most `max_bytes` of them.
/// @param[in] where  function named in error messages.
/// @param[in] what   kind of file for messages, e.g. "URDF", "mesh file".
/// @throws vpc::ModelError naming the file if it is missing, not a regular file, unreadable or
///         larger than max_bytes.
VPC_INLINE std::string read_file_bounded(const std::string& path,
                                         const char* where,
                                         const std::string& what,
                                         std::uintmax_t max_bytes = kMaxModelFileBytes);

/// "URDF 'source'": how the URDF readers name the file (or string) in their messages.
inline std::string where_in(const std::string& source) { return "URDF '" + source + "'"; }

}  // namespace vpc::detail

#ifndef VPC_COMPILED
#include <vpc/parsers/file_read.hxx>
#endif
