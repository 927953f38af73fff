// A stand-in for icVision's src/icFilterModule/icImage.h (Juxi/icVision), which cannot be installed here:
// the declarations an evolved filter uses (the IplImage* member, the constructors and the destructor),
// implemented on OpenCV 4's C API so that a generated filter can be compiled and run against it. icImage's
// image operations (add, gauss, ...) are left out: cgpip's filters call cgpip::ops instead.

#ifndef CGPIP_TEST_ICVISION_ICIMAGE_H
#define CGPIP_TEST_ICVISION_ICIMAGE_H

#include <opencv2/core/core_c.h>

class icImage {
 public:
  IplImage* Image;

  icImage() : Image(nullptr) {}
  // Takes ownership of img_in, as icVision's does.
  explicit icImage(IplImage* img_in) : Image(img_in) {}
  // A single-channel 32F image of this size.
  explicit icImage(CvSize size) : Image(cvCreateImage(size, IPL_DEPTH_32F, 1)) {}
  icImage(double value, int width, int height) : Image(cvCreateImage(cvSize(width, height), IPL_DEPTH_32F, 1)) {
    cvSet(Image, cvRealScalar(value));
  }
  ~icImage() {
    if (Image) cvReleaseImage(&Image);
  }
  icImage(const icImage&) = delete;
  icImage& operator=(const icImage&) = delete;

  CvSize getSize() { return cvGetSize(Image); }
};

#endif
