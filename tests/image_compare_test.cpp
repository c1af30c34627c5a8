// Image error metrics: known differences give known RMSE, relMSE and PSNR.
#include "common/image/image_compare.h"

#include <gtest/gtest.h>

#include <cmath>

namespace reyes {
namespace {

TEST(ImageCompare, IdenticalImagesHaveNoError) {
  std::vector<float> a = {0.1f, 0.2f, 0.3f, 1.0f, 0.5f, 0.5f, 0.5f, 1.0f};
  ImageError e = compare_pixels(a, a, 4);
  EXPECT_EQ(e.rmse, 0.0);
  EXPECT_EQ(e.relmse, 0.0);
  EXPECT_TRUE(std::isinf(e.psnr));
  EXPECT_EQ(e.values, 6u);  // RGB of two pixels: alpha is not compared
}

TEST(ImageCompare, KnownDifference) {
  // Every RGB value off by 0.1 against a reference of 0.5; alpha differs but is ignored.
  std::vector<float> ref(4 * 10, 0.5f), a(4 * 10, 0.6f);
  for (size_t i = 3; i < a.size(); i += 4) a[i] = 0.0f;
  ImageError e = compare_pixels(a, ref, 4, 0.01);
  EXPECT_NEAR(e.rmse, 0.1, 1e-6);
  EXPECT_NEAR(e.relmse, 0.01 / (0.25 + 0.01), 1e-6);
  EXPECT_NEAR(e.psnr, 20.0, 1e-4);  // 10 log10(1 / 0.01)
}

TEST(ImageCompare, RelMseWeighsDarkPixelsMore) {
  std::vector<float> ref = {0.0f, 1.0f}, a = {0.1f, 1.1f};
  ImageError e = compare_pixels(a, ref, 1, 0.01);
  EXPECT_NEAR(e.relmse, 0.5 * (0.01 / 0.01 + 0.01 / 1.01), 1e-6);
}

TEST(ImageCompare, SizeMismatchIsAnError) {
  EXPECT_THROW(compare_pixels({0.0f, 1.0f}, {0.0f}, 1), std::runtime_error);
}

TEST(ImageCompare, MissingFileIsNamed) {
  try {
    compare_image_files("/nonexistent/a.exr", "/nonexistent/b.exr");
    FAIL();
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/a.exr"), std::string::npos);
  }
}

}  // namespace
}  // namespace reyes
