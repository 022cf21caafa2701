// An RGB image in memory (row 0 at the top), PNG in and out, and the comparison the image
// tests use.
#pragma once
#include <cstdint>
#include <string>
#include <vector>

namespace repose {

struct Image {
    int width = 0, height = 0;
    std::vector<std::uint8_t> rgb;  // width * height * 3
    std::uint8_t* pixel(int x, int y) { return &rgb[3 * (std::size_t(y) * width + x)]; }
    const std::uint8_t* pixel(int x, int y) const { return &rgb[3 * (std::size_t(y) * width + x)]; }
};

std::string encode_png(const Image& image);
void write_png(const Image& image, const std::string& path);  // atomic
Image read_png(const std::string& path);                      // throws naming the file

// Per pixel, the largest difference over the three channels (0-255). Two images match when
// at most `max_bad_fraction` of the pixels differ by more than `pixel_threshold`.
struct ImageDifference {
    bool same_size = false;
    double bad_fraction = 1.0;  // pixels over the threshold / all pixels
    int bad_pixels = 0;
    double mean_abs = 255.0;  // mean of the per-pixel difference
    int max_abs = 255;
    Image amplified;  // |a - b| x 8, clamped: where they differ, bright
};
ImageDifference compare_images(const Image& a, const Image& b, int pixel_threshold);

}  // namespace repose
