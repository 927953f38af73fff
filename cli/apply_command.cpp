#include <iostream>
#include <optional>

#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

#include "cgpip/datasets/planes.hpp"
#include "cgpip/genome/genome_json.hpp"
#include "cgpip/genome/interpreter.hpp"
#include "cgpip/image_input/read_image.hpp"
#include "cgpip/instances/label_instances.hpp"
#include "cgpip/training/detections.hpp"
#include "commands.hpp"

namespace cgpip {

namespace {

struct ApplyArgs {
  std::string genome;
  std::vector<std::string> images;
  std::string out = "detections";
  std::string instances;  // empty: masks only
};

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
  const Detector detector = load_detector(args.genome).detector;
  const Genome& genome = detector.genome;
  const Phenotype program = decode(genome);
  std::optional<instances::InstanceMethod> method;
  if (!args.instances.empty()) {
    method = instances::parse_instance_method(args.instances);
    if (!method) throw UsageError("--instances must be components or watershed, got '" + args.instances + "'");
    if (!detector.binary()) throw UsageError("--instances needs a detector that makes masks (mcc), not a filter");
  }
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
      const cv::Mat mask = detect(detector, program, planes);
      write_detection(args.out, name, frame8, mask);
      if (method) {
        std::cout << name << ": " << write_instances(args.out, name, mask, *method) << " objects\n";
        continue;
      }
    } else {
      write_filtered(args.out, name, run_program(program, planes));
    }
    std::cout << name << "\n";
  }
  std::cout << "results: " << std::filesystem::absolute(args.out).string() << "\n";
}

}  // namespace

void add_apply_command(CLI::App& app) {
  auto args = std::make_shared<ApplyArgs>();
  auto* cmd = app.add_subcommand("apply", "Run an evolved detector on new images; writes masks/ and overlays/");
  cmd->add_option("GENOME", args->genome, "best.json of a training run")->required()->check(CLI::ExistingFile);
  cmd->add_option("IMAGES", args->images, "Images to process")->required()->check(CLI::ExistingFile);
  cmd->add_option("--out", args->out, "Output folder")->capture_default_str();
  cmd->add_option("--instances", args->instances,
                  "Also split each mask into objects and write instances/NAME.png (16-bit labels) and the count: "
                  "components, or watershed (splits touching objects, e.g. cells)")
      ->check(CLI::IsMember({"components", "watershed"}));
  cmd->callback([args] { run(*args); });
}

}  // namespace cgpip
