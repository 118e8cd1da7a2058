// Reading and writing in tests: the result, with the reader's or writer's
// message as a test failure when there is none.
#pragma once

#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <utility>

#include "gapless/io.h"

namespace gapless {

// The trial `bytes` holds; a failure (and an empty trial) when unreadable.
inline Trial read_ok(const std::string& bytes, const ReadOptions& options = {}) {
  Result<Trial> r = read_trial(bytes, options);
  EXPECT_TRUE(r.ok()) << r.error();
  return r.ok() ? std::move(*r) : Trial();
}

// The reader's message for `bytes`; a failure when they read.
inline std::string error_of(const std::string& bytes) {
  Result<Trial> r = read_trial(bytes);
  EXPECT_FALSE(r.ok());
  return r.ok() ? "" : r.error();
}

// Fails unless `got` holds the coordinates of `want`, equal as doubles
// (missing where it is missing). Only the coordinates: test_qualisys.cpp's
// expect_same_samples also compares markers, frames, times, rate and units.
inline void expect_same_coordinates(const Trial& got, const Trial& want) {
  ASSERT_EQ(got.xyz.size(), want.xyz.size());
  for (std::size_t i = 0; i < got.xyz.size(); ++i)
    ASSERT_TRUE(got.xyz[i] == want.xyz[i] || (std::isnan(got.xyz[i]) && std::isnan(want.xyz[i])))
        << i;
}

// `t` written in its own format; a failure (and "") when it cannot be.
inline std::string write_ok(const Trial& t) {
  Result<std::string> r = write_trial(t);
  EXPECT_TRUE(r.ok()) << r.error();
  return r.ok() ? *r : "";
}

}  // namespace gapless
