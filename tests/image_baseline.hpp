// Image tests against committed baselines (tests/baselines/NAME.png), shared by the view
// and figure tests. A pixel is "bad" when a channel differs by more than 32 of 255; an
// image matches when at most 0.02 % of its pixels are bad. On a mismatch the new image and
// an amplified difference image go to build/tests/render_output/ and the failure says
// where; a missing baseline writes a candidate there and fails. REPOSE_UPDATE_BASELINES=1
// (scripts/update_baselines.sh) rewrites the baselines on purpose.
#pragma once
#include <catch2/catch.hpp>
#include <cstdlib>
#include <filesystem>
#include <string>

#include "render/image.hpp"

namespace repose::test {

namespace fs = std::filesystem;

inline constexpr int kPixelThreshold = 32;
inline constexpr double kMaxBadFraction = 2e-4;

inline fs::path output_dir() {
    fs::path dir = fs::path(REPOSE_BINARY_DIR) / "tests" / "render_output";
    fs::create_directories(dir);
    return dir;
}

// Compares with the baseline `name`; returns the difference for further checks.
inline ImageDifference check_against_baseline(const std::string& name, const Image& image) {
    const fs::path baseline = fs::path(REPOSE_SOURCE_DIR) / "tests" / "baselines" / (name + ".png");
    const char* update = std::getenv("REPOSE_UPDATE_BASELINES");
    if (update && std::string(update) == "1") {
        write_png(image, baseline.string());
        WARN("baseline rewritten: " << baseline.string());
        return compare_images(image, image, kPixelThreshold);
    }
    const fs::path candidate = output_dir() / (name + ".png");
    if (!fs::exists(baseline)) {
        write_png(image, candidate.string());
        FAIL("no baseline " << baseline.string() << "; candidate written to " << candidate.string()
                            << " (accept it with scripts/update_baselines.sh)");
    }
    const Image expected = read_png(baseline.string());
    ImageDifference diff = compare_images(image, expected, kPixelThreshold);
    if (!diff.same_size || diff.bad_fraction > kMaxBadFraction) {
        write_png(image, candidate.string());
        const fs::path diff_path = output_dir() / (name + ".diff.png");
        if (diff.same_size) write_png(diff.amplified, diff_path.string());
        FAIL(
            name << ": " << diff.bad_pixels << " pixels (" << 100 * diff.bad_fraction << " %) differ by more than "
                 << kPixelThreshold << "; tolerance " << 100 * kMaxBadFraction
                 << " %. New image: " << candidate.string()
                 << (diff.same_size ? ", amplified difference: " + diff_path.string() : std::string(", sizes differ")));
    }
    return diff;
}

inline bool compare_images_equal(const Image& a, const Image& b) {
    return a.width == b.width && a.height == b.height && a.rgb == b.rgb;
}

}  // namespace repose::test
