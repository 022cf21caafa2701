#include "engine.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numeric>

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
    if (constants_.law == ContactLaw::linear_dashpot) {
        padded_gamma_n_ = DampingTable::padded(constants_.pair.gamma_n);
        padded_gamma_t_ = DampingTable::padded(constants_.pair.gamma_t);
    }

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
    if (constants_.law == ContactLaw::hertz_mindlin) {  // grains that rotate, from rest
        grains_.resize_rotation(start.size());
        for (std::size_t i = 0; i < start.size(); ++i)
            grains_.inv_inertia[i] = inverse_inertia(grains_.inv_mass[i], grains_.radius[i]);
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
    std::fill(grains_.torque.begin(), grains_.torque.end(), Vec3{});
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
    if (!grains_.rotates()) return;
    permute(grains_.angular_velocity, order, vec_scratch_);
    permute(grains_.torque, order, vec_scratch_);
    for (auto& w : grains_.wall_rolling) permute(w, order, vec_scratch_);
    permute(grains_.inv_inertia, order, real_scratch_);
}

void Engine::rebuild_neighbours() {
    check_inside();
    const bool memory = grains_.rotates();  // the one law with pair memory turns its grains
    if (memory) collect_pair_memory(neighbours_.starts(), neighbours_.partners(), grains_.id, pair_memory_, carried_);
    // Sort grains by cell first: pair partners then sit close in memory.
    neighbours_.cell_order(grains_.position, order_scratch_);
    reorder(order_scratch_);
    neighbours_.build(grains_.position, grains_.radius);
    if (memory) place_pair_memory(carried_, neighbours_.starts(), neighbours_.partners(), grains_.id, pair_memory_);
    travel_since_build_ = 0.0;
    ++rebuilds_;
}

void Engine::kick_rotation(std::size_t lo, std::size_t hi, double half) {
    Vec3* w = grains_.angular_velocity.data();
    const Vec3* tau = grains_.torque.data();
    const double* inv_i = grains_.inv_inertia.data();
    for (std::size_t i = lo; i < hi; ++i) w[i] += (half * inv_i[i]) * tau[i];
}

