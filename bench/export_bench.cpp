// Time per frame of exported filters: the generated C++ of a detector, pruned and as evolved, compiled at
// bench time with the system compiler (c++ -std=c++17 -O2, OpenCV from pkg-config) into a shared library
// that is loaded with dlopen, then run on one core on a BGR frame at 320x240 and 640x480 (the whole
// apply(): planes from the frame, the operations, the threshold). The interpreter's time for the same
// programs is printed next to it, and the compiled masks are checked against the interpreter's.
//
//   bench_export [best.json] [--dataset DIR] [--evals N] [--seed S] [--runs R]
//
// Without a genome it first trains a short run on ../shared/datasets/weizmann_horse (the first 10 images
// for training and 10 for validation, at 320x240, 2 islands).

#include <dlfcn.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <sstream>

#include <CLI/CLI.hpp>
#include <opencv2/core/utility.hpp>
#include <opencv2/imgproc.hpp>

#include "cgpip/codegen/emit_cpp.hpp"
#include "cgpip/codegen/prune.hpp"
#include "cgpip/codegen/training_images.hpp"
#include "cgpip/datasets/planes.hpp"
#include "cgpip/genome/endpoint.hpp"
#include "cgpip/genome/genome_json.hpp"
#include "cgpip/genome/interpreter.hpp"
#include "cgpip/training/run_training.hpp"

using namespace cgpip;
namespace fs = std::filesystem;

namespace {

// A measured run goes to its budget; Ctrl-C ends the whole bench.
const std::atomic<bool> kRunToBudget{false};

// Runs a filter `runs` times inside the library, so that the timing includes no copying across the
// boundary; writes each run's milliseconds.
constexpr const char* kShim = R"(#include "UnprunedFilter.cpp"
#include "PrunedFilter.cpp"

#include <chrono>
#include <cstring>

namespace {
cv::Mat (*const kApply[])(const cv::Mat&) = {&UnprunedFilter::apply, &PrunedFilter::apply};
}

extern "C" int cgpip_bench_mask(int which, const unsigned char* bgr, int rows, int cols, unsigned char* mask) {
  const cv::Mat frame(rows, cols, CV_8UC3, const_cast<unsigned char*>(bgr));
  const cv::Mat m = kApply[which](frame);
  if (m.type() != CV_8UC1 || m.rows != rows || m.cols != cols) return 1;
  m.copyTo(cv::Mat(rows, cols, CV_8UC1, mask));
  return 0;
}

extern "C" void cgpip_bench_time(int which, const unsigned char* bgr, int rows, int cols, int runs, double* ms) {
  const cv::Mat frame(rows, cols, CV_8UC3, const_cast<unsigned char*>(bgr));
  for (int i = 0; i < runs; ++i) {
    const auto t0 = std::chrono::steady_clock::now();
    const cv::Mat m = kApply[which](frame);
    ms[i] = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  }
}
)";

using MaskFn = int (*)(int, const unsigned char*, int, int, unsigned char*);
using TimeFn = void (*)(int, const unsigned char*, int, int, int, double*);

struct Stats {
  double median = 0, min = 0;
};

Stats stats(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return {v[v.size() / 2], v.front()};
}

Stats interpreter_time(const Phenotype& program, const cv::Mat& frame, bool inverted, int runs) {
  std::vector<double> ms;
  for (int i = 0; i < runs + 1; ++i) {
    const auto t0 = std::chrono::steady_clock::now();
    const cv::Mat m =
        endpoint_mask(run_program(program, frame_to_planes(frame)), program.endpoint, program.threshold, inverted);
    if (i > 0) ms.push_back(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count());
  }
  return stats(ms);
}

