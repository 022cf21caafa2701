// The benchmark behind `repose bench`: the rotating phase of fixed drums of 2.5 mm grains in
// R = 3.5 cm, the drum length following from the grain count at half fill. Settled beds are
// cached, so only the first run of a size pays for settling.
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#if defined(__x86_64__) || defined(__i386__)
#include <immintrin.h>
#endif

#include "bench/bench_session.hpp"
#include "engine/units.hpp"
#include "io/lammps_files.hpp"
#include "run/describe.hpp"
#include "run/thread_wait.hpp"
#include "engine/contact_constants.hpp"
#include "engine/engine.hpp"
#include "engine/fill.hpp"
#include "engine/run_phases.hpp"
#include "scene/scene_json.hpp"
#include "io/atomic_file.hpp"
#include "io/lammps_files.hpp"
#include "io/snapshot_vtp.hpp"
#include "bench/memory.hpp"
#include "version.hpp"

namespace fs = std::filesystem;

namespace repose {

namespace {

Scene bench_scene(long grains) {
    Scene s;
    s.name = "bench-" + std::to_string(grains);
    const double v_grain = kPi / 6.0 * std::pow(s.grains.diameter_m, 3);
    const double area = kPi * s.drum.radius_m * s.drum.radius_m;
    s.drum.length_m = double(grains) * v_grain / (s.fill.fraction * s.fill.packing_fraction * area);
    s.output.snapshots = false;
    return parse_scene(scene_to_json(s));  // the same checks as a user's scene
}

// A settled bed, from the cache or settled now (the run's own settle phase, at most 0.5 s
// simulated, nothing after it). Returns the seconds spent settling (0 from the cache).
double settled_bed(const Scene& scene, const fs::path& path, const BenchSettings& o, std::vector<InitialGrain>& out) {
    double settle_s = 0;
    if (!fs::exists(path)) {
        if (!o.quiet)
            std::fprintf(stderr, "bench: settling a bed once (%s, cached in %s)\n", scene.name.c_str(),
                         path.parent_path().c_str());
        Scene settle_scene = scene;
        settle_scene.phases.settle_max_s = 0.5;
        settle_scene.phases.transient_rev = settle_scene.phases.measure_rev = 0.0;
        Engine settling(settle_scene);
        auto t1 = std::chrono::steady_clock::now();
        run_phases(settling, {}, nullptr);
        settle_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t1).count();
        fs::create_directories(path.parent_path());
        write_snapshot_vtp(settling.snapshot("settle"), path.string());
    }
    Snapshot bed = read_snapshot_vtp(path.string());
    out.resize(bed.size());
    for (std::size_t i = 0; i < bed.size(); ++i)
        out[i] = {bed.id[i], bed.position_m[i], bed.velocity_m_s[i], bed.diameter_m[i]};
    return settle_s;
}

// A settled bed of any length from one settled periodic slab: its copies laid end to end
// (the slab is periodic, so the copies join without a seam), cut at the caps.
constexpr double kTileLength_m = 0.025;
double tiled_bed(const Scene& scene, const std::string& cache, const BenchSettings& o, std::vector<InitialGrain>& out) {
    Scene tile = scene;
    tile.name = "bench-tile";
    tile.drum.length_m = kTileLength_m;
    tile.drum.periodic_axis = true;
    tile.analysis.needs_theta_endcap = tile.analysis.needs_profile = tile.analysis.needs_both_caps = false;
    tile = parse_scene(scene_to_json(tile));
    std::vector<InitialGrain> slab;
    const double settle_s = settled_bed(tile, fs::path(cache) / ("bench-tile-" + scene_hash(tile) + ".vtp"), o, slab);
    const double L = scene.drum.length_m;
    out.clear();
    for (int k = 0; k * kTileLength_m < L; ++k)
        for (const InitialGrain& g : slab) {
            InitialGrain c = g;
            c.position_m.z += k * kTileLength_m;
            const double r = 0.5 * c.diameter_m;
            if (c.position_m.z - r < 0 || c.position_m.z + r > L) continue;  // through a cap
            c.id = std::uint32_t(out.size());
            out.push_back(c);
        }
    return settle_s;
}

std::string default_cache() {
    if (const char* x = std::getenv("XDG_CACHE_HOME")) return std::string(x) + "/repose";
    if (const char* h = std::getenv("HOME")) return std::string(h) + "/.cache/repose";
    return "/tmp/repose-cache";
}

// The bed and the constants in LAMMPS's terms (bench/peers/drum.lmp reads them): atom_style
// sphere data, and `variable` lines. LAMMPS's gran dashpots are per unit effective mass
// (1/s); ours are N s/m, so they are divided by the pair's and the wall contact's m_eff.
void export_lammps(const Engine& e, const std::string& name, const std::string& dir) {
    fs::create_directories(dir);
    const PhysicsScene& s = e.scene();
    const Snapshot bed = e.snapshot("bench");
    write_file_atomic(dir + "/bed.data",
                      lammps_data_text(bed, s.grains.density_kg_m3, "repose settled bed (" + name + ")"));
    const ContactConstants& c = e.constants();
    const double m = grain_mass(s.grains.diameter_m, s.grains.density_kg_m3);
    const double R = s.drum.radius_m, L = s.drum.length_m;
    std::string params;
    char line[256];
    auto var = [&](const char* name, double value) {
        std::snprintf(line, sizeof line, "variable %s equal %.17g\n", name, value);
        params += line;
    };
    var("kn", c.k_n);
    var("kt_wall", c.k_s);
    var("gamman_pair", c.pair.normal(0.5 * m) / (0.5 * m));
    var("gammat_pair", c.pair.tangential(0.5 * m) / (0.5 * m));
    var("gamman_wall", c.wall.normal(m) / m);
    var("mu_pair", c.mu_pp);
    var("mu_wall", c.mu_pw);
    var("dt", c.dt_s);
    var("radius", R);
    var("length", L);
    var("omega", rad_s_from_rpm(s.drum.omega_rpm));
    var("g", norm(s.gravity_m_s2));
    var("skin", e.neighbours().skin());
    write_file_atomic(dir + "/params.lmp", params);
}

// The bed mirrored in x (copy 1), in z (copy 2) or both (copy 3): a mirror image of a
// settled bed is a settled bed with the same contacts, met in another order once sorted by cell.
std::vector<InitialGrain> mirrored(std::vector<InitialGrain> bed, int copy, double length_m) {
    for (InitialGrain& g : bed) {
        if (copy & 1) g.position_m.x = -g.position_m.x, g.velocity_m_s.x = -g.velocity_m_s.x;
        if (copy & 2) g.position_m.z = length_m - g.position_m.z, g.velocity_m_s.z = -g.velocity_m_s.z;
    }
    return bed;
}

template <class T>
void evict(const std::vector<T>& v) {
#if defined(__x86_64__) || defined(__i386__)
    const char* p = reinterpret_cast<const char*>(v.data());
    for (std::size_t b = 0; b < v.size() * sizeof(T); b += 64) _mm_clflush(p + b);
#else
    (void)v;
    throw std::runtime_error("--evict-caches: flushing caches is written for x86 only");
#endif
}

// Every array the step reads or writes, out of every cache level.
void evict_engine(const Engine& e) {
    const Grains& g = e.grains();
    evict(g.position), evict(g.velocity), evict(g.force), evict(g.radius), evict(g.inv_mass), evict(g.id);
    for (const auto& w : g.wall_spring) evict(w);
    evict(e.neighbours().partners()), evict(e.neighbours().starts());
#if defined(__x86_64__) || defined(__i386__)
    _mm_mfence();
#endif
}

}  // namespace

