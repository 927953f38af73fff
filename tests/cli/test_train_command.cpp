#include <catch2/catch.hpp>
#include <cstdio>

#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "cgpip/datasets/demo_scenes.hpp"
#include "support/run_cgpip.hpp"
#include "support/temp_dir.hpp"

using namespace cgpip;
using namespace cgpip::test;
namespace fs = std::filesystem;

namespace {

std::size_t files_in(const fs::path& dir) {
  std::size_t n = 0;
  for (const auto& e : fs::directory_iterator(dir)) n += e.is_regular_file();
  return n;
}

// Demo scenes in dir/scenes: `train` training and `validation` validation images of `size`.
void write_scenes(const fs::path& dir, int train, int validation, cv::Size size) {
  DemoSceneOptions scenes;
  scenes.train = train;
  scenes.validation = validation;
  scenes.size = size;
  write_demo_scenes(dir / "scenes", scenes);
}

}  // namespace

TEST_CASE("cgpip train writes its results, and one island with one seed gives the same best.json") {
  TempDir tmp("train");
  write_scenes(tmp.path(), 3, 2, {160, 120});
  const std::string common =
      "train '" + (tmp.path() / "scenes").string() + "' --islands 1 --max-evals 400 --seed 3 --no-progress";
  const CommandResult a = run_cgpip(common + " --out '" + (tmp.path() / "a").string() + "'");
  REQUIRE(a.status == 0);
  CHECK_THAT(a.output, Catch::Contains("results: "));
  const CommandResult b = run_cgpip(common + " --out '" + (tmp.path() / "b").string() + "'");
  REQUIRE(b.status == 0);
  const std::string best = read_file(tmp.path() / "a" / "best.json");
  REQUIRE_FALSE(best.empty());
  CHECK(best == read_file(tmp.path() / "b" / "best.json"));
  // --no-early-rejection reaches the islands, and changes the work done, not the run.
  const CommandResult c = run_cgpip(common + " --no-early-rejection --out '" + (tmp.path() / "c").string() + "'");
  REQUIRE(c.status == 0);
  CHECK(best == read_file(tmp.path() / "c" / "best.json"));
  const auto evaluator_of = [&](const char* run) {
    return nlohmann::json::parse(read_file(tmp.path() / run / "summary.json"))["evaluator"];
  };
  CHECK(evaluator_of("a")["programs_rejected_early"].get<long>() > 0);
  CHECK(evaluator_of("c")["programs_rejected_early"].get<long>() == 0);
  CHECK(evaluator_of("c")["images_skipped"].get<long>() == 0);

  const auto summary = nlohmann::json::parse(read_file(tmp.path() / "a" / "summary.json"));
  CHECK(summary["evaluations"].get<int>() >= 400);
  CHECK(summary["dataset"]["training_images"] == 3);
  CHECK(summary["dataset"]["validation_images"] == 2);
  const double mcc = summary["validation"]["mcc"];
  CHECK(mcc >= -1.0);
  CHECK(mcc <= 1.0);
  const auto& t = summary["validation"];
  CHECK(t["tp"].get<long>() + t["fp"].get<long>() + t["tn"].get<long>() + t["fn"].get<long>() == 2 * 160 * 120);
  CHECK(summary["training"]["fitness"].get<double>() ==
        Approx(1.0 - std::abs(summary["training"]["mcc"].get<double>())));

  const std::string history = read_file(tmp.path() / "a" / "history.csv");
  CHECK(std::count(history.begin(), history.end(), '\n') >= 10);  // a sync every 40 evaluations
  CHECK(files_in(tmp.path() / "a" / "masks") == 2);
  CHECK(files_in(tmp.path() / "a" / "overlays") == 2);
  const cv::Mat mask = cv::imread((tmp.path() / "a" / "masks" / "scene_03.png").string(), cv::IMREAD_UNCHANGED);
  REQUIRE(mask.type() == CV_8UC1);
  CHECK(cv::countNonZero((mask != 0) & (mask != 255)) == 0);

  SECTION("cgpip apply reproduces the validation masks of the run") {
    const fs::path image = tmp.path() / "scenes" / "validation" / "images" / "scene_03.png";
    const CommandResult r = run_cgpip("apply '" + (tmp.path() / "a" / "best.json").string() + "' '" + image.string() +
                                      "' --out '" + (tmp.path() / "applied").string() + "'");
    REQUIRE(r.status == 0);
    const cv::Mat applied =
        cv::imread((tmp.path() / "applied" / "masks" / "scene_03.png").string(), cv::IMREAD_UNCHANGED);
    REQUIRE(applied.size() == mask.size());
    CHECK(cv::countNonZero(applied != mask) == 0);
  }

  SECTION("cgpip apply --masks scores each image against its own mask, as the run scored its validation images") {
    const fs::path val = tmp.path() / "scenes" / "validation";
    const fs::path out = tmp.path() / "scored";
    const CommandResult r =
        run_cgpip("apply '" + (tmp.path() / "a" / "best.json").string() + "' '" +
                  (val / "images" / "scene_03.png").string() + "' '" + (val / "images" / "scene_04.png").string() +
                  "' --masks '" + (val / "masks").string() + "' --out '" + out.string() + "'");
    INFO(r.output);
    REQUIRE(r.status == 0);
    const auto scores = nlohmann::json::parse(read_file(out / "scores.json"));
    REQUIRE(scores["images"].size() == 2);
    long tp = 0, fp = 0, tn = 0, fn = 0;
    for (const auto& image : scores["images"]) {
      const std::string name = image["name"];
      // Each image's counts are those of the mask written for it against the true mask.
      const cv::Mat found = cv::imread((out / "masks" / (name + ".png")).string(), cv::IMREAD_GRAYSCALE) > 0;
      const cv::Mat truth = cv::imread((val / "masks" / (name + ".png")).string(), cv::IMREAD_GRAYSCALE) > 0;
      CHECK(image["tp"].get<long>() == cv::countNonZero(found & truth));
      CHECK(image["fp"].get<long>() == cv::countNonZero(found & ~truth));
      CHECK(image["fn"].get<long>() == cv::countNonZero(~found & truth));
      tp += image["tp"].get<long>(), fp += image["fp"].get<long>(), tn += image["tn"].get<long>(),
          fn += image["fn"].get<long>();
      char line[64];
      std::snprintf(line, sizeof line, "%s: MCC %.3f", name.c_str(), image["mcc"].get<double>());
      CHECK_THAT(r.output, Catch::Contains(line));
    }
    // Pooled over the two validation images, the counts are the run's own validation score.
    CHECK(tp == t["tp"].get<long>());
    CHECK(fp == t["fp"].get<long>());
    CHECK(tn == t["tn"].get<long>());
    CHECK(fn == t["fn"].get<long>());
    CHECK(scores["mcc"].get<double>() == Approx(mcc).margin(1e-12));
    CHECK(scores["mcc_low"].get<double>() <= scores["mcc_high"].get<double>());
    CHECK_THAT(r.output, Catch::Contains("over 2 images"));

    // An image without a mask of its name, and a mask of another size, are refused by name.
    const CommandResult missing =
        run_cgpip("apply '" + (tmp.path() / "a" / "best.json").string() + "' '" +
                  (tmp.path() / "scenes" / "images" / "scene_00.png").string() + "' --masks '" +
                  (val / "masks").string() + "' --out '" + (tmp.path() / "m").string() + "'");
    CHECK(missing.status != 0);
    CHECK_THAT(missing.output, Catch::Contains("no mask named scene_00"));
    fs::create_directories(tmp.path() / "small");
    cv::imwrite((tmp.path() / "small" / "scene_03.png").string(), cv::Mat(10, 10, CV_8UC1, cv::Scalar(255)));
    const CommandResult small = run_cgpip(
        "apply '" + (tmp.path() / "a" / "best.json").string() + "' '" + (val / "images" / "scene_03.png").string() +
        "' --masks '" + (tmp.path() / "small").string() + "' --out '" + (tmp.path() / "s").string() + "'");
    CHECK(small.status != 0);
    CHECK_THAT(small.output, Catch::Contains("10x10, but its image"));
  }

  SECTION("cgpip apply --instances labels the objects of the mask and counts them") {
    const fs::path image = tmp.path() / "scenes" / "validation" / "images" / "scene_03.png";
    const CommandResult r = run_cgpip("apply '" + (tmp.path() / "a" / "best.json").string() + "' '" + image.string() +
                                      "' --instances components --out '" + (tmp.path() / "inst").string() + "'");
    REQUIRE(r.status == 0);
    const cv::Mat labels =
        cv::imread((tmp.path() / "inst" / "instances" / "scene_03.png").string(), cv::IMREAD_UNCHANGED);
    REQUIRE(labels.type() == CV_16UC1);
    // Labelled exactly where the mask is, and as many labels as the count printed.
    CHECK(cv::countNonZero((labels != 0) != (mask != 0)) == 0);
    double most = 0;
    cv::minMaxLoc(labels, nullptr, &most);
    cv::Mat components;
    CHECK(static_cast<int>(most) == cv::connectedComponents(mask != 0, components, 8) - 1);
    CHECK_THAT(r.output, Catch::Contains("scene_03: " + std::to_string(static_cast<int>(most)) + " objects"));
    CHECK(run_cgpip("apply '" + (tmp.path() / "a" / "best.json").string() + "' '" + image.string() +
                    "' --instances blobs")
              .status != 0);
  }
}