std::string shell_quote(const fs::path& p) { return std::string("'").append(p.string()).append("'"); }

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"Time per frame of exported (compiled) filters, pruned against unpruned"};
  std::string genome_file, dataset_dir;
  std::uint64_t evals = 20000, seed = 1;
  int runs = 200;
  app.add_option("GENOME", genome_file, "best.json to export (default: train a short run on weizmann_horse)");
  app.add_option("--dataset", dataset_dir, "Dataset to prune against (default: the one recorded in the genome)");
  app.add_option("--evals", evals, "Evaluations of the default training run")->capture_default_str();
  app.add_option("--seed", seed, "Seed of the default training run")->capture_default_str();
  app.add_option("--runs", runs, "Timed runs per measurement")->capture_default_str()->check(CLI::Range(3, 100000));
  CLI11_PARSE(app, argc, argv);

  try {
    Genome genome;
    std::optional<Dataset> dataset;
    if (genome_file.empty()) {
      LoadOptions load;
      load.resize = cv::Size(320, 240);
      load.train_count = 10;
      load.validation_count = 10;
      dataset = load_dataset(fs::path(CGPIP_SHARED_DIR) / "datasets" / "weizmann_horse", load);
      TrainSettings settings;
      settings.islands = 2;
      settings.stop.max_evaluations = evals;
      settings.seed = seed;
      settings.progress = false;
      std::printf("training on weizmann_horse (10 + 10 images, 320x240), 2 islands, %llu evaluations, seed %llu ...\n",
                  static_cast<unsigned long long>(evals), static_cast<unsigned long long>(seed));
      const TrainResult r = run_training(*dataset, settings, kRunToBudget);
      genome = r.best.best;
      std::printf("trained: training fitness %.4f, validation MCC %.4f\n", r.best.training.fitness,
                  r.best.validation.mcc());
    } else {
      // The one reader of detector files: version 1 and 2 alike, bounded and checked.
      const DetectorFile file = load_detector(genome_file);
      genome = file.detector.genome;
      dataset = codegen::load_training_images(
          file.meta, dataset_dir.empty() ? std::nullopt : std::optional<fs::path>(dataset_dir));
      if (!dataset) throw std::runtime_error(genome_file + " names no dataset; give --dataset DIR to prune against");
    }
    if (genome.input_count != 7) throw std::runtime_error("the bench runs colour detectors (7 planes)");

    Evaluator evaluator(dataset->train, FitnessType::mcc);
    const codegen::PruneResult pruned = codegen::prune(genome, evaluator);
    const Phenotype before = decode(genome), after = decode(pruned.genome);
    // The polarity of each program is its own (pruning keeps |MCC|, not necessarily its sign).
    auto inverted_of = [&](const Phenotype& p) {
      Evaluator e(dataset->train, FitnessType::mcc, EvaluatorOptions{.cache = false});
      return e.evaluate(p).confusion.mcc() < 0;
    };
    const bool inverted_before = inverted_of(before), inverted_after = inverted_of(after);
    std::printf("active nodes %d -> %d, operations %d -> %d, training fitness %.6f -> %.6f\n", pruned.active_before,
                pruned.active_after, pruned.operations_before, pruned.operations_after, pruned.fitness_before,
                pruned.fitness_after);

    const fs::path dir = fs::temp_directory_path() / ("cgpip_bench_export_" + std::to_string(::getpid()));
    fs::create_directories(dir);
    for (const auto& [name, program, inverted] :
         {std::tuple{"Unpruned", &before, inverted_before}, std::tuple{"Pruned", &after, inverted_after}}) {
      codegen::EmitOptions o;
      o.name = name;
      o.inverted = inverted;
      codegen::write_generated(codegen::emit_filter(*program, o, codegen::ExportTarget::plain), dir);
    }
    std::ofstream(dir / "bench_shim.cpp") << kShim;
    const fs::path library = dir / "libbench_filters.so";
    const std::string command = "c++ -std=c++17 -O2 -shared -fPIC $(pkg-config --cflags opencv4) " +
                                shell_quote(dir / "bench_shim.cpp") + " -o " + shell_quote(library) +
                                " -lopencv_imgproc -lopencv_core";
    const auto c0 = std::chrono::steady_clock::now();
    if (std::system(command.c_str()) != 0) throw std::runtime_error("compiling the generated code failed: " + command);
    std::printf("compiled the generated code (%s) in %.1f s\n", command.c_str(),
                std::chrono::duration<double>(std::chrono::steady_clock::now() - c0).count());
    void* handle = dlopen(library.c_str(), RTLD_NOW | RTLD_LOCAL);
    if (!handle) throw std::runtime_error(std::string("dlopen: ") + dlerror());
    const auto mask_fn = reinterpret_cast<MaskFn>(dlsym(handle, "cgpip_bench_mask"));
    const auto time_fn = reinterpret_cast<TimeFn>(dlsym(handle, "cgpip_bench_time"));
    if (!mask_fn || !time_fn) throw std::runtime_error("the bench library lacks its entry points");

    cv::setNumThreads(1);
    const cv::Mat source = (dataset->validation.empty() ? dataset->train : dataset->validation).front().frame;
    std::printf("\none core, median (min) of %d runs of apply(frame): planes, operations and threshold\n",
                std::max(1, runs / 10) * 10);
    std::printf("%-9s %-9s %10s %22s %22s %10s\n", "size", "program", "ops", "compiled ms/frame",
                "interpreter ms/frame", "same mask");
    for (const cv::Size size : {cv::Size(320, 240), cv::Size(640, 480)}) {
      cv::Mat frame;
      cv::resize(source, frame, size, 0, 0, cv::INTER_AREA);
      // Both programs are timed in alternating rounds, so that neither gets a warmer cache or a quieter machine.
      std::vector<double> ms[2];
      const int rounds = 10, per_round = std::max(1, runs / rounds);
      for (int round = 0; round <= rounds; ++round)
        for (int which = 0; which < 2; ++which) {
          std::vector<double> t(static_cast<std::size_t>(per_round));
          time_fn(which, frame.ptr(), frame.rows, frame.cols, per_round, t.data());
          if (round > 0) ms[which].insert(ms[which].end(), t.begin(), t.end());  // round 0 warms up
        }
      for (int which = 0; which < 2; ++which) {
        const Phenotype& p = which ? after : before;
        const bool inverted = which ? inverted_after : inverted_before;
        cv::Mat mask(size, CV_8UC1);
        if (mask_fn(which, frame.ptr(), frame.rows, frame.cols, mask.ptr()) != 0)
          throw std::runtime_error("the compiled filter failed");
        const cv::Mat expected =
            endpoint_mask(run_program(p, frame_to_planes(frame)), p.endpoint, p.threshold, inverted);
        const bool same = cv::countNonZero(mask != expected) == 0;
        const Stats compiled = stats(ms[which]);
        const Stats interpreted = interpreter_time(p, frame, inverted, std::min(runs, 50));
        char a[64], b[64];
        std::snprintf(a, sizeof a, "%.3f (%.3f)", compiled.median, compiled.min);
        std::snprintf(b, sizeof b, "%.3f (%.3f)", interpreted.median, interpreted.min);
        std::printf("%-9s %-9s %10zu %22s %22s %10s\n",
                    (std::to_string(size.width) + "x" + std::to_string(size.height)).c_str(),
                    which ? "pruned" : "unpruned", p.ops.size(), a, b, same ? "yes" : "NO");
      }
    }
    dlclose(handle);
    fs::remove_all(dir);
  } catch (const std::exception& e) {
    std::cerr << "bench_export: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
