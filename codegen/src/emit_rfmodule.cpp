#include "emit_rfmodule.hpp"

#include "cpp_text.hpp"

namespace cgpip::codegen {

namespace {

// The module as current iCub vision modules are written: an RFModule whose updateModule() waits for the next
// camera image on a BufferedPort, runs the filter and writes the mask with the image's envelope, so a reader can
// pair it with the frame it came from. Only the Image API that YARP 3.x and 4.0 share is used (raw rows), so
// that no yarp::cv conversion (with its own colour-order rules) stands between the camera and the filter.
constexpr const char* kModule = R"(#pragma once

#include <cstring>
#include <string>

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>
#include <yarp/os/BufferedPort.h>
#include <yarp/os/RFModule.h>
#include <yarp/os/ResourceFinder.h>
#include <yarp/os/Stamp.h>
#include <yarp/sig/Image.h>

#include "@C@.hpp"

// Ports: <name>/img:i (yarp::sig::ImageOf<PixelRgb>, e.g. from /icub/cam/left) and <name>/mask:o
// (ImageOf<PixelMono>: object 255, background 0, with the input's envelope). --name sets <name>.
class @C@Module : public yarp::os::RFModule {
 public:
  bool configure(yarp::os::ResourceFinder& rf) override {
    const std::string name = rf.check("name") ? rf.find("name").asString() : std::string("@DEFAULT@");
    return in_.open(name + "/img:i") && out_.open(name + "/mask:o");
  }
  // Paced by the camera: updateModule() waits for each image.
  double getPeriod() override { return 0.0; }
  bool updateModule() override {
    yarp::sig::ImageOf<yarp::sig::PixelRgb>* image = in_.read(true);
    if (image == nullptr) return true;  // interrupted: RFModule stops the loop itself
    // The camera's RGB rows (each getRowSize() bytes, padded) as the BGR frame the filter was evolved on.
    const cv::Mat rgb(static_cast<int>(image->height()), static_cast<int>(image->width()), CV_8UC3,
                      image->getRawImage(), image->getRowSize());
    cv::Mat frame;
    cv::cvtColor(rgb, frame, cv::COLOR_RGB2BGR);
    const cv::Mat mask = @C@::apply(frame);
    yarp::os::Stamp stamp;
    in_.getEnvelope(stamp);
    yarp::sig::ImageOf<yarp::sig::PixelMono>& out = out_.prepare();
    out.resize(static_cast<std::size_t>(mask.cols), static_cast<std::size_t>(mask.rows));
    for (int y = 0; y < mask.rows; ++y)
      std::memcpy(out.getRow(static_cast<std::size_t>(y)), mask.ptr<unsigned char>(y), static_cast<std::size_t>(mask.cols));
    out_.setEnvelope(stamp);
    out_.write();
    return true;
  }
  bool interruptModule() override {
    in_.interrupt();
    out_.interrupt();
    return true;
  }
  bool close() override {
    in_.close();
    out_.close();
    return true;
  }

 private:
  yarp::os::BufferedPort<yarp::sig::ImageOf<yarp::sig::PixelRgb>> in_;
  yarp::os::BufferedPort<yarp::sig::ImageOf<yarp::sig::PixelMono>> out_;
};
)";

constexpr const char* kMain = R"(#include <yarp/os/Network.h>
#include <yarp/os/ResourceFinder.h>

#include "@C@Module.hpp"

int main(int argc, char* argv[]) {
  yarp::os::Network yarp;
  if (!yarp::os::Network::checkNetwork()) return 1;  // no name server: nothing to connect to
  yarp::os::ResourceFinder rf;
  rf.configure(argc, argv);
  @C@Module module;
  return module.runModule(rf);
}
)";

constexpr const char* kCMake = R"(# Builds the @C@ module against an installed YARP (3.x or 4.0) and OpenCV 4:
#   cmake -S . -B build && cmake --build build && build/@EXE@ --name @DEFAULT@
#   yarp connect /icub/cam/left @DEFAULT@/img:i
cmake_minimum_required(VERSION 3.16)
project(@EXE@ CXX)
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
find_package(YARP REQUIRED COMPONENTS os sig)
find_package(OpenCV REQUIRED COMPONENTS core imgproc)
add_executable(@EXE@ main.cpp @C@.cpp)
target_link_libraries(@EXE@ PRIVATE YARP::YARP_os YARP::YARP_init YARP::YARP_sig ${OpenCV_LIBS})
install(TARGETS @EXE@)
)";

std::string lower_kebab(const std::string& camel) {
  std::string out;
  for (std::size_t i = 0; i < camel.size(); ++i) {
    const char c = camel[i];
    if (c >= 'A' && c <= 'Z') {
      if (i) out += '-';
      out += static_cast<char>(c - 'A' + 'a');
    } else {
      out += c;
    }
  }
  return out;
}

}  // namespace

RfModuleFileNames rfmodule_file_names(const std::string& class_name) {
  return {class_name + "Module.hpp", "main.cpp", "CMakeLists.txt"};
}

std::vector<GeneratedFile> rfmodule_files(const FilterShape& shape, const std::string& preamble) {
  const std::string& c = shape.class_name;
  RfModuleFileNames names = rfmodule_file_names(c);
  const std::string exe = lower_kebab(c);
  const auto fill = [&](std::string text) {
    return replace_all(replace_all(replace_all(std::move(text), "@C@", c), "@EXE@", exe), "@DEFAULT@", "/" + exe);
  };
  return {{std::move(names.module),
           preamble + "//\n// A YARP RFModule around the filter; see CMakeLists.txt to build it.\n\n" + fill(kModule)},
          {std::move(names.main), preamble + "\n" + fill(kMain)},
          {std::move(names.cmake), fill(kCMake)}};
}

}  // namespace cgpip::codegen
