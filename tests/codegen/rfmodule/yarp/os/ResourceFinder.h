#pragma once
// Stand-in (see ../../README.md): yarp::os::ResourceFinder's command-line part (--key value).
#include <map>
#include <string>

namespace yarp::os {
class Value {
 public:
  Value() = default;
  explicit Value(std::string s) : s_(std::move(s)) {}
  std::string asString() const { return s_; }

 private:
  std::string s_;
};

class ResourceFinder {
 public:
  bool configure(int argc, char* argv[]) {
    for (int i = 1; i + 1 < argc; i += 2) {
      const std::string key = argv[i];
      if (key.rfind("--", 0) == 0) values_[key.substr(2)] = Value(argv[i + 1]);
    }
    return true;
  }
  bool check(const std::string& key) const { return values_.count(key) > 0; }
  Value find(const std::string& key) const {
    const auto it = values_.find(key);
    return it == values_.end() ? Value() : it->second;
  }

 private:
  std::map<std::string, Value> values_;
};
}  // namespace yarp::os
