#include <catch2/catch.hpp>

#include <filesystem>
#include <string>
#include <vector>

#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

#include "support/run_cgpip.hpp"
#include "support/temp_dir.hpp"

using namespace cgpip::test;
namespace fs = std::filesystem;

// The cluster commands end with a message that names the cause when there is nothing to talk to, or
// when their input is wrong; the multi-process behaviour is in tests/cluster.
TEST_CASE("cluster commands without a server, or with bad input, fail with a message naming the cause") {
  const CommandResult status = run_cgpip("status --domain 53 --loopback --timeout 0.5");
  CHECK(status.status == 1);
  CHECK_THAT(status.output, Catch::Contains("no cgpip server answered on DDS domain 53 within 0.5 s"));

  const CommandResult cancel = run_cgpip("cancel 4 --domain 53 --loopback --timeout 0.5");
  CHECK(cancel.status == 1);
  CHECK_THAT(cancel.output, Catch::Contains("no cgpip server answered"));

  TempDir dir("cluster_cli");
  const CommandResult no_db = run_cgpip("results 1 --out '" + (dir.path() / "r").string() + "' --db '" +
                                        (dir.path() / "missing.db").string() + "'");
  CHECK(no_db.status == 1);
  CHECK_THAT(no_db.output, Catch::Contains("missing.db: no such file"));

  const CommandResult bad_db = run_cgpip("server --db /proc/no/such/dir/x.db --domain 53 --loopback");
  CHECK(bad_db.status == 1);
  CHECK_THAT(bad_db.output, Catch::Contains("x.db: cannot open the database"));

  const CommandResult no_dataset =
      run_cgpip("submit '" + (dir.path() / "nothing").string() + "' --domain 53 --loopback");
  CHECK(no_dataset.status != 0);
  CHECK_THAT(no_dataset.output, Catch::Contains("nothing"));

  // Multi-page TIFF images: the cluster carries their pages as planes, so the dataset is taken as it is, and
  // the command fails only for want of a server (none runs here). test_cluster_pages.cpp trains such a job.
  const fs::path stacks = dir.path() / "stacks";
  fs::create_directories(stacks / "images");
  fs::create_directories(stacks / "masks");
  for (const std::string name : {"a", "b"}) {
    std::vector<cv::Mat> pages;
    for (int p = 0; p < 3; ++p) pages.push_back(cv::Mat(12, 16, CV_8UC1, cv::Scalar(40 * p + 10)));
    REQUIRE(cv::imwritemulti((stacks / "images" / (name + ".tif")).string(), pages));
    cv::Mat mask = cv::Mat::zeros(12, 16, CV_8UC1);
    mask(cv::Rect(4, 4, 6, 4)).setTo(255);
    REQUIRE(cv::imwrite((stacks / "masks" / (name + ".png")).string(), mask));
  }
  const CommandResult pages = run_cgpip("submit '" + stacks.string() + "' --domain 53 --loopback --timeout 0.5");
  CHECK(pages.status != 0);
  CHECK_THAT(pages.output, Catch::Contains("3 planes") && Catch::Contains("no cgpip server"));
}
