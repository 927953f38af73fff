// The thesis' noise-removal table (table 3.1): CGP-IP with Type A fitness (mean absolute error of the 8-bit
// output against the clean image) learns a filter on 4 noisy grey images and is scored on 6 others, for
// salt-and-pepper noise on 5% of the pixels and for Gaussian noise with sigma 16. Beside it: the thesis' figures,
// the noisy input itself, and OpenCV filters whose parameters are chosen on the same training images.
// Two protocols (noise_images.hpp): the thesis' centre crops, and training images that cover the test images'
// grey range; the test images are the same in both. Prints a Markdown table for each; --json writes the same
// figures.

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/photo.hpp>

#include "cgpip/datasets/image_size.hpp"
#include "cgpip/datasets/planes.hpp"
#include "cgpip/functions/ops.hpp"
#include "cgpip/genome/genome_json.hpp"
#include "cgpip/genome/interpreter.hpp"
#include "cgpip/genome/phenotype.hpp"
#include "cgpip/genome/rng.hpp"
#include "cgpip/training/run_training.hpp"
#include "noise_images.hpp"
#include "run_stats.hpp"

using namespace cgpip;
using bench::run_stats;

namespace {

// A measured run goes to its budget; Ctrl-C ends the whole bench.
const std::atomic<bool> kRunToBudget{false};

// The lossless images of SOURCE.txt, sorted by name; the first 4 train, the next 6 test (text.png, the odd
// 448x172 one, and smarties/rubberwhale are left over). rocket, baboon and fruits are JPEG at the source.
const std::vector<std::string> kImages = {"astronaut",   "brick",    "cameraman", "chelsea", "chicky",
                                          "coffee",      "coins",    "grass",     "gravel",  "immunohistochemistry",
                                          "rubberwhale", "smarties", "text"};
constexpr std::size_t kTrain = 4, kTest = 6;

using bench::Noise;
using bench::Protocol;
using Pair = bench::NoisyPair;
const char* noise_name(Noise n) { return n == Noise::salt_pepper ? "salt and pepper" : "Gaussian"; }

// The reason the covering protocol exists, measured: how much of the bright end each set of images holds.
constexpr int kBright = 240;

// Mean absolute pixel error of each image.
std::vector<double> image_errors(const std::vector<Pair>& set, const std::function<cv::Mat(const cv::Mat&)>& filter) {
  std::vector<double> out;
  for (const Pair& p : set)
    out.push_back(cv::norm(filter(p.noisy), p.clean, cv::NORM_L1) / static_cast<double>(p.clean.total()));
  return out;
}

// Mean absolute pixel error over all pixels of all images.
double pooled_error(const std::vector<Pair>& set, const std::vector<double>& e) {
  double sum = 0, pixels = 0;
  for (std::size_t i = 0; i < set.size(); ++i) {
    sum += e[i] * static_cast<double>(set[i].clean.total());
    pixels += static_cast<double>(set[i].clean.total());
  }
  return sum / pixels;
}
double mean_error(const std::vector<Pair>& set, const std::function<cv::Mat(const cv::Mat&)>& filter) {
  return pooled_error(set, image_errors(set, filter));
}

struct Baseline {
  std::string name, params;
  double test = 0;
};

// The candidate filter with the lowest training error, scored on the test images.
Baseline best_on_training(const std::string& name, const std::vector<Pair>& train, const std::vector<Pair>& test,
                          const std::vector<std::pair<std::string, std::function<cv::Mat(const cv::Mat&)>>>& grid) {
  std::size_t best = 0;
  double best_err = 1e30;
  for (std::size_t i = 0; i < grid.size(); ++i) {
    const double e = mean_error(train, grid[i].second);
    if (e < best_err) best_err = e, best = i;
  }
  return {name, grid[best].first, mean_error(test, grid[best].second)};
}

std::vector<Baseline> baselines(Noise kind, const std::vector<Pair>& train, const std::vector<Pair>& test) {
  std::vector<Baseline> out;
  out.push_back({"noisy input (do nothing)", "", mean_error(test, [](const cv::Mat& m) { return m; })});
  using Grid = std::vector<std::pair<std::string, std::function<cv::Mat(const cv::Mat&)>>>;
  auto median = [](int k) {
    return [k](const cv::Mat& m) {
      cv::Mat d;
      cv::medianBlur(m, d, k);
      return d;
    };
  };
  if (kind == Noise::salt_pepper) {
    out.push_back({"median 3x3", "", mean_error(test, median(3))});
    out.push_back({"median 5x5", "", mean_error(test, median(5))});
    // Not in the list, but the classic answer to this noise: only pixels at 0 or 255 take the
    // 3x3 median, the others stay as they are (a switching median filter).
    out.push_back({"switching median 3x3", "only 0 and 255 replaced", mean_error(test, [](const cv::Mat& m) {
                     cv::Mat med, out = m.clone();
                     cv::medianBlur(m, med, 3);
                     med.copyTo(out, (m == 0) | (m == 255));
                     return out;
                   })});
    return out;
  }
  char buf[64];
  Grid gauss, bilateral, nlm;
  for (double s : {0.5, 0.75, 1.0, 1.25, 1.5, 2.0, 2.5, 3.0}) {
    std::snprintf(buf, sizeof buf, "sigma %.2g", s);
    gauss.emplace_back(buf, [s](const cv::Mat& m) {
      cv::Mat d;
      cv::GaussianBlur(m, d, cv::Size(), s);
      return d;
    });
  }
  for (double sc : {15.0, 25.0, 35.0, 50.0, 75.0, 100.0})
    for (int d : {3, 5, 7, 9}) {  // d = the neighbourhood's diameter; sigmaSpace = d / 2 reaches its edge
      std::snprintf(buf, sizeof buf, "d %d, sigmaColor %g, sigmaSpace %g", d, sc, d / 2.0);
      bilateral.emplace_back(buf, [d, sc](const cv::Mat& m) {
        cv::Mat o;
        cv::bilateralFilter(m, o, d, sc, d / 2.0);
        return o;
      });
    }
  for (float h : {6.f, 8.f, 10.f, 12.f, 14.f, 16.f, 18.f, 20.f, 24.f}) {  // OpenCV's default 7x7 patch, 21x21 search
    std::snprintf(buf, sizeof buf, "h %g", static_cast<double>(h));
    nlm.emplace_back(buf, [h](const cv::Mat& m) {
      cv::Mat d;
      cv::fastNlMeansDenoising(m, d, h);
      return d;
    });
  }
  out.push_back(best_on_training("Gaussian blur", train, test, gauss));
  out.push_back(best_on_training("bilateral filter", train, test, bilateral));
  out.push_back(best_on_training("non-local means", train, test, nlm));
  return out;
}

struct KindResult {
  Noise kind;
  std::vector<double> test_errors, train_errors, seconds;
  std::vector<std::vector<double>> test_errors_per_image;  // [run][test image]
  std::vector<unsigned long long> evaluations, restarts;
  // [run][accepted best]: {evaluations, training MAE}, the run's climb, to see where it stalled
  std::vector<std::vector<std::pair<unsigned long long, double>>> climbs;
  std::vector<Baseline> base;
};

const char* kind_key(Noise n) { return n == Noise::salt_pepper ? "salt_and_pepper" : "gaussian"; }

nlohmann::json kind_json(const KindResult& k) {
  const bench::RunStats st = run_stats(k.test_errors);
  nlohmann::json bl = nlohmann::json::array();
  for (const Baseline& b : k.base) bl.push_back({{"name", b.name}, {"params", b.params}, {"test_mae", b.test}});
  return {{"cgpip",
           {{"mean", st.mean},
            {"std_dev", st.sd},
            {"best", st.min},
            {"test_mae", k.test_errors},
            {"test_mae_per_image", k.test_errors_per_image},
            {"train_mae", k.train_errors},
            {"evaluations", k.evaluations},
            {"restarts", k.restarts},
            {"climbs", k.climbs},
            {"seconds", k.seconds}}},
          {"baselines", bl}};
}

Sample to_sample(const std::string& name, const Pair& p) {
  Sample s;
  s.name = name;
  s.frame = p.noisy;
  s.planes = frame_to_planes(p.noisy);  // a grey frame gives 7 planes (R = G = B = V = grey, H = S = 0)
  p.clean.convertTo(s.target, CV_32F);  // Type A target: CV_32FC1 grey 0..255
  return s;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"Table 3.1 of the thesis: CGP-IP noise removal against OpenCV filters on the shared noise images"};
  std::string dataset = std::string(CGPIP_SHARED_DIR) + "/datasets/noise";
  std::string size_text = "128x128", json_path, protocol_text = "both";
  int runs = 10;  // as the thesis
  std::uint64_t noise_seed = 2012;
  TrainSettings s;
  s.islands = 1;  // deterministic runs; the cores run several of them at once instead
  // Salt and pepper needs long runs: the switching structure (replace only the extreme pixels) takes many
  // evaluations to assemble (150k gave test errors of 1.3), and a run that has not found it for both extremes
  // stays near 1.0. At 600k, 3 of the covering protocol's 10 runs were still in that state on their *training*
  // images (training error 0.88-1.54 against 0.36-0.48, and still falling), so the budget was doubled; the
  // climbs show the decisive steps coming after neutral walks of up to 100k generations. Gaussian runs level
  // off much earlier (150k and 600k gave the same test error to 0.01).
  s.stop.max_evaluations = 1200000;  // 2-4 minutes a run at 128x128 on one core
  std::uint64_t gaussian_max_evaluations = 300000;
  int parallel = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  s.fitness = FitnessType::mae;
  s.graph_length = 50;
  s.progress = false;
  app.add_option("--dataset", dataset, "Folder of the clean noise images")->capture_default_str();
  app.add_option("--size", size_text,
                 "Centre crop WxH of every image (smaller images kept whole); the covering protocol's training "
                 "images are the whole images scaled to it")
      ->capture_default_str();
  app.add_option("--protocol", protocol_text,
                 "thesis: every image a centre crop; covering: the training images whole, scaled down, the test "
                 "images as in thesis; both: a table for each")
      ->capture_default_str()
      ->check(CLI::IsMember({"thesis", "covering", "both"}));
  app.add_option("--runs", runs, "Independent runs per noise kind and protocol (seeds 1..N)")
      ->capture_default_str()
      ->check(CLI::Range(1, 1000));
  app.add_option("--max-evals", s.stop.max_evaluations, "Evaluation budget per salt-and-pepper run")
      ->capture_default_str();
  app.add_option("--gaussian-max-evals", gaussian_max_evaluations, "Evaluation budget per Gaussian run")
      ->capture_default_str();
  app.add_option("--islands", s.islands, "Islands per run (more than 1 makes runs depend on thread timing)")
      ->capture_default_str()
      ->check(CLI::Range(1, 64));
  app.add_option("--restart-after", s.search.restart_after,
                 "Restart an island after this many generations without improvement (0: never, the thesis' search)")
      ->capture_default_str()
      ->check(CLI::Range(std::uint64_t{0}, SearchSettings::kMaxRestartAfter));
  app.add_option("--parallel", parallel, "Runs at once (default: one per core)")
      ->capture_default_str()
      ->check(CLI::Range(1, 256));
  app.add_option("--noise-seed", noise_seed, "Seed of the noise generator (cgpip::Rng)")->capture_default_str();
  app.add_option("--json", json_path, "Also write the figures to this JSON file");
  std::string genomes_dir;
  bool only_sp = false, only_gauss = false;
  app.add_flag("--salt-pepper-only", only_sp,
               "Run only the salt-and-pepper half (for exploring; the table needs both)");
  app.add_flag("--gaussian-only", only_gauss, "Run only the Gaussian half");
  app.add_option("--save-genomes", genomes_dir, "Write each run's best genome as DIR/<protocol>/<kind>_seed<N>.json");
  CLI11_PARSE(app, argc, argv);
  const std::optional<cv::Size> parsed = parse_image_size(size_text);
  if (!parsed || parsed->width < 8 || parsed->height < 8) {
    std::fprintf(stderr, "--size: expected WxH of at least 8x8, e.g. 128x128, got '%s'\n", size_text.c_str());
    return 2;
  }
  const cv::Size size = *parsed;
  std::vector<Protocol> protocols;
  if (protocol_text != "covering") protocols.push_back(Protocol::thesis);
  if (protocol_text != "thesis") protocols.push_back(Protocol::covering);

