// A stand-in for icVision's boolList: which input images a filter uses.

#ifndef CGPIP_TEST_ICVISION_BOOLLIST_H
#define CGPIP_TEST_ICVISION_BOOLLIST_H

#include <set>

class boolList {
 public:
  void Add(int index) { used_.insert(index); }
  bool uses(int index) const { return used_.count(index) != 0; }
  void clear() { used_.clear(); }

 private:
  std::set<int> used_;
};

#endif
