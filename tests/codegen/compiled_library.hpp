#pragma once
// Compiling generated code in a test: the system compiler builds a shared library that the test loads
// with dlopen, as an engineer would compile the exported files (C++17, OpenCV from pkg-config).

#include <dlfcn.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

namespace cgpip::test {

struct CompileResult {
  bool ok = false;
  std::string command, log;
  double seconds = 0;
};

// c++ -std=c++17 -O2 -Wall -Wextra -shared -fPIC -I<dir>... SOURCE -o LIBRARY, with OpenCV core and imgproc.
inline CompileResult compile_shared_library(const std::filesystem::path& source,
                                            const std::vector<std::filesystem::path>& includes,
                                            const std::filesystem::path& library) {
  CompileResult r;
  const std::filesystem::path log = library.string() + ".log";
  std::string command = "c++ -std=c++17 -O2 -Wall -Wextra -shared -fPIC";
  for (const auto& dir : includes) command += " -I'" + dir.string() + "'";
  command += " $(pkg-config --cflags opencv4) '" + source.string() + "' -o '" + library.string() +
             "' -lopencv_imgproc -lopencv_core > '" + log.string() + "' 2>&1";
  r.command = command;
  const auto t0 = std::chrono::steady_clock::now();
  const int status = std::system(command.c_str());
  r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::ifstream in(log);
  std::stringstream s;
  s << in.rdbuf();
  r.log = s.str();
  r.ok = status == 0;
  return r;
}

class SharedLibrary {
 public:
  explicit SharedLibrary(const std::filesystem::path& file) : handle_(dlopen(file.c_str(), RTLD_NOW | RTLD_LOCAL)) {
    if (!handle_) throw std::runtime_error(std::string("dlopen: ") + dlerror());
  }
  ~SharedLibrary() {
    if (handle_) dlclose(handle_);
  }
  SharedLibrary(const SharedLibrary&) = delete;
  SharedLibrary& operator=(const SharedLibrary&) = delete;

  template <class F>
  F symbol(const char* name) const {
    void* p = dlsym(handle_, name);
    if (!p) throw std::runtime_error(std::string("dlsym ") + name + ": " + dlerror());
    return reinterpret_cast<F>(p);
  }

 private:
  void* handle_;
};

}  // namespace cgpip::test
