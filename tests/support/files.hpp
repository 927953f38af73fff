#pragma once
// Whole files in and out, for tests that compare bytes or plant files for the code under test to find.

#include <filesystem>
#include <fstream>
#include <iterator>
#include <stdexcept>
#include <string>
#include <string_view>

namespace cgpip::test {

// The file's bytes as they are on disk; "" when it cannot be opened, so a missing output fails the
// comparison that follows rather than the read.
inline std::string read_file(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

// Writes `bytes` as they are (no newline translation), making the parent folders; throws when the file
// cannot be written, so that a test never goes on without the input it meant to plant.
inline void write_file(const std::filesystem::path& file, std::string_view bytes) {
  if (file.has_parent_path()) std::filesystem::create_directories(file.parent_path());
  std::ofstream out(file, std::ios::binary | std::ios::trunc);
  out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  if (!out) throw std::runtime_error("cannot write " + file.string());
}

}  // namespace cgpip::test
