#pragma once
// Image error metrics for the error-against-time study (and for tests): RMSE, relative MSE
// and PSNR of an image against a reference, over the RGB channels.
#include <string>
#include <vector>

namespace reyes {

struct ImageError {
  double rmse = 0;    // sqrt(mean (a - r)^2)
  double relmse = 0;  // mean (a - r)^2 / (r^2 + epsilon)
  double psnr = 0;    // 10 log10(1 / MSE), peak 1; +inf for identical images
  size_t values = 0;  // channel values compared
};

// `a` and `ref` hold `channels` floats per pixel; the first min(3, channels) are compared.
ImageError compare_pixels(const std::vector<float>& a, const std::vector<float>& ref, int channels,
                          double epsilon = 0.01);

// Reads two image files (any format OpenImageIO reads) of equal size; throws
// std::runtime_error naming the file on a read error or a size mismatch.
ImageError compare_image_files(const std::string& path, const std::string& ref_path,
                               double epsilon = 0.01);

}  // namespace reyes
