#pragma once
// Stand-in (see ../../README.md): yarp::os::RFModule's virtual interface and its loop.
#include "yarp/os/ResourceFinder.h"

namespace yarp::os {
class RFModule {
 public:
  virtual ~RFModule() = default;
  virtual bool configure(ResourceFinder&) { return true; }
  virtual double getPeriod() { return 1.0; }
  virtual bool updateModule() = 0;
  virtual bool interruptModule() { return true; }
  virtual bool close() { return true; }
  int runModule(ResourceFinder& rf) {
    if (!configure(rf)) return 1;
    while (updateModule()) {}
    interruptModule();
    close();
    return 0;
  }
};
}  // namespace yarp::os