TEST_CASE("cgpip train --objectives quality,time writes a front, and cgpip export --max-ms picks from it") {
  TempDir tmp("front");
  write_scenes(tmp.path(), 3, 2, {96, 72});
  const fs::path run = tmp.path() / "run";
  const CommandResult t = run_cgpip("train '" + (tmp.path() / "scenes").string() + "' --islands 1 --max-evals 1500 " +
                                    "--seed 4 --no-progress --objectives quality,time --out '" + run.string() + "'");
  REQUIRE(t.status == 0);
  const auto front = nlohmann::json::parse(read_file(run / "front.json"));
  const auto& entries = front["entries"];
  REQUIRE(entries.size() >= 2);
  // The independent reference: the fittest entry measured within the budget, by reading the file.
  double slowest = 0;
  for (const auto& e : entries) slowest = std::max(slowest, e["measured_ms"].get<double>());
  const double budget = entries[entries.size() / 2]["measured_ms"].get<double>() + 1e-6;
  std::size_t expected = 0;
  for (std::size_t i = 0; i < entries.size(); ++i) {
    const auto& e = entries[i];
    if (e["measured_ms"].get<double>() > budget) continue;
    const auto& b = entries[expected];
    if (b["measured_ms"].get<double>() > budget || e["training_fitness"] < b["training_fitness"] ||
        (e["training_fitness"] == b["training_fitness"] && e["measured_ms"] < b["measured_ms"]))
      expected = i;
  }
  char text[32];
  std::snprintf(text, sizeof text, "%.6f", budget);
  const CommandResult x = run_cgpip("export '" + (run / "best.json").string() + "' --max-ms " + text + " --out '" +
                                    (tmp.path() / "x").string() + "'");
  REQUIRE(x.status == 0);
  CHECK_THAT(x.output,
             Catch::Contains("point " + std::to_string(expected + 1) + " of " + std::to_string(entries.size())));
  CHECK_THAT(read_file(tmp.path() / "x" / "report.html"), Catch::Contains("Quality against time"));

  const CommandResult none = run_cgpip("export '" + (run / "best.json").string() + "' --max-ms 0.000001");
  CHECK(none.status != 0);
  CHECK_THAT(none.output, Catch::Contains("the fastest measured"));
  // A run without the objective has no front to pick from, and says so; nor has a vote, whose members each had one.
  const CommandResult plain = run_cgpip("train '" + (tmp.path() / "scenes").string() + "' --islands 1 --max-evals " +
                                        "100 --vote 1 --no-progress --out '" + (tmp.path() / "plain").string() + "'");
  REQUIRE(plain.status == 0);
  const CommandResult missing = run_cgpip("export '" + (tmp.path() / "plain" / "best.json").string() + "' --max-ms 5");
  CHECK(missing.status != 0);
  CHECK_THAT(missing.output, Catch::Contains("--objectives quality,time"));
  const CommandResult voted = run_cgpip("train '" + (tmp.path() / "scenes").string() + "' --islands 1 --max-evals " +
                                        "100 --no-progress --out '" + (tmp.path() / "voted").string() + "'");
  REQUIRE(voted.status == 0);
  const CommandResult of_vote = run_cgpip("export '" + (tmp.path() / "voted" / "best.json").string() + "' --max-ms 5");
  CHECK(of_vote.status != 0);
  CHECK_THAT(of_vote.output, Catch::Contains("is a vote of 4 detectors, which has none"));
  // Any other objective is refused by name, before any training.
  const CommandResult speed =
      run_cgpip("train '" + (tmp.path() / "scenes").string() + "' --objectives speed --no-progress --out '" +
                (tmp.path() / "speed").string() + "'");
  CHECK(speed.status != 0);
  CHECK_THAT(speed.output, Catch::Contains("--objectives must be quality or quality,time, got 'speed'"));
  CHECK_FALSE(fs::exists(tmp.path() / "speed" / "best.json"));
}

