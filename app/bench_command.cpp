// `repose bench`: the sizes asked for through bench/bench_session, printed as lines or JSON.
#include <cstdio>

#include "bench/bench_session.hpp"
#include "commands.hpp"

namespace repose {

int bench_command(const BenchOptions& o) {
    const std::vector<long> sizes = !o.grains.empty() ? o.grains : std::vector<long>{3500, 29000};
    std::vector<nlohmann::json> results;
    for (long n : sizes) {
        BenchSettings settings = o;
        settings.quiet = o.json;  // a JSON reader gets nothing but the objects
        auto r = bench_one(n, settings);
        results.push_back(r);
        if (o.json) {
            std::printf("%s\n", r.dump().c_str());
        } else {
            std::string diagnostics;
            if (o.mirrored_copies > 1)
                diagnostics += "  " + std::to_string(o.mirrored_copies) + " mirrored copies in turn";
            if (o.evict_caches) diagnostics += "  caches evicted before each step";
            std::printf(
                "%8zu grains  L = %.4f m  %6ld steps  %.3e particle-steps/s  %.1f ns/particle-step  %.0f bytes/grain "
                "(RSS)  %.0f bytes/grain (arrays)  %s kernel%s\n",
                r["particles"].get<std::size_t>(), r["drum_length_m"].get<double>(), r["steps"].get<long>(),
                r["particle_steps_per_second"].get<double>(), r["ns_per_particle_step"].get<double>(),
                r["bytes_per_grain"].get<double>(), r["engine_bytes_per_grain"].get<double>(),
                r["force_kernel"].get<std::string>().c_str(), diagnostics.c_str());
        }
    }
    if (results.size() >= 2 && !o.json) {
        const double first = results[0]["ns_per_particle_step"];
        for (std::size_t k = 1; k < results.size(); ++k)
            std::printf(
                "cost per particle-step, %zu / %zu grains: %.2f (O(N) means near 1; the target is within 1.3x)\n",
                results[k]["particles"].get<std::size_t>(), results[0]["particles"].get<std::size_t>(),
                results[k]["ns_per_particle_step"].get<double>() / first);
    }
    return 0;
}

}  // namespace repose
