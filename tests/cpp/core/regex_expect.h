// Regex checks on messages with plain GoogleTest (no gmock): the error message must name the
// key, the value and the accepted range.
#pragma once

#include <regex>
#include <string>

#include <gtest/gtest.h>

namespace rcc::testing {

/// Passes when `text` contains a match of the ECMAScript regex `pattern`.
inline ::testing::AssertionResult ContainsRegex(const std::string& text, const std::string& pattern) {
  if (std::regex_search(text, std::regex(pattern))) return ::testing::AssertionSuccess();
  return ::testing::AssertionFailure() << "\"" << text << "\" does not match /" << pattern << "/";
}

}  // namespace rcc::testing

/// Expects `statement` to throw `exception_type` with a message matching `pattern`.
#define RCC_EXPECT_THROW_MATCHING(statement, exception_type, pattern)                 \
  do {                                                                                \
    try {                                                                             \
      statement;                                                                      \
      ADD_FAILURE() << "expected " #statement " to throw " #exception_type;           \
    } catch (const exception_type& error) {                                           \
      EXPECT_TRUE(::rcc::testing::ContainsRegex(error.what(), pattern));              \
    }                                                                                 \
  } while (false)
