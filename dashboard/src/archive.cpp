#include "archive.hpp"

#include <algorithm>
#include <fstream>
#include <iterator>
#include <memory>
#include <stdexcept>
#include <vector>

#include <archive.h>
#include <archive_entry.h>

namespace cgpip::dashboard {

namespace fs = std::filesystem;

void write_tar_gz(const fs::path& dir, const std::string& prefix, const fs::path& out) {
  std::vector<fs::path> files;
  for (const auto& e : fs::directory_iterator(dir))
    if (e.is_regular_file()) files.push_back(e.path());
  std::sort(files.begin(), files.end());
  const std::unique_ptr<archive, decltype(&archive_write_free)> a(archive_write_new(), archive_write_free);
  const auto check = [&](int rc, const std::string& what) {
    if (rc != ARCHIVE_OK) throw std::runtime_error(what + ": " + archive_error_string(a.get()));
  };
  check(archive_write_add_filter_gzip(a.get()), "gzip");
  check(archive_write_set_format_pax_restricted(a.get()), "tar format");
  check(archive_write_open_filename(a.get(), out.string().c_str()), out.string());
  for (const fs::path& file : files) {
    std::ifstream in(file, std::ios::binary);
    const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    const std::unique_ptr<archive_entry, decltype(&archive_entry_free)> entry(archive_entry_new(), archive_entry_free);
    archive_entry_set_pathname(entry.get(), (prefix + "/" + file.filename().string()).c_str());
    archive_entry_set_size(entry.get(), static_cast<la_int64_t>(bytes.size()));
    archive_entry_set_filetype(entry.get(), AE_IFREG);
    archive_entry_set_perm(entry.get(), 0644);
    check(archive_write_header(a.get(), entry.get()), file.string());
    if (archive_write_data(a.get(), bytes.data(), bytes.size()) != static_cast<la_ssize_t>(bytes.size()))
      throw std::runtime_error(file.string() + ": " + archive_error_string(a.get()));
  }
  check(archive_write_close(a.get()), out.string());
}

}  // namespace cgpip::dashboard
