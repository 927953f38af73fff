// The shared DSB2018 nuclei: the union masks split into instances and scored against the true instance labels.
// The union merges touching nuclei, so connected components cannot be perfect; the watershed should win some back.
// The figures are printed, not hard-coded: they are measurements of the two methods, not of cgpip's programs.
#include <catch2/catch.hpp>

#include <algorithm>
#include <filesystem>
#include <string>
#include <vector>

#include <opencv2/imgcodecs.hpp>

#include "cgpip/instances/instance_labels_file.hpp"
#include "cgpip/instances/label_instances.hpp"
#include "cgpip/instances/match_instances.hpp"

namespace fs = std::filesystem;
using namespace cgpip::instances;

TEST_CASE("the DSB2018 union masks split into instances score a plausible AP at IoU 0.5") {
  const fs::path dir = fs::path(CGPIP_SHARED_DIR) / "datasets" / "dsb2018_nuclei";
  if (!fs::is_directory(dir / "labels16") || !fs::is_directory(dir / "masks")) {
    WARN("skipped: " << (dir / "labels16") << " or " << (dir / "masks") << " is absent");
    return;
  }
  std::vector<fs::path> files;
  for (const auto& e : fs::directory_iterator(dir / "labels16")) files.push_back(e.path());
  std::sort(files.begin(), files.end());
  REQUIRE(files.size() >= 10u);
  for (const std::string kind : {"stain_", "fluo_"}) {
    std::vector<InstanceCounts> components, watershed;
    int watershed_better = 0, watershed_worse = 0;
    for (const fs::path& file : files) {
      if (file.filename().string().rfind(kind, 0) != 0) continue;
      INFO(file);
      const cv::Mat truth = read_instance_labels(file);
      const cv::Mat mask = cv::imread((dir / "masks" / file.filename()).string(), cv::IMREAD_GRAYSCALE);
      REQUIRE(mask.size() == truth.size());
      // The union mask is the labels' union, so any loss below comes from splitting, not from the masks.
      CHECK(cv::countNonZero((mask > 0) != (truth > 0)) == 0);
      components.push_back(match_instances(label_instances(mask, InstanceMethod::components), truth));
      watershed.push_back(match_instances(label_instances(mask, InstanceMethod::watershed), truth));
      CHECK(components.back().truth == watershed.back().truth);
      if (watershed.back().ap() > components.back().ap()) ++watershed_better;
      if (watershed.back().ap() < components.back().ap()) ++watershed_worse;
    }
    REQUIRE_FALSE(components.empty());
    const double ap_components = mean_ap(components), ap_watershed = mean_ap(watershed);
    WARN(kind << "*: " << components.size() << " images, AP50 of the union mask's connected components "
              << ap_components << ", of its watershed " << ap_watershed << "; the watershed is better on "
              << watershed_better << " images and worse on " << watershed_worse);
    // Plausible: most nuclei stand alone, so components find many, yet touching ones make it imperfect.
    CHECK(ap_components > 0.3);
    CHECK(ap_components < 1.0);
    CHECK(ap_watershed > 0.3);
  }
}
