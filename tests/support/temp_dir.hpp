#pragma once
// A fresh folder under the system temp directory, removed with everything in it at the end of the scope.

#include <filesystem>
#include <string>
#include <system_error>

#include <unistd.h>

namespace cgpip::test {

class TempDir {
 public:
  explicit TempDir(const std::string& purpose = "test") {
    static int counter = 0;
    path_ = std::filesystem::temp_directory_path() /
            ("cgpip_" + purpose + "_" + std::to_string(::getpid()) + "_" + std::to_string(counter++));
    std::filesystem::remove_all(path_);
    std::filesystem::create_directories(path_);
  }
  ~TempDir() {
    std::error_code ec;
    std::filesystem::remove_all(path_, ec);
  }
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;
  const std::filesystem::path& path() const { return path_; }

 private:
  std::filesystem::path path_;
};

}  // namespace cgpip::test
