// Image tests, done the way VTK tests itself: each view of a bed made by a fixed procedure
// (never a live simulation) is rendered off screen at a fixed size and camera, without
// anti-aliasing, and compared with a committed baseline in tests/baselines/.
// Tolerance: a pixel is "bad" when a channel differs by more than 32 of 255; an image
// matches when at most 0.02 % of its pixels are bad (26 of 480x270), below the ~50 pixels
// that one moved grain changes. On a mismatch the new image and an amplified difference
// image are written to build/tests/render_output/ and the failure says where; a missing
// baseline writes a candidate there and fails. REPOSE_UPDATE_BASELINES=1 (or
// scripts/update_baselines.sh) rewrites the baselines on purpose.
#include <catch2/catch.hpp>
#include <cmath>
#include <cstdlib>
#include <filesystem>

#include "render/offscreen_canvas.hpp"
#include "render/synthetic_snapshot.hpp"
#include "render/views.hpp"
#include "image_baseline.hpp"

using namespace repose;
using namespace repose::test;
namespace fs = std::filesystem;

namespace {

constexpr int kWidth = 480, kHeight = 270;

SyntheticBed test_bed() {
    SyntheticBed bed;
    bed.length_m = 0.04;
    bed.zeta_m = 0.005;
    return bed;
}

ViewStyle test_style(bool caption = false) {
    ViewStyle st;
    st.width_px = kWidth;
    st.height_px = kHeight;
    st.caption = caption;
    st.scene_name = "image-test";
    st.speed_max_m_s = 0.5;
    return st;
}

double bed_theta_deg(const SyntheticBed& bed, double z) {
    return bed.theta_inf_deg +
           bed.delta_theta_deg * (std::exp(-z / bed.zeta_m) + std::exp(-(bed.length_m - z) / bed.zeta_m));
}

// The surface line the bed was built with (through the axis at Theta(z)), so that the
// image does not depend on the analysis code either.
SurfaceLine known_line(const SyntheticBed& bed, double z) {
    SurfaceLine line;
    line.valid = true;
    line.theta_deg = bed_theta_deg(bed, z);
    const double a = line.theta_deg * M_PI / 180;
    line.centre = {0, 0, 0};
    line.direction = {std::cos(a), std::sin(a), 0};
    line.half_length_m = 0.8 * bed.radius_m;
    return line;
}

// A profile with a known fit, as the angle meter's results would hold it.
nlohmann::json known_profile(const SyntheticBed& bed) {
    nlohmann::json raw = nlohmann::json::array();
    const int slices = 16;
    for (int k = 0; k < slices; ++k) {
        const double z = (k + 0.5) * bed.length_m / slices;
        raw.push_back({{"z_m", z},
                       {"theta_deg", bed_theta_deg(bed, z) + 0.3 * std::sin(7.0 * k)},
                       {"err_deg", 0.4 + 0.05 * (k % 3)}});
    }
    return {{"theta_profile", {{"raw", raw}}},
            {"slices", slices},
            {"slice_width_m", bed.length_m / slices},
            {"fit",
             {{"theta_inf_deg", bed.theta_inf_deg},
              {"theta_inf_err_deg", 0.2},
              {"delta_theta_deg", bed.delta_theta_deg},
              {"delta_theta_err_deg", 0.3},
              {"zeta_m", bed.zeta_m},
              {"zeta_err_m", 0.001}}}};
}

// The fixed bed at the test size, with the end-cap overlay it was built with.
struct TestFrame {
    SyntheticBed bed = test_bed();
    Snapshot s = synthetic_snapshot(bed);
    OffscreenCanvas canvas{kWidth, kHeight};
    FrameInput in;
    TestFrame() {
        in.snapshot = &s;
        in.line = known_line(bed, bed.diameter_m);
    }
};

}  // namespace

TEST_CASE("image comparison: identical images match, a changed pixel is counted", "[unit][render]") {
    Image a{4, 3, std::vector<std::uint8_t>(36, 100)};
    Image b = a;
    CHECK(compare_images(a, b, 0).bad_pixels == 0);
    b.pixel(2, 1)[1] = 140;
    const auto d = compare_images(a, b, 32);
    CHECK(d.bad_pixels == 1);
    CHECK(d.max_abs == 40);
    CHECK(d.amplified.pixel(2, 1)[1] == 255);
    CHECK(compare_images(a, b, 40).bad_pixels == 0);
    CHECK_FALSE(compare_images(a, Image{3, 4, std::vector<std::uint8_t>(36, 100)}, 0).same_size);
}

