#pragma once
// The message of the core::Error that f throws; a test failure (and "<no error>") when none is.
#include <gtest/gtest.h>

#include <string>

#include "core/errors.h"

namespace sixpack::testing {

template <typename F>
std::string error_of(F&& f) {
  try {
    f();
  } catch (const core::Error& e) {
    return e.what();
  }
  ADD_FAILURE() << "no core::Error thrown";
  return "<no error>";
}

}  // namespace sixpack::testing