TEST_CASE("without a validation folder, cgpip train holds out half of the images that --prefix takes") {
  TempDir tmp("prefix");
  write_scenes(tmp.path(), 12, 0, {96, 72});  // scene_00 .. scene_11, no validation/
  REQUIRE_FALSE(fs::exists(tmp.path() / "scenes" / "validation"));
  const auto split_of = [&](const std::string& extra, const char* out) {
    const CommandResult r = run_cgpip("train " + q(tmp.path() / "scenes") + " --islands 1 --max-evals 50 --vote 1 " +
                                      "--no-progress --no-export" + extra + " --out " + q(tmp.path() / out));
    INFO(r.output);
    REQUIRE(r.status == 0);
    const auto d = nlohmann::json::parse(read_file(tmp.path() / out / "summary.json"))["dataset"];
    return std::pair{d["training_images"].get<int>(), d["validation_images"].get<int>()};
  };
  CHECK(split_of("", "all") == std::pair{6, 6});
  // scene_00 .. scene_09: half of those ten, not of the folder's twelve.
  CHECK(split_of(" --prefix scene_0", "prefixed") == std::pair{5, 5});
  CHECK(split_of(" --prefix scene_0 --validation-count 2", "counted") == std::pair{8, 2});
}

TEST_CASE("cgpip train --parsimony-price reaches the islands' search, and needs parsimony") {
  TempDir tmp("price");
  write_scenes(tmp.path(), 2, 1, {96, 72});
  const std::string common = "train " + q(tmp.path() / "scenes") + " --islands 1 --max-evals 200 --no-progress";
  const CommandResult r = run_cgpip(common + " --parsimony-price 0.002 --out " + q(tmp.path() / "a"));
  REQUIRE(r.status == 0);
  const auto search = nlohmann::json::parse(read_file(tmp.path() / "a" / "summary.json"))["settings"]["search"];
  CHECK(search["parsimony_price"].get<double>() == 0.002);
  CHECK_THAT(search["described"].get<std::string>(), Catch::Contains("parsimony at 0.002 an operation"));

  const CommandResult off = run_cgpip(common + " --parsimony off --parsimony-price 0.002 --out " + q(tmp.path() / "b"));
  CHECK(off.status != 0);
  CHECK_THAT(off.output, Catch::Contains("--parsimony on"));
  CHECK_FALSE(fs::exists(tmp.path() / "b" / "best.json"));
  CHECK(run_cgpip(common + " --parsimony-price 0.5 --out " + q(tmp.path() / "c")).status != 0);
}

