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

#include <vpc/core/error.hpp>

namespace vpc::detail {

/// Largest model or mesh file vpc reads: 64 MiB.
inline constexpr std::uintmax_t kMaxModelFileBytes = std::uintmax_t{64} << 20;

/// @brief The bytes of the regular file `path`, at most `max_bytes` of them.
/// @param[in] where  function named in error messages.
/// @param[in] what   kind of file for messages, e.g. "URDF", "mesh file".
/// @throws vpc::ModelError naming the file if it is missing, not a regular file, unreadable or
///         larger than max_bytes.
inline std::string read_file_bounded(const std::string& path,
                                     const char* where,
                                     const std::string& what,
                                     std::uintmax_t max_bytes = kMaxModelFileBytes) {
  const std::string in = what + " '" + path + "'";
  std::error_code ec;
  const std::filesystem::file_status st = std::filesystem::status(path, ec);
  if (ec || !std::filesystem::exists(st)) {
    raise<ModelError>(
        where, in + ": cannot open the file (no such file); expected an existing, readable file");
  }
  if (!std::filesystem::is_regular_file(st)) {
    raise<ModelError>(where, in + ": not a regular file (a folder, device or pipe); expected a "
                                  "file");
  }
  const std::uintmax_t size = std::filesystem::file_size(path, ec);
  if (ec) raise<ModelError>(where, in + ": cannot read its size (" + ec.message() + ")");
  if (size > max_bytes) {
    raise<ModelError>(where, in + ": size " + std::to_string(size) + " bytes; expected at most " +
                                 std::to_string(max_bytes) + " bytes (" +
                                 std::to_string(max_bytes >> 20) + " MiB, vpc's bound)");
  }
  std::ifstream file(path, std::ios::binary);
  if (!file)
    raise<ModelError>(where,
                      in + ": cannot open the file (permission denied?); expected a readable file");
  std::string bytes(static_cast<std::size_t>(size), '\0');
  file.read(bytes.data(), static_cast<std::streamsize>(size));
  // A file that shrank since its size was read gives fewer bytes: keep what was read. One that
  // grew is cut at `size`, within the bound.
  bytes.resize(static_cast<std::size_t>(file.gcount()));
  if (file.bad()) raise<ModelError>(where, in + ": read error");
  return bytes;
}

}  // namespace vpc::detail
