// The icVision target compiles against declarations of icVision's icImage and EvolvedFilterModule
// (tests/codegen/icvision, a stand-in: icVision is not installable) and, run the way icVision runs it,
// gives the interpreter's mask.

#include <catch2/catch.hpp>

#include <fstream>

#include "cgpip/codegen/emit_cpp.hpp"
#include "cgpip/datasets/planes.hpp"
#include "cgpip/functions/ops.hpp"
#include "cgpip/genome/interpreter.hpp"
#include "compiled_library.hpp"
#include "support/temp_dir.hpp"
#include "test_frames.hpp"
#include "test_genomes.hpp"

using namespace cgpip;
using namespace cgpip::codegen;
using namespace cgpip::test;

namespace {

// Drives the generated module as icVision's updateModule() does: setUsedInputs(), then InputImages with a
// 32F image for every used input and NULL for the others, then runFilter().
const char* kShim = R"(#include "IcTestFilter.cpp"

#include <cstring>

namespace {
class Driver : public IcTestFilter {
 public:
  int run(const float* const* planes7, int rows, int cols, float* result, int* used) {
    setUsedInputs();
    InputImages.clear();
    for (int k = 0; k < 7; ++k) {
      used[k] = UsedInputs.uses(k);
      if (!used[k]) {
        InputImages.push_back(nullptr);
        continue;
      }
      icImage* image = new icImage(cvSize(cols, rows));
      cv::Mat(rows, cols, CV_32FC1, const_cast<float*>(planes7[k])).copyTo(cv::cvarrToMat(image->Image));
      InputImages.push_back(image);
    }
    icImage* out = runFilter();
    const cv::Mat m = cv::cvarrToMat(out->Image);
    const int ok = m.type() == CV_32FC1 && m.rows == rows && m.cols == cols;
    if (ok) m.copyTo(cv::Mat(rows, cols, CV_32FC1, result));
    delete out;
    for (icImage* image : InputImages) delete image;
    InputImages.clear();
    return ok ? 0 : 1;
  }
};
}  // namespace

extern "C" int cgpip_test_icvision(const float* const* planes7, int rows, int cols, float* result, int* used) {
  try {
    Driver d;
    return d.run(planes7, rows, cols, result, used);
  } catch (...) {
    return 2;
  }
}
)";

using IcVisionFn = int (*)(const float* const*, int, int, float*, int*);

}  // namespace

TEST_CASE("the icVision filter compiles against icVision's declarations and gives the interpreter's mask") {
  TempDir dir("icvision");
  const std::vector<Sample> train = demo_training(3, {96, 72});
  Rng rng(5);
  // An evolved detector, plus a random genome for a longer program, ending in an adaptive threshold (the endpoint
  // is applyPlanes', which runFilter calls); both inverted and not.
  std::vector<std::pair<Genome, bool>> genomes = {{evolve(train, 7, 300), false}, {random_genome(50, 7, rng), true}};
  genomes[1].first.endpoint = {EndpointKind::adaptive, 6, 2};
  for (std::size_t g = 0; g < genomes.size(); ++g) {
    const Phenotype program = decode(genomes[g].first);
    const bool inverted = genomes[g].second;
    EmitOptions options;
    options.name = "IcTest";
    options.inverted = inverted;
    const GeneratedCode code = emit_filter(program, options, ExportTarget::icvision);
    REQUIRE(code.header().name == "IcTestFilter.h");
    CHECK_THAT(code.header().text, Catch::Contains("class IcTestFilter : public EvolvedFilterModule"));
    CHECK_THAT(code.header().text, Catch::Contains("icImage* runFilter();"));
    CHECK_THAT(code.header().text, Catch::Contains("#include \"../icFilterModule/icEvolvedFilterModule.h\""));
    CHECK_THAT(code.source().text, Catch::Contains("icImage* IcTestFilter::runFilter()"));
    const auto sub = dir.path() / ("filter" + std::to_string(g));
    write_generated(code, sub);
    std::ofstream(sub / "shim.cpp") << kShim;
    const auto fake = std::filesystem::path(CGPIP_SOURCE_DIR) / "tests/codegen/icvision/icFilterModule";
    const CompileResult c = compile_shared_library(sub / "shim.cpp", {fake}, sub / "libicvision.so");
    INFO(c.command << "\n" << c.log);
    REQUIRE(c.ok);
    CHECK(c.log.find("warning") == std::string::npos);
    SharedLibrary library(sub / "libicvision.so");
    const auto run = library.symbol<IcVisionFn>("cgpip_test_icvision");
    for (const TestFrame& tf : unseen_frames()) {
      INFO("genome " << g << " on " << tf.name);
      const std::vector<cv::Mat> planes = frame_to_planes(tf.frame);
      std::vector<const float*> data;
      for (const cv::Mat& p : planes) data.push_back(p.ptr<float>());
      cv::Mat result(tf.frame.size(), CV_32FC1);
      int used[7] = {};
      REQUIRE(run(data.data(), tf.frame.rows, tf.frame.cols, result.ptr<float>(), used) == 0);
      // The filter asks icVision only for the red, green and blue images, from which it rebuilds its planes.
      CHECK(used[1] + used[2] + used[3] == 3);
      CHECK(used[0] + used[4] + used[5] + used[6] == 0);
      cv::Mat expected;
      endpoint_mask(run_program(program, planes), program.endpoint, program.threshold, inverted)
          .convertTo(expected, CV_32F);
      CHECK(cv::countNonZero(result != expected) == 0);
    }
  }
}
