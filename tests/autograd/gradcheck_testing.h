#pragma once
// GRADCHECK_OP(name, f, inputs[, options]): runs autograd::gradcheck(f, inputs, options) and
// expects it to pass, reporting the op name and gradcheck's message. The literal
// `GRADCHECK_OP("name"` is also what op_coverage_test.cpp looks for in the text of
// tests/autograd/*_gradcheck_test.cpp to prove every op of autograd::op_names() is checked, so
// always write the name as a string literal directly after the parenthesis. The check also
// fails when the function's graph has no node of that op, so a marker cannot name an op it
// does not check.
//
//   GRADCHECK_OP("mul", [](const auto& v) { return mul(v[0], v[1]); },
//                {random_tensor({2, 3}, 1), random_tensor({3}, 2)});
#include <gtest/gtest.h>

#include "autograd/gradcheck.h"

#define GRADCHECK_OP(name, ...)                                                         \
  do {                                                                                  \
    const ::sixpack::autograd::GradcheckResult gradcheck_result_ =                      \
        ::sixpack::autograd::gradcheck(__VA_ARGS__);                                    \
    EXPECT_TRUE(gradcheck_result_.ok) << (name) << ": " << gradcheck_result_.message;   \
    EXPECT_TRUE(gradcheck_result_.ops.contains(name))                                   \
        << "GRADCHECK_OP(\"" << (name) << "\"): the checked function has no such node"; \
  } while (0)