TEST_CASE("cgpip refuses bad input with a message naming the cause") {
  TempDir tmp("bad");
  SECTION("a missing dataset folder") {
    const CommandResult r = run_cgpip("train '" + (tmp.path() / "nothing").string() + "'");
    CHECK(r.status != 0);
    CHECK_THAT(r.output, Catch::Contains("nothing"));
  }
  SECTION("an image without its mask") {
    DemoSceneOptions scenes;
    scenes.train = 2;
    scenes.validation = 0;
    scenes.size = {64, 48};
    write_demo_scenes(tmp.path() / "s", scenes);
    fs::remove(tmp.path() / "s" / "masks" / "scene_01.png");
    const CommandResult r = run_cgpip("train '" + (tmp.path() / "s").string() + "' --max-evals 10 --no-progress");
    CHECK(r.status != 0);
    CHECK_THAT(r.output, Catch::Contains("scene_01"));
  }
  SECTION("a corrupt genome") {
    std::ofstream(tmp.path() / "g.json")
        << R"({"format":"cgpip-genome","version":1,"input_count":7,"threshold":5,)"
        << R"("nodes":[{"function":"nope","connections":[1,1],"p0":0,"p1":0,"p2":0,"frequency":0,"orientation":0}]})";
    cv::imwrite((tmp.path() / "x.png").string(), cv::Mat(8, 8, CV_8UC3, cv::Scalar(1, 2, 3)));
    const CommandResult r =
        run_cgpip("apply '" + (tmp.path() / "g.json").string() + "' '" + (tmp.path() / "x.png").string() + "'");
    CHECK(r.status != 0);
    CHECK_THAT(r.output, Catch::Contains("nodes[0].function") && Catch::Contains("nope"));
  }
  SECTION("an unknown option") {
    const CommandResult r = run_cgpip("train --islandz 3");
    CHECK(r.status != 0);
  }
}

