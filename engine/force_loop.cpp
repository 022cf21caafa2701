// The force loop, written once over a contact law (engine/laws/): the pairs of the Verlet
// list and the walls, for grains [lo, hi) and their partners. A law says what one contact
// gives (pair() and wall()), whether its grains rotate, whether it remembers a contact, and
// whether a pair's force can run in a vector lane; the loop does the rest. The axial boundary
// is a template parameter so that the drum with caps pays nothing per pair for the periodic
// one's nearest image. The kernel is one body built three times (engine/force_kernel.hpp).
#include <algorithm>
#include <cmath>

#include "engine.hpp"
#include "laws/hertz_mindlin.hpp"
#include "laws/linear_dashpot.hpp"

#include <omp.h>

namespace repose {

namespace {

// The loop's state for one call: the arrays it reads, the chunk buffers of the vector path.
template <class Law, bool periodic>
struct ForceLoop {
    const Law& law;
    const NeighbourList& list;
    const DrumWalls& walls;
    const Vec3* x;
    const Vec3* v;
    const double* r;
    const double* inv_m;
    const std::uint32_t* partner;
    Vec3* f;
    Vec3* tau;
    double period, inv_period;
    bool mirror;
    std::size_t n_all;

    // The pair forces in chunks of the neighbour list that span several grains: every entry's
    // force is computed (branch-free, so the compiler runs the lanes on the vector unit, and
    // long enough that the lanes stay full), then each grain's contacts are added in list
    // order. Each lane's arithmetic is the scalar law's, and every sum is taken in the order a
    // loop over contacts takes it: the result is bit-identical to that loop, whichever kernel
    // runs (tests/test_force_kernels.cpp). A grain with more entries than a chunk holds gets
    // chunks of its own.
    static constexpr std::uint32_t kChunk = 128;
    static constexpr std::uint32_t kOwnerRun = 16;
    alignas(64) double fx[kChunk], fy[kChunk], fz[kChunk], ov[kChunk];
    alignas(64) std::uint32_t owner[kChunk + kOwnerRun];
    std::uint32_t k0 = 0;       // where the current chunk begins in the list
    std::size_t chunk_end = 0;  // grains before it have their pairs computed
    std::size_t prefetched = 0, prefetch_end = 0, lead = 0;

    [[gnu::always_inline]] Vec3 separation(std::size_t i, std::size_t j) const {
        Vec3 d = x[i] - x[j];
        if constexpr (periodic) d.z -= period * std::nearbyint(d.z * inv_period);  // nearest image across the seam
        return d;
    }

    // Every entry of [k0, k0 + m) computed, contact or not.
    [[gnu::always_inline]] void pair_lanes(std::uint32_t first, std::uint32_t m) {
        const std::uint32_t* pj = partner + first;
        REPOSE_IVDEP
        for (std::uint32_t l = 0; l < m; ++l) {
            const std::uint32_t i = owner[l], j = pj[l];
            const Vec3 d = separation(i, j);
            const double reach = r[i] + r[j];
            const double dist2 = norm2(d);
            const bool touch = dist2 < reach * reach;
            const double dist = std::sqrt(dist2);
            const PairContact p{
                {reach - dist, (1.0 / dist) * d, v[i] - v[j]}, i, j, first + l, r[i], r[j], inv_m[i], inv_m[j]};
            const Vec3 fij = law.pair(p);
            fx[l] = touch ? fij.x : 0.0;
            fy[l] = touch ? fij.y : 0.0;
            fz[l] = touch ? fij.z : 0.0;
            ov[l] = touch ? p.g.overlap / reach : -1.0;  // -1: no contact
        }
    }

