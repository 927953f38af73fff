#include <algorithm>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <map>
#include <optional>
#include <sstream>

#include <nlohmann/json.hpp>

#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

#include "cgpip/datasets/dataset.hpp"
#include "cgpip/datasets/planes.hpp"
#include "cgpip/genome/genome_json.hpp"
#include "cgpip/genome/interpreter.hpp"
#include "cgpip/image_input/read_image.hpp"
#include "cgpip/instances/label_instances.hpp"
#include "cgpip/island/fitness.hpp"
#include "cgpip/island/score_interval.hpp"
#include "cgpip/training/detections.hpp"
#include "commands.hpp"

namespace cgpip {

namespace {

struct ApplyArgs {
  std::string genome;
  std::vector<std::string> images;
  std::string out = "detections";
  std::string instances;  // empty: masks only
  std::string masks;      // a folder of true masks by image stem: score each detection against its own
};

// The true mask of `image` in the folder, by stem, as a dataset pairs them: 0/255, any non-zero pixel the object.
cv::Mat true_mask(const std::map<std::string, std::filesystem::path>& masks, const std::string& image,
                  const std::string& folder, cv::Size size) {
  const std::string stem = std::filesystem::path(image).stem().string();
  const auto it = masks.find(stem);
  if (it == masks.end()) throw std::runtime_error(image + ": no mask named " + stem + ".* in " + folder);
  cv::Mat mask;
  try {
    mask = image_input::read_image_file(it->second.string(), cv::IMREAD_GRAYSCALE);
  } catch (const image_input::ImageFileError& e) {
    throw std::runtime_error(it->second.string() + ": " + e.what());
  }
  if (mask.size() != size)
    throw std::runtime_error(it->second.string() + ": " + std::to_string(mask.cols) + "x" + std::to_string(mask.rows) +
                             ", but its image " + image + " is " + std::to_string(size.width) + "x" +
                             std::to_string(size.height));
  return mask > 0;
}

// How the detector did on images it was not trained on: each image's MCC, the pooled MCC and how far other images
// like them could move it (island/score_interval.hpp); also written to DIR/scores.json.
void report_scores(const std::filesystem::path& dir, const std::vector<std::string>& names,
                   const std::vector<Confusion>& scores) {
  Confusion pooled;
  nlohmann::json images = nlohmann::json::array();
  for (std::size_t i = 0; i < scores.size(); ++i) {
    pooled += scores[i];
    images.push_back({{"name", names[i]},
                      {"mcc", scores[i].mcc()},
                      {"tp", scores[i].tp},
                      {"fp", scores[i].fp},
                      {"tn", scores[i].tn},
                      {"fn", scores[i].fn}});
  }
  const ScoreInterval interval = mcc_interval(scores);
  const auto worst = std::min_element(scores.begin(), scores.end(),
                                      [](const Confusion& a, const Confusion& b) { return a.mcc() < b.mcc(); });
  std::ostringstream line;
  line << std::fixed << std::setprecision(3) << "MCC " << pooled.mcc() << " over " << scores.size()
       << " images (95% of it in " << interval.low << ".." << interval.high
       << " with other images like them, drawn again from these); worst "
       << names[static_cast<std::size_t>(worst - scores.begin())] << " (" << worst->mcc() << ")\n";
  std::cout << line.str();
  const nlohmann::json j = {{"mcc", pooled.mcc()},       {"accuracy", pooled.accuracy()},   {"mcc_low", interval.low},
                            {"mcc_high", interval.high}, {"resamples", interval.resamples}, {"images", images}};
  std::ofstream out(dir / "scores.json");
  out << j.dump(2) << "\n";
  if (!out) throw std::runtime_error("cannot write " + (dir / "scores.json").string());
}

// DIR/instances/NAME.png: the objects of the mask, one label each (16 bit, 0 background), for counting.
std::size_t write_instances(const std::filesystem::path& dir, const std::string& name, const cv::Mat& mask,
                            instances::InstanceMethod method) {
  const cv::Mat labels = instances::label_instances(mask, method);
  double most = 0;
  cv::minMaxLoc(labels, nullptr, &most);
  if (most > 65535)
    throw std::runtime_error(name + ": " + std::to_string(static_cast<long>(most)) +
                             " objects, more than a 16-bit label image holds");
  cv::Mat labels16;
  labels.convertTo(labels16, CV_16U);
  std::filesystem::create_directories(dir / "instances");
  const std::string file = (dir / "instances" / (name + ".png")).string();
  if (!cv::imwrite(file, labels16)) throw std::runtime_error("cannot write " + file);
  return static_cast<std::size_t>(most);
}

void run(const ApplyArgs& args) {
  // A file of one detector is the vote of that one, and gives what it gives.
  const Vote detector = load_vote(args.genome).vote;
  const Genome& genome = detector.members.front().genome;
  const std::vector<Phenotype> programs = decode(detector);
  std::optional<instances::InstanceMethod> method;
  if (!args.instances.empty()) {
    method = instances::parse_instance_method(args.instances);
    if (!method) throw UsageError("--instances must be components or watershed, got '" + args.instances + "'");
    if (!detector.binary()) throw UsageError("--instances needs a detector that makes masks (mcc), not a filter");
  }
  std::optional<std::map<std::string, std::filesystem::path>> masks;
  if (!args.masks.empty()) {
    if (!detector.binary()) throw UsageError("--masks scores masks; this detector is a filter (mae), not a detector");
    try {
      masks = image_files_by_stem(args.masks);
    } catch (const DatasetError& e) {
      throw std::runtime_error(std::string("--masks: ") + e.what());
    }
  }
  std::vector<std::string> scored;
  std::vector<Confusion> scores;
  for (const std::string& file : args.images) {
    cv::Mat frame;
    try {
      frame = image_input::read_image_file(file, cv::IMREAD_UNCHANGED);
    } catch (const image_input::ImageFileError& e) {
      throw std::runtime_error(file + ": " + e.what());
    }
    const cv::Mat frame8 = to_8bit_frame(frame);
    const std::vector<cv::Mat> planes = frame_to_planes(frame8);
    if (static_cast<int>(planes.size()) != genome.input_count)
      throw std::runtime_error(file + ": gives " + std::to_string(planes.size()) + " planes, the genome reads " +
                               std::to_string(genome.input_count));
    const std::string name = std::filesystem::path(file).stem().string();
    if (detector.binary()) {
      const cv::Mat mask = vote_result(detector, programs, planes);
      if (masks) {
        const cv::Mat truth = true_mask(*masks, file, args.masks, frame8.size());
        write_detection(args.out, name, frame8, mask, truth);
        scores.push_back(confusion_of_masks(mask, truth));
        scored.push_back(name);
        std::cout << name << ": MCC " << std::fixed << std::setprecision(3) << scores.back().mcc() << std::defaultfloat
                  << (method ? ", " : "\n");
        if (method) std::cout << write_instances(args.out, name, mask, *method) << " objects\n";
        continue;
      }
      write_detection(args.out, name, frame8, mask);
      if (method) {
        std::cout << name << ": " << write_instances(args.out, name, mask, *method) << " objects\n";
        continue;
      }
    } else {
      write_filtered(args.out, name, run_program(programs.front(), planes));
    }
    std::cout << name << "\n";
  }
  if (!scores.empty()) report_scores(args.out, scored, scores);
  std::cout << "results: " << std::filesystem::absolute(args.out).string() << "\n";
}

}  // namespace

void add_apply_command(CLI::App& app) {
  auto args = std::make_shared<ApplyArgs>();
  auto* cmd = app.add_subcommand("apply", "Run an evolved detector on new images; writes masks/ and overlays/");
  cmd->add_option("GENOME", args->genome, "best.json of a training run (a detector, or a vote of detectors)")
      ->required()
      ->check(CLI::ExistingFile);
  cmd->add_option("IMAGES", args->images, "Images to process")->required()->check(CLI::ExistingFile);
  cmd->add_option("--out", args->out, "Output folder")->capture_default_str();
  cmd->add_option("--instances", args->instances,
                  "Also split each mask into objects and write instances/NAME.png (16-bit labels) and the count: "
                  "components, or watershed (splits touching objects, e.g. cells)")
      ->check(CLI::IsMember({"components", "watershed"}));
  cmd->add_option("--masks", args->masks,
                  "A folder of the images' true masks, paired by name as in a dataset (NAME.png for NAME.jpg): "
                  "prints each image's MCC, the MCC over all of them with the range other images like them "
                  "could give, and writes scores.json; overlays then show misses and false alarms")
      ->check(CLI::ExistingDirectory);
  cmd->callback([args] { run(*args); });
}

}  // namespace cgpip
