// instances_runtime.hpp travels with exported filters, which promise to need nothing but OpenCV: the header may
// include only OpenCV's core and imgproc and the standard library, and never a header of cgpip.

#include <catch2/catch.hpp>

#include <filesystem>
#include <regex>
#include <sstream>
#include <string>

#include "support/files.hpp"

TEST_CASE("the header-only labelling includes only OpenCV core and imgproc and the standard library") {
  const std::string text = cgpip::test::read_file(std::filesystem::path(CGPIP_SOURCE_DIR) /
                                                  "instances/include/cgpip/instances/instances_runtime.hpp");
  const std::regex include_re(R"re(^\s*#\s*include\s*([<"])([^>"]+)[>"])re");
  const std::regex standard(R"re([a-z_]+)re");  // <vector>, <cstdint>: no folder, no extension
  std::istringstream lines(text);
  int includes = 0;
  std::string line;
  for (int n = 1; std::getline(lines, line); ++n) {
    std::smatch m;
    if (!std::regex_search(line, m, include_re)) continue;
    ++includes;
    const std::string bracket = m[1], header = m[2];
    INFO("instances_runtime.hpp:" << n << ": " << line);
    CHECK(bracket == "<");
    CHECK((header == "opencv2/core.hpp" || header == "opencv2/imgproc.hpp" || std::regex_match(header, standard)));
  }
  CHECK(includes >= 3);
}