    // Adds the forces of entries [k, e) of a grain's list (chunk starting at `first`) into fi
    // and their reactions into f, without a branch on whether each is a contact: which entries
    // touch is a coin toss in a large bed, and a mispredicted branch costs more than adding a
    // zero. That is exact: a non-contact's force is +0, fi starts at +0 and so is never -0
    // (x + +0 == x for every other x), f[j] - +0 == f[j] always, and its ov of -1 never raises
    // max_pair (>= 0).
    [[gnu::always_inline]] void add_lanes(std::uint32_t k, std::uint32_t e, std::uint32_t first, Vec3& fi,
                                          double& max_pair) {
        for (; k < e; ++k) {
            const std::uint32_t l = k - first;
            const Vec3 fij{fx[l], fy[l], fz[l]};
            fi += fij;
            f[partner[k]] -= fij;
            max_pair = std::max(max_pair, ov[l]);
        }
    }

    // A bed larger than the cache first reads a grain's state as the partner of a grain a
    // list's lead behind it, at scattered indices the hardware's stream prefetch does not
    // follow: each chunk prefetches the state of the grains its successors will first read.
    [[gnu::always_inline]] void prefetch_until(std::size_t g) {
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
    }

    [[gnu::always_inline]] void chunked_pairs(std::size_t i, std::size_t hi, Vec3& fi, double& max_pair) {
        const std::uint32_t b = list.begin(i), e = list.end(i);
        if (e - b > kChunk) {  // a long list: chunks of its own
            for (std::uint32_t c0 = b; c0 < e; c0 += kChunk) {
                const std::uint32_t m = std::min(kChunk, e - c0);
                for (std::uint32_t l = 0; l < m; ++l) owner[l] = std::uint32_t(i);
                pair_lanes(c0, m);
                add_lanes(c0, c0 + m, c0, fi, max_pair);
            }
            chunk_end = i + 1;
            return;
        }
        if (i >= chunk_end) {  // the next chunk: as many whole grains as fit
            k0 = b;
            std::size_t g = i;
            while (g < hi && list.end(g) - k0 <= kChunk) {
                // A fixed-length store (the next grain overwrites the excess): a loop to each
                // list's own end mispredicts its exit once a grain (11 % of a step).
                const std::uint32_t gb = list.begin(g), ge = list.end(g);
                for (std::uint32_t t = 0; t < kOwnerRun; ++t) owner[gb - k0 + t] = std::uint32_t(g);
                for (std::uint32_t k = gb + kOwnerRun; k < ge; ++k) owner[k - k0] = std::uint32_t(g);
                ++g;
            }
            chunk_end = g;
            prefetch_until(g);
            pair_lanes(k0, list.begin(g) - k0);
        }
        add_lanes(b, e, k0, fi, max_pair);
    }

    // The reference: a loop over the list that skips what does not touch. Faster than the
    // chunks without vector units (measured: 1.07x on the 29,000-grain drum), and the loop of
    // every law whose contacts remember or turn their grains.
    [[gnu::always_inline]] void scalar_pairs(std::size_t i, Vec3& fi, Vec3& ti, double& max_pair) {
        const Vec3 vi = v[i];
        const double ri = r[i];
        for (std::uint32_t k = list.begin(i), e = list.end(i); k < e; ++k) {
            const std::uint32_t j = partner[k];
            const Vec3 d = separation(i, j);
            const double reach = ri + r[j];
            const double dist2 = norm2(d);
            if (dist2 >= reach * reach) {
                if constexpr (Law::pair_memory) law.pair_apart(k);
                continue;
            }
            const double dist = std::sqrt(dist2);
            const PairContact p{{reach - dist, (1.0 / dist) * d, vi - v[j]}, i, j, k, ri, r[j], inv_m[i], inv_m[j]};
            if constexpr (Law::rotates) {
                const ContactForce c = law.pair(p);
                fi += c.force;
                f[j] -= c.force;
                ti += c.torque_i;
                tau[j] += c.torque_j;
            } else {
                const Vec3 fij = law.pair(p);
                fi += fij;
                f[j] -= fij;
            }
            max_pair = std::max(max_pair, p.g.overlap / reach);
        }
    }

    [[gnu::always_inline]] void add_wall(const WallContact& w, Vec3& fi, Vec3& ti, double& max_wall) {
        if constexpr (Law::rotates) {
            const ContactForce c = law.wall(w);
            fi += c.force;
            ti += c.torque_i;
        } else {
            fi += law.wall(w);
        }
        max_wall = std::max(max_wall, w.g.overlap / w.r_i);
    }

