// The files that run cgpip elsewhere: the Kubernetes manifests of deploy/k8s/, the Slurm batch script of
// scripts/slurm/ and the Containerfile. None of them is compiled, so nothing else notices when a flag they
// use is renamed: these tests parse them and ask the built binary's --help about every command and flag.

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <initializer_list>
#include <map>
#include <regex>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include <yaml-cpp/yaml.h>
#include <catch2/catch.hpp>

#include "support/files.hpp"
#include "support/run_cgpip.hpp"

namespace fs = std::filesystem;

namespace {

const fs::path kRoot = CGPIP_SOURCE_DIR;

std::vector<YAML::Node> manifests() {
  std::vector<YAML::Node> docs;
  for (const auto& e : fs::directory_iterator(kRoot / "deploy/k8s")) {
    if (e.path().extension() != ".yaml" || e.path().filename() == "kustomization.yaml") continue;
    for (YAML::Node doc : YAML::LoadAllFromFile(e.path().string()))
      if (doc && !doc.IsNull()) docs.push_back(doc);
  }
  return docs;
}

YAML::Node find(const std::vector<YAML::Node>& docs, const std::string& kind, const std::string& name) {
  for (const auto& d : docs)
    if (d["kind"].as<std::string>("") == kind && d["metadata"]["name"].as<std::string>("") == name) return d;
  return YAML::Node();
}

// node[k0][k1]..., or a null node where a key is missing (yaml-cpp throws on indexing a missing key's node).
YAML::Node path(YAML::Node node, std::initializer_list<const char*> keys) {
  for (const char* k : keys) {
    if (!node || !node.IsMap() || !node[k]) return YAML::Node();
    const YAML::Node child = node[k];
    node.reset(child);  // rebinds; `node = child` would overwrite the parent's value in the tree
  }
  return node;
}

std::vector<std::string> strings(const YAML::Node& list) {
  std::vector<std::string> out;
  if (list && list.IsSequence())
    for (const auto& v : list) out.push_back(v.as<std::string>());
  return out;
}

// `cgpip SUB --help`, once per subcommand.
const std::string& help_of(const std::string& sub) {
  static std::map<std::string, std::string> cache;
  auto it = cache.find(sub);
  if (it == cache.end()) {
    const auto r = cgpip::test::run_cgpip(sub + " --help");
    INFO(r.output);
    REQUIRE(r.status == 0);
    it = cache.emplace(sub, r.output).first;
  }
  return it->second;
}

bool has_flag(const std::string& sub, const std::string& flag) {
  // CLI11 lists an option as "  --flag TYPE ..." or "  --flag" alone, with its other names after commas
  // ("  -h,--help", "  --threads,--islands INT").
  const std::regex listed("(^|\\n)\\s+(-\\w,\\s*)?(--[\\w-]+,)*" + flag + "(\\s|,|$)");
  return std::regex_search(help_of(sub), listed);
}

// A cgpip command line: its subcommand and every --flag in it, each of which --help must list.
void check_command(const std::vector<std::string>& argv, const std::string& where) {
  INFO(where);
  REQUIRE_FALSE(argv.empty());
  const std::string sub = argv[0];
  CHECK(help_of("").find("\n  " + sub) != std::string::npos);
  for (const auto& arg : argv) {
    if (arg.rfind("--", 0) != 0) continue;
    const std::string flag = arg.substr(0, arg.find('='));
    INFO("cgpip " << sub << " " << flag);
    CHECK(has_flag(sub, flag));
  }
}

// The containers of a workload that run the cgpip image without another command: their args are cgpip's.
std::vector<YAML::Node> cgpip_containers(const YAML::Node& workload) {
  std::vector<YAML::Node> out;
  for (const char* key : {"containers", "initContainers"})
    for (const auto& c : path(workload, {"spec", "template", "spec", key}))
      if (c["image"].as<std::string>("").rfind("cgpip", 0) == 0) out.push_back(c);
  return out;
}

std::string value_of(const std::vector<std::string>& argv, const std::string& flag) {
  const auto it = std::find(argv.begin(), argv.end(), flag);
  return it != argv.end() && it + 1 != argv.end() ? *(it + 1) : "";
}

std::vector<std::string> words(const std::string& line) {
  std::istringstream in(line);
  std::vector<std::string> out;
  for (std::string w; in >> w;) out.push_back(w);
  return out;
}

std::set<std::string> package_list(const std::string& name) {
  std::istringstream in(cgpip::test::read_file(kRoot / "scripts/deps" / name));
  std::set<std::string> out;
  for (std::string line; std::getline(in, line);) {
    line = line.substr(0, line.find('#'));
    for (const auto& w : words(line)) out.insert(w);
  }
  return out;
}

std::string shell(const std::string& command) {
  std::string out;
  if (FILE* p = ::popen(command.c_str(), "r")) {
    char buffer[4096];
    for (std::size_t n; (n = std::fread(buffer, 1, sizeof buffer, p)) > 0;) out.append(buffer, n);
    ::pclose(p);
  }
  return out;
}

}  // namespace