TEST_CASE("cgpip train votes by default, and the vote goes through export, apply and deploy as one detector does") {
  TempDir tmp("train_vote");
  write_scenes(tmp.path(), 3, 2, {96, 72});
  const std::string scenes = "'" + (tmp.path() / "scenes").string() + "'";
  const auto version_of = [&](const std::string& run) {
    return nlohmann::json::parse(read_file(tmp.path() / run / "best.json"))["version"].get<int>();
  };
  const CommandResult voted = run_cgpip("train " + scenes + " --islands 1 --max-evals 400 --no-progress --out '" +
                                        (tmp.path() / "v").string() + "'");
  REQUIRE(voted.status == 0);
  CHECK_THAT(voted.output, Catch::Contains("shared by a vote of 4 searches (at least 2 must mark a pixel)"));
  CHECK(version_of("v") == 3);
  // The thesis' preset and --vote 1 train one detector, as before votes.
  REQUIRE(run_cgpip("train " + scenes +
                    " --islands 1 --max-evals 100 --preset thesis --no-progress --no-export --out '" +
                    (tmp.path() / "t").string() + "'")
              .status == 0);
  CHECK(version_of("t") == 2);
  REQUIRE(run_cgpip("train " + scenes + " --islands 1 --max-evals 100 --vote 1 --no-progress --no-export --out '" +
                    (tmp.path() / "one").string() + "'")
              .status == 0);
  CHECK(version_of("one") == 2);
  const CommandResult quorum =
      run_cgpip("train " + scenes + " --vote 3 --quorum 4 --max-evals 10 --out '" + (tmp.path() / "q").string() + "'");
  CHECK(quorum.status != 0);
  CHECK_THAT(quorum.output, Catch::Contains("quorum 4 of a vote of 3"));

  // apply scores the vote's masks; their counts are the training run's validation counts.
  const fs::path v = tmp.path() / "v";
  const CommandResult applied = run_cgpip(
      "apply '" + (v / "best.json").string() + "' '" + (tmp.path() / "scenes" / "validation" / "images").string() +
      "'/*.png --masks '" + (tmp.path() / "scenes" / "validation" / "masks").string() + "' --out '" +
      (tmp.path() / "applied").string() + "'");
  REQUIRE(applied.status == 0);
  const nlohmann::json summary = nlohmann::json::parse(read_file(v / "summary.json"));
  const nlohmann::json scores = nlohmann::json::parse(read_file(tmp.path() / "applied" / "scores.json"));
  long long tp = 0, fp = 0;
  for (const auto& image : scores["images"]) tp += image["tp"].get<long long>(), fp += image["fp"].get<long long>();
  CHECK(tp == summary["validation"]["tp"].get<long long>());
  CHECK(fp == summary["validation"]["fp"].get<long long>());

  // The plugin of the vote's export matches the interpreter's vote on every pixel.
  const CommandResult deployed = run_cgpip("deploy '" + v.string() + "' --timing 0");
  INFO(deployed.output);
  REQUIRE(deployed.status == 0);
  CHECK_THAT(deployed.output, Catch::Contains("matches the interpreter running"));
  const CommandResult icvision = run_cgpip("export '" + (v / "best.json").string() + "' --target icvision --out '" +
                                           (tmp.path() / "ic").string() + "'");
  CHECK(icvision.status != 0);
  CHECK_THAT(icvision.output, Catch::Contains("an icVision filter is one evolved program"));
}
