#pragma once

// The message of the error a call throws, for tests of error messages.

#include <string>
#include <utility>

#include "common/error.h"

namespace warmstart::testing {

// The what() of the E that f() throws, or "" when it throws none (so a test of the message
// fails, and EXPECT_EQ(ErrorOf(f), "") checks that f is accepted).
template <typename E = InputError, typename F>
std::string ErrorOf(F&& f) {
  try {
    std::forward<F>(f)();
  } catch (const E& e) {
    return e.what();
  }
  return "";
}

}  // namespace warmstart::testing
