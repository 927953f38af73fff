#include "emit_icvision.hpp"

#include "cpp_text.hpp"

namespace cgpip::codegen {

namespace {

constexpr const char* kRunFilter = R"(@C@::@C@() { setName("@C@"); }

void @C@::setUsedInputs() {
  // runFilter() rebuilds the frame from the red, green and blue input images.
  UsedInputs.Add(1);
  UsedInputs.Add(2);
  UsedInputs.Add(3);
}

icImage* @C@::runFilter() {
  // InputImages[1..3] are icVision's red, green and blue planes (IPL_DEPTH_32F, the camera's 0..255 values).
  // icVision's own grey and HSV planes use other conversions and ranges (hue 0..360, saturation 0..1) than
  // the planes this filter was evolved on, so the frame is rebuilt and converted as in training. (With an
  // icVision --scale other than 1 these planes are resized, and rounding them only approximates the frame.)
  std::vector<cv::Mat> bgr32 = {cv::cvarrToMat(InputImages[3]->Image), cv::cvarrToMat(InputImages[2]->Image),
                                cv::cvarrToMat(InputImages[1]->Image)};
  cv::Mat merged, frame;
  cv::merge(bgr32, merged);
  merged.convertTo(frame, CV_8U);
  const cv::Mat result = applyPlanes(planesFromFrame(frame, kUsedPlanes));
  // icVision keeps the pixels above 250 of the returned image: the object is 255, the rest 0.
  icImage* out = new icImage(cvSize(result.cols, result.rows));
  cv::Mat image = cv::cvarrToMat(out->Image);
  result.convertTo(image, CV_32F);
  return out;
}

)";

}  // namespace

std::vector<GeneratedFile> icvision_files(const FilterShape& shape, const std::string& preamble,
                                          const std::string& runtime_includes) {
  const std::string& c = shape.class_name;
  const std::string guard = "CGPIP_" + c + "_H";
  std::string header =
      preamble +
      "//\n// An icVision filter module (Juxi/icVision): put this folder next to icVision's src/icFilterModule,\n"
      "// e.g. as src/evolvedFilters, and compile it with C++17 and OpenCV 4.\n\n#ifndef " +
      guard + "\n#define " + guard +
      "\n\n#include <vector>\n\n#include <opencv2/core.hpp>\n\n"
      "#include \"../icFilterModule/icEvolvedFilterModule.h\"\n#include \"../icFilterModule/icImage.h\"\n\n";
  header += "class " + c +
            " : public EvolvedFilterModule {\n protected:\n  virtual void setUsedInputs();\n\n public:\n  " + c +
            "();\n  // The evolved filter on icVision's input images: the mask as a 32F image, object 255.\n"
            "  icImage* runFilter();\n\n" +
            public_member_declarations(shape) + "\n private:\n" + private_member_declarations(shape) +
            "};\n\n#endif  // " + guard + "\n";
  std::string source =
      preamble + "\n#include \"" + c + ".h\"\n\n#include <cstddef>\n#include <stdexcept>\n#include <string>\n\n" +
      "#include <opencv2/core/check.hpp>\n#include <opencv2/core/core_c.h>\n#include <opencv2/imgproc.hpp>\n\n" +
      runtime_includes + "\n" + replace_all(kRunFilter, "@C@", c) + member_definitions(shape);
  return {{c + ".h", std::move(header)}, {c + ".cpp", std::move(source)}};
}

}  // namespace cgpip::codegen