TEST_CASE("deployment files: the check finds a flag that cgpip does not have") {
  // Without this, a has_flag that matched anything would pass every test below.
  CHECK(has_flag("island", "--threads"));
  CHECK(has_flag("island", "--islands"));  // its other name, as in `cgpip train`
  CHECK_FALSE(has_flag("island", "--thread"));
  CHECK_FALSE(has_flag("island", "--no-such-flag"));
  CHECK_FALSE(has_flag("server", "--threads"));
}

TEST_CASE("deployment files: the Kubernetes manifests parse and hold the server, the islands and their DDS setup") {
  const auto docs = manifests();
  REQUIRE(docs.size() >= 4);
  for (const auto& d : docs) {
    INFO(d["kind"].as<std::string>("?") << " " << d["metadata"]["name"].as<std::string>("?"));
    CHECK(d["apiVersion"].IsScalar());
    CHECK(d["metadata"]["name"].IsScalar());
  }
  const YAML::Node server = find(docs, "StatefulSet", "cgpip-server");
  const YAML::Node islands = find(docs, "Deployment", "cgpip-islands");
  const YAML::Node dds = find(docs, "ConfigMap", "cgpip-dds");
  REQUIRE(server);
  REQUIRE(islands);
  REQUIRE(dds);

  // One server (a second on the domain steps down), named through a headless Service.
  CHECK(server["spec"]["replicas"].as<int>() == 1);
  const std::string service_name = server["spec"]["serviceName"].as<std::string>();
  const YAML::Node service = find(docs, "Service", service_name);
  REQUIRE(service);
  CHECK(service["spec"]["clusterIP"].as<std::string>() == "None");

  // The SQLite file lives on the StatefulSet's persistent volume.
  const YAML::Node container = server["spec"]["template"]["spec"]["containers"][0];
  const auto argv = strings(container["args"]);
  const fs::path db = value_of(argv, "--db");
  REQUIRE_FALSE(db.empty());
  const std::string claim = server["spec"]["volumeClaimTemplates"][0]["metadata"]["name"].as<std::string>();
  bool on_volume = false;
  for (const auto& m : container["volumeMounts"])
    on_volume |= m["name"].as<std::string>() == claim && db.parent_path() == m["mountPath"].as<std::string>();
  CHECK(on_volume);

  // Pod networks carry no multicast: fixed ports, and the islands peer the server's stable name.
  for (const char* file : {"island.xml", "server.xml"}) {
    const std::string xml = dds["data"][file].as<std::string>("");
    INFO(file << ":\n" << xml);
    CHECK(xml.find("<AllowMulticast>false</AllowMulticast>") != std::string::npos);
    CHECK(xml.find("<ParticipantIndex>auto</ParticipantIndex>") != std::string::npos);
  }
  const std::string stable_name = server["metadata"]["name"].as<std::string>() + "-0." + service_name;
  CHECK(dds["data"]["island.xml"].as<std::string>().find("<Peer address=\"" + stable_name + "\"/>") !=
        std::string::npos);

  // Every cgpip container reads a configuration that the ConfigMap holds, where it mounts it.
  for (const YAML::Node& workload : {server, islands}) {
    std::map<std::string, std::string> config_mounts;  // volume name -> mount path
    for (const auto& v : path(workload, {"spec", "template", "spec", "volumes"}))
      if (path(v, {"configMap", "name"}).as<std::string>("") == "cgpip-dds")
        config_mounts[v["name"].as<std::string>()] = "";
    for (const auto& c : cgpip_containers(workload)) {
      if (c["command"]) continue;  // not cgpip itself
      std::string uri;
      for (const auto& e : c["env"])
        if (e["name"].as<std::string>() == "CYCLONEDDS_URI") uri = e["value"].as<std::string>();
      INFO(workload["metadata"]["name"].as<std::string>() << ": CYCLONEDDS_URI=" << uri);
      REQUIRE(uri.rfind("file://", 0) == 0);
      const fs::path file = uri.substr(7);
      bool found = false;
      for (const auto& m : c["volumeMounts"])
        found |= config_mounts.count(m["name"].as<std::string>()) &&
                 file.parent_path() == m["mountPath"].as<std::string>() && dds["data"][file.filename().string()];
      CHECK(found);
    }
  }

  // kustomization.yaml names every manifest of the folder.
  const YAML::Node kustomization = YAML::LoadFile((kRoot / "deploy/k8s/kustomization.yaml").string());
  std::set<std::string> listed;
  for (const auto& r : strings(kustomization["resources"])) listed.insert(r);
  for (const auto& e : fs::directory_iterator(kRoot / "deploy/k8s"))
    if (e.path().extension() == ".yaml" && e.path().filename() != "kustomization.yaml") {
      INFO(e.path().filename());
      CHECK(listed.count(e.path().filename().string()));
    }
}

