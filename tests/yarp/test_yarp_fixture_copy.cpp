// The protocol fixtures are kept in tests/data so that they run on a lone clone; this keeps the copy honest
// against the captures in ../shared/fixtures whenever they are beside the repository.
#include <catch2/catch.hpp>

#include <filesystem>

#include "support/files.hpp"

namespace fs = std::filesystem;
using cgpip::test::read_file;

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
    CHECK(read_file(copy / relative) == read_file(entry.path()));
    ++compared;
  }
  CHECK(compared > 10);
}
