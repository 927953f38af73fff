// A vote of detectors exported as C++ (emit_vote), compiled by the system compiler, must give the interpreter's vote
// (vote_result) pixel for pixel, from a frame and from planes, and label its instances as label_instances labels
// the interpreter's mask.

#include <catch2/catch.hpp>

#include <fstream>
#include <memory>
#include <sstream>

#include "cgpip/codegen/emit_cpp.hpp"
#include "cgpip/datasets/planes.hpp"
#include "cgpip/genome/interpreter.hpp"
#include "cgpip/genome/vote.hpp"
#include "cgpip/instances/label_instances.hpp"
#include "compiled_library.hpp"
#include "genome/genome_builder.hpp"
#include "support/temp_dir.hpp"
#include "test_frames.hpp"
#include "test_genomes.hpp"

using namespace cgpip;
using namespace cgpip::codegen;
using namespace cgpip::test;

namespace {

// Three members that disagree: the red plane over a global threshold, the green plane by Otsu (inverted), and a
// program evolved on demo scenes with an adaptive endpoint.
Vote make_vote(int quorum) {
  Vote v;
  v.quorum = quorum;
  Detector red;
  red.genome = genome({node("INP"), node("INP"), node("gauss2", 1, 1, {.p1 = 3, .p2 = 3})}, 128.0);
  v.members.push_back(red);
  Detector green;
  green.genome = genome({node("INP"), node("INP"), node("INP"), node("max", 3, 3)}, 0.0);
  green.genome.endpoint.kind = EndpointKind::otsu;
  green.inverted = true;
  v.members.push_back(green);
  Detector evolved;
  evolved.genome = evolve(demo_training(3, {96, 72}), 5, 300);
  evolved.genome.endpoint = {EndpointKind::adaptive, 6, -4};
  v.members.push_back(evolved);
  return v;
}

using VoteApplyFn = int (*)(int which, int planes_entry, const unsigned char* frame, const float* const* planes,
                            int rows, int cols, unsigned char* mask, int* labels);

struct CompiledVotes {
  TempDir dir{"compiled_vote"};
  std::vector<Vote> votes = {make_vote(1), make_vote(2), make_vote(3)};
  std::vector<GeneratedCode> code;
  CompileResult compile;
  std::unique_ptr<SharedLibrary> library;
  VoteApplyFn apply = nullptr;
};

std::string vote_shim_source(const std::vector<GeneratedCode>& code) {
  std::ostringstream o;
  for (const GeneratedCode& c : code) o << "#include \"" << c.source().name << "\"\n";
  o << "\nextern \"C\" int cgpip_test_vote(int which, int planes_entry, const unsigned char* frame, const float* "
       "const* "
       "planes, int rows, int cols, unsigned char* mask, int* labels) {\n"
       "  try {\n"
       "    std::vector<cv::Mat> p;\n"
       "    for (int k = 0; k < 7; ++k) p.emplace_back(rows, cols, CV_32FC1, const_cast<float*>(planes[k]));\n"
       "    const cv::Mat f(rows, cols, CV_8UC3, const_cast<unsigned char*>(frame));\n"
       "    cv::Mat m, l;\n";
  for (std::size_t i = 0; i < code.size(); ++i) {
    const std::string& k = code[i].class_name;
    o << "    if (which == " << i << ") {\n"
      << "      m = planes_entry ? " << k << "::applyPlanes(p) : " << k << "::apply(f);\n"
      << "      l = planes_entry ? " << k << "::instancesFromPlanes(p) : " << k << "::instances(f);\n"
      << "    }\n";
  }
  o << "    m.copyTo(cv::Mat(rows, cols, CV_8UC1, mask));\n"
       "    l.copyTo(cv::Mat(rows, cols, CV_32SC1, labels));\n"
       "    return 0;\n"
       "  } catch (...) {\n"
       "    return 1;\n"
       "  }\n"
       "}\n";
  return o.str();
}

CompiledVotes& compiled_votes() {
  static const std::unique_ptr<CompiledVotes> c = [] {
    auto built = std::make_unique<CompiledVotes>();
    for (const Vote& v : built->votes) {
      const std::vector<Phenotype> programs = decode(v);
      std::vector<VoteMemberCode> members;
      for (std::size_t i = 0; i < programs.size(); ++i) members.push_back({&programs[i], v.members[i].inverted});
      EmitOptions options;
      options.name = "vote of " + std::to_string(v.quorum);
      options.instances = instances::InstanceMethod::watershed;
      built->code.push_back(emit_vote(members, v.quorum, options, ExportTarget::plain));
      write_generated(built->code.back(), built->dir.path());
    }
    const auto shim = built->dir.path() / "shim.cpp";
    std::ofstream(shim) << vote_shim_source(built->code);
    built->compile = compile_shared_library(shim, {}, built->dir.path() / "libvote.so");
    if (built->compile.ok) {
      built->library = std::make_unique<SharedLibrary>(built->dir.path() / "libvote.so");
      built->apply = built->library->symbol<VoteApplyFn>("cgpip_test_vote");
    }
    return built;
  }();
  return *c;
}

}  // namespace

