// The architecture as a property of the source tree: which part may include which, where public headers live,
// what they document, and what comments may cite. A change that breaks the layout fails here, by file and line.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <regex>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "support/files.hpp"

#include <unistd.h>

namespace fs = std::filesystem;

namespace {

const fs::path kRoot = CGPIP_SOURCE_DIR;

// Each library part and the parts it may include directly. Dependencies point one way: this table is in
// dependency order, and a part names only parts above it.
const std::vector<std::pair<std::string, std::vector<std::string>>> kParts = {
    {"json_input", {}},
    {"functions", {}},
    {"genome", {"functions", "json_input"}},
    {"image_input", {}},
    {"instances", {"image_input"}},  // labels16/ files are images that people share
    {"datasets", {"instances"}},     // a dataset's labels16/ are instance label files
    {"process", {}},
    {"island", {"functions", "genome", "datasets", "instances"}},  // the AP50 fitness
    {"baselines", {"island"}},
    {"server", {"island"}},
    {"transport", {"server"}},
    {"codegen", {"island", "instances"}},
    {"training", {"server", "codegen"}},
    {"dashboard", {"training", "transport"}},
    {"yarp", {}},
    {"localise", {"json_input"}},
    {"deploy", {"codegen"}},
    {"robot_bridge", {"yarp", "localise", "deploy"}},
    {"fake_robot", {"yarp", "localise", "datasets"}},
};

std::vector<fs::path> sources_under(const fs::path& dir) {
  std::vector<fs::path> files;
  if (!fs::is_directory(dir)) return files;
  for (const auto& e : fs::recursive_directory_iterator(dir)) {
    const std::string ext = e.path().extension().string();
    if (e.is_regular_file() && (ext == ".cpp" || ext == ".hpp" || ext == ".h")) files.push_back(e.path());
  }
  std::sort(files.begin(), files.end());
  return files;
}

// Everything a part may reach: its own direct dependencies and theirs.
std::set<std::string> reachable(const std::string& part) {
  std::map<std::string, std::vector<std::string>> direct(kParts.begin(), kParts.end());
  std::set<std::string> seen;
  std::vector<std::string> todo = direct[part];
  while (!todo.empty()) {
    const std::string p = todo.back();
    todo.pop_back();
    if (!seen.insert(p).second) continue;
    for (const auto& q : direct[p]) todo.push_back(q);
  }
  return seen;
}

std::string shown(const fs::path& file) { return fs::relative(file, kRoot).generic_string(); }

}  // namespace

TEST_CASE("architecture: the dependency table itself points one way") {
  std::set<std::string> above;
  for (const auto& [part, deps] : kParts) {
    for (const auto& d : deps) {
      INFO(part << " depends on " << d);
      CHECK(above.count(d) == 1);
    }
    above.insert(part);
  }
}

TEST_CASE("architecture: every part includes only the parts below it") {
  const std::regex include_re(R"re(#include\s+"cgpip/([a-z_]+)/)re");
  std::set<std::string> known;
  for (const auto& [part, deps] : kParts) known.insert(part);
  std::size_t checked = 0;
  for (const auto& [part, deps] : kParts) {
    const std::set<std::string> allowed = reachable(part);
    const std::vector<fs::path> files = sources_under(kRoot / part);
    INFO(part);
    CHECK_FALSE(files.empty());
    for (const fs::path& file : files) {
      std::istringstream lines(cgpip::test::read_file(file));
      std::string line;
      for (int n = 1; std::getline(lines, line); ++n) {
        std::smatch m;
        if (!std::regex_search(line, m, include_re)) continue;
        const std::string target = m[1];
        if (target == part) continue;
        INFO(shown(file) << ":" << n << ": " << line);
        CHECK(known.count(target) == 1);
        CHECK(allowed.count(target) == 1);
        ++checked;
      }
    }
  }
  CHECK(checked > 50);
}

TEST_CASE("architecture: each part is one folder with its CMakeLists.txt and public headers under its own name") {
  for (const auto& [part, deps] : kParts) {
    INFO(part);
    CHECK(fs::is_regular_file(kRoot / part / "CMakeLists.txt"));
    CHECK(fs::is_directory(kRoot / part / "include" / "cgpip" / part));
    const fs::path include = kRoot / part / "include";
    for (const auto& e : fs::recursive_directory_iterator(include)) {
      if (!e.is_regular_file()) continue;
      INFO(shown(e.path()));
      CHECK(e.path().generic_string().find("/include/cgpip/" + part + "/") != std::string::npos);
    }
  }
}

