#include "ss/core/check.hpp"

#include <gtest/gtest.h>

namespace ss {
namespace {

TEST(Check, MessageNamesArgumentValueAndExpectation) {
  try {
    check_arg(false, "window", 4, "an odd number from 1 to 31");
    FAIL() << "no throw";
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(), "window = 4: expected an odd number from 1 to 31");
  }
}

TEST(Check, StringsAreQuoted) {
  EXPECT_THROW(check_arg(false, "order", "zigzag", "scanline, random or interval"), std::invalid_argument);
  try {
    check_arg(false, "order", std::string("zigzag"), "scanline");
    FAIL() << "no throw";
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(), "order = 'zigzag': expected scanline");
  }
}

TEST(Check, PassingCheckDoesNotThrow) { EXPECT_NO_THROW(check_arg(true, "x", 1, "anything")); }

TEST(Check, InputErrorNamesFile) {
  try {
    fail_input("image", "a.png", "truncated PNG");
    FAIL() << "no throw";
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(), "image 'a.png': truncated PNG");
  }
}

}  // namespace
}  // namespace ss
