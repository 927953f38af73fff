// `cgpip localise train|predict`: the learned 3D localiser of thesis section 3.5.

#include <cstdio>
#include <filesystem>
#include <iostream>
#include <string>
#include <vector>

#include "cgpip/datasets/image_size.hpp"
#include "cgpip/localise/localiser.hpp"
#include "cgpip/localise/samples.hpp"
#include "commands.hpp"

namespace cgpip {

namespace {

struct LocaliseTrainArgs {
  std::string samples;
  std::string out = "localiser.json";
  std::string image_size = "640x480";
  std::uint64_t seed = 1;
  int max_epochs = localise::MlpSettings{}.max_epochs;
  std::string output_limits = "table";
};

struct LocalisePredictArgs {
  std::string model;
  std::vector<double> values;  // xL yL xR yR, then the 9 joints
};

cv::Size image_size_option(const std::string& s) {
  const std::optional<cv::Size> size = parse_image_size(s);
  if (!size) throw UsageError("--image-size: expected WIDTHxHEIGHT such as 320x240, got '" + s + "'");
  return *size;
}

std::string mm(double x) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.2f", x);
  return buf;
}

std::string pad(const std::string& s, std::size_t width) {
  return s.size() >= width ? s + " " : s + std::string(width - s.size(), ' ');
}

void run_train(const LocaliseTrainArgs& args) {
  localise::LocaliserSettings settings;
  const cv::Size image = image_size_option(args.image_size);
  settings.image_width = image.width;
  settings.image_height = image.height;
  settings.seed = args.seed;
  settings.mlp.max_epochs = args.max_epochs;
  settings.output_limits_from_data = args.output_limits == "data";
  const std::vector<localise::Sample> samples = localise::read_samples(args.samples);
  if (samples.size() < 10)
    throw UsageError(args.samples + ": " + std::to_string(samples.size()) +
                     " samples; training needs at least 10 (the thesis had about 1000)");
  std::cerr << "cgpip: training 3 nets (13-10-1, learning rate " << settings.mlp.learning_rate << ", momentum "
            << settings.mlp.momentum << ") on " << samples.size() << " samples, at most " << settings.mlp.max_epochs
            << " epochs\n";
  localise::LocaliserReport report;
  const localise::Localiser model = localise::Localiser::train(samples, settings, &report);
  for (const std::string& w : report.warnings) std::cerr << "cgpip: warning: " << w << "\n";
  model.save(args.out);

  std::cout << report.samples << " samples from " << args.samples << ": " << report.train_count << " training, "
            << report.test_count << " test; images " << settings.image_width << "x" << settings.image_height
            << ", seed " << settings.seed << "\n\n";
  // The thesis reports the mean absolute error per axis on its held-out 20% (tables 3.8 and 3.10).
  const char* names[3] = {"X", "Y", "Z"};
  const char* thesis_2d[3] = {"5.40", "5.43", "-"};
  const char* thesis_3d[3] = {"15.9", "43.1", "37.3"};
  std::cout << pad("axis", 6) << pad("epochs", 8) << pad("test MAE", 10) << pad("test RMS", 10) << pad("train MAE", 11)
            << "| thesis MAE: " << pad("2D table", 10) << "3D Katana\n";
  for (int a = 0; a < 3; ++a) {
    const auto& t = report.training[a];
    std::cout << pad(names[a], 6) << pad(std::to_string(t.epochs) + (t.converged ? "" : "*"), 8)
              << pad(mm(report.test.axes[a].mae_mm), 10) << pad(mm(report.test.axes[a].rms_mm), 10)
              << pad(mm(report.train.axes[a].mae_mm), 11) << "|             " << pad(thesis_2d[a], 10) << thesis_3d[a]
              << "\n";
  }
  std::cout << "(millimetres";
  if (!report.training[0].converged || !report.training[1].converged || !report.training[2].converged)
    std::cout << "; * stopped at --max-epochs before the error converged";
  std::cout << ")\nmean Euclidean test error: " << mm(report.test.mean_euclidean_mm)
            << " mm (thesis, 2D table: 8.46 mm)\n";
  std::cout << "output limits (m):";
  for (int a = 0; a < 3; ++a)
    std::cout << " " << names[a] << " " << model.output_limits()[a].min << ".." << model.output_limits()[a].max;
  std::cout << "\nmodel: " << std::filesystem::absolute(args.out).string() << "\n";
}

void run_predict(const LocalisePredictArgs& args) {
  if (args.values.size() != 13)
    throw UsageError("localise predict: expected 13 numbers (xL yL xR yR and the 9 joints), got " +
                     std::to_string(args.values.size()));
  const localise::Localiser model = localise::Localiser::load(args.model);
  std::array<double, 4> pixels;
  std::array<double, 9> joints;
  for (int k = 0; k < 4; ++k) pixels[k] = args.values[k];
  for (int k = 0; k < 9; ++k) joints[k] = args.values[4 + k];
  localise::Localiser::Prediction p;
  try {
    p = model.predict_checked(pixels, joints);
  } catch (const std::invalid_argument& e) {
    throw UsageError(e.what());
  }
  for (int k = 0; k < localise::input_count; ++k) {
    if (!((p.clamped_mask >> k) & 1u)) continue;
    const auto& l = model.input_limits()[k];
    std::cerr << "cgpip: warning: " << localise::sample_columns[k] << " = " << args.values[k] << " is outside " << l.min
              << ".." << l.max << "; clamped\n";
  }
  char buf[96];
  std::snprintf(buf, sizeof buf, "%.4f %.4f %.4f\n", p.position.x(), p.position.y(), p.position.z());
  std::cout << buf;
}

}  // namespace

