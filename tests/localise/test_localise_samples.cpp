#include <filesystem>
#include <sstream>
#include <string>

#include <catch2/catch.hpp>

#include "cgpip/localise/samples.hpp"
#include "support/temp_dir.hpp"

using cgpip::localise::parse_samples;
using cgpip::localise::Sample;
using cgpip::localise::SampleFileError;

namespace {

const std::string header = "xL,yL,xR,yR,neck0,neck1,neck2,eye0,eye1,eye2,torso0,torso1,torso2,X,Y,Z\n";
const std::string row =
    "479,411,429,401,-10.0,0.0,0.0,-19.9,-19.9,0.0,-0.1,-9.9,10.1,0.42,0.27,-0.12\n";  // table 3.3/3.4

// The error a text raises, for checking where it points.
SampleFileError error_of(const std::string& text) {
  std::istringstream in(text);
  try {
    parse_samples(in, "s.csv");
  } catch (const SampleFileError& e) {
    return e;
  }
  FAIL("no error for:\n" << text);
  return SampleFileError("", 0, 0, "");
}

}  // namespace

TEST_CASE("localise samples: the thesis' example entry reads into pixels, joints and position") {
  std::istringstream in(header + row);
  const auto s = parse_samples(in, "s.csv");
  REQUIRE(s.size() == 1);
  CHECK(s[0].pixels == std::array<double, 4>{479, 411, 429, 401});
  CHECK(s[0].joints == std::array<double, 9>{-10, 0, 0, -19.9, -19.9, 0, -0.1, -9.9, 10.1});
  CHECK(s[0].position == Eigen::Vector3d(0.42, 0.27, -0.12));
}

TEST_CASE("localise samples: write then read gives back the same doubles") {
  std::vector<Sample> samples(3);
  for (int k = 0; k < 3; ++k) {
    for (int i = 0; i < 4; ++i) samples[k].pixels[i] = 100.0 / 3.0 * (i + 1) + k;
    for (int i = 0; i < 9; ++i) samples[k].joints[i] = -12.345678901234567 + 0.1 * i * k;
    samples[k].position = {0.1 / 3 + k, -1e-17, -0.2};
  }
  const cgpip::test::TempDir tmp("localise_samples");
  const auto file = tmp.path() / "roundtrip.csv";
  cgpip::localise::write_samples(file, samples);
  const auto back = cgpip::localise::read_samples(file);
  REQUIRE(back.size() == samples.size());
  for (std::size_t k = 0; k < samples.size(); ++k) {
    CHECK(back[k].pixels == samples[k].pixels);
    CHECK(back[k].joints == samples[k].joints);
    CHECK(back[k].position == samples[k].position);
  }
  Sample bad;
  bad.joints[3] = std::numeric_limits<double>::infinity();
  std::ostringstream out;
  CHECK_THROWS_AS(cgpip::localise::write_samples(out, {bad}), std::invalid_argument);
}

TEST_CASE("localise samples: CRLF, blank lines, spaces and a BOM are accepted") {
  std::string crlf = "\xEF\xBB\xBF" + header + "\n" + row + " 1 , 2,3,4,5,6,7,8,9,1,2,3,4,0.5,+0.1,-0.5\r\n\r\n";
  std::istringstream in(crlf);
  const auto s = parse_samples(in, "s.csv");
  REQUIRE(s.size() == 2);
  CHECK(s[1].pixels[0] == 1);
  CHECK(s[1].position == Eigen::Vector3d(0.5, 0.1, -0.5));
}

TEST_CASE("localise samples: a malformed file names file, line and column") {
  SECTION("too few columns") {
    const auto e = error_of(header + row + "1,2,3,4,5,6,7,8,9,10,11,12,13,0.1,0.2\n");
    CHECK(e.line() == 3);
    CHECK(e.column() == 16);
    CHECK_THAT(e.what(),
               Catch::StartsWith("s.csv:3:16: ") && Catch::Contains("15 columns, expected 16") && Catch::Contains("Z"));
  }
  SECTION("too many columns") {
    const auto e = error_of(header + "1,2,3,4,5,6,7,8,9,10,11,12,13,0.1,0.2,0.3,7\n");
    CHECK(e.line() == 2);
    CHECK(e.column() == 17);
  }
  SECTION("not a number") {
    const auto e = error_of(header + row + row + "1,2,3,4,5,6,x7,8,9,10,11,12,13,0.1,0.2,0.3\n");
    CHECK(e.line() == 4);
    CHECK(e.column() == 7);
    CHECK_THAT(e.what(), Catch::Contains("neck2") && Catch::Contains("'x7' is not a number"));
  }
  SECTION("an empty field") {
    const auto e = error_of(header + "1,2,3,4,5,6,7,8,9,10,11,12,13,,0.2,0.3\n");
    CHECK(e.column() == 14);
  }
  SECTION("a number with trailing junk") {
    const auto e = error_of(header + "1,2,3,4,5,6,7,8,9,10,11,12,13,0.1m,0.2,0.3\n");
    CHECK(e.column() == 14);
  }
  SECTION("NaN and infinity") {
    CHECK(error_of(header + "1,2,3,4,5,6,7,8,9,10,11,12,13,0.1,nan,0.3\n").column() == 15);
    CHECK_THAT(error_of(header + "inf,2,3,4,5,6,7,8,9,10,11,12,13,0.1,0.2,0.3\n").what(),
               Catch::Contains(":2:1:") && Catch::Contains("not finite"));
  }
  SECTION("missing header") {
    const auto e = error_of(row);
    CHECK(e.line() == 1);
    CHECK_THAT(e.what(), Catch::Contains("missing header"));
  }
  SECTION("a header with a wrong or missing name") {
    const auto e = error_of("xL,yL,xR,yR,neck0,neck1,neck2,eye0,eye1,eye2,torso0,torso1,torso2,X,Y,W\n" + row);
    CHECK(e.line() == 1);
    CHECK(e.column() == 16);
    CHECK_THAT(e.what(), Catch::Contains("'W'") && Catch::Contains("'Z'"));
    CHECK(error_of("xL,yL,xR,yR\n").column() == 5);
  }
  SECTION("an empty file") { CHECK_THAT(error_of("").what(), Catch::Contains("no header")); }
}

TEST_CASE("localise samples: a file that cannot be opened says so") {
  CHECK_THROWS_WITH(cgpip::localise::read_samples("/nonexistent/cgpip/samples.csv"),
                    Catch::Contains("/nonexistent/cgpip/samples.csv"));
}