TEST_CASE("PNG round trip is lossless", "[unit][render]") {
    Image a{5, 2, {}};
    for (int i = 0; i < 30; ++i) a.rgb.push_back(std::uint8_t(i * 8));
    const fs::path p = output_dir() / "roundtrip.png";
    write_png(a, p.string());
    const Image b = read_png(p.string());
    CHECK(b.width == 5);
    CHECK(b.height == 2);
    CHECK(b.rgb == a.rgb);
}

TEST_CASE("views match their baselines", "[render]") {
    TestFrame frame;
    auto& [bed, s, canvas, in] = frame;
    check_against_baseline("endcap", render_view(canvas, View::endcap, in, test_style()));
    check_against_baseline("endcap_caption", render_view(canvas, View::endcap, in, test_style(true)));
    in.line = known_line(bed, 0.5 * bed.length_m);
    check_against_baseline("middle", render_view(canvas, View::middle, in, test_style()));
    check_against_baseline("3d", render_view(canvas, View::surface_3d, in, test_style()));
    FrameInput profile;
    profile.profile = known_profile(bed);
    check_against_baseline("profile", render_view(canvas, View::profile, profile, test_style()));
}

TEST_CASE("renders are deterministic: the same frame twice is the same image", "[render]") {
    TestFrame frame;
    auto& [bed, s, canvas, in] = frame;
    const Image a = render_view(canvas, View::endcap, in, test_style());
    const Image b = render_view(canvas, View::endcap, in, test_style());
    CHECK(compare_images(a, b, 0).bad_pixels == 0);
}

TEST_CASE("the comparison fails for a slightly changed scene", "[render]") {
    TestFrame frame;
    auto& [bed, s, canvas, in] = frame;
    const Image reference = render_view(canvas, View::endcap, in, test_style());

    SECTION("one grain moved by one diameter") {
        // The front grain highest above the surface line moves further up, into the empty
        // part of the drum; the overlay stays as it was.
        const double a = in.line.theta_deg * M_PI / 180;
        std::size_t top = 0;
        double best = -1e9;
        for (std::size_t i = 0; i < s.size(); ++i) {
            const Vec3 p = s.position_m[i];
            const double above = p.y * std::cos(a) - p.x * std::sin(a);
            if (p.z < bed.diameter_m && std::hypot(p.x, p.y) < 0.6 * bed.radius_m && above > best)
                best = above, top = i;
        }
        s.position_m[top] += Vec3{-std::sin(a), std::cos(a), 0} * bed.diameter_m;
        const auto d = compare_images(render_view(canvas, View::endcap, in, test_style()), reference, kPixelThreshold);
        INFO(d.bad_pixels << " bad pixels; tolerance " << kMaxBadFraction * kWidth * kHeight);
        CHECK(d.bad_fraction > kMaxBadFraction);
    }
    SECTION("the surface line rotated by 1 degree (label unchanged)") {
        FrameInput turned = in;
        turned.line = rotated(in.line, 1.0);
        turned.line.theta_deg = in.line.theta_deg;
        const auto d =
            compare_images(render_view(canvas, View::endcap, turned, test_style()), reference, kPixelThreshold);
        INFO(d.bad_pixels << " bad pixels; tolerance " << kMaxBadFraction * kWidth * kHeight);
        CHECK(d.bad_fraction > kMaxBadFraction);
    }
}

TEST_CASE("bad render input: a clear error", "[unit][render]") {
    CHECK_THROWS_WITH(parse_view("side"),
                      Catch::Contains("unknown view \"side\"") && Catch::Contains("endcap, middle, 3d, profile"));
    CHECK_THROWS_WITH(OffscreenCanvas(0, 720), Catch::Contains("0x720"));
    OffscreenCanvas canvas(64, 64);
    FrameInput none;
    ViewStyle st = test_style();
    st.width_px = st.height_px = 64;
    CHECK_THROWS_WITH(render_view(canvas, View::endcap, none, st), Catch::Contains("needs a snapshot"));
    CHECK_THROWS_WITH(render_view(canvas, View::profile, none, st), Catch::Contains("no profile"));
    st.width_px = 65;
    CHECK_THROWS_WITH(render_view(canvas, View::profile, none, st), Catch::Contains("canvas is 64x64"));
}