TEST_CASE("deployment files: every cgpip command and flag in the Kubernetes manifests exists in cgpip --help") {
  const auto docs = manifests();
  std::size_t commands = 0;
  for (const auto& d : docs) {
    if (!path(d, {"spec", "template"})) continue;
    const std::string name = d["metadata"]["name"].as<std::string>();
    for (const auto& c : cgpip_containers(d)) {
      if (!c["command"]) {
        check_command(strings(c["args"]), name + ": container " + c["name"].as<std::string>());
        ++commands;
      }
      for (const char* probe : {"readinessProbe", "livenessProbe", "startupProbe"}) {
        auto argv = strings(path(c, {probe, "exec", "command"}));
        if (argv.empty() || argv[0] != "cgpip") continue;
        argv.erase(argv.begin());
        check_command(argv, name + ": " + probe);
        ++commands;
      }
    }
  }
  CHECK(commands >= 3);

  // The islands' CPU request is their thread count, so that islands do not share cores.
  const YAML::Node islands = find(docs, "Deployment", "cgpip-islands");
  REQUIRE(islands);
  for (const auto& c : cgpip_containers(islands)) {
    const auto argv = strings(c["args"]);
    if (c["command"] || argv.empty() || argv[0] != "island") continue;
    const std::string requested = path(c, {"resources", "requests", "cpu"}).as<std::string>("");
    CHECK(value_of(argv, "--threads") == requested);
    CHECK(requested == path(c, {"resources", "limits", "cpu"}).as<std::string>(""));
  }
}

TEST_CASE("deployment files: every cgpip command and flag of the Slurm batch script and the Containerfile exists") {
  // The batch script calls "$CGPIP" SUB --flag ...; a command may go on over lines ending in a backslash.
  std::string body = cgpip::test::read_file(kRoot / "scripts/slurm/islands-body.sh");
  body = std::regex_replace(body, std::regex("\\\\\\n"), " ");
  std::istringstream lines(body);
  std::size_t commands = 0;
  for (std::string line; std::getline(lines, line);) {
    const auto at = line.find("\"$CGPIP\" ");
    if (at == std::string::npos || line.find_first_not_of(' ') == line.find('#')) continue;
    std::vector<std::string> argv = words(line.substr(at + 9));
    check_command(argv, "scripts/slurm/islands-body.sh: " + line);
    ++commands;
  }
  CHECK(commands >= 2);  // the server and the islands

  const std::string containerfile = cgpip::test::read_file(kRoot / "Containerfile");
  std::smatch m;
  REQUIRE(std::regex_search(containerfile, m, std::regex("CMD cgpip ([^>\\n]*)")));
  check_command(words(m[1].str()), "Containerfile HEALTHCHECK");
}

