// A stand-in for icVision's src/icFilterModule/icEvolvedFilterModule.h (Juxi/icVision): the members an
// evolved filter overrides or reads (setUsedInputs, runFilter, InputImages, UsedInputs, ImageWidth,
// ImageHeight, setName), without YARP. In icVision, updateModule() calls setUsedInputs(), builds
// InputImages[0..6] = grey, R, G, B, H, S, V as 32F images (NULL where unused), calls runFilter() and keeps
// the pixels of its result above 250.

#ifndef CGPIP_TEST_ICVISION_EVOLVEDFILTERMODULE_H
#define CGPIP_TEST_ICVISION_EVOLVEDFILTERMODULE_H

#include <string>
#include <vector>

#include "boolList.h"
#include "icImage.h"

class EvolvedFilterModule {
 protected:
  boolList UsedInputs;
  virtual void setUsedInputs() {}

  std::vector<icImage*> InputImages;

  int ImageWidth = 640;
  int ImageHeight = 480;

  void setName(const char* name) { moduleName = name; }
  std::string moduleName;

 public:
  EvolvedFilterModule() = default;
  virtual ~EvolvedFilterModule() = default;

  virtual icImage* runFilter() { return nullptr; }
};

#endif