  std::vector<cv::Mat> whole;
  for (std::size_t i = 0; i < kTrain + kTest; ++i) {
    const std::string path = dataset + "/" + kImages[i] + ".png";
    const cv::Mat grey = cv::imread(path, cv::IMREAD_GRAYSCALE);  // BGR2GRAY weights, as frame_to_planes' grey
    if (grey.empty()) {
      std::fprintf(stderr, "%s: cannot read\n", path.c_str());
      return 1;
    }
    whole.push_back(grey);
  }

  // Every half's images and baselines first, then every (protocol, noise kind, seed) run as one job for a pool
  // of `parallel` workers: single-island runs are deterministic (the same seed gives the same run), so the
  // tables are the same however many run at once, and the same for a protocol run alone as beside the other.
  struct Half {
    Protocol protocol;
    Noise kind;
    Dataset d;
    std::vector<Pair> test;
    KindResult result;
  };
  struct Bright {  // the fractions of the clean training and test pixels above kBright
    double train = 0, test = 0;
  };
  std::vector<Half> halves;
  std::vector<Bright> bright(protocols.size());
  for (std::size_t pi = 0; pi < protocols.size(); ++pi) {
    const Protocol protocol = protocols[pi];
    for (Noise kind : {Noise::salt_pepper, Noise::gaussian}) {
      if ((only_sp && kind != Noise::salt_pepper) || (only_gauss && kind != Noise::gaussian)) continue;
      bench::NoiseImages images = bench::noise_images(whole, kTrain, protocol, kind, size, noise_seed);
      // Of the clean pixels, so the same for both kinds.
      bright[pi] = {bench::fraction_above(images.train, kBright), bench::fraction_above(images.test, kBright)};
      Half h{protocol, kind, {}, std::move(images.test), {}};
      h.d.name = kind == Noise::salt_pepper ? "noise_salt_pepper" : "noise_gaussian";
      h.d.kind = TargetKind::image;
      for (std::size_t i = 0; i < kTrain; ++i) h.d.train.push_back(to_sample(kImages[i], images.train[i]));
      // No validation set: the test images stay unseen by the run and are scored here, with the interpreter.
      h.result.kind = kind;
      h.result.base = baselines(kind, images.train, h.test);
      for (auto* v : {&h.result.test_errors, &h.result.train_errors, &h.result.seconds}) v->resize(runs);
      h.result.evaluations.resize(static_cast<std::size_t>(runs));
      h.result.restarts.resize(static_cast<std::size_t>(runs));
      h.result.climbs.resize(static_cast<std::size_t>(runs));
      h.result.test_errors_per_image.resize(static_cast<std::size_t>(runs));
      halves.push_back(std::move(h));
    }
  }
  std::atomic<std::size_t> next{0};
  std::mutex print;
  std::string failure;
  auto worker = [&] {
    for (std::size_t job; (job = next++) < halves.size() * static_cast<std::size_t>(runs);) {
      Half& h = halves[job / static_cast<std::size_t>(runs)];
      const auto r = static_cast<std::size_t>(job % static_cast<std::size_t>(runs));
      TrainSettings rs = s;
      rs.seed = r + 1;
      if (h.kind == Noise::gaussian) rs.stop.max_evaluations = gaussian_max_evaluations;
      try {
        const auto t0 = std::chrono::steady_clock::now();
        const TrainResult tr = run_training(h.d, rs, kRunToBudget);
        const double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        const Phenotype program = decode(tr.best.best);
        const std::vector<double> per_image = image_errors(h.test, [&](const cv::Mat& m) {
          return ops::saturate8(run_program(program, frame_to_planes(m)));  // as Type A fitness scores it
        });
        const double err = pooled_error(h.test, per_image);
        if (!genomes_dir.empty()) {
          const std::filesystem::path dir = std::filesystem::path(genomes_dir) / bench::protocol_name(h.protocol);
          std::filesystem::create_directories(dir);
          save_detector(dir / (h.d.name + "_seed" + std::to_string(rs.seed) + ".json"),
                        Detector{tr.best.best, FitnessType::mae, false},
                        {{"train_mae", tr.best.training.mean_abs_error}, {"test_mae", err}});
        }
        h.result.test_errors[r] = err;
        h.result.test_errors_per_image[r] = per_image;
        h.result.train_errors[r] = tr.best.training.mean_abs_error;
        h.result.evaluations[r] = static_cast<unsigned long long>(tr.best.evaluations);
        h.result.seconds[r] = secs;
        for (const IslandReport& ir : tr.islands.runs) h.result.restarts[r] += ir.restarts;
        for (const StoredBest& b : tr.bests)
          h.result.climbs[r].emplace_back(static_cast<unsigned long long>(b.evaluations), b.fitness);
        const std::lock_guard lock(print);
        std::fprintf(stderr,
                     "%s protocol, %s run %zu (seed %llu): train %.3f test %.3f, %llu evaluations, %llu restarts, "
                     "%.1f s\n",
                     bench::protocol_name(h.protocol), noise_name(h.kind), r + 1,
                     static_cast<unsigned long long>(rs.seed), tr.best.training.mean_abs_error, err,
                     h.result.evaluations[r], h.result.restarts[r], secs);
      } catch (const std::exception& e) {
        const std::lock_guard lock(print);
        failure = std::string(bench::protocol_name(h.protocol)) + " protocol, " + noise_name(h.kind) + " run " +
                  std::to_string(r + 1) + ": " + e.what();
        next = halves.size() * static_cast<std::size_t>(runs);
      }
    }
  };
  std::vector<std::thread> pool;
  for (int w = 0; w < parallel; ++w) pool.emplace_back(worker);
  for (std::thread& t : pool) t.join();
  if (!failure.empty()) {
    std::fprintf(stderr, "%s\n", failure.c_str());
    return 1;
  }

