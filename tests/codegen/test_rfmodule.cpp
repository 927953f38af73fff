// The rfmodule target compiles against declarations of the YARP API it uses (tests/codegen/rfmodule, a stand-in:
// YARP is not packaged in Debian, so this is unverified against a real YARP build) and, driven as an RFModule
// is driven, turns an RGB camera image (rows padded as YARP pads them) into the interpreter's mask, with the
// image's envelope on the mask.

#include <catch2/catch.hpp>

#include <fstream>

#include <opencv2/imgproc.hpp>

#include "cgpip/codegen/emit_cpp.hpp"
#include "cgpip/datasets/planes.hpp"
#include "cgpip/genome/interpreter.hpp"
#include "compiled_library.hpp"
#include "support/temp_dir.hpp"
#include "test_frames.hpp"
#include "test_genomes.hpp"

using namespace cgpip;
using namespace cgpip::codegen;
using namespace cgpip::test;

namespace {

// configure() from a command line, one RGB image with a stamp into <name>/img:i, updateModule(), then the mask
// and stamp that <name>/mask:o wrote. main.cpp is compiled too (under another name), so that it is checked.
const char* kRfModuleShim = R"(#include "RfTestFilterModule.hpp"
#include "RfTestFilter.cpp"
#define main rfmodule_main
#include "main.cpp"
#undef main

extern "C" int cgpip_test_rfmodule(const unsigned char* rgb, int rows, int cols, unsigned char* mask, int* count,
                                   double* time) {
  try {
    RfTestFilterModule module;
    yarp::os::ResourceFinder rf;
    char a0[] = "module", a1[] = "--name", a2[] = "/rftest";
    char* argv[] = {a0, a1, a2};
    rf.configure(3, argv);
    if (!module.configure(rf) || module.getPeriod() != 0.0) return 1;
    auto* in = static_cast<yarp::os::BufferedPort<yarp::sig::ImageOf<yarp::sig::PixelRgb>>*>(
        yarp::os::test_ports().at("/rftest/img:i"));
    auto* out = static_cast<yarp::os::BufferedPort<yarp::sig::ImageOf<yarp::sig::PixelMono>>*>(
        yarp::os::test_ports().at("/rftest/mask:o"));
    yarp::sig::ImageOf<yarp::sig::PixelRgb> image;
    image.resize(static_cast<std::size_t>(cols), static_cast<std::size_t>(rows));
    for (int y = 0; y < rows; ++y) std::memcpy(image.getRow(y), rgb + 3 * cols * y, 3 * static_cast<std::size_t>(cols));
    in->inbox.emplace_back(image, yarp::os::Stamp(41, 1797164468.25));
    if (!module.updateModule() || out->written.size() != 1) return 2;
    auto& [m, stamp] = out->written[0];
    if (m.width() != static_cast<std::size_t>(cols) || m.height() != static_cast<std::size_t>(rows)) return 3;
    for (int y = 0; y < rows; ++y) std::memcpy(mask + cols * y, m.getRow(y), static_cast<std::size_t>(cols));
    *count = stamp.getCount();
    *time = stamp.getTime();
    module.interruptModule();
    module.close();
    return 0;
  } catch (...) {
    return 9;
  }
}
)";

using RfModuleFn = int (*)(const unsigned char*, int, int, unsigned char*, int*, double*);

}  // namespace

TEST_CASE("the RFModule export compiles against YARP's declarations and gives the interpreter's mask",
          "[codegen][rfmodule]") {
  TempDir dir("rfmodule");
  const std::vector<Sample> train = demo_training(3, {96, 72});
  Rng rng(9);
  // An evolved detector and a longer random program ending in Otsu, inverted.
  std::vector<std::pair<Genome, bool>> genomes = {{evolve(train, 11, 300), false}, {random_genome(50, 7, rng), true}};
  genomes[1].first.endpoint = {EndpointKind::otsu, 0, 0};
  for (std::size_t g = 0; g < genomes.size(); ++g) {
    const Phenotype program = decode(genomes[g].first);
    EmitOptions options;
    options.name = "RfTest";
    options.inverted = genomes[g].second;
    const GeneratedCode code = emit_filter(program, options, ExportTarget::rfmodule);
    REQUIRE(code.file("RfTestFilterModule.hpp"));
    REQUIRE(code.file("main.cpp"));
    REQUIRE(code.file("CMakeLists.txt"));
    CHECK_THAT(code.file("RfTestFilterModule.hpp")->text,
               Catch::Contains("class RfTestFilterModule : public yarp::os::RFModule"));
    CHECK_THAT(code.file("CMakeLists.txt")->text, Catch::Contains("find_package(YARP REQUIRED COMPONENTS os sig)"));
    CHECK_THAT(code.file("CMakeLists.txt")->text,
               Catch::Contains("add_executable(rf-test-filter main.cpp RfTestFilter.cpp)"));
    CHECK(code.instances_runtime() == nullptr);
    const auto sub = dir.path() / ("filter" + std::to_string(g));
    write_generated(code, sub);
    std::ofstream(sub / "shim.cpp") << kRfModuleShim;
    const auto yarp = std::filesystem::path(CGPIP_SOURCE_DIR) / "tests/codegen/rfmodule";
    const CompileResult c = compile_shared_library(sub / "shim.cpp", {yarp, sub}, sub / "librfmodule.so");
    INFO(c.command << "\n" << c.log);
    REQUIRE(c.ok);
    CHECK(c.log.find("warning") == std::string::npos);
    SharedLibrary library(sub / "librfmodule.so");
    const auto run = library.symbol<RfModuleFn>("cgpip_test_rfmodule");
    for (TestFrame tf : unseen_frames()) {
      // An odd width, so that YARP's rows (padded to 8 bytes) are wider than the pixels.
      tf.frame = tf.frame(cv::Rect(0, 0, tf.frame.cols - 3, tf.frame.rows)).clone();
      INFO("genome " << g << " on " << tf.name << " at " << tf.frame.cols << "x" << tf.frame.rows);
      cv::Mat rgb;
      cv::cvtColor(tf.frame, rgb, cv::COLOR_BGR2RGB);
      cv::Mat mask(tf.frame.size(), CV_8UC1, cv::Scalar(7));
      int count = 0;
      double time = 0;
      REQUIRE(run(rgb.ptr<unsigned char>(), rgb.rows, rgb.cols, mask.ptr<unsigned char>(), &count, &time) == 0);
      const cv::Mat expected = endpoint_mask(run_program(program, frame_to_planes(tf.frame)), program.endpoint,
                                             program.threshold, genomes[g].second);
      CHECK(cv::countNonZero(mask != expected) == 0);
      CHECK(count == 41);  // the image's envelope, on the mask
      CHECK(time == 1797164468.25);
    }
  }
}
