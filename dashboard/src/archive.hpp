#pragma once
// A folder's files as one .tar.gz (libarchive), for the dashboard's "export as an archive" download.

#include <filesystem>
#include <string>

namespace cgpip::dashboard {

// Writes `out` with the regular files directly in `dir`, under `prefix/NAME`; throws std::runtime_error
// naming what failed.
void write_tar_gz(const std::filesystem::path& dir, const std::string& prefix, const std::filesystem::path& out);

}  // namespace cgpip::dashboard
