// The two protocols of bench_noise differ only in the training images: the thesis' are centre crops, the
// covering protocol's the whole images scaled down. The test images, clean and noisy, must be the same in
// both, or the two tables' test figures would not compare.

#include <catch2/catch.hpp>

#include <filesystem>
#include <string>
#include <vector>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "bench/noise_images.hpp"

using namespace cgpip::bench;
namespace fs = std::filesystem;

namespace {

bool same(const cv::Mat& a, const cv::Mat& b) {
  return a.size() == b.size() && a.type() == b.type() && cv::countNonZero(a != b) == 0;
}

// Recomputed here rather than with the header's helpers, so a wrong crop or scale there shows.
cv::Mat expected_crop(const cv::Mat& m, cv::Size size) {
  return m(cv::Rect((m.cols - size.width) / 2, (m.rows - size.height) / 2, size.width, size.height));
}
cv::Mat expected_scaled(const cv::Mat& m, cv::Size size) {
  cv::Mat out;
  cv::resize(m, out, size, 0, 0, cv::INTER_AREA);
  return out;
}

void check_protocols(const std::vector<cv::Mat>& whole, std::size_t train_count, cv::Size size) {
  for (Noise kind : {Noise::salt_pepper, Noise::gaussian}) {
    INFO((kind == Noise::salt_pepper ? "salt and pepper" : "Gaussian"));
    const NoiseImages thesis = noise_images(whole, train_count, Protocol::thesis, kind, size, 2012);
    const NoiseImages covering = noise_images(whole, train_count, Protocol::covering, kind, size, 2012);
    REQUIRE(thesis.train.size() == train_count);
    REQUIRE(covering.train.size() == train_count);
    REQUIRE(thesis.test.size() == whole.size() - train_count);
    REQUIRE(covering.test.size() == thesis.test.size());
    for (std::size_t i = 0; i < train_count; ++i) {
      INFO("training image " << i);
      CHECK(same(thesis.train[i].clean, expected_crop(whole[i], size)));
      CHECK(same(covering.train[i].clean, expected_scaled(whole[i], size)));
      CHECK(covering.train[i].noisy.size() == size);
      CHECK_FALSE(same(covering.train[i].noisy, covering.train[i].clean));  // the noise is drawn over them too
    }
    for (std::size_t i = 0; i < thesis.test.size(); ++i) {
      INFO("test image " << i);
      CHECK(same(thesis.test[i].clean, expected_crop(whole[train_count + i], size)));
      CHECK(same(covering.test[i].clean, thesis.test[i].clean));
      CHECK(same(covering.test[i].noisy, thesis.test[i].noisy));
    }
  }
}

}  // namespace

TEST_CASE("noise images: the covering protocol scales the whole training images, the test images stay the same") {
  // Bright only at the border: a centre crop sees none of it, the whole image scaled down does.
  std::vector<cv::Mat> whole;
  for (int i = 0; i < 4; ++i) {
    cv::Mat m(48 + 8 * i, 64, CV_8UC1, cv::Scalar(250));
    m(cv::Rect(16, 16, 32, m.rows - 32)).setTo(40 + 20 * i);
    whole.push_back(m);
  }
  const cv::Size size(16, 16);
  check_protocols(whole, 2, size);
  const NoiseImages thesis = noise_images(whole, 2, Protocol::thesis, Noise::gaussian, size, 1);
  const NoiseImages covering = noise_images(whole, 2, Protocol::covering, Noise::gaussian, size, 1);
  CHECK(fraction_above(thesis.train, 240) == 0);
  CHECK(fraction_above(covering.train, 240) > 0.25);
}

TEST_CASE("noise images: on the shared noise images the covering training images hold more near-white pixels") {
  const fs::path data = fs::path(CGPIP_SHARED_DIR) / "datasets" / "noise";
  if (!fs::exists(data)) {
    WARN("skipped: " << data.string() << " is absent");
    return;
  }
  // bench_noise's training and test images, in its order.
  std::vector<cv::Mat> whole;
  for (const char* name : {"astronaut", "brick", "cameraman", "chelsea", "chicky", "coffee", "coins", "grass", "gravel",
                           "immunohistochemistry"}) {
    whole.push_back(cv::imread((data / (std::string(name) + ".png")).string(), cv::IMREAD_GRAYSCALE));
    REQUIRE_FALSE(whole.back().empty());
  }
  const cv::Size size(128, 128);
  check_protocols(whole, 4, size);
  const NoiseImages thesis = noise_images(whole, 4, Protocol::thesis, Noise::salt_pepper, size, 2012);
  const NoiseImages covering = noise_images(whole, 4, Protocol::covering, Noise::salt_pepper, size, 2012);
  // The reason the covering protocol exists: the test crops' highlights are missing from the thesis' training.
  const double test = fraction_above(thesis.test, 240);
  CHECK(fraction_above(thesis.train, 240) < test / 4);
  CHECK(fraction_above(covering.train, 240) > 2 * fraction_above(thesis.train, 240));
}