TEST_CASE("deployment files: the Containerfile and install-deps.sh install the package lists of scripts/deps/") {
  const std::string containerfile = cgpip::test::read_file(kRoot / "Containerfile");
  const std::string install_deps = cgpip::test::read_file(kRoot / "scripts/install-deps.sh");
  // One source: the image's stages read the lists, and no apt-get line names packages of its own.
  CHECK(containerfile.find("scripts/deps/build.txt") != std::string::npos);
  CHECK(containerfile.find("scripts/deps/runtime.txt") != std::string::npos);
  std::istringstream lines(containerfile);
  std::size_t installs = 0;
  for (std::string line; std::getline(lines, line);) {
    if (line.find("apt-get install") == std::string::npos) continue;
    INFO(line);
    CHECK(std::regex_search(line, std::regex("sed .* /tmp/deps/(build|runtime)\\.txt \\| xargs ")));
    ++installs;
  }
  CHECK(installs == 2);
  CHECK(install_deps.find("$deps/build.txt") != std::string::npos);
  CHECK(install_deps.find("$deps/test.txt") != std::string::npos);

  const auto build = package_list("build.txt"), test = package_list("test.txt"), runtime = package_list("runtime.txt");
  CHECK(build.count("libopencv-dev"));
  CHECK(build.count("cyclonedds-tools"));  // idlc: the build stage found it missing once
  for (const auto& p : build) CHECK_FALSE(test.count(p));
  CHECK_FALSE(runtime.empty());
}

TEST_CASE("deployment files: scripts/deps/runtime.txt holds the package of every library cgpip links directly") {
  if (shell("command -v dpkg-query readelf ldd").empty()) {
    WARN("skipped: needs dpkg-query, readelf and ldd (a Debian machine)");
    return;
  }
  const std::string binary = cgpip::test::cgpip_binary();
  // NEEDED entries are the direct dependencies; apt brings theirs.
  std::set<std::string> needed;
  std::istringstream dynamic(shell("readelf -d '" + binary + "'"));
  const std::regex entry(R"(\(NEEDED\).*\[(.+)\])");
  for (std::string line; std::getline(dynamic, line);) {
    std::smatch m;
    if (std::regex_search(line, m, entry)) needed.insert(m[1]);
  }
  REQUIRE(needed.size() >= 5);
  std::map<std::string, std::string> path_of;
  std::istringstream resolved(shell("ldd '" + binary + "'"));
  for (std::string line; std::getline(resolved, line);) {
    const auto w = words(line);
    if (w.size() >= 3 && w[1] == "=>") path_of[w[0]] = w[2];
  }
  const auto runtime = package_list("runtime.txt");
  // In every Debian 12 image already: the C and C++ runtimes (apt itself needs them).
  const std::set<std::string> base = {"libc6", "libstdc++6", "libgcc-s1"};
  std::set<std::string> owners;
  for (const auto& lib : needed) {
    // A sanitizer build (scripts/test.sh --sanitize) links the sanitizers' runtimes, which no release binary does.
    if (lib.rfind("libasan.", 0) == 0 || lib.rfind("libubsan.", 0) == 0) continue;
    INFO(lib << " at " << path_of[lib]);
    REQUIRE(path_of.count(lib));
    const std::string real = fs::canonical(path_of[lib]).string();
    std::string owner = shell("dpkg-query -S '" + real + "' 2> /dev/null || dpkg-query -S '" + path_of[lib] + "'");
    owner = owner.substr(0, owner.find(':'));
    INFO("package " << owner);
    CHECK((runtime.count(owner) || base.count(owner)));
    owners.insert(owner);
  }
  // And nothing in the list that the binary does not use.
  for (const auto& p : runtime) {
    INFO(p);
    CHECK(owners.count(p));
  }
}
