// `repose calibrate`: the MPI world around one calibration session
// (calibration/calibration_session.hpp).
#include "calibration/calibration_session.hpp"
#include "commands.hpp"
#include "study/mpi_world.hpp"

namespace repose {

int calibrate_command(const CalibrateOptions& o, int* argc, char*** argv) {
    MpiWorld world = mpi_start(argc, argv);
    struct Finish {
        MpiWorld& w;
        ~Finish() { mpi_finish(w); }
    } finish{world};
    return run_calibration_file(o, world);
}

}  // namespace repose