void add_localise_command(CLI::App& app) {
  auto* cmd = app.add_subcommand("localise",
                                 "Learn where objects are in 3D from both eyes and the robot's pose "
                                 "(thesis 3.5: one 13-10-1 MLP per axis)");
  cmd->require_subcommand(1);

  auto train = std::make_shared<LocaliseTrainArgs>();
  auto* t = cmd->add_subcommand("train", "Train on a samples CSV (80/20 split) and report the test error per axis");
  t->option_defaults()->multi_option_policy(CLI::MultiOptionPolicy::TakeLast);
  t->add_option("SAMPLES", train->samples,
                "CSV: xL,yL,xR,yR,neck0,neck1,neck2,eye0,eye1,eye2,torso0,torso1,torso2,X,Y,Z "
                "(pixels, degrees, metres)")
      ->required()
      ->check(CLI::ExistingFile);
  t->add_option("--out", train->out, "Model file (JSON)")->capture_default_str();
  t->add_option("--image-size", train->image_size, "Camera image size WxH: the pixel limits")->capture_default_str();
  t->add_option("--seed", train->seed, "Seed of the split, the initial weights and the sample order")
      ->capture_default_str();
  t->add_option(
       "--output-limits", train->output_limits,
       "Scale positions by thesis table 3.4 (widened where the data leaves it), or by the training data's range")
      ->capture_default_str()
      ->check(CLI::IsMember({"table", "data"}));
  t->add_option("--max-epochs", train->max_epochs, "Stop here if the error has not converged (thesis: ~1800)")
      ->capture_default_str()
      ->check(CLI::Range(1, 1000000));
  t->callback([train] { run_train(*train); });

  auto predict = std::make_shared<LocalisePredictArgs>();
  auto* p = cmd->add_subcommand("predict", "Print X Y Z (metres) for pixels in both eyes and the 9 joints (degrees)");
  p->add_option("MODEL", predict->model, "Model file from `cgpip localise train`")
      ->required()
      ->check(CLI::ExistingFile);
  p->add_option("VALUES", predict->values, "xL yL xR yR neck0 neck1 neck2 eye0 eye1 eye2 torso0 torso1 torso2")
      ->required()
      ->expected(13);
  p->callback([predict] { run_predict(*predict); });
}

}  // namespace cgpip
