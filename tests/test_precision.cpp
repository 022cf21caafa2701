// Why the engine is double only (docs/presets-and-accuracy.md): at the paper's dt a
// float position cannot take a slow grain's step without losing a tenth of it.
#include <catch2/catch.hpp>

TEST_CASE("precision: a float position drops a tenth of a slow grain's drift at the paper's dt", "[unit]") {
    const double dt_s = 6.55e-7, speed_m_s = 0.05;  // t_c/40 for k_n = 6e4 N/m; a grain in the bed's slow core
    const int steps = 200000;
    for (double z0 : {0.01, 0.1}) {
        float zf = float(z0);
        double zd = z0;
        const float step_f = float(dt_s * speed_m_s);
        for (int i = 0; i < steps; ++i) {
            zf = zf + step_f;
            zd = zd + dt_s * speed_m_s;
        }
        const double exact = steps * dt_s * speed_m_s;
        CHECK((zd - z0) / exact == Approx(1.0).epsilon(1e-9));
        const double float_ratio = (double(zf) - z0) / exact;
        INFO("z0 = " << z0 << " m: a float position moved " << float_ratio << " of the drift");
        if (z0 > 0.05)
            CHECK(float_ratio < 0.95);  // 0.91 here: every step rounded down by the same amount
        else
            CHECK(float_ratio > 0.99);  // near the origin the float grid is fine enough
    }
}
