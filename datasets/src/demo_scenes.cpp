#include "cgpip/datasets/demo_scenes.hpp"
#include "cgpip/datasets/dataset_writer.hpp"

#include "scene_layout.hpp"
#include "scene_noise.hpp"
#include "scene_objects.hpp"
#include "scene_table.hpp"

#include <opencv2/imgproc.hpp>

#include <cmath>
#include <fstream>
#include <stdexcept>
#include <string>
#include <system_error>

namespace cgpip {
namespace {

namespace fs = std::filesystem;
using detail::SceneRng;

struct Lighting {
  double gain, gradient, gradient_angle, vignette, noise;
  cv::Vec3d cast;  // BGR
};

Lighting pick_lighting(SceneRng& rng) {
  Lighting l{};
  l.gain = rng.uniform(0.6, 1.3);
  l.gradient = rng.uniform(0.05, 0.3);
  l.gradient_angle = rng.uniform(0, 6.283185307179586);
  l.vignette = rng.uniform(0.05, 0.2);
  l.noise = rng.uniform(1.5, 4.0);
  const double warm = rng.uniform(-0.05, 0.05);
  const double green = rng.uniform(-0.03, 0.03);
  l.cast = cv::Vec3d(1 - warm, 1 + green, 1 + warm);
  return l;
}

// The camera: light falloff, optics blur, colour cast, sensor noise, 8-bit quantisation.
cv::Mat expose(const cv::Mat& scene, const Lighting& l, SceneRng& rng) {
  cv::Mat soft;
  cv::GaussianBlur(scene, soft, cv::Size(3, 3), 0.6);
  cv::Mat frame(scene.size(), CV_8UC3);
  const double cx = scene.cols / 2.0, cy = scene.rows / 2.0, half = std::max(cx, cy);
  const double gx = std::cos(l.gradient_angle), gy = std::sin(l.gradient_angle);
  for (int y = 0; y < scene.rows; ++y) {
    const auto* in = soft.ptr<cv::Vec3f>(y);
    auto* out = frame.ptr<cv::Vec3b>(y);
    for (int x = 0; x < scene.cols; ++x) {
      const double dx = (x - cx) / half, dy = (y - cy) / half;
      const double light = l.gain * (1 + l.gradient * (dx * gx + dy * gy)) * (1 - l.vignette * (dx * dx + dy * dy));
      for (int c = 0; c < 3; ++c) {
        const double value = in[x][c] * light * l.cast[c] + l.noise * rng.gaussian();
        out[x][c] = cv::saturate_cast<std::uint8_t>(value);
      }
    }
  }
  return frame;
}

std::string scene_stem(std::size_t index, std::size_t total) {
  std::size_t digits = 2;
  for (std::size_t limit = 100; limit < total; limit *= 10) ++digits;
  std::string number = std::to_string(index);
  return "scene_" + std::string(digits > number.size() ? digits - number.size() : 0, '0') + number;
}

void write_readme(const fs::path& file, const DemoSceneOptions& o) {
  std::ofstream out(file);
  out << "cgpip demo scenes: toy table scenes drawn by cgpip::write_demo_scenes (no external data)\n"
         "=========================================================================================\n"
         "What: coloured toy blocks and cups on a textured table (wood, linen or gingham cloth), seen from slightly\n"
         "      above. Other toys are orange, green and yellow cups and blocks, and small blue distractors "
         "(dice-sized\n"
         "      blocks, marbles, a thin pen) that are NOT part of the target.\n"
         "Target: the blue cup(s), 1 or 2 per scene: body, rim, inside and handle. Type B (binary classification).\n"
         "      masks/ are exact (drawn from the same geometry as the cups, not thresholded): 255 = blue cup.\n"
         "Variation: positions, sizes, object counts, lighting (gain 0.6..1.3, brightness gradient, vignetting,\n"
         "      slight colour cast), sensor noise and occasional partial occlusion of a cup by a block.\n"
         "Why it is solvable: the cups differ from everything else by hue, and from the blue distractors by size\n"
         "      and shape, so colour planes plus morphology or blurs can find them.\n"
      << "Generated with: size " << o.size.width << "x" << o.size.height << ", seed " << o.seed << ", " << o.train
      << " training scenes (images/, masks/) and " << o.validation
      << " validation scenes (validation/images, validation/masks).\n"
         "Names: scene_<index>.png; the same options always give the same pixels.\n";
  if (!out) throw std::runtime_error(file.string() + ": cannot write README");
}

}  // namespace

DemoScene render_demo_scene(std::size_t index, const DemoSceneOptions& options) {
  const cv::Size size = options.size;
  if (size.width < 64 || size.height < 48) throw std::invalid_argument("demo scenes need at least 64x48 pixels");
  SceneRng rng(detail::mix64(options.seed ^ detail::mix64(0xC0FFEE + index)));
  const double unit = std::min(size.width / 320.0, size.height / 240.0);

  cv::Mat scene = detail::render_table(rng, size, unit);
  const double light_x = rng.uniform(-0.8, 0.8);
  const std::vector<detail::SceneObject> objects = detail::layout_scene(rng, size, unit);

  cv::Mat shadow(size, CV_32FC1, cv::Scalar(1.0));
  for (const auto& object : objects) detail::draw_shadow(object, light_x, shadow);
  cv::GaussianBlur(shadow, shadow, cv::Size(), 2.5 * unit);
  cv::Mat shadow3;
  cv::merge(std::vector<cv::Mat>{shadow, shadow, shadow}, shadow3);
  scene = scene.mul(shadow3);

  cv::Mat ids = cv::Mat::zeros(size, CV_8UC1);
  for (std::size_t i = 0; i < objects.size(); ++i) {
    detail::draw_object(objects[i], light_x, scene, ids, std::uint8_t(i + 1));
  }
  DemoScene result;
  result.mask = cv::Mat::zeros(size, CV_8UC1);
  for (std::size_t i = 0; i < objects.size(); ++i) {
    if (objects[i].target) result.mask.setTo(255, ids == int(i + 1));
  }
  const Lighting lighting = pick_lighting(rng);
  result.frame = expose(scene, lighting, rng);
  return result;
}

std::size_t write_demo_scenes(const fs::path& dir, const DemoSceneOptions& options) {
  if (options.train == 0) throw std::invalid_argument("write_demo_scenes needs at least one training scene");
  const std::size_t total = options.train + options.validation;
  DatasetWriter writer(dir, {.kind = TargetKind::mask, .validation = options.validation > 0, .owned_prefix = "scene_"});
  for (std::size_t k = 0; k < total; ++k) {
    const DemoScene scene = render_demo_scene(k, options);
    writer.write(k < options.train ? DatasetPart::train : DatasetPart::validation, scene_stem(k, total), scene.frame,
                 scene.mask);
  }
  write_readme(dir / "README.txt", options);
  return total;
}

}  // namespace cgpip
