// The force loop's builds (engine/force_kernel.hpp): the vector kernels compute each contact
// with the scalar reference's arithmetic and sum in its order, so from one state they must
// give the same bits, step after step, for every wall model and size distribution. Kernels
// this CPU cannot run are skipped (and said).
#include <catch2/catch.hpp>
#include <cmath>

#include "engine/run_phases.hpp"
#include "helpers.hpp"

using namespace repose;

namespace {

Engine falling_bed(const nlohmann::json& extra) {
    nlohmann::json j = {{"drum", {{"radius_m", 0.012}, {"length_m", 0.008}, {"omega_rpm", 30}}},
                        {"grains", {{"diameter_m", 0.0015}}},
                        {"contact", {{"stiffness_n_m", 1000}}},
                        {"time", {{"steps_per_contact", 10}}},
                        {"phases", {{"settle_max_s", 0.05}, {"transient_rev", 0}, {"measure_rev", 0}}}};
    j.merge_patch(extra);
    return Engine(parse_scene(j));
}

// Steps `steps` times with each kernel from the same start; every position and velocity must
// be identical to the reference's.
void check_kernels_agree(const nlohmann::json& extra, int steps) {
    Engine reference = falling_bed(extra);
    reference.set_kernel(ForceKernel::portable);
    const EngineState start = reference.state();
    for (int k = 0; k < steps; ++k) reference.step();
    REQUIRE(reference.max_pair_overlap() > 0.001);  // the grains collided: every pair path ran
    const Snapshot want = reference.snapshot("t");
    for (ForceKernel kernel : {ForceKernel::avx2, ForceKernel::avx512}) {
        if (!cpu_runs(kernel)) {
            WARN("this CPU cannot run the " << kernel_name(kernel) << " kernel: not compared");
            continue;
        }
        Engine other = falling_bed(extra);
        other.set_kernel(kernel);
        other.restore(start);
        for (int k = 0; k < steps; ++k) other.step();
        const Snapshot got = other.snapshot("t");
        REQUIRE(got.size() == want.size());
        std::size_t differ = 0;
        for (std::size_t i = 0; i < got.size(); ++i) {
            const Vec3 dx = got.position_m[i] - want.position_m[i], dv = got.velocity_m_s[i] - want.velocity_m_s[i];
            if (dx.x != 0 || dx.y != 0 || dx.z != 0 || dv.x != 0 || dv.y != 0 || dv.z != 0) ++differ;
        }
        for (std::size_t i = 0; i < other.grains().angular_velocity.size(); ++i) {
            const Vec3 dw = other.grains().angular_velocity[i] - reference.grains().angular_velocity[i];
            if (dw.x != 0 || dw.y != 0 || dw.z != 0) ++differ;
        }
        INFO(kernel_name(kernel) << " against portable, after " << steps << " steps");
        CHECK(differ == 0);
        CHECK(other.max_pair_overlap() == reference.max_pair_overlap());
        CHECK(other.max_wall_overlap() == reference.max_wall_overlap());
    }
}

}  // namespace

TEST_CASE("the vector force kernels give the reference's bits: capped drum, one size", "[physics]") {
    check_kernels_agree(nlohmann::json::object(), 3000);
}

TEST_CASE("the vector force kernels give the reference's bits: a size spread (damping table)", "[physics]") {
    check_kernels_agree(
        {{"grains", {{"spread", {{"type", "uniform"}, {"half_width_m", 0.0003}}}}}, {"fill", {{"fraction", 0.3}}}},
        3000);
}

TEST_CASE("the vector force kernels give the reference's bits: periodic axis and mirrored half drum", "[physics]") {
    check_kernels_agree({{"drum", {{"axial_boundary", "periodic"}}},
                         {"grains", {{"spread", {{"type", "uniform"}, {"half_width_m", 0.0003}}}}},
                         {"fill", {{"fraction", 0.3}}}},
                        3000);
    check_kernels_agree({{"drum", {{"axial_boundary", "mirror"}}}}, 3000);
}

TEST_CASE("the vector force kernels give the reference's bits: Hertz-Mindlin, rotating grains, rolling resistance",
          "[physics]") {
    check_kernels_agree({{"contact",
                          {{"stiffness_n_m", nullptr},
                           {"law", "hertz_mindlin"},
                           {"youngs_modulus_pa", 2e6},
                           {"rolling_resistance", {{"model", "epsd"}, {"friction_pp", 0.1}, {"friction_pw", 0.2}}}}},
                         {"drum", {{"axial_boundary", "mirror"}}}},
                        3000);
}

TEST_CASE("REPOSE_KERNEL picks a kernel and refuses an unknown one", "[unit]") {
    CHECK(cpu_runs(ForceKernel::portable));
    CHECK(std::string(kernel_name(ForceKernel::avx512)) == "avx512");
    ::setenv("REPOSE_KERNEL", "portable", 1);
    CHECK(default_force_kernel() == ForceKernel::portable);
    ::setenv("REPOSE_KERNEL", "sse9", 1);
    CHECK_THROWS_WITH(default_force_kernel(), Catch::Contains("expected portable, avx2 or avx512"));
    ::unsetenv("REPOSE_KERNEL");
}
