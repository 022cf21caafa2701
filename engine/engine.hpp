// The step loop: velocity Verlet on contiguous arrays. It knows grains, walls and the
// contact law; it knows nothing of files, VTK or analysis. Phases live in run_phases.hpp.
#pragma once
#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

#include "contact_constants.hpp"
#include "fill.hpp"
#include "grains.hpp"
#include "neighbour_list.hpp"
#include "pair_memory.hpp"
#include "force_kernel.hpp"
#include "snapshot.hpp"

namespace repose {

// Everything the engine needs to continue a run bit-identically: the grains in their
// current (cell-sorted) order, the Verlet list as built, and the counters.
struct EngineState {
    double time_s = 0, drum_angle_rad = 0, omega_rad_s = 0, travel_since_build_m = 0;
    double max_pair_overlap = 0, max_wall_overlap = 0;
    std::uint64_t steps = 0, rebuilds = 0;
    Grains grains;
    std::vector<std::uint32_t> list_start, list_partner;
    // A law with pair memory: its state per list entry (tangential spring, rolling spring).
    std::vector<Vec3> pair_spring, pair_rolling;
};

// The watchdog's finding: a grain whose state cannot be physical. what() names the grain,
// the step and the likely cause.
struct SimulationError : std::runtime_error {
    SimulationError(const std::string& what, std::uint32_t grain_id, std::uint64_t step)
        : std::runtime_error(what), grain_id(grain_id), step(step) {}
    std::uint32_t grain_id;
    std::uint64_t step;
};

class Engine {
public:
    // Grains come from the scene (explicit list or filling) unless `initial` is given (a
    // saved bed). Throws ConfigError for scenes that cannot be simulated.
    explicit Engine(const PhysicsScene& scene, const std::vector<InitialGrain>* initial = nullptr);

    // One velocity-Verlet step. Throws SimulationError when a grain's velocity is not
    // finite, or (checked at each neighbour rebuild) a grain's centre has left the drum.
    void step();
    void advance(double seconds);  // whole steps, at least one per call when seconds > 0

    void set_omega(double omega_rad_s) { walls_.omega_rad_s = omega_rad_s; }
    double omega() const { return walls_.omega_rad_s; }
    double time_s() const { return time_s_; }
    std::uint64_t steps() const { return steps_; }
    double drum_angle_rad() const { return drum_angle_rad_; }
    double dt() const { return constants_.dt_s; }
    std::size_t size() const { return grains_.size(); }

    const PhysicsScene& scene() const { return scene_; }
    const ContactConstants& constants() const { return constants_; }
    const Grains& grains() const { return grains_; }

    Snapshot snapshot(const char* phase) const;  // grains in id order
    double kinetic_energy_j() const;
    double rms_speed_m_s() const;
    // Largest overlap seen since the last reset, relative to the sum of radii (pairs)
    // or the grain radius (walls).
    double max_pair_overlap() const { return max_pair_overlap_; }
    double max_wall_overlap() const { return max_wall_overlap_; }
    void reset_overlap_record() { max_pair_overlap_ = max_wall_overlap_ = 0.0; }
    std::uint64_t neighbour_rebuilds() const { return rebuilds_; }
    std::size_t bytes() const {
        std::size_t per_thread = 0;
        for (const auto& b : thread_force_) per_thread += b.capacity() * sizeof(Vec3);
        for (const auto& b : thread_torque_) per_thread += b.capacity() * sizeof(Vec3);
        per_thread += (pair_memory_.spring.capacity() + pair_memory_.rolling.capacity()) * sizeof(Vec3) +
                      carried_.capacity() * sizeof(CarriedContact);
        return grains_.bytes() + neighbours_.bytes() + order_scratch_.capacity() * 4 + vec_scratch_.capacity() * 24 +
               real_scratch_.capacity() * 8 + id_scratch_.capacity() * 4 + per_thread;
    }
    double mean_diameter_m() const { return d_mean_; }
    // Threads for the step loop (OpenMP). Results are bit-identical for a given count.
    void set_threads(int threads);
    int threads() const { return threads_; }
    // The build of the force loop (engine/force_kernel.hpp); results are the same with either.
    ForceKernel kernel() const { return kernel_; }
    void set_kernel(ForceKernel kernel);  // throws std::runtime_error if this CPU cannot run it
    EngineState state() const;
    // Continues from `state` (taken from an engine of the same scene); throws ConfigError
    // when it does not fit.
    void restore(const EngineState& state);
    // Throws SimulationError for the first grain with a non-finite position or velocity.
    void check_finite() const;
    const NeighbourList& neighbours() const { return neighbours_; }

private:
    // The force loop's output for grains [lo, hi) and their partners: forces, and torques
    // where the law rotates its grains (else null).
    struct ForceOut {
        Vec3* force;
        Vec3* torque;
        double max_pair, max_wall;
    };