TEST_CASE("architecture: every public header says what it is for") {
  std::size_t headers = 0;
  for (const auto& [part, deps] : kParts) {
    for (const fs::path& file : sources_under(kRoot / part / "include")) {
      std::istringstream lines(cgpip::test::read_file(file));
      std::string first, second;
      std::getline(lines, first);
      std::getline(lines, second);
      INFO(shown(file));
      // A C header (the plugin ABI) opens with its comment and keeps a classic include guard for C compilers.
      if (file.extension() == ".h") {
        CHECK(first.rfind("/*", 0) == 0);
        CHECK(cgpip::test::read_file(file).find("#ifndef") != std::string::npos);
        ++headers;
        continue;
      }
      CHECK(first == "#pragma once");
      // The header's own comment comes right after the guard: what the part or type is for.
      CHECK((second.rfind("//", 0) == 0 || second.rfind("/*", 0) == 0));
      ++headers;
    }
  }
  CHECK(headers > 60);
}

TEST_CASE("architecture: comments cite only documents the repository holds") {
  // "issue 5" or "spec 1d" name documents that live elsewhere; comments cite docs/spec/ files by name instead.
  const std::regex bad(R"re((\b[Ii]ssue\s+#?[0-9]+)|(\bspec\s+(section\s+)?[0-9]+[a-z]?\b)|(\(spec\b))re");
  std::vector<std::string> dirs;
  for (const auto& [part, deps] : kParts) dirs.push_back(part);
  for (const char* other : {"cli", "bench", "fuzz", "tests"}) dirs.push_back(other);
  std::size_t files = 0;
  for (const auto& dir : dirs) {
    for (const fs::path& file : sources_under(kRoot / dir)) {
      if (file.filename() == "test_architecture.cpp") continue;  // this file spells the patterns it forbids
      std::istringstream lines(cgpip::test::read_file(file));
      std::string line;
      for (int n = 1; std::getline(lines, line); ++n) {
        INFO(shown(file) << ":" << n << ": " << line);
        CHECK_FALSE(std::regex_search(line, bad));
      }
      ++files;
    }
  }
  CHECK(files > 100);
  for (const char* doc : {"docs/spec/CGP-IP.md", "docs/spec/ROBOT-INTERFACES.md", "docs/references.md"}) {
    INFO(doc);
    CHECK(fs::is_regular_file(kRoot / doc));
  }
}

TEST_CASE("architecture: code outside yarp/ names cgpip's YARP as cgpip::yarp, never a bare yarp::") {
  // A bare yarp:: would mean YARP's own namespace to a reader, and collide with it for a user who links both.
  const std::regex bare(R"re((^|[^\w:])yarp::)re");
  const std::regex quoted(R"re("([^"\\]|\\.)*")re");  // what a string says is not a name the code uses
  for (const fs::path& dir : {kRoot / "robot_bridge", kRoot / "fake_robot", kRoot / "cli", kRoot / "tests"}) {
    for (const fs::path& file : sources_under(dir)) {
      if (file.filename() == "test_architecture.cpp") continue;  // this file spells the pattern it forbids
      // The stand-in for YARP's own headers, and the test that drives the RFModule export through them, name
      // YARP's namespace on purpose: that is the real yarp::, which the export is written against.
      if (file.filename() == "test_rfmodule.cpp" ||
          fs::relative(file, kRoot).string().rfind("tests/codegen/rfmodule/", 0) == 0)
        continue;
      std::istringstream lines(cgpip::test::read_file(file));
      std::string line;
      for (int n = 1; std::getline(lines, line); ++n) {
        const std::string code = std::regex_replace(line.substr(0, line.find("//")), quoted, "\"\"");
        INFO(shown(file) << ":" << n << ": " << line);
        CHECK_FALSE(std::regex_search(code, bare));
      }
    }
  }
}

TEST_CASE("architecture: the code follows .clang-format") {
  if (std::system("command -v clang-format > /dev/null 2>&1") != 0) {
    WARN("skipped: clang-format is not installed (scripts/install-deps.sh installs it)");
    return;
  }
  std::vector<std::string> dirs;
  for (const auto& [part, deps] : kParts) dirs.push_back(part);
  for (const char* other : {"cli", "bench", "fuzz", "tests"}) dirs.push_back(other);
  const fs::path list = fs::temp_directory_path() / ("cgpip_format_list_" + std::to_string(::getpid()));
  std::size_t files = 0;
  {
    std::ofstream out(list);
    for (const auto& dir : dirs) {
      for (const fs::path& file : sources_under(kRoot / dir)) {
        if (file.generic_string().find("/tests/data/") != std::string::npos) continue;
        out << file.string() << '\n';
        ++files;
      }
    }
  }
  // --dry-run -Werror names every file and line that differs; the exit status says whether any did.
  const std::string command = "cd '" + kRoot.string() + "' && xargs -d '\\n' clang-format --dry-run -Werror < '" +
                              list.string() + "' > '" + list.string() + ".out' 2>&1";
  const int status = std::system(command.c_str());
  const std::string report = cgpip::test::read_file(list.string() + ".out");
  fs::remove(list);
  fs::remove(list.string() + ".out");
  INFO("bash scripts/format.sh fixes it:\n" << report.substr(0, 4000));
  CHECK(files > 200);
  CHECK(status == 0);
}
