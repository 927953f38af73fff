#include <catch2/catch.hpp>

#include "cgpip/island/node_cache.hpp"

using namespace cgpip;

namespace {

cv::Mat image(int bytes, float value) { return cv::Mat(1, bytes / 4, CV_32FC1, cv::Scalar(value)); }

ImageKey key(int i, std::uint32_t sample = 0) { return {StructureKey{}.mix(static_cast<std::uint64_t>(i)), sample}; }

}  // namespace

TEST_CASE("the node cache keeps the most recently used images within its byte budget") {
  NodeCache cache(1000);
  cache.insert(key(1), image(400, 1));
  cache.insert(key(2), image(400, 2));
  REQUIRE(cache.bytes() == 800);
  REQUIRE(!cache.find(key(1)).empty());  // 1 is now the most recent
  cache.insert(key(3), image(400, 3));   // evicts 2
  CHECK(cache.find(key(2)).empty());
  REQUIRE(!cache.find(key(1)).empty());
  CHECK(cache.find(key(1)).at<float>(0) == 1.0f);
  CHECK(cache.find(key(3)).at<float>(0) == 3.0f);
  CHECK(cache.bytes() <= cache.budget());
  CHECK(cache.peak_bytes() == 800);
}

TEST_CASE("the same operation on another training image is another entry") {
  NodeCache cache(1000);
  cache.insert(key(1, 0), image(400, 1));
  CHECK(cache.find(key(1, 1)).empty());
  cache.insert(key(1, 1), image(400, 2));
  CHECK(cache.find(key(1, 0)).at<float>(0) == 1.0f);
  CHECK(cache.find(key(1, 1)).at<float>(0) == 2.0f);
}

TEST_CASE("an image larger than the budget is not kept, and users keep evicted images") {
  NodeCache cache(1000);
  cache.insert(key(1), image(1200, 1));
  CHECK(cache.size() == 0);
  cache.insert(key(2), image(800, 2));
  const cv::Mat held = cache.find(key(2));
  cache.insert(key(3), image(800, 3));
  CHECK(cache.find(key(2)).empty());
  CHECK(held.at<float>(0) == 2.0f);
}

TEST_CASE("re-inserting a key replaces it without double counting") {
  NodeCache cache(1000);
  cache.insert(key(1), image(400, 1));
  cache.insert(key(1), image(400, 5));
  CHECK(cache.size() == 1);
  CHECK(cache.bytes() == 400);
  CHECK(cache.find(key(1)).at<float>(0) == 5.0f);
}
