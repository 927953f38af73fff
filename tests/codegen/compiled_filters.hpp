#pragma once
// Many exported filters compiled into one shared library with the system compiler, built once per test
// process: one compiler call keeps the test's compile time bounded. A small C interface (the shim below)
// runs filter i on a frame or on planes.

#include <fstream>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include "cgpip/codegen/emit_cpp.hpp"
#include "cgpip/genome/genome.hpp"
#include "cgpip/genome/phenotype.hpp"
#include "compiled_library.hpp"
#include "support/temp_dir.hpp"

namespace cgpip::test {

struct FilterCase {
  std::string name;  // becomes the class <name>Filter
  Genome genome;
  bool binary = true;
  bool inverted = false;
};

// C interface of the shim: 0 on success, 1 when the filter threw.
using RunFrameFn = int (*)(int which, const unsigned char* frame, int channels, int rows, int cols, float* output,
                           unsigned char* result);
using RunPlanesFn = int (*)(int which, const float* const* planes, int count, int rows, int cols, float* output,
                            unsigned char* result);
using PlanesFn = int (*)(const unsigned char* frame, int channels, int rows, int cols, float* planes7);

struct CompiledFilters {
  TempDir dir{"compiled_filters"};
  std::vector<FilterCase> cases;
  std::vector<Phenotype> programs;
  std::vector<codegen::GeneratedCode> code;
  CompileResult compile;
  std::unique_ptr<SharedLibrary> library;
  RunFrameFn run_frame = nullptr;
  RunPlanesFn run_planes = nullptr;
  PlanesFn planes = nullptr;
};

inline std::string shim_source(const std::vector<codegen::GeneratedCode>& code) {
  std::ostringstream o;
  for (const codegen::GeneratedCode& c : code) o << "#include \"" << c.source().name << "\"\n";
  o << R"(
#include <cstring>
#include <vector>

namespace {

struct Entry {
  cv::Mat (*apply)(const cv::Mat&);
  cv::Mat (*applyPlanes)(const std::vector<cv::Mat>&);
  cv::Mat (*output)(const std::vector<cv::Mat>&);
  std::vector<cv::Mat> (*planesFromFrame)(const cv::Mat&, unsigned);
};

const Entry kEntries[] = {
)";
  for (const codegen::GeneratedCode& c : code) {
    const std::string& k = c.class_name;
    o << "    {&" << k << "::apply, &" << k << "::applyPlanes, &" << k << "::output, &" << k << "::planesFromFrame},\n";
  }
  o << R"(};

void copy_out(const cv::Mat& m, int type, void* dst) {
  CV_Assert(m.type() == type);
  m.copyTo(cv::Mat(m.rows, m.cols, type, dst));
}

}  // namespace

extern "C" int cgpip_test_run_frame(int which, const unsigned char* frame, int channels, int rows, int cols,
                                    float* output, unsigned char* result) {
  try {
    const cv::Mat f(rows, cols, CV_8UC(channels), const_cast<unsigned char*>(frame));
    const Entry& e = kEntries[which];
    copy_out(e.output(e.planesFromFrame(f, 0x7fu)), CV_32FC1, output);
    copy_out(e.apply(f), CV_8UC1, result);
    return 0;
  } catch (...) {
    return 1;
  }
}

extern "C" int cgpip_test_run_planes(int which, const float* const* planes, int count, int rows, int cols,
                                     float* output, unsigned char* result) {
  try {
    std::vector<cv::Mat> p;
    for (int k = 0; k < count; ++k) p.emplace_back(rows, cols, CV_32FC1, const_cast<float*>(planes[k]));
    const Entry& e = kEntries[which];
    copy_out(e.output(p), CV_32FC1, output);
    copy_out(e.applyPlanes(p), CV_8UC1, result);
    return 0;
  } catch (...) {
    return 1;
  }
}

extern "C" int cgpip_test_planes(const unsigned char* frame, int channels, int rows, int cols, float* planes7) {
  try {
    const cv::Mat f(rows, cols, CV_8UC(channels), const_cast<unsigned char*>(frame));
    const std::vector<cv::Mat> p = kEntries[0].planesFromFrame(f, 0x7fu);
    for (int k = 0; k < 7; ++k) copy_out(p[k], CV_32FC1, planes7 + static_cast<std::size_t>(k) * rows * cols);
    return 0;
  } catch (...) {
    return 1;
  }
}
)";
  return o.str();
}

// Exports every case into one folder (the runtime header is the same for all), writes the shim and
// compiles it.
inline void build_filters(CompiledFilters& c) {
  for (const FilterCase& fc : c.cases) {
    c.programs.push_back(decode(fc.genome));
    codegen::EmitOptions options;
    options.name = fc.name;
    options.binary = fc.binary;
    options.inverted = fc.inverted;
    options.description = {"Test case " + fc.name + "."};
    c.code.push_back(codegen::emit_filter(c.programs.back(), options, codegen::ExportTarget::plain));
    codegen::write_generated(c.code.back(), c.dir.path());
  }
  const auto shim = c.dir.path() / "shim.cpp";
  std::ofstream(shim) << shim_source(c.code);
  c.compile = compile_shared_library(shim, {}, c.dir.path() / "libfilters.so");
  if (!c.compile.ok) return;
  c.library = std::make_unique<SharedLibrary>(c.dir.path() / "libfilters.so");
  c.run_frame = c.library->symbol<RunFrameFn>("cgpip_test_run_frame");
  c.run_planes = c.library->symbol<RunPlanesFn>("cgpip_test_run_planes");
  c.planes = c.library->symbol<PlanesFn>("cgpip_test_planes");
}

}  // namespace cgpip::test
