/// @file
/// @brief The definitions of <vpc/parsers/file_read.hpp>, which includes this file unless
/// VPC_COMPILED is defined (vpc/core/compiled.hpp).
#pragma once

#include <vpc/parsers/file_read.hpp>

namespace vpc::detail {

VPC_INLINE std::string read_file_bounded(const std::string& path,
                                         const char* where,
                                         const std::string& what,
                                         std::uintmax_t max_bytes) {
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
