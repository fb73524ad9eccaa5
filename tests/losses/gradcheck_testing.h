#pragma once
// EXPECT_GRADCHECK(f, inputs[, options]): autograd::gradcheck must pass; prints its message.
#include <gtest/gtest.h>

#include "autograd/gradcheck.h"

#define EXPECT_GRADCHECK(...)                                       \
  do {                                                              \
    const ::sixpack::autograd::GradcheckResult gradcheck_result_ =  \
        ::sixpack::autograd::gradcheck(__VA_ARGS__);                \
    EXPECT_TRUE(gradcheck_result_.ok) << gradcheck_result_.message; \
  } while (0)
