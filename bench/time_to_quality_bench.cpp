// Validation MCC against wall time. Evaluations per second swing with
// the functions a run happens to use, so this measures what users want to know: how good the detector is after a
// given time. Each run is `cgpip train`'s search (the default preset) on a task's first 10 training and 10
// validation images at 320x240, stopped by a time limit; every best the job accepted is scored on the validation
// images afterwards (its polarity chosen on the training images, as exports do), so the curve is the validation
// MCC of the job's best at each moment. Runs: --seeds seeds on 1 island, and on one island per hardware thread.
//
// Prints the median (and range) over seeds at four moments, and writes the median curves as an SVG plot.

#include <algorithm>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include <CLI/CLI.hpp>
#include <opencv2/core/utility.hpp>

#include "cgpip/datasets/dataset.hpp"
#include "cgpip/training/run_training.hpp"

using namespace cgpip;

namespace {

struct Task {
  std::string label, folder, prefix;
};

const std::vector<Task> kTasks = {{"weizmann_horse", "weizmann_horse", ""},
                                  {"dsb2018 stained", "dsb2018_nuclei", "stain_"},
                                  {"magnetic_tile blowhole", "magnetic_tile", "blowhole_"}};

// The job's validation MCC as a step function of time.
struct Curve {
  std::vector<std::pair<double, double>> steps;  // (seconds, validation MCC from then on)
  double evaluations_per_second = 0;
  double at(double t) const {
    double v = 0;
    for (const auto& [s, m] : steps)
      if (s <= t) v = m;
    return v;
  }
};

Curve run(const Dataset& d, int islands, std::uint64_t seed, double seconds) {
  TrainSettings s;
  s.islands = islands;
  s.stop.time_limit_seconds = seconds;
  s.seed = seed;
  s.search = SearchSettings::generalising();
  s.progress = false;
  const std::atomic<bool> never{false};
  const TrainResult r = run_training(d, s, never);
  Curve c;
  c.evaluations_per_second = r.best.seconds > 0 ? static_cast<double>(r.best.evaluations) / r.best.seconds : 0;
  Evaluator train(d.train, FitnessType::mcc, EvaluatorOptions{.cache = false});
  Evaluator validation(d.validation, FitnessType::mcc, EvaluatorOptions{.cache = false});
  for (const StoredBest& b : r.bests) {
    const Phenotype p = decode(b.genome);
    const bool inverted = train.evaluate(p).confusion.mcc() < 0;
    c.steps.emplace_back(b.seconds, held_out_scores_of(validation.evaluate(p), FitnessType::mcc, inverted).mcc());
  }
  return c;
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n == 0 ? 0 : n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

struct Series {
  std::string label;
  bool all_cores;
  std::vector<Curve> runs;
};

std::string svg(const std::vector<Series>& series, double seconds) {
  const int W = 760, H = 420, left = 60, right = 230, top = 20, bottom = 50;
  const double pw = W - left - right, ph = H - top - bottom;
  double lo = 0, hi = 0.2;
  for (const Series& s : series)
    for (const Curve& c : s.runs)
      for (const auto& [t, m] : c.steps) lo = std::min(lo, m), hi = std::max(hi, m);
  hi = std::min(1.0, hi + 0.05);
  const auto x = [&](double t) { return left + pw * t / seconds; };
  const auto y = [&](double m) { return top + ph * (1 - (m - lo) / (hi - lo)); };
  const char* colours[] = {"#1f77b4", "#d62728", "#2ca02c", "#9467bd", "#ff7f0e", "#8c564b"};
  std::ostringstream o;
  o << "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" << W << "\" height=\"" << H << "\" viewBox=\"0 0 " << W
    << ' ' << H
    << "\" font-family=\"sans-serif\" font-size=\"12\">\n<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n";
  o << "<line x1=\"" << left << "\" y1=\"" << top + ph << "\" x2=\"" << left + pw << "\" y2=\"" << top + ph
    << "\" stroke=\"black\"/>\n<line x1=\"" << left << "\" y1=\"" << top << "\" x2=\"" << left << "\" y2=\"" << top + ph
    << "\" stroke=\"black\"/>\n";
  for (int k = 0; k <= 4; ++k) {
    const double t = seconds * k / 4, m = lo + (hi - lo) * k / 4;
    o << "<text x=\"" << x(t) << "\" y=\"" << top + ph + 16 << "\" text-anchor=\"middle\">" << t << "</text>\n";
    char label[16];
    std::snprintf(label, sizeof label, "%.2f", m);
    o << "<text x=\"" << left - 6 << "\" y=\"" << y(m) + 4 << "\" text-anchor=\"end\">" << label << "</text>\n";
    o << "<line x1=\"" << left << "\" y1=\"" << y(m) << "\" x2=\"" << left + pw << "\" y2=\"" << y(m)
      << "\" stroke=\"#ddd\"/>\n";
  }
  o << "<text x=\"" << left + pw / 2 << "\" y=\"" << H - 12 << "\" text-anchor=\"middle\">seconds</text>\n";
  o << "<text x=\"16\" y=\"" << top + ph / 2 << "\" transform=\"rotate(-90 16 " << top + ph / 2
    << ")\" text-anchor=\"middle\">validation MCC (median of seeds)</text>\n";
  for (std::size_t i = 0; i < series.size(); ++i) {
    const Series& s = series[i];
    const char* colour = colours[(i / 2) % 6];
    std::ostringstream points;
    const int samples = 200;
    for (int k = 0; k <= samples; ++k) {
      const double t = seconds * k / samples;
      std::vector<double> v;
      for (const Curve& c : s.runs) v.push_back(c.at(t));
      points << x(t) << ',' << y(median(v)) << ' ';
    }
    o << "<polyline points=\"" << points.str() << "\" fill=\"none\" stroke=\"" << colour << "\" stroke-width=\"2\""
      << (s.all_cores ? "" : " stroke-dasharray=\"6 4\"") << "/>\n";
    const double ly = top + 14 + 18.0 * static_cast<double>(i);
    o << "<line x1=\"" << left + pw + 12 << "\" y1=\"" << ly - 4 << "\" x2=\"" << left + pw + 40 << "\" y2=\"" << ly - 4
      << "\" stroke=\"" << colour << "\" stroke-width=\"2\"" << (s.all_cores ? "" : " stroke-dasharray=\"6 4\"")
      << "/>\n<text x=\"" << left + pw + 46 << "\" y=\"" << ly << "\">" << s.label
      << (s.all_cores ? ", all cores" : ", 1 core") << "</text>\n";
  }
  o << "</svg>\n";
  return o.str();
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"Validation MCC against wall time on the shared tasks, 1 island and all cores"};
  std::string shared = CGPIP_SHARED_DIR, svg_file = "time_to_quality.svg";
  int seeds = 5;
  double seconds = 40;
  std::vector<std::string> only;
  app.add_option("--shared", shared, "Folder holding datasets/")->capture_default_str();
  app.add_option("--seeds", seeds, "Seeds per task and setting")->capture_default_str()->check(CLI::Range(1, 50));
  app.add_option("--seconds", seconds, "Wall time of each run")->capture_default_str();
  app.add_option("--only", only, "Tasks to run (labels as printed)");
  app.add_option("--svg", svg_file, "Where to write the plot")->capture_default_str();
  CLI11_PARSE(app, argc, argv);
  cv::setNumThreads(1);
  const int cores = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  std::printf(
      "Each run: the default search, 10 training and 10 validation images at 320x240, %.0f s of wall time;\n"
      "%d seeds on 1 island and on %d islands (one per hardware thread). Validation MCC of the job's best:\n"
      "median over seeds [lowest, highest].\n\n",
      seconds, seeds, cores);
  const double moments[] = {seconds / 8, seconds / 4, seconds / 2, seconds};
  std::printf("| task | islands |");
  for (double t : moments) std::printf(" at %.0f s |", t);
  std::printf(" evaluations/s |\n|---|---|");
  for (std::size_t k = 0; k < std::size(moments); ++k) std::printf("---|");
  std::printf("---|\n");
  std::vector<Series> series;
  for (const Task& task : kTasks) {
    if (!only.empty() && std::find(only.begin(), only.end(), task.label) == only.end()) continue;
    LoadOptions load;
    load.resize = cv::Size(320, 240);
    load.name_prefix = task.prefix;
    load.train_count = 10;
    load.validation_count = 10;
    const Dataset d = load_dataset(shared + "/datasets/" + task.folder, load);
    for (const int islands : {1, cores}) {
      Series s{task.label, islands > 1, {}};
      for (int seed = 1; seed <= seeds; ++seed)
        s.runs.push_back(run(d, islands, static_cast<std::uint64_t>(seed), seconds));
      std::printf("| %s | %d |", task.label.c_str(), islands);
      for (double t : moments) {
        std::vector<double> v;
        for (const Curve& c : s.runs) v.push_back(c.at(t));
        std::printf(" %.3f [%.3f, %.3f] |", median(v), *std::min_element(v.begin(), v.end()),
                    *std::max_element(v.begin(), v.end()));
      }
      std::vector<double> rates;
      for (const Curve& c : s.runs) rates.push_back(c.evaluations_per_second);
      std::printf(" %.0f |\n", median(rates));
      std::fflush(stdout);
      series.push_back(std::move(s));
    }
  }
  std::ofstream(svg_file) << svg(series, seconds);
  std::printf("\nPlot: %s (dashed: 1 island; solid: %d islands).\n", svg_file.c_str(), cores);
  return 0;
}