  if (only_sp || only_gauss) {  // an exploring run of one half: its figures, no table
    for (const Half& h : halves) {
      const bench::RunStats st = run_stats(h.result.test_errors);
      std::printf("%s protocol, %s: test error mean %.3f, std. dev. %.3f, best %.3f over %zu runs\n",
                  bench::protocol_name(h.protocol), noise_name(h.kind), st.mean, st.sd, st.min,
                  h.result.test_errors.size());
    }
    if (!json_path.empty()) {
      nlohmann::json j;
      for (const Half& h : halves) j[bench::protocol_name(h.protocol)][kind_key(h.kind)] = kind_json(h.result);
      j["restart_after"] = s.search.restart_after;
      std::ofstream(json_path) << nlohmann::json{{"protocols", j}}.dump(2) << "\n";
    }
    return 0;
  }
  auto evals_text = [](const KindResult& k) {
    const auto [lo, hi] = std::minmax_element(k.evaluations.begin(), k.evaluations.end());
    return k.evaluations.empty() ? std::string("-")
                                 : std::to_string(*lo) + (*lo == *hi ? "" : ".." + std::to_string(*hi));
  };
  const std::string restart_text =
      s.search.restart_after
          ? ", an island restarted after " + std::to_string(s.search.restart_after) + " generations without improvement"
          : std::string();
  nlohmann::json protocols_json;
  for (std::size_t pi = 0; pi < protocols.size(); ++pi) {
    const Protocol protocol = protocols[pi];
    const KindResult &sp = halves[2 * pi].result, &ga = halves[2 * pi + 1].result;
    const bench::RunStats a = run_stats(sp.test_errors), b = run_stats(ga.test_errors);
    if (pi > 0) std::printf("\n");
    if (protocol == Protocol::thesis)
      std::printf("### Thesis protocol: every image a %dx%d centre crop\n\n", size.width, size.height);
    else
      std::printf(
          "### Covering protocol: the training images whole, scaled to %dx%d; the test images as in the thesis "
          "protocol\n\n",
          size.width, size.height);
    std::printf("Mean absolute pixel error on the 6 test images (lower is better)\n\n");
    std::printf("| approach | salt and pepper | Gaussian |\n|---|---|---|\n");
    std::printf("| **cgpip CGP-IP (average)** | **%.2f** | **%.2f** |\n", a.mean, b.mean);
    std::printf("| cgpip CGP-IP (std. dev.) | %.2f | %.2f |\n", a.sd, b.sd);
    std::printf("| cgpip CGP-IP (best) | %.2f | %.2f |\n", a.min, b.min);
    std::printf("| cgpip runs x evaluations | %zu x %s | %zu x %s |\n", sp.test_errors.size(), evals_text(sp).c_str(),
                ga.test_errors.size(), evals_text(ga).c_str());
    std::printf("| thesis CGP-IP (average) | 0.57 | 11.00 |\n| thesis CGP-IP (std. dev.) | 0.16 | 0.53 |\n");
    std::printf("| thesis CGP-IP (best) | 0.41 | 9.58 |\n| thesis: CGP on GPU (average) | 0.39 | n/a |\n");
    std::printf("| thesis: CGP on FPGA (best) | 0.48 | 6.43 |\n| thesis: IRCGP (best) | n/a | 6.32 |\n");
    std::printf("| thesis: ECGP (best) | n/a | 6.32 |\n");
    for (const KindResult* k : {&sp, &ga})
      for (const Baseline& bl : k->base) {
        char v[32];
        std::snprintf(v, sizeof v, "%.2f", bl.test);
        const std::string label = (bl.name.starts_with("noisy") ? "" : "OpenCV ") + bl.name +
                                  (bl.params.empty() ? "" : " (" + bl.params + ")");
        if (k->kind == Noise::salt_pepper)
          std::printf("| %s | %s | |\n", label.c_str(), v);
        else
          std::printf("| %s | | %s |\n", label.c_str(), v);
      }
    char images[160];
    if (protocol == Protocol::thesis)
      std::snprintf(images, sizeof images, "grey, centre crop %dx%d", size.width, size.height);
    else
      std::snprintf(images, sizeof images,
                    "grey; training images whole, scaled to %dx%d (INTER_AREA); test images centre crop %dx%d",
                    size.width, size.height, size.width, size.height);
    std::printf(
        "\nsettings: images %s (%s), train %s %s %s %s, test %s %s %s %s %s %s; clean pixels above %d: %.2f%% of "
        "the training pixels, %.2f%% of the test pixels; noise seed %llu (cgpip::Rng); %d island(s) a run, graph "
        "length 50, MAE fitness, run seeds 1..%d, budget %llu evaluations (salt and pepper) and %llu (Gaussian) a "
        "run%s; baseline parameters chosen on the training images\n",
        dataset.c_str(), images, kImages[0].c_str(), kImages[1].c_str(), kImages[2].c_str(), kImages[3].c_str(),
        kImages[4].c_str(), kImages[5].c_str(), kImages[6].c_str(), kImages[7].c_str(), kImages[8].c_str(),
        kImages[9].c_str(), kBright, 100 * bright[pi].train, 100 * bright[pi].test,
        static_cast<unsigned long long>(noise_seed), s.islands, runs,
        static_cast<unsigned long long>(s.stop.max_evaluations),
        static_cast<unsigned long long>(gaussian_max_evaluations), restart_text.c_str());

    nlohmann::json& j = protocols_json[bench::protocol_name(protocol)];
    j["settings"] = {
        {"dataset", dataset},
        {"size", {size.width, size.height}},
        {"protocol", bench::protocol_name(protocol)},
        {"train_image_preparation", protocol == Protocol::thesis ? "centre crop" : "whole, scaled (INTER_AREA)"},
        {"test_image_preparation", "centre crop"},
        {"clean_fraction_above_" + std::to_string(kBright), {{"train", bright[pi].train}, {"test", bright[pi].test}}},
        {"train_images", std::vector<std::string>(kImages.begin(), kImages.begin() + kTrain)},
        {"test_images", std::vector<std::string>(kImages.begin() + kTrain, kImages.begin() + kTrain + kTest)},
        {"noise_seed", noise_seed},
        {"islands", s.islands},
        {"restart_after", s.search.restart_after},
        {"graph_length", s.graph_length},
        {"max_evaluations", {{"salt_and_pepper", s.stop.max_evaluations}, {"gaussian", gaussian_max_evaluations}}},
        {"runs", runs}};
    for (const KindResult* k : {&sp, &ga}) j[kind_key(k->kind)] = kind_json(*k);
    j["thesis_table_3_1"] = {{"salt_and_pepper",
                              {{"cgpip_mean", 0.57},
                               {"cgpip_std_dev", 0.16},
                               {"cgpip_best", 0.41},
                               {"cgp_gpu_mean", 0.39},
                               {"cgp_fpga_best", 0.48}}},
                             {"gaussian",
                              {{"cgpip_mean", 11.00},
                               {"cgpip_std_dev", 0.53},
                               {"cgpip_best", 9.58},
                               {"cgp_fpga_best", 6.43},
                               {"ircgp_best", 6.32},
                               {"ecgp_best", 6.32}}}};
  }
  if (!json_path.empty()) std::ofstream(json_path) << nlohmann::json{{"protocols", protocols_json}}.dump(2) << "\n";
  return 0;
}