TEST_CASE("an exported vote, compiled by the system compiler, gives the interpreter's vote pixel for pixel") {
  CompiledVotes& c = compiled_votes();
  INFO(c.compile.command << "\n" << c.compile.log);
  REQUIRE(c.compile.ok);
  CHECK(c.compile.log.find("warning") == std::string::npos);
  CHECK(c.code.front().class_name == "VoteOf1Filter");
  CHECK(c.code.front().header().text.find("class VoteOf1Member3Filter {") != std::string::npos);
  CHECK(c.code.front().header().text.find("static constexpr int kQuorum = 1;") != std::string::npos);

  int differing_members = 0;
  for (const TestFrame& tf : unseen_frames()) {
    const std::vector<cv::Mat> planes = frame_to_planes(tf.frame);
    std::vector<const float*> data;
    for (const cv::Mat& p : planes) data.push_back(p.ptr<float>());
    std::vector<cv::Mat> marked;
    for (std::size_t i = 0; i < c.votes.size(); ++i) {
      const Vote& v = c.votes[i];
      INFO("quorum " << v.quorum << " on " << tf.name << " (" << tf.frame.cols << "x" << tf.frame.rows << ")");
      const cv::Mat expected = vote_result(v, decode(v), planes);
      const cv::Mat labels = instances::label_instances(expected, instances::InstanceMethod::watershed);
      for (const int planes_entry : {0, 1}) {
        cv::Mat mask(tf.frame.size(), CV_8UC1, cv::Scalar(7)), got_labels(tf.frame.size(), CV_32SC1, cv::Scalar(-1));
        REQUIRE(c.apply(static_cast<int>(i), planes_entry, tf.frame.ptr(), data.data(), tf.frame.rows, tf.frame.cols,
                        mask.ptr(), got_labels.ptr<int>()) == 0);
        CHECK(cv::countNonZero(mask != expected) == 0);
        CHECK(cv::countNonZero(got_labels != labels) == 0);
      }
      marked.push_back(expected);
    }
    // The comparison means something only where the quorums give different masks: the members disagree.
    if (cv::countNonZero(marked[0] != marked[2]) > 0) ++differing_members;
  }
  CHECK(differing_members >= 2);
}

TEST_CASE("emit_vote refuses what it cannot write, naming why") {
  const Vote v = make_vote(2);
  const std::vector<Phenotype> programs = decode(v);
  std::vector<VoteMemberCode> members;
  for (std::size_t i = 0; i < programs.size(); ++i) members.push_back({&programs[i], v.members[i].inverted});
  EmitOptions options;
  CHECK_THROWS_WITH(emit_vote(members, 2, options, ExportTarget::icvision), Catch::Contains("one evolved program"));
  CHECK_THROWS_WITH(emit_vote(members, 4, options, ExportTarget::plain), Catch::Contains("quorum 4 of a vote of 3"));
  CHECK_THROWS_WITH(emit_vote({members.front()}, 1, options, ExportTarget::plain), Catch::Contains("at least 2"));
  options.binary = false;
  CHECK_THROWS_WITH(emit_vote(members, 2, options, ExportTarget::plain), Catch::Contains("not of filters"));
}
