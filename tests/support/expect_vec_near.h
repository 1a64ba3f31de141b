// EXPECT_VEC_NEAR(a, b, eps): GoogleTest's EXPECT_NEAR for each component of two GLM
// vectors of the same length, naming the component that differs.
#pragma once

#include <gtest/gtest.h>

#define EXPECT_VEC_NEAR(a, b, eps)                                    \
    do {                                                              \
        const auto va_ = (a);                                         \
        const auto vb_ = (b);                                         \
        for (int k_ = 0; k_ < va_.length(); ++k_)                     \
            EXPECT_NEAR(va_[k_], vb_[k_], eps) << "component " << k_; \
    } while (0)
