#include <catch2/catch.hpp>

#include "cgpip/island/node_cache.hpp"

using namespace cgpip;

namespace {

SharedImageSet images(int bytes_each, int count, float value) {
  auto set = std::make_shared<ImageSet>();
  for (int i = 0; i < count; ++i) set->push_back(cv::Mat(1, bytes_each / 4, CV_32FC1, cv::Scalar(value)));
  return set;
}

StructureKey key(int i) { return StructureKey{}.mix(static_cast<std::uint64_t>(i)); }

}  // namespace

TEST_CASE("the node cache keeps the most recently used entries within its byte budget") {
  NodeCache cache(1000);
  cache.insert(key(1), images(400, 1, 1));
  cache.insert(key(2), images(400, 1, 2));
  REQUIRE(cache.bytes() == 800);
  REQUIRE(cache.find(key(1)));              // 1 is now the most recent
  cache.insert(key(3), images(400, 1, 3));  // evicts 2
  CHECK(cache.find(key(2)) == nullptr);
  REQUIRE(cache.find(key(1)));
  CHECK(cache.find(key(1))->front().at<float>(0) == 1.0f);
  CHECK(cache.find(key(3))->front().at<float>(0) == 3.0f);
  CHECK(cache.bytes() <= cache.budget());
  CHECK(cache.peak_bytes() == 800);
}

TEST_CASE("an entry larger than the budget is not kept, and users keep evicted images") {
  NodeCache cache(1000);
  cache.insert(key(1), images(400, 3, 1));
  CHECK(cache.size() == 0);
  cache.insert(key(2), images(800, 1, 2));
  const SharedImageSet held = cache.find(key(2));
  cache.insert(key(3), images(800, 1, 3));
  CHECK(cache.find(key(2)) == nullptr);
  CHECK(held->front().at<float>(0) == 2.0f);
}

TEST_CASE("re-inserting a key replaces it without double counting") {
  NodeCache cache(1000);
  cache.insert(key(1), images(400, 1, 1));
  cache.insert(key(1), images(400, 1, 5));
  CHECK(cache.size() == 1);
  CHECK(cache.bytes() == 400);
  CHECK(cache.find(key(1))->front().at<float>(0) == 5.0f);
}
