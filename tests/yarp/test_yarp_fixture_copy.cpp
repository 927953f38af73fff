// The protocol fixtures are kept in tests/data so that they run on a lone clone; this keeps the copy honest
// against the captures in ../shared/fixtures whenever they are beside the repository.
#include <catch2/catch.hpp>

#include <filesystem>
#include <fstream>
#include <sstream>

namespace fs = std::filesystem;

namespace {

std::string bytes_of(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

}  // namespace

TEST_CASE("the YARP fixtures in tests/data are byte for byte the shared captures", "[yarp][fixture]") {
  const fs::path shared = fs::path(CGPIP_SHARED_DIR) / "fixtures";
  const fs::path copy = fs::path(CGPIP_SOURCE_DIR) / "tests" / "data";
  if (!fs::is_directory(shared)) {
    WARN("skipped: " << shared.string() << " is missing; the copies in tests/data are used as they are");
    return;
  }
  std::size_t compared = 0;
  for (const auto& entry : fs::recursive_directory_iterator(shared)) {
    if (!entry.is_regular_file()) continue;
    const fs::path relative = fs::relative(entry.path(), shared);
    INFO(relative.string());
    REQUIRE(fs::exists(copy / relative));
    CHECK(bytes_of(copy / relative) == bytes_of(entry.path()));
    ++compared;
  }
  CHECK(compared > 10);
}
