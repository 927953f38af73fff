#pragma once
// One check for "these two ways of counting agree pixel for pixel", with the count that differs named.

#include <catch2/catch.hpp>

#include "cgpip/island/fitness.hpp"

namespace cgpip::test {

inline void check_same(const Confusion& a, const Confusion& b) {
  CHECK(a.tp == b.tp);
  CHECK(a.fp == b.fp);
  CHECK(a.tn == b.tn);
  CHECK(a.fn == b.fn);
}

}  // namespace cgpip::test
