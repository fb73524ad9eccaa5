// core::load_intrinsics: six finite numbers, whole image sides within the limit, each bad one
// named.
#include "core/camera.h"

#include <gtest/gtest.h>

#include "core/io.h"
#include "tests/testing/error_of.h"
#include "tests/testing/temp_dir.h"

namespace sixpack::core {
namespace {

class IntrinsicsTest : public sixpack::testing::TempDirTest {
 protected:
  std::string error_loading(const std::string& text) {
    const std::string file = path("intrinsics.txt");
    write_text_atomic(file, text);
    return sixpack::testing::error_of([&] { load_intrinsics(file); });
  }
};

TEST_F(IntrinsicsTest, ReadsSixNumbersWithComments) {
  write_text_atomic(path("k.txt"), "# fx fy cx cy width height\n150 151 80 60 160 120\n");
  EXPECT_EQ(load_intrinsics(path("k.txt")), (Intrinsics{150, 151, 80, 60, 160, 120}));
}

TEST_F(IntrinsicsTest, EachBadNumberIsNamed) {
  const std::string file = path("intrinsics.txt");
  EXPECT_EQ(error_loading("150 150 nan 60 160 120"),
            file + ": cx: expected a finite number, got nan");
  EXPECT_EQ(error_loading("150 inf 80 60 160 120"),
            file + ": fy: expected a finite number, got inf");
  EXPECT_EQ(error_loading("150 150 80 60 160.5 120"),
            file + ": width must be a whole number of pixels in [1, 8192], got 160.5");
  EXPECT_EQ(error_loading("150 150 80 60 160 1e9"),
            file + ": height must be a whole number of pixels in [1, 8192], got 1000000000");
  EXPECT_EQ(error_loading("-150 150 80 60 160 120"),
            file + ": focal lengths must be positive, got -150 and 150");
}

}  // namespace
}  // namespace sixpack::core