void Engine::set_threads(int threads) {
    if (threads < 1 || threads > 256) throw ConfigError("--threads " + std::to_string(threads) + ": expected 1-256");
    threads_ = threads;
    thread_force_.assign(std::size_t(threads - 1), std::vector<Vec3>(grains_.size()));
    thread_torque_.assign(grains_.rotates() ? std::size_t(threads - 1) : 0, std::vector<Vec3>(grains_.size()));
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
    const bool rotates = grains_.rotates();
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
            if (rotates) {
                kick_rotation(lo, hi, half);
                std::fill(grains_.torque.begin() + std::ptrdiff_t(lo), grains_.torque.begin() + std::ptrdiff_t(hi),
                          Vec3{});
            }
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
            ForceOut own{t == 0 ? grains_.force.data() : thread_force_[std::size_t(t - 1)].data(),
                         !rotates ? nullptr
                         : t == 0 ? grains_.torque.data()
                                  : thread_torque_[std::size_t(t - 1)].data(),
                         0.0, 0.0};
            force_range(lo, hi, own);
            maxima[4 * std::size_t(t) + 2] = own.max_pair;
            maxima[4 * std::size_t(t) + 3] = own.max_wall;
#pragma omp barrier
            const Vec3* total = grains_.force.data();
            Vec3* v = grains_.velocity.data();
            const double* inv_m = grains_.inv_mass.data();
            for (std::size_t i = lo; i < hi; ++i) {
                sum_thread_buffers(i);
                v[i] += half * (inv_m[i] * total[i] + g);
            }
            if (rotates) kick_rotation(lo, hi, half);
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
    if (grains_.rotates()) {
        kick_rotation(0, n, half);
        std::fill(grains_.torque.begin(), grains_.torque.end(), Vec3{});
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
    if (grains_.rotates()) kick_rotation(0, n, half);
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
    s.pair_spring = pair_memory_.spring;
    s.pair_rolling = pair_memory_.rolling;
    return s;
}

namespace {
void check_saved_rotation(const Grains& g, std::size_t i) {
    const std::string grain = "checkpoint: grain " + std::to_string(g.id[i]);
    if (g.inv_inertia[i] != inverse_inertia(g.inv_mass[i], g.radius[i]))
        throw ConfigError(grain + " has a moment of inertia its size and mass cannot give it");
    Vec3 sum = g.angular_velocity[i] + g.torque[i] + g.wall_rolling[0][i] + g.wall_rolling[1][i];
    if (!std::isfinite(sum.x + sum.y + sum.z))
        throw ConfigError(grain + " has a non-finite angular velocity, torque or rolling spring");
}
}  // namespace

void check_saved_grains(const Grains& g, const PhysicsScene& scene) {
    const std::size_t n = g.size();
    if (g.velocity.size() != n || g.force.size() != n || g.radius.size() != n || g.inv_mass.size() != n ||
        g.id.size() != n || g.wall_spring[0].size() != n || g.wall_spring[1].size() != n)
        throw ConfigError("checkpoint: its grain arrays differ in length");
    // Rotation exists only where the scene's law turns its grains.
    const std::size_t turning = scene.contact.law == ContactLaw::hertz_mindlin ? n : 0;
    if (g.angular_velocity.size() != turning || g.torque.size() != turning || g.inv_inertia.size() != turning ||
        g.wall_rolling[0].size() != turning || g.wall_rolling[1].size() != turning)
        throw ConfigError(turning ? "checkpoint: the scene's contact law rotates its grains, and the checkpoint has "
                                    "no rotation for them (or not for every grain)"
                                  : "checkpoint: it has grain rotation, and the scene's contact law has none");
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
        if (turning) check_saved_rotation(g, i);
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
    const std::size_t turning = grains_.rotates() ? n : 0, entries = grains_.rotates() ? s.list_partner.size() : 0;
    const Grains& sg = s.grains;
    if (sg.angular_velocity.size() != turning || sg.torque.size() != turning || sg.inv_inertia.size() != turning ||
        sg.wall_rolling[0].size() != turning || sg.wall_rolling[1].size() != turning ||
        s.pair_spring.size() != entries || s.pair_rolling.size() != entries)
        throw ConfigError(turning ? "checkpoint: the scene's contact law rotates its grains and remembers its "
                                    "contacts, and the checkpoint's rotation or contact memory does not fit"
                                  : "checkpoint: it has grain rotation or contact memory the scene's law has not");
    for (std::uint32_t j : s.list_partner)
        if (j >= n) throw ConfigError("checkpoint: the neighbour list names a grain beyond the bed");
    // The force loop indexes by the list's offsets: they must stay inside the list.
    if (n > 0 && s.list_start[0] != 0) throw ConfigError("checkpoint: the neighbour list does not start at 0");
    for (std::size_t i = 0; i < n; ++i)
        if (s.list_start[i + 1] < s.list_start[i])
            throw ConfigError("checkpoint: the neighbour list's offsets decrease at grain " + std::to_string(i));
    grains_ = s.grains;
    neighbours_.restore(s.list_start, s.list_partner);
    pair_memory_.spring = s.pair_spring;
    pair_memory_.rolling = s.pair_rolling;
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
    if (grains_.rotates())
        for (std::size_t i = 0; i < grains_.size(); ++i)
            e += 0.5 / grains_.inv_inertia[i] * norm2(grains_.angular_velocity[i]);
    return e;
}

double Engine::rms_speed_m_s() const {
    double s = 0;
    for (const auto& v : grains_.velocity) s += norm2(v);
    return grains_.size() ? std::sqrt(s / double(grains_.size())) : 0.0;
}

}  // namespace repose