    void compute_forces();  // adds to grains_.force (and .torque), which the caller has zeroed
    void step_threaded();   // step() on more than one thread
    void force_range(std::size_t lo, std::size_t hi, ForceOut& out);
    template <class Law>
    void force_range_law(const Law& law, std::size_t lo, std::size_t hi, ForceOut& out);
    // The force loop, written once over a contact law (engine/laws/).
    template <class Law, bool periodic, bool chunked>
    [[gnu::always_inline]] inline void force_range_body(const Law& law, std::size_t lo, std::size_t hi, ForceOut& out);
    template <class Law, bool periodic>
    void force_range_kernel(const Law& law, std::size_t lo, std::size_t hi, ForceOut& out);
    template <class Law, bool periodic>
    void force_range_portable(const Law& law, std::size_t lo, std::size_t hi, ForceOut& out);
    template <class Law, bool periodic>
    REPOSE_TARGET_AVX2 void force_range_avx2(const Law& law, std::size_t lo, std::size_t hi, ForceOut& out);
    template <class Law, bool periodic>
    REPOSE_TARGET_AVX512 void force_range_avx512(const Law& law, std::size_t lo, std::size_t hi, ForceOut& out);
    void sum_thread_buffers(std::size_t i);
    void kick_rotation(std::size_t lo, std::size_t hi, double half);  // omega += half tau / I
    void rebuild_neighbours();
    void reorder(const std::vector<std::uint32_t>& order);
    [[noreturn]] void fail_unstable() const;
    void check_inside() const;

    PhysicsScene scene_;
    ContactConstants constants_;
    std::vector<double> padded_gamma_n_, padded_gamma_t_;  // the pair damping tables as the force loop reads them
    DrumWalls walls_;
    Grains grains_;
    NeighbourList neighbours_;
    std::vector<std::uint32_t> order_scratch_;
    std::vector<Vec3> vec_scratch_;
    std::vector<double> real_scratch_;
    std::vector<std::uint32_t> id_scratch_;
    double time_s_ = 0, drum_angle_rad_ = 0;
    std::uint64_t steps_ = 0, rebuilds_ = 0;
    double half_skin_ = 0;
    double travel_since_build_ = 0;  // bound on any grain's displacement since the last build
    double max_pair_overlap_ = 0, max_wall_overlap_ = 0;
    double d_mean_ = 0;
    int threads_ = 1;
    ForceKernel kernel_ = ForceKernel::portable;
    double period_m_ = 0, inv_period_ = 0;          // periodic axis (0: end caps)
    bool mirror_ = false;                           // frictionless cap at z = L
    std::vector<std::vector<Vec3>> thread_force_;   // one force buffer per thread beyond the first
    std::vector<std::vector<Vec3>> thread_torque_;  // and torque buffer, where grains rotate
    std::vector<double> thread_max_;
    PairMemory pair_memory_;               // per neighbour-list entry, where the law remembers
    std::vector<CarriedContact> carried_;  // rebuild scratch, capacity kept
};

// Throws ConfigError when saved grains cannot be `scene`'s: an id twice, a size or a mass
// its density does not give, a non-finite number, a grain outside the drum. A checkpoint's
// grains are checked before an engine is built from them, and again by Engine::restore.
void check_saved_grains(const Grains& grains, const PhysicsScene& scene);

// Throws ConfigError when a saved state cannot be a run of `engine`'s scene: a clock that is
// not finite or disagrees with the step count, an omega beyond the scene's, and the grain
// checks above. A checkpoint's checksum catches damage in transit; this catches a state
// written wrong or edited. Engine::restore itself checks only what keeps memory safe (array
// lengths, the neighbour list's indices), so that tests can still inject broken states.
void check_saved_state(const EngineState& state, const Engine& engine);

}  // namespace repose
