#include "engine.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numeric>

#include "contact_law.hpp"
#include "fill.hpp"
#include "config_error.hpp"
#include "units.hpp"

#include <omp.h>

#include <exception>

namespace repose {

namespace {

template <class T>
void permute(std::vector<T>& v, const std::vector<std::uint32_t>& order, std::vector<T>& scratch) {
    reserve_in_huge_pages(scratch, v.size());
    scratch.resize(v.size());
    for (std::size_t k = 0; k < order.size(); ++k) scratch[k] = v[order[k]];
    v.swap(scratch);
}
}  // namespace

Engine::Engine(const PhysicsScene& scene, const std::vector<InitialGrain>* initial)
    : scene_(scene), kernel_(default_force_kernel()) {
    std::vector<InitialGrain> made;  // only when the caller gives none (a copy of a million costs 64 MB)
    if (!initial && scene_.explicit_particles()) {
        for (std::size_t i = 0; i < scene_.particles.size(); ++i) {
            const auto& p = scene_.particles[i];
            made.push_back({std::uint32_t(i), p.position_m, p.velocity_m_s, p.diameter_m});
        }
    } else if (!initial) {
        made = lattice_fill(scene_);
    }
    const std::vector<InitialGrain>& start = initial ? *initial : made;
    if (start.empty()) throw ConfigError("the scene has no grains");

    double d_min = start[0].diameter_m, d_max = d_min, d_sum = 0;
    for (const auto& g : start) {
        d_min = std::min(d_min, g.diameter_m);
        d_max = std::max(d_max, g.diameter_m);
        d_sum += g.diameter_m;
    }
    d_mean_ = d_sum / double(start.size());
    constants_ = derive_contact_constants(scene_, d_min, d_mean_, d_max);
    padded_gamma_n_ = DampingTable::padded(constants_.pair.gamma_n);
    padded_gamma_t_ = DampingTable::padded(constants_.pair.gamma_t);

    walls_.radius_m = scene_.drum.radius_m;
    walls_.length_m = scene_.drum.length_m;
    walls_.omega_rad_s = 0.0;

    grains_.resize(start.size());
    for (std::size_t i = 0; i < start.size(); ++i) {
        grains_.position[i] = start[i].position_m;
        grains_.velocity[i] = start[i].velocity_m_s;
        grains_.radius[i] = 0.5 * start[i].diameter_m;
        grains_.inv_mass[i] = 1.0 / grain_mass(start[i].diameter_m, scene_.grains.density_kg_m3);
        grains_.id[i] = start[i].id;
    }
    const double skin = 0.1 * d_max;
    half_skin_ = 0.5 * skin;
    const double R = scene_.drum.radius_m;
    period_m_ = scene_.drum.periodic_axis ? scene_.drum.length_m : 0.0;
    inv_period_ = period_m_ > 0 ? 1.0 / period_m_ : 0.0;
    mirror_ = scene_.drum.mirror_axis;
    if (period_m_ > 0 && scene_.drum.length_m < 3 * (d_max + skin))
        throw ConfigError(
            "drum.length_m = " + std::to_string(scene_.drum.length_m) +
            ": a periodic axis needs at least 3 neighbour cells, L >= " + std::to_string(3 * (d_max + skin)) + " m");
    neighbours_.configure({-R, -R, 0.0}, {R, R, scene_.drum.length_m}, d_max, skin, period_m_);
    rebuild_neighbours();
    std::fill(grains_.force.begin(), grains_.force.end(), Vec3{});
    compute_forces();
    reset_overlap_record();
}

void Engine::reorder(const std::vector<std::uint32_t>& order) {
    permute(grains_.position, order, vec_scratch_);
    permute(grains_.velocity, order, vec_scratch_);
    permute(grains_.force, order, vec_scratch_);
    for (auto& w : grains_.wall_spring) permute(w, order, vec_scratch_);
    permute(grains_.radius, order, real_scratch_);
    permute(grains_.inv_mass, order, real_scratch_);
    permute(grains_.id, order, id_scratch_);
}

void Engine::rebuild_neighbours() {
    check_inside();
    // Sort grains by cell first: pair partners then sit close in memory.
    neighbours_.cell_order(grains_.position, order_scratch_);
    reorder(order_scratch_);
    neighbours_.build(grains_.position, grains_.radius);
    travel_since_build_ = 0.0;
    ++rebuilds_;
}

// The forces on grains [lo, hi) and their pair partners, added into `f`. The axial
// boundary is a template parameter so that the drum with caps pays nothing per pair for
// the periodic one's nearest image.
// One damping constant (monodisperse grains) needs no table lookup per pair. The kernel is
// one body built three times (engine/force_kernel.hpp), chosen here once a call.
void Engine::force_range(std::size_t lo, std::size_t hi, Vec3* f, double& max_pair, double& max_wall) {
    const bool mono = constants_.pair.gamma_n.size() == 1;
    if (period_m_ > 0)
        mono ? force_range_kernel<true, true>(lo, hi, f, max_pair, max_wall)
             : force_range_kernel<true, false>(lo, hi, f, max_pair, max_wall);
    else
        mono ? force_range_kernel<false, true>(lo, hi, f, max_pair, max_wall)
             : force_range_kernel<false, false>(lo, hi, f, max_pair, max_wall);
}

template <bool periodic, bool monodisperse>
void Engine::force_range_kernel(std::size_t lo, std::size_t hi, Vec3* f, double& max_pair, double& max_wall) {
    switch (kernel_) {
        case ForceKernel::avx512: return force_range_avx512<periodic, monodisperse>(lo, hi, f, max_pair, max_wall);
        case ForceKernel::avx2: return force_range_avx2<periodic, monodisperse>(lo, hi, f, max_pair, max_wall);
        default: return force_range_portable<periodic, monodisperse>(lo, hi, f, max_pair, max_wall);
    }
}

template <bool periodic, bool monodisperse>
void Engine::force_range_portable(std::size_t lo, std::size_t hi, Vec3* f, double& max_pair, double& max_wall) {
    force_range_body<periodic, monodisperse, false>(lo, hi, f, max_pair, max_wall);
}

// The functions of contact_law.hpp inline into it (a callee of the baseline target may
// inline into an AVX2 caller); no AVX2 copy of a shared inline function is emitted.
template <bool periodic, bool monodisperse>
REPOSE_TARGET_AVX2 void Engine::force_range_avx2(std::size_t lo, std::size_t hi, Vec3* f, double& max_pair,
                                                 double& max_wall) {
    force_range_body<periodic, monodisperse, true>(lo, hi, f, max_pair, max_wall);
}

template <bool periodic, bool monodisperse>
REPOSE_TARGET_AVX512 void Engine::force_range_avx512(std::size_t lo, std::size_t hi, Vec3* f, double& max_pair,
                                                     double& max_wall) {
    force_range_body<periodic, monodisperse, true>(lo, hi, f, max_pair, max_wall);
}

void Engine::set_kernel(ForceKernel kernel) {
    if (!cpu_runs(kernel))
        throw std::runtime_error(std::string("this CPU cannot run the ") + kernel_name(kernel) + " force kernel");
    kernel_ = kernel;
}

template <bool periodic, bool monodisperse, bool chunked>
[[gnu::always_inline]] inline void Engine::force_range_body(std::size_t lo, std::size_t hi, Vec3* f,
                                                            double& max_pair_out, double& max_wall_out) {
    // The maxima in locals: through the references, which may alias f, every contact loaded,
    // compared and stored max_pair in memory, with a branch (perf: the sums' loop).
    double max_pair = max_pair_out, max_wall = max_wall_out;
    const Vec3* x = grains_.position.data();
    const Vec3* v = grains_.velocity.data();
    const double* r = grains_.radius.data();
    const double* inv_m = grains_.inv_mass.data();
    const std::uint32_t* partner = neighbours_.partners().data();
    const ContactConstants& c = constants_;

    const double period = period_m_, inv_period = inv_period_;
    const DampingTable& damping = c.pair;
    const double gamma_n0 = damping.gamma_n.front(), gamma_t0 = damping.gamma_t.front();
    const double *table_n = padded_gamma_n_.data(), *table_t = padded_gamma_t_.data();
    const std::size_t table_size = damping.gamma_n.size();
    const double m_lo = damping.m_lo, inv_step = damping.inv_step;
    // The pair forces in chunks of the neighbour list that span several grains: every entry's
    // force is computed (branch-free, so the compiler runs the lanes on the vector unit, and
    // long enough that the lanes stay full), then each grain's contacts are added in list
    // order. Each lane's arithmetic is the scalar law's, and every sum is taken in the order a
    // loop over contacts takes it: the result is bit-identical to that loop, whichever kernel
    // runs (tests/test_force_kernels.cpp). A grain with more entries than a chunk holds gets chunks
    // of its own.
    constexpr std::uint32_t kChunk = 128;
    alignas(64) double fx[kChunk], fy[kChunk], fz[kChunk], ov[kChunk];
    constexpr std::uint32_t kOwnerRun = 16;
    alignas(64) std::uint32_t owner[kChunk + kOwnerRun];
    // always_inline: a lambda is a function of its own, and it must take the caller's target.
    auto pair_forces = [&](std::uint32_t k0, std::uint32_t m) __attribute__((always_inline)) {
        const std::uint32_t* pj = partner + k0;
        REPOSE_IVDEP
        for (std::uint32_t l = 0; l < m; ++l) {
            const std::uint32_t i = owner[l], j = pj[l];
            Vec3 d = x[i] - x[j];
            if constexpr (periodic) d.z -= period * std::nearbyint(d.z * inv_period);  // nearest image across the seam
            const double reach = r[i] + r[j];
            const double dist2 = norm2(d);
            const bool touch = dist2 < reach * reach;
            const double dist = std::sqrt(dist2);
            double gamma_n = gamma_n0, gamma_t = gamma_t0;
            if constexpr (!monodisperse) {
                const double m_eff = 1.0 / (inv_m[i] + inv_m[j]);
                gamma_n = DampingTable::lookup_branchless(table_n, table_size, m_lo, inv_step, m_eff);
                gamma_t = DampingTable::lookup_branchless(table_t, table_size, m_lo, inv_step, m_eff);
            }
            ContactGeometry g{reach - dist, (1.0 / dist) * d, v[i] - v[j]};
            double f_n;
            const Vec3 fij = pair_contact_force(g, c.k_n, gamma_n, gamma_t, c.mu_pp, c.dt_s, f_n);
            fx[l] = touch ? fij.x : 0.0;
            fy[l] = touch ? fij.y : 0.0;
            fz[l] = touch ? fij.z : 0.0;
            ov[l] = touch ? g.overlap / reach : -1.0;  // -1: no contact
        }
    };
    // Adds the forces of entries [k, e) of a grain's list (chunk starting at k0) into fi and
    // their reactions into f, without a branch on whether each is a contact: which entries
    // touch is a coin toss in a large bed, and a mispredicted branch costs more than adding
    // a zero. That is exact: a non-contact's force is +0, fi starts at +0 and so is never -0
    // (x + +0 == x for every other x), f[j] - +0 == f[j] always, and its ov of -1 never
    // raises max_pair (>= 0).
    auto add_contacts = [&](std::uint32_t k, std::uint32_t e, std::uint32_t k0, Vec3 & fi)
        __attribute__((always_inline)) {
        for (; k < e; ++k) {
            const std::uint32_t l = k - k0;
            const Vec3 fij{fx[l], fy[l], fz[l]};
            fi += fij;
            f[partner[k]] -= fij;
            max_pair = std::max(max_pair, ov[l]);
        }
    };
    std::uint32_t k0 = 0;        // where the current chunk begins in the list
    std::size_t chunk_end = lo;  // grains before it have their pairs computed
    // A bed larger than the cache first reads a grain's state as the partner of a grain a
    // list's lead behind it, at scattered indices the hardware's stream prefetch does not
    // follow: each chunk prefetches the state of the grains its successors will first read.
    const std::size_t n_all = grains_.size(), lead = neighbours_.lead();
    const std::size_t prefetch_end = n_all >= 8 ? n_all - 8 : 0;  // whole runs of 8 grains only
    std::size_t prefetched = std::min(prefetch_end, lo + lead);
    for (std::size_t i = lo; i < hi; ++i) {
        const Vec3 xi = x[i], vi = v[i];
        const double ri = r[i];
        Vec3 fi{};
        const std::uint32_t b = neighbours_.begin(i), e = neighbours_.end(i);
        if constexpr (!chunked) {
            // The reference: a loop over the list that skips what does not touch. Faster than
            // the chunks without vector units (measured: 1.07x on the 29,000-grain drum).
            for (std::uint32_t k = b; k < e; ++k) {
                const std::uint32_t j = partner[k];
                Vec3 d = xi - x[j];
                if constexpr (periodic)
                    d.z -= period * std::nearbyint(d.z * inv_period);  // nearest image across the seam
                const double reach = ri + r[j];
                const double dist2 = norm2(d);
                if (dist2 >= reach * reach) continue;
                const double dist = std::sqrt(dist2);
                const double m_eff = 1.0 / (inv_m[i] + inv_m[j]);
                ContactGeometry g{reach - dist, (1.0 / dist) * d, vi - v[j]};
                double f_n;
                const Vec3 fij =
                    pair_contact_force(g, c.k_n, c.pair.normal(m_eff), c.pair.tangential(m_eff), c.mu_pp, c.dt_s, f_n);
                fi += fij;
                f[j] -= fij;
                max_pair = std::max(max_pair, g.overlap / reach);
            }
        } else if (e - b > kChunk) {  // a long list: chunks of its own
            for (std::uint32_t c0 = b; c0 < e; c0 += kChunk) {
                const std::uint32_t m = std::min(kChunk, e - c0);
                for (std::uint32_t l = 0; l < m; ++l) owner[l] = std::uint32_t(i);
                pair_forces(c0, m);
                add_contacts(c0, c0 + m, c0, fi);
            }
            chunk_end = i + 1;
        } else {
            if (i >= chunk_end) {  // the next chunk: as many whole grains as fit
                k0 = b;
                std::size_t g = i;
                while (g < hi && neighbours_.end(g) - k0 <= kChunk) {
                    // A fixed-length store (the next grain overwrites the excess): a loop to
                    // each list's own end mispredicts its exit once a grain (11 % of a step).
                    const std::uint32_t gb = neighbours_.begin(g), ge = neighbours_.end(g);
                    for (std::uint32_t t = 0; t < kOwnerRun; ++t) owner[gb - k0 + t] = std::uint32_t(g);
                    for (std::uint32_t k = gb + kOwnerRun; k < ge; ++k) owner[k - k0] = std::uint32_t(g);
                    ++g;
                }
                chunk_end = g;
                for (const std::size_t ahead = std::min(prefetch_end, g + lead); prefetched < ahead; prefetched += 8) {
                    const char* xp = reinterpret_cast<const char*>(x + prefetched);
                    const char* vp = reinterpret_cast<const char*>(v + prefetched);
                    const char* fp = reinterpret_cast<const char*>(f + prefetched);
                    for (int q = 0; q < 3; ++q) {  // 8 Vec3 are 3 lines
                        __builtin_prefetch(xp + 64 * q, 0, 2);
                        __builtin_prefetch(vp + 64 * q, 0, 2);
                        __builtin_prefetch(fp + 64 * q, 1, 2);
                    }
                    __builtin_prefetch(r + prefetched, 0, 2);
                }
                pair_forces(k0, neighbours_.begin(g) - k0);
            }
            add_contacts(b, e, k0, fi);
        }
        // Walls: partners of infinite mass; m_eff is the grain's own mass, divided out only
        // for a grain that touches one (a division every grain was 5 % of a step).
        ContactGeometry g;
        double f_n;
        if (walls_.cylinder(xi, ri, vi, g)) {
            const double m_i = 1.0 / inv_m[i];
            fi += wall_contact_force(g, c.k_n, c.wall.normal(m_i), c.k_s, c.mu_pw, c.dt_s,
                                     grains_.wall_spring[kCylinderSlot][i], f_n);
            max_wall = std::max(max_wall, g.overlap / ri);
        } else if (norm2(grains_.wall_spring[kCylinderSlot][i]) != 0.0) {
            grains_.wall_spring[kCylinderSlot][i] = {};  // written only when a contact ends
        }
        if (!periodic && walls_.cap(xi, ri, vi, g)) {
            // The mirror cap (z = L of a half drum) is frictionless: grains slide along the
            // symmetry plane as they would past their mirror images.
            const double mu_cap = mirror_ && g.normal.z < 0 ? 0.0 : c.mu_pw;
            const double m_i = 1.0 / inv_m[i];
            fi += wall_contact_force(g, c.k_n, c.wall.normal(m_i), c.k_s, mu_cap, c.dt_s,
                                     grains_.wall_spring[kCapSlot][i], f_n);
            max_wall = std::max(max_wall, g.overlap / ri);
        } else if (norm2(grains_.wall_spring[kCapSlot][i]) != 0.0) {
            grains_.wall_spring[kCapSlot][i] = {};
        }
        f[i] += fi;
    }
    max_pair_out = max_pair;
    max_wall_out = max_wall;
}

// With T threads, thread t takes the t-th contiguous block of grains and adds its forces
// (its grains' own and their partners' reactions) into a buffer of its own: thread 0 into
// grains_.force, the others into thread_force_. The buffers are then summed in a fixed
// order, so a run is bit-identical for a given thread count; different counts differ in
// the last bits of the sums (and a chaotic flow amplifies that).
void Engine::compute_forces() {
    const std::size_t n = grains_.size();
    double max_pair = max_pair_overlap_, max_wall = max_wall_overlap_;
    if (threads_ <= 1) {
        force_range(0, n, grains_.force.data(), max_pair, max_wall);
        max_pair_overlap_ = max_pair;
        max_wall_overlap_ = max_wall;
        return;
    }
    const int T = threads_;
    std::vector<double>& maxima = thread_max_;  // 2 per thread, reused
    maxima.assign(2 * std::size_t(T), 0.0);
#pragma omp parallel num_threads(T)
    {
        const int t = omp_get_thread_num();
        const std::size_t lo = n * std::size_t(t) / std::size_t(T), hi = n * std::size_t(t + 1) / std::size_t(T);
        Vec3* f = t == 0 ? grains_.force.data() : thread_force_[std::size_t(t - 1)].data();
        double mp = 0, mw = 0;
        force_range(lo, hi, f, mp, mw);
        maxima[2 * std::size_t(t)] = mp;
        maxima[2 * std::size_t(t) + 1] = mw;
#pragma omp barrier
        Vec3* total = grains_.force.data();
#pragma omp for schedule(static)
        for (std::size_t i = 0; i < n; ++i)
            for (int b = 0; b + 1 < T; ++b) {
                Vec3& part = thread_force_[std::size_t(b)][i];
                total[i] += part;
                part = {};  // zeroed for the next step while it is in cache
            }
    }
    for (int t = 0; t < T; ++t) {
        max_pair = std::max(max_pair, maxima[2 * std::size_t(t)]);
        max_wall = std::max(max_wall, maxima[2 * std::size_t(t) + 1]);
    }
    max_pair_overlap_ = max_pair;
    max_wall_overlap_ = max_wall;
}

void Engine::set_threads(int threads) {
    if (threads < 1 || threads > 256) throw ConfigError("--threads " + std::to_string(threads) + ": expected 1-256");
    threads_ = threads;
    thread_force_.assign(std::size_t(threads - 1), std::vector<Vec3>(grains_.size()));
}

// The step on T > 1 threads in one parallel region: each thread kicks and drifts its block,
// a barrier, one thread does the bookkeeping (clock, watchdog, rebuild), each computes its
// block's forces into its buffer, a barrier, and each sums the buffers for its block and
// kicks it. The same arithmetic as three regions (kick-drift, forces, kick) with two fewer
// fork/join points a step, each a futex sleep and wake under the passive wait policy.
void Engine::step_threaded() {
    const std::size_t n = grains_.size();
    const double dt = constants_.dt_s, half = 0.5 * dt;
    const Vec3 g = scene_.gravity_m_s2;
    const double period = period_m_, inv_period = inv_period_;
    const int T = threads_;
    std::vector<double>& maxima = thread_max_;  // 4 per thread: speed^2 max and sum, overlaps
    maxima.assign(4 * std::size_t(T), 0.0);
    bool stop = false;  // unstable, or a grain escaped: thrown after the region
    bool unstable = false;
    std::exception_ptr error;
#pragma omp parallel num_threads(T)
    {
        const int t = omp_get_thread_num();
        const std::size_t lo = n * std::size_t(t) / std::size_t(T), hi = n * std::size_t(t + 1) / std::size_t(T);
        {
            Vec3* x = grains_.position.data();
            Vec3* v = grains_.velocity.data();
            Vec3* f = grains_.force.data();
            const double* inv_m = grains_.inv_mass.data();
            double max_speed2 = 0.0, sum_speed2 = 0.0;  // the sum carries any NaN to the watchdog
            for (std::size_t i = lo; i < hi; ++i) {
                v[i] += half * (inv_m[i] * f[i] + g);
                x[i] += dt * v[i];
                if (period > 0) x[i].z -= period * std::floor(x[i].z * inv_period);  // back into [0, L)
                f[i] = {};
                const double v2 = norm2(v[i]);
                max_speed2 = std::max(max_speed2, v2);
                sum_speed2 += v2;
            }
            maxima[4 * std::size_t(t)] = max_speed2;
            maxima[4 * std::size_t(t) + 1] = sum_speed2;
        }
#pragma omp barrier
#pragma omp single
        {
            double max_speed2 = 0.0, sum_speed2 = 0.0;
            for (int b = 0; b < T; ++b) {
                max_speed2 = std::max(max_speed2, maxima[4 * std::size_t(b)]);
                sum_speed2 += maxima[4 * std::size_t(b) + 1];
            }
            time_s_ += dt;
            drum_angle_rad_ += walls_.omega_rad_s * dt;
            ++steps_;
            if (!(max_speed2 <= 1e12) || !(sum_speed2 <= 1e12 * double(n))) {
                unstable = stop = true;
            } else {
                travel_since_build_ += dt * std::sqrt(max_speed2);
                if (travel_since_build_ > half_skin_) try {
                        rebuild_neighbours();
                    } catch (...) {
                        error = std::current_exception();
                        stop = true;
                    }
            }
        }  // implicit barrier: every thread sees `stop` and the rebuilt arrays
        if (!stop) {
            Vec3* own = t == 0 ? grains_.force.data() : thread_force_[std::size_t(t - 1)].data();
            double mp = 0, mw = 0;
            force_range(lo, hi, own, mp, mw);
            maxima[4 * std::size_t(t) + 2] = mp;
            maxima[4 * std::size_t(t) + 3] = mw;
#pragma omp barrier
            Vec3* total = grains_.force.data();
            Vec3* v = grains_.velocity.data();
            const double* inv_m = grains_.inv_mass.data();
            for (std::size_t i = lo; i < hi; ++i) {
                for (int b = 0; b + 1 < T; ++b) {
                    Vec3& part = thread_force_[std::size_t(b)][i];
                    total[i] += part;
                    part = {};  // zeroed for the next step while it is in cache
                }
                v[i] += half * (inv_m[i] * total[i] + g);
            }
        }
    }
    if (error) std::rethrow_exception(error);
    if (unstable) fail_unstable();
    for (int t = 0; t < T; ++t) {
        max_pair_overlap_ = std::max(max_pair_overlap_, maxima[4 * std::size_t(t) + 2]);
        max_wall_overlap_ = std::max(max_wall_overlap_, maxima[4 * std::size_t(t) + 3]);
    }
}

void Engine::step() {
    if (threads_ > 1) {
        step_threaded();
        return;
    }
    // Velocity Verlet (kick-drift-kick). Forces depend on velocity through the dashpots;
    // they see the half-step velocity, and the damping calibration accounts for that lag.
    const std::size_t n = grains_.size();
    const double dt = constants_.dt_s, half = 0.5 * dt;
    const Vec3 g = scene_.gravity_m_s2;
    Vec3* x = grains_.position.data();
    Vec3* v = grains_.velocity.data();
    Vec3* f = grains_.force.data();
    const double* inv_m = grains_.inv_mass.data();
    double max_speed2 = 0.0, sum_speed2 = 0.0;  // the sum carries any NaN to the watchdog
    const double period = period_m_, inv_period = inv_period_;
#pragma omp parallel for num_threads(threads_) schedule(static) reduction(max : max_speed2) reduction(+ : sum_speed2) if (threads_ > 1)
    for (std::size_t i = 0; i < n; ++i) {
        v[i] += half * (inv_m[i] * f[i] + g);
        x[i] += dt * v[i];
        if (period > 0) x[i].z -= period * std::floor(x[i].z * inv_period);  // back into [0, L)
        f[i] = {};  // ready for this step's forces, while the line is in cache
        const double v2 = norm2(v[i]);
        max_speed2 = std::max(max_speed2, v2);
        sum_speed2 += v2;
    }
    time_s_ += dt;
    drum_angle_rad_ += walls_.omega_rad_s * dt;
    ++steps_;
    // No grain has moved further than the fastest one could have: rebuild before that
    // bound exceeds half the skin. (Cheaper than storing every grain's position at the
    // last build; in a drum it rebuilds at most a little earlier.)
    // NaN compares false: the watchdog costs one test per step.
    if (!(max_speed2 <= 1e12) || !(sum_speed2 <= 1e12 * double(n))) fail_unstable();
    travel_since_build_ += dt * std::sqrt(max_speed2);
    if (travel_since_build_ > half_skin_) rebuild_neighbours();
    compute_forces();
    f = grains_.force.data();
    x = grains_.position.data();
    v = grains_.velocity.data();
    inv_m = grains_.inv_mass.data();
#pragma omp parallel for num_threads(threads_) schedule(static) if (threads_ > 1)
    for (std::size_t i = 0; i < n; ++i) v[i] += half * (inv_m[i] * f[i] + g);
}

namespace {
std::string grain_text(std::uint32_t id, std::uint64_t step, double t) {
    char buf[96];
    std::snprintf(buf, sizeof buf, "grain %u at step %llu (t = %.6g s)", id, static_cast<unsigned long long>(step), t);
    return buf;
}
}  // namespace

void Engine::fail_unstable() const {
    for (std::size_t i = 0; i < grains_.size(); ++i) {
        const double v2 = norm2(grains_.velocity[i]);
        if (v2 <= 1e12) continue;  // NaN fails this test too
        char cause[400];
        if (constants_.dt_s > 0.5 * constants_.stability_dt_s)
            std::snprintf(
                cause, sizeof cause,
                ": the integration became unstable; likely cause: dt = %.3g s is close to the stability bound %.3g s "
                "(pair contact time %.3g s, dt/t_c = %.3g): use a smaller dt",
                constants_.dt_s, constants_.stability_dt_s, constants_.contact_time_min_pair_s,
                constants_.dt_s / constants_.contact_time_min_pair_s);
        else
            std::snprintf(
                cause, sizeof cause,
                ": the integration became unstable; dt = %.3g s is well inside the stability bound %.3g s, so the "
                "likely cause is a grain given a velocity or position far out of range (an explicit particle, a "
                "bed file), or overlaps so deep that the contact forces run away",
                constants_.dt_s, constants_.stability_dt_s);
        throw SimulationError(grain_text(grains_.id[i], steps_, time_s_) +
                                  (std::isfinite(v2) ? " moves faster than 1e6 m/s" : " has a non-finite velocity") +
                                  cause,
                              grains_.id[i], steps_);
    }
    throw SimulationError("a non-finite speed at step " + std::to_string(steps_), 0, steps_);
}

void Engine::check_finite() const {
    for (std::size_t i = 0; i < grains_.size(); ++i) {
        const Vec3 p = grains_.position[i], v = grains_.velocity[i];
        if (!std::isfinite(p.x + p.y + p.z + v.x + v.y + v.z))
            throw SimulationError(grain_text(grains_.id[i], steps_, time_s_) + " has a non-finite position or velocity",
                                  grains_.id[i], steps_);
    }
}

// A grain pressed through a wall by more than its own radius cannot come back: stop with
// the reason rather than simulate a bed with a grain outside it.
void Engine::check_inside() const {
    const double R = scene_.drum.radius_m, L = scene_.drum.length_m;
    for (std::size_t i = 0; i < grains_.size(); ++i) {
        const Vec3 p = grains_.position[i];
        const double rxy = std::hypot(p.x, p.y);
        if (rxy <= R && p.z >= 0 && p.z <= L) continue;
        if (!std::isfinite(rxy + p.z)) check_finite();
        char buf[400];
        std::snprintf(
            buf, sizeof buf,
            " left the drum (centre at r = %.4g m of R = %.4g m, z = %.4g m of L = %.4g m); likely cause: "
            "contacts too soft for the load (k_n = %.3g N/m, g = %.3g m/s^2, expected maximum overlap %.2g %% of "
            "a diameter) or dt too large (dt/t_c = %.3g)",
            rxy, R, p.z, L, constants_.k_n, norm(scene_.gravity_m_s2), 100 * constants_.expected_max_overlap_pair,
            constants_.dt_s / constants_.contact_time_min_pair_s);
        throw SimulationError(grain_text(grains_.id[i], steps_, time_s_) + buf, grains_.id[i], steps_);
    }
}

EngineState Engine::state() const {
    EngineState s;
    s.time_s = time_s_;
    s.drum_angle_rad = drum_angle_rad_;
    s.omega_rad_s = walls_.omega_rad_s;
    s.travel_since_build_m = travel_since_build_;
    s.max_pair_overlap = max_pair_overlap_;
    s.max_wall_overlap = max_wall_overlap_;
    s.steps = steps_;
    s.rebuilds = rebuilds_;
    s.grains = grains_;
    s.list_start = neighbours_.starts();
    s.list_partner = neighbours_.partners();
    return s;
}

void check_saved_grains(const Grains& g, const PhysicsScene& scene) {
    const std::size_t n = g.size();
    if (g.velocity.size() != n || g.force.size() != n || g.radius.size() != n || g.inv_mass.size() != n ||
        g.id.size() != n || g.wall_spring[0].size() != n || g.wall_spring[1].size() != n)
        throw ConfigError("checkpoint: its grain arrays differ in length");
    // Grains: each id once, a size inside the drum, the mass its size and the density give,
    // a place inside the drum.
    std::vector<std::uint32_t> ids = g.id;
    std::sort(ids.begin(), ids.end());
    const auto twice = std::adjacent_find(ids.begin(), ids.end());
    if (twice != ids.end()) throw ConfigError("checkpoint: grain id " + std::to_string(*twice) + " appears twice");
    const double R = scene.drum.radius_m, L = scene.drum.length_m;
    for (std::size_t i = 0; i < n; ++i) {
        const std::uint32_t id = g.id[i];
        const double r = g.radius[i];
        if (!(r > 0 && r < R) || g.inv_mass[i] != 1.0 / grain_mass(2.0 * r, scene.grains.density_kg_m3))
            throw ConfigError("checkpoint: grain " + std::to_string(id) +
                              " has a radius or mass the scene cannot give it");
        const Vec3 p = g.position[i], v = g.velocity[i], f = g.force[i];
        if (!std::isfinite(p.x + p.y + p.z + v.x + v.y + v.z + f.x + f.y + f.z))
            throw ConfigError("checkpoint: grain " + std::to_string(id) +
                              " has a non-finite position, velocity or force");
        for (const auto& spring : g.wall_spring)
            if (!std::isfinite(spring[i].x + spring[i].y + spring[i].z))
                throw ConfigError("checkpoint: grain " + std::to_string(id) + " has a non-finite wall spring");
        if (std::hypot(p.x, p.y) > R + g.radius[i] || p.z < -g.radius[i] || p.z > L + g.radius[i])
            throw ConfigError("checkpoint: grain " + std::to_string(id) + " lies outside the drum");
    }
}

void check_saved_state(const EngineState& s, const Engine& engine) {
    const double dt = engine.constants().dt_s;
    if (!std::isfinite(s.time_s) || s.time_s < 0 ||
        std::abs(s.time_s - double(s.steps) * dt) > 1e-9 * s.time_s + 2 * dt)
        throw ConfigError("checkpoint: time_s = " + std::to_string(s.time_s) + " does not fit its " +
                          std::to_string(s.steps) + " steps of dt = " + std::to_string(dt) + " s");
    for (double v : {s.drum_angle_rad, s.omega_rad_s, s.travel_since_build_m, s.max_pair_overlap, s.max_wall_overlap})
        if (!std::isfinite(v))
            throw ConfigError("checkpoint: a non-finite engine scalar (drum angle, omega, travel or overlap record)");
    if (std::abs(s.omega_rad_s) > rad_s_from_rpm(std::abs(engine.scene().drum.omega_rpm)) * (1 + 1e-12))
        throw ConfigError("checkpoint: omega " + std::to_string(s.omega_rad_s) + " rad/s exceeds the scene's");
    check_saved_grains(s.grains, engine.scene());
}

void Engine::restore(const EngineState& s) {
    const std::size_t n = s.grains.size();
    auto fits = [&](std::size_t size) { return size == n; };
    if (n != grains_.size() || !fits(s.grains.velocity.size()) || !fits(s.grains.force.size()) ||
        !fits(s.grains.radius.size()) || !fits(s.grains.inv_mass.size()) || !fits(s.grains.id.size()) ||
        !fits(s.grains.wall_spring[0].size()) || !fits(s.grains.wall_spring[1].size()) ||
        s.list_start.size() != n + 1 || (n > 0 && s.list_start.back() != s.list_partner.size()))
        throw ConfigError("checkpoint: its grain arrays or neighbour list do not fit the scene's " +
                          std::to_string(grains_.size()) + " grains");
    for (std::uint32_t j : s.list_partner)
        if (j >= n) throw ConfigError("checkpoint: the neighbour list names a grain beyond the bed");
    // The force loop indexes by the list's offsets: they must stay inside the list.
    if (n > 0 && s.list_start[0] != 0) throw ConfigError("checkpoint: the neighbour list does not start at 0");
    for (std::size_t i = 0; i < n; ++i)
        if (s.list_start[i + 1] < s.list_start[i])
            throw ConfigError("checkpoint: the neighbour list's offsets decrease at grain " + std::to_string(i));
    grains_ = s.grains;
    neighbours_.restore(s.list_start, s.list_partner);
    time_s_ = s.time_s;
    drum_angle_rad_ = s.drum_angle_rad;
    walls_.omega_rad_s = s.omega_rad_s;
    travel_since_build_ = s.travel_since_build_m;
    max_pair_overlap_ = s.max_pair_overlap;
    max_wall_overlap_ = s.max_wall_overlap;
    steps_ = s.steps;
    rebuilds_ = s.rebuilds;
}

void Engine::advance(double seconds) {
    auto count = std::uint64_t(std::llround(seconds / constants_.dt_s));
    if (seconds > 0 && count == 0) count = 1;
    for (std::uint64_t k = 0; k < count; ++k) step();
}

Snapshot Engine::snapshot(const char* phase) const {
    Snapshot s;
    s.time_s = time_s_;
    s.drum_radius_m = scene_.drum.radius_m;
    s.drum_length_m = scene_.drum.length_m;
    s.drum_angle_rad = drum_angle_rad_;
    s.omega_rad_s = walls_.omega_rad_s;
    s.gravity_m_s2 = scene_.gravity_m_s2;
    s.phase = phase;
    s.step = steps_;
    const std::size_t n = grains_.size();
    std::vector<std::uint32_t> order(n);
    std::iota(order.begin(), order.end(), 0u);
    std::sort(order.begin(), order.end(), [&](auto a, auto b) { return grains_.id[a] < grains_.id[b]; });
    s.id.resize(n);
    s.position_m.resize(n);
    s.velocity_m_s.resize(n);
    s.diameter_m.resize(n);
    for (std::size_t k = 0; k < n; ++k) {
        auto i = order[k];
        s.id[k] = grains_.id[i];
        s.position_m[k] = grains_.position[i];
        s.velocity_m_s[k] = grains_.velocity[i];
        s.diameter_m[k] = 2.0 * grains_.radius[i];
    }
    return s;
}

double Engine::kinetic_energy_j() const {
    double e = 0;
    for (std::size_t i = 0; i < grains_.size(); ++i) e += 0.5 / grains_.inv_mass[i] * norm2(grains_.velocity[i]);
    return e;
}

double Engine::rms_speed_m_s() const {
    double s = 0;
    for (const auto& v : grains_.velocity) s += norm2(v);
    return grains_.size() ? std::sqrt(s / double(grains_.size())) : 0.0;
}

}  // namespace repose
