// The images a job evolves on and those it holds out (search_samples.hpp), and the photometric copies.

#include <catch2/catch.hpp>

#include <set>

#include "cgpip/datasets/augment.hpp"
#include "cgpip/datasets/planes.hpp"
#include "cgpip/island/search_samples.hpp"
#include "island/synthetic.hpp"

using namespace cgpip;
using namespace cgpip::test;

namespace {

std::vector<Sample> colour_samples(int n) {
  std::vector<Sample> out;
  cv::RNG rng(3);
  for (int i = 0; i < n; ++i) {
    Sample s;
    s.name = "img" + std::to_string(i);
    s.frame = cv::Mat(20, 30, CV_8UC3);
    rng.fill(s.frame, cv::RNG::UNIFORM, 0, 256);
    s.planes = frame_to_planes(s.frame);
    s.target = s.planes[1] > 128;
    out.push_back(std::move(s));
  }
  return out;
}

std::set<std::string> names(const std::vector<Sample>& v) {
  std::set<std::string> n;
  for (const Sample& s : v) n.insert(s.name);
  return n;
}

bool same_pixels(const cv::Mat& a, const cv::Mat& b) {
  return a.size() == b.size() && a.type() == b.type() && cv::norm(a, b, cv::NORM_INF) == 0;
}

}  // namespace

TEST_CASE("search samples: the thesis' search evolves on every training image, unchanged") {
  const auto train = colour_samples(5);
  const SearchSamples s = search_samples(train, SearchSettings::thesis(), 7);
  REQUIRE(s.evolution.size() == 5);
  CHECK(s.selection.empty());
  for (std::size_t i = 0; i < 5; ++i) CHECK(s.evolution[i].name == train[i].name);
}

TEST_CASE("search samples: held-out images leave the evolution, chosen by the seed, the same every time") {
  const auto train = colour_samples(10);
  SearchSettings settings;
  settings.selection_share = 0.3;
  const SearchSamples a = search_samples(train, settings, 7), b = search_samples(train, settings, 7);
  REQUIRE(a.selection.size() == 3);
  REQUIRE(a.evolution.size() == 7);
  CHECK(names(a.selection) == names(b.selection));
  std::set<std::string> all = names(a.selection);
  for (const std::string& n : names(a.evolution)) CHECK(all.insert(n).second);  // disjoint
  CHECK(all.size() == 10);
  // Other seeds hold out other images: of the 120 possible sets, ten seeds find several.
  std::set<std::set<std::string>> chosen;
  for (std::uint64_t seed = 1; seed <= 10; ++seed)
    chosen.insert(names(search_samples(train, settings, seed).selection));
  CHECK(chosen.size() >= 6);
  // Always at least one held out, and two left to evolve on; none from fewer than 3.
  settings.selection_share = 0.01;
  CHECK(search_samples(colour_samples(4), settings, 1).selection.size() == 1);
  settings.selection_share = 0.5;
  CHECK(search_samples(colour_samples(3), settings, 1).selection.size() == 1);
  CHECK(search_samples(colour_samples(2), settings, 1).selection.empty());
}

TEST_CASE("search samples: photometric copies change the image and keep the mask, the same on every call") {
  const auto train = colour_samples(4);
  SearchSettings settings;
  settings.augment = 2;
  const SearchSamples a = search_samples(train, settings, 11), b = search_samples(train, settings, 11);
  REQUIRE(a.evolution.size() == 12);
  for (std::size_t i = 0; i < a.evolution.size(); ++i) {
    const Sample& copy = a.evolution[i];
    const Sample& original = train[i % 4];
    CHECK(same_pixels(copy.target, original.target));
    CHECK(same_pixels(copy.frame, b.evolution[i].frame));
    REQUIRE(copy.planes.size() == 7);
    if (i < 4) {
      CHECK(same_pixels(copy.frame, original.frame));
    } else {
      CHECK_FALSE(same_pixels(copy.frame, original.frame));
      // The planes are those of the changed frame, as a camera would deliver it.
      const auto planes = frame_to_planes(copy.frame);
      for (std::size_t k = 0; k < 7; ++k) CHECK(same_pixels(planes[k], copy.planes[k]));
    }
  }
  CHECK(a.evolution[4].name == "img0~light1");
  CHECK(a.evolution[8].name == "img0~light2");
}

TEST_CASE("photometric copies: gain and shift as documented, planes without a frame changed plane by plane") {
  Sample s;
  s.name = "flat";
  s.planes = {cv::Mat(4, 4, CV_32FC1, cv::Scalar(100)), cv::Mat(4, 4, CV_32FC1, cv::Scalar(250))};
  s.target = cv::Mat(4, 4, CV_8UC1, cv::Scalar(255));
  const Sample c = photometric_copy(s, {1.5, 10.0, 0.0, 1}, "x");
  // 1.5·(100 − 128) + 128 + 10 = 96; 1.5·(250 − 128) + 138 = 321, clamped to 255.
  CHECK(cv::norm(c.planes[0], cv::Mat(4, 4, CV_32FC1, cv::Scalar(96)), cv::NORM_INF) < 1e-4);
  CHECK(cv::norm(c.planes[1], cv::Mat(4, 4, CV_32FC1, cv::Scalar(255)), cv::NORM_INF) == 0);
  CHECK(c.name == "flat~x");
}

TEST_CASE("search samples: mirror copies mirror image, planes, mask and labels alike, after the photometric ones") {
  auto train = colour_samples(3);
  for (Sample& s : train) {
    s.instances = cv::Mat(s.target.size(), CV_32SC1, cv::Scalar(0));
    s.instances(cv::Rect(0, 0, 5, 4)).setTo(7);  // an object in the top left corner
  }
  SearchSettings settings;
  settings.augment = 1;
  settings.mirror = 3;
  const SearchSamples s = search_samples(train, settings, 5);
  REQUIRE(s.evolution.size() == 3 + 3 + 3 * 3);
  const int codes[] = {1, 0, -1};  // cv::flip: left-right, upside down, both
  const char* suffixes[] = {"mirror", "upside-down", "half-turn"};
  for (int m = 0; m < 3; ++m)
    for (std::size_t i = 0; i < 3; ++i) {
      const Sample& copy = s.evolution[6 + 3 * static_cast<std::size_t>(m) + i];
      INFO(copy.name);
      CHECK(copy.name == train[i].name + "~" + suffixes[m]);
      cv::Mat frame, target, labels;
      cv::flip(train[i].frame, frame, codes[m]);
      cv::flip(train[i].target, target, codes[m]);
      cv::flip(train[i].instances, labels, codes[m]);
      CHECK(same_pixels(copy.frame, frame));
      CHECK(same_pixels(copy.target, target));
      CHECK(same_pixels(copy.instances, labels));
      // The planes are those of the mirrored frame, as if it had been loaded.
      const std::vector<cv::Mat> planes = frame_to_planes(frame);
      REQUIRE(copy.planes.size() == planes.size());
      for (std::size_t k = 0; k < planes.size(); ++k) CHECK(same_pixels(copy.planes[k], planes[k]));
      CHECK_FALSE(same_pixels(copy.frame, train[i].frame));  // random pixels: any mirror moves some
    }
  // The labelled corner moves with the mirror: the half turn puts it bottom right.
  const Sample& half = s.evolution[6 + 6];
  CHECK(half.instances.at<int>(half.instances.rows - 1, half.instances.cols - 1) == 7);
  CHECK(half.instances.at<int>(0, 0) == 0);
  // None without the lever, and only the originals are mirrored.
  settings.mirror = 0;
  CHECK(search_samples(train, settings, 5).evolution.size() == 6);
}
