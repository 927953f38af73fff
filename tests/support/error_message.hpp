#pragma once
// The message of the error a call throws, for tests that check what a refusal says; "" when it throws nothing.

#include <string>

namespace cgpip::test {

template <class Error, class Call>
std::string error_message(Call&& call) {
  try {
    call();
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

}  // namespace cgpip::test
