#include <iostream>

#include <opencv2/imgcodecs.hpp>

#include "cgpip/datasets/planes.hpp"
#include "cgpip/genome/genome_json.hpp"
#include "cgpip/genome/interpreter.hpp"
#include "cgpip/training/detections.hpp"
#include "commands.hpp"

namespace cgpip {

namespace {

struct ApplyArgs {
  std::string genome;
  std::vector<std::string> images;
  std::string out = "detections";
};

void run(const ApplyArgs& args) {
  const Detector detector = load_detector(args.genome).detector;
  const Genome& genome = detector.genome;
  const Phenotype program = decode(genome);
  for (const std::string& file : args.images) {
    const cv::Mat frame = cv::imread(file, cv::IMREAD_UNCHANGED);
    if (frame.empty()) throw std::runtime_error(file + ": cannot read the image");
    const cv::Mat frame8 = to_8bit_frame(frame);
    const std::vector<cv::Mat> planes = frame_to_planes(frame8);
    if (static_cast<int>(planes.size()) != genome.input_count)
      throw std::runtime_error(file + ": gives " + std::to_string(planes.size()) + " planes, the genome reads " +
                               std::to_string(genome.input_count));
    const std::string name = std::filesystem::path(file).stem().string();
    if (detector.binary())
      write_detection(args.out, name, frame8, detect(detector, program, planes));
    else
      write_filtered(args.out, name, run_program(program, planes));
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
  cmd->callback([args] { run(*args); });
}

}  // namespace cgpip