nlohmann::json bench_one(long grains, const BenchSettings& o) {
    Scene scene = bench_scene(grains);
    const std::string cache = o.cache_dir.empty() ? default_cache() : o.cache_dir;
    const fs::path bed_path = fs::path(cache) / ("bench-bed-" + scene_hash(scene) + ".vtp");

    double settle_s = 0;
    bool cached = fs::exists(bed_path);
    std::vector<InitialGrain> start;
    if (o.unsettled) {
        start = lattice_fill(scene);
        cached = false;
    } else if (o.tiled) {
        settle_s = tiled_bed(scene, cache, o, start);
        cached = settle_s == 0;
    } else {
        settle_s = settled_bed(scene, bed_path, o, start);
    }
    // Memory: the process before the engine exists (the bed's own list excluded) against
    // the peak while it steps.
    const std::size_t start_bytes = start.capacity() * sizeof(InitialGrain);
    const std::size_t rss_before = resident_bytes() - std::min(resident_bytes(), start_bytes);
    auto t0 = std::chrono::steady_clock::now();
    auto engine = std::make_unique<Engine>(scene, &start);
    const double setup_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    std::vector<std::unique_ptr<Engine>> copies;  // the mirrored copies, beyond the first
    for (int c = 1; c < o.mirrored_copies; ++c) {
        const std::vector<InitialGrain> bed = mirrored(start, c, scene.drum.length_m);
        copies.push_back(std::make_unique<Engine>(scene, &bed));
    }
    std::vector<InitialGrain> start_copy;
    if (!o.export_lammps.empty()) start_copy = start;
    std::vector<InitialGrain>().swap(start);
    std::vector<Engine*> engines{engine.get()};
    for (auto& c : copies) engines.push_back(c.get());
    for (Engine* e : engines) {
        e->set_threads(o.threads);
        e->set_omega(rad_s_from_rpm(scene.drum.omega_rpm));
    }
    for (long k = 0; k < o.warm_steps; ++k)
        for (Engine* e : engines) e->step();
    const bool peak_reset = reset_peak_resident();
    const std::uint64_t rebuilds0 = engine->neighbour_rebuilds();
    const long steps =
        o.particle_steps > 0 ? std::max(10L, long(std::ceil(o.particle_steps / double(engine->size())))) : o.steps;
    double wall = 0;       // the timed steps of every copy
    if (o.evict_caches) {  // each step timed alone, after its eviction
        for (long k = 0; k < steps; ++k)
            for (Engine* e : engines) {
                evict_engine(*e);
                auto t = std::chrono::steady_clock::now();
                e->step();
                wall += std::chrono::duration<double>(std::chrono::steady_clock::now() - t).count();
            }
    } else {
        auto t_run = std::chrono::steady_clock::now();
        for (long k = 0; k < steps; ++k)
            for (Engine* e : engines) e->step();
        wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t_run).count();
    }
    const std::size_t peak = peak_reset ? peak_resident_bytes() : resident_bytes();
    const double n = double(engine->size()), grain_steps = n * double(steps) * double(engines.size());
    if (!o.export_lammps.empty()) {  // the bed as it was before the timed steps
        Engine fresh(scene, &start_copy);
        export_lammps(fresh, scene.name, o.export_lammps);
    }
    return {
        {"particles", engine->size()},
        {"steps", steps},
        {"threads", o.threads},
        {"force_kernel", kernel_name(engine->kernel())},
        {"omp_wait_policy", thread_wait_text()},
        {"particle_steps_per_second", grain_steps / wall},
        {"ns_per_particle_step", 1e9 * wall / grain_steps},
        {"bytes_per_grain", double(peak > rss_before ? peak - rss_before : 0) / (n * double(engines.size()))},
        {"warm_steps", o.warm_steps},
        {"mirrored_copies", engines.size()},
        {"evicted_caches", o.evict_caches},
        {"engine_bytes_per_grain", double(engine->bytes()) / n},
        {"wall_seconds", wall},
        {"setup_seconds", setup_s},
        {"settle_seconds", settle_s},
        {"bed_from_cache", cached},
        {"bed", o.unsettled ? "unsettled lattice"
                : o.tiled   ? "settled periodic slab, tiled"
                            : "settled"},
        {"drum_length_m", scene.drum.length_m},
        {"drum_radius_m", scene.drum.radius_m},
        {"dt_s", engine->dt()},
        {"neighbour_rebuilds", engine->neighbour_rebuilds() - rebuilds0},
        {"list_pairs_per_grain", double(engine->neighbours().pair_count()) / n},
        {"git_revision", REPOSE_GIT_REVISION},
    };
}

}  // namespace repose
