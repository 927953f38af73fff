// A job of multi-page TIFF images through the cluster: `cgpip submit`, a server and an island process over
// loopback DDS (domain 67, used by no other test). The pages are the input planes; the job must train on them,
// as `cgpip train` does, and not on the 7 colour planes of the first page.

#include <string>
#include <vector>

#include <catch2/catch.hpp>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

#include "cluster_processes.hpp"
#include "support/temp_dir.hpp"

using namespace cgpip::test::cluster;

TEST_CASE("cluster: a job of 3-page TIFF images trains on its 3 planes", "[cluster]") {
  cgpip::test::TempDir tmp("cluster-pages");
  const fs::path dir = tmp.path();
  const std::string domain = "67";
  // The object shows in page 2 only; pages 0 and 1 are noise, so a program must read page 2 to find it.
  const fs::path stacks = dir / "stacks";
  fs::create_directories(stacks / "images");
  fs::create_directories(stacks / "masks");
  cv::RNG rng(4);
  for (int k = 0; k < 4; ++k) {
    cv::Mat mask = cv::Mat::zeros(48, 64, CV_8UC1);
    mask(cv::Rect(8 + 6 * k, 10 + 3 * k, 20, 16)).setTo(255);
    std::vector<cv::Mat> pages;
    for (int p = 0; p < 2; ++p) {
      cv::Mat noise(48, 64, CV_8UC1);
      rng.fill(noise, cv::RNG::UNIFORM, 0, 256);
      pages.push_back(noise);
    }
    pages.push_back(mask / 2 + 60);
    const std::string name = std::string("s").append(std::to_string(k));
    REQUIRE(cv::imwritemulti((stacks / "images" / (name + ".tif")).string(), pages));
    REQUIRE(cv::imwrite((stacks / "masks" / (name + ".png")).string(), mask));
  }
  LogsOnFailure logs{{dir / "server.err", dir / "island.err"}};
  Process server(command({"server", "--db", (dir / "jobs.db").string()}, domain), dir / "server.out",
                 dir / "server.err");
  Process island(command({"island", "--threads", "1", "--cache-mb", "0"}, domain), dir / "island.out",
                 dir / "island.err");
  const auto submitted = run_child(
      command({"submit", stacks.string(), "--name", "pages", "--max-evals", "3000", "--validation-count", "1"}, domain),
      dir, 60);
  INFO("submit: " << submitted.out << submitted.err);
  REQUIRE(submitted.status == 0);
  CHECK(submitted.err.find("3 planes") != std::string::npos);
  const std::string job = std::to_string(std::stoll(submitted.out));
  const auto waited = run_child(command({"wait", job, "--timeout", "120"}, domain), dir, 150);
  INFO("wait: " << waited.out << waited.err);
  REQUIRE(waited.status == 0);

  const auto results = run_child(command({"results", job, "--out", (dir / "out").string()}, domain), dir, 60);
  INFO("results: " << results.out << results.err);
  REQUIRE(results.status == 0);
  const nlohmann::json best = nlohmann::json::parse(cgpip::read_text_file(dir / "out" / "best.json"));
  CHECK(best["input_count"] == 3);
  // The stored images are the 3 pages; a program that finds the object on the training images reads page 2.
  const auto status = cluster_status(dir, domain);
  REQUIRE(status);
  const nlohmann::json* j = find_job(*status, std::stoll(job));
  REQUIRE(j);
  CHECK(j->value("state", "") == "done");
  CHECK(j->value("training_score", 0.0) > 0.9);
}