    // Walls: partners of infinite mass. The mirror cap (z = L of a half drum) is frictionless.
    [[gnu::always_inline]] void wall_contacts(std::size_t i, Vec3& fi, Vec3& ti, double& max_wall) {
        const Vec3 xi = x[i], vi = v[i];
        const double ri = r[i];
        ContactGeometry g;
        if (walls.cylinder(xi, ri, vi, g))
            add_wall({g, i, kCylinderSlot, ri, inv_m[i], false}, fi, ti, max_wall);
        else
            law.wall_apart(i, kCylinderSlot);
        if (!periodic && walls.cap(xi, ri, vi, g))
            add_wall({g, i, kCapSlot, ri, inv_m[i], mirror && g.normal.z < 0}, fi, ti, max_wall);
        else
            law.wall_apart(i, kCapSlot);
    }
};

}  // namespace

template <class Law, bool periodic, bool chunked>
[[gnu::always_inline]] inline void Engine::force_range_body(const Law& law, std::size_t lo, std::size_t hi,
                                                            ForceOut& out) {
    // The maxima in locals: through the references, which may alias f, every contact loaded,
    // compared and stored max_pair in memory, with a branch (perf: the sums' loop).
    ForceLoop<Law, periodic> loop{law,
                                  neighbours_,
                                  walls_,
                                  grains_.position.data(),
                                  grains_.velocity.data(),
                                  grains_.radius.data(),
                                  grains_.inv_mass.data(),
                                  neighbours_.partners().data(),
                                  out.force,
                                  out.torque,
                                  period_m_,
                                  inv_period_,
                                  mirror_,
                                  grains_.size()};
    double max_pair = out.max_pair, max_wall = out.max_wall;
    loop.chunk_end = lo;
    loop.lead = neighbours_.lead();
    loop.prefetch_end = loop.n_all >= 8 ? loop.n_all - 8 : 0;  // whole runs of 8 grains only
    loop.prefetched = std::min(loop.prefetch_end, lo + loop.lead);
    for (std::size_t i = lo; i < hi; ++i) {
        Vec3 fi{}, ti{};
        if constexpr (chunked && Law::branch_free_pairs)
            loop.chunked_pairs(i, hi, fi, max_pair);
        else
            loop.scalar_pairs(i, fi, ti, max_pair);
        loop.wall_contacts(i, fi, ti, max_wall);
        out.force[i] += fi;
        if constexpr (Law::rotates) out.torque[i] += ti;
    }
    out.max_pair = max_pair;
    out.max_wall = max_wall;
}

template <class Law, bool periodic>
void Engine::force_range_portable(const Law& law, std::size_t lo, std::size_t hi, ForceOut& out) {
    force_range_body<Law, periodic, false>(law, lo, hi, out);
}

// The laws' functions inline into it (a callee of the baseline target may inline into an
// AVX2 caller); no AVX2 copy of a shared inline function is emitted.
template <class Law, bool periodic>
REPOSE_TARGET_AVX2 void Engine::force_range_avx2(const Law& law, std::size_t lo, std::size_t hi, ForceOut& out) {
    force_range_body<Law, periodic, true>(law, lo, hi, out);
}

template <class Law, bool periodic>
REPOSE_TARGET_AVX512 void Engine::force_range_avx512(const Law& law, std::size_t lo, std::size_t hi, ForceOut& out) {
    force_range_body<Law, periodic, true>(law, lo, hi, out);
}

template <class Law, bool periodic>
void Engine::force_range_kernel(const Law& law, std::size_t lo, std::size_t hi, ForceOut& out) {
    switch (kernel_) {
        case ForceKernel::avx512: return force_range_avx512<Law, periodic>(law, lo, hi, out);
        case ForceKernel::avx2: return force_range_avx2<Law, periodic>(law, lo, hi, out);
        default: return force_range_portable<Law, periodic>(law, lo, hi, out);
    }
}

template <class Law>
void Engine::force_range_law(const Law& law, std::size_t lo, std::size_t hi, ForceOut& out) {
    if (period_m_ > 0)
        force_range_kernel<Law, true>(law, lo, hi, out);
    else
        force_range_kernel<Law, false>(law, lo, hi, out);
}

// The registry of laws: one line each. One damping constant (monodisperse grains) needs no
// table lookup per pair.
void Engine::force_range(std::size_t lo, std::size_t hi, ForceOut& out) {
    const ContactConstants& c = constants_;
    switch (c.law) {
        case ContactLaw::hertz_mindlin:
            return force_range_law(hertz_mindlin_law(c.hertz, c.dt_s, walls_.omega_rad_s, grains_, pair_memory_), lo,
                                   hi, out);
        case ContactLaw::linear_dashpot:
            if (c.pair.gamma_n.size() == 1)
                return force_range_law(linear_dashpot_law<true>(c, padded_gamma_n_, padded_gamma_t_, grains_), lo, hi,
                                       out);
            return force_range_law(linear_dashpot_law<false>(c, padded_gamma_n_, padded_gamma_t_, grains_), lo, hi,
                                   out);
    }
}

void Engine::set_kernel(ForceKernel kernel) {
    if (!cpu_runs(kernel))
        throw std::runtime_error(std::string("this CPU cannot run the ") + kernel_name(kernel) + " force kernel");
    kernel_ = kernel;
}

// With T threads, thread t takes the t-th contiguous block of grains and adds its forces
// (its grains' own and their partners' reactions) into a buffer of its own: thread 0 into
// grains_.force, the others into thread_force_ (torques likewise). The buffers are then
// summed in a fixed order, so a run is bit-identical for a given thread count; different
// counts differ in the last bits of the sums (and a chaotic flow amplifies that).
void Engine::compute_forces() {
    const std::size_t n = grains_.size();
    const bool rotates = grains_.rotates();
    if (threads_ <= 1) {
        ForceOut out{grains_.force.data(), rotates ? grains_.torque.data() : nullptr, max_pair_overlap_,
                     max_wall_overlap_};
        force_range(0, n, out);
        max_pair_overlap_ = out.max_pair;
        max_wall_overlap_ = out.max_wall;
        return;
    }
    const int T = threads_;
    std::vector<double>& maxima = thread_max_;  // 2 per thread, reused
    maxima.assign(2 * std::size_t(T), 0.0);
#pragma omp parallel num_threads(T)
    {
        const int t = omp_get_thread_num();
        const std::size_t lo = n * std::size_t(t) / std::size_t(T), hi = n * std::size_t(t + 1) / std::size_t(T);
        ForceOut out{t == 0 ? grains_.force.data() : thread_force_[std::size_t(t - 1)].data(),
                     !rotates ? nullptr
                     : t == 0 ? grains_.torque.data()
                              : thread_torque_[std::size_t(t - 1)].data(),
                     0.0, 0.0};
        force_range(lo, hi, out);
        maxima[2 * std::size_t(t)] = out.max_pair;
        maxima[2 * std::size_t(t) + 1] = out.max_wall;
#pragma omp barrier
#pragma omp for schedule(static)
        for (std::size_t i = 0; i < n; ++i) sum_thread_buffers(i);
    }
    for (int t = 0; t < T; ++t) {
        max_pair_overlap_ = std::max(max_pair_overlap_, maxima[2 * std::size_t(t)]);
        max_wall_overlap_ = std::max(max_wall_overlap_, maxima[2 * std::size_t(t) + 1]);
    }
}

// Grain i's force (and torque) from every thread's buffer, in a fixed order; each part is
// zeroed for the next step while it is in cache.
void Engine::sum_thread_buffers(std::size_t i) {
    Vec3& total = grains_.force[i];
    for (auto& buffer : thread_force_) {
        total += buffer[i];
        buffer[i] = {};
    }
    if (thread_torque_.empty()) return;
    Vec3& torque = grains_.torque[i];
    for (auto& buffer : thread_torque_) {
        torque += buffer[i];
        buffer[i] = {};
    }
}

}  // namespace repose
