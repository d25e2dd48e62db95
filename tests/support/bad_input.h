// The message of the skinbot::Error(kBadInput) a call throws; a failure when it throws another
// kind or nothing (shared by the tests of readers and validators).
#pragma once

#include <gtest/gtest.h>

#include <functional>
#include <string>

#include "core/error.h"

namespace skinbot::test {

inline std::string badInputMessage(const std::function<void()>& f) {
  try {
    f();
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::kBadInput) << e.what();
    return e.what();
  }
  ADD_FAILURE() << "no error";
  return "";
}

}  // namespace skinbot::test
