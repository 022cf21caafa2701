// `repose figures`: the MPI world around figure-set sessions (report/figure_set_session.hpp).
#include "commands.hpp"
#include "report/figure_set_session.hpp"
#include "study/mpi_world.hpp"

namespace repose {

int figures_command(const FiguresOptions& o, int* argc, char*** argv) {
    MpiWorld world = mpi_start(argc, argv);
    struct Finish {
        MpiWorld& w;
        ~Finish() { mpi_finish(w); }
    } finish{world};
    return run_figure_sets(o.paths, o, world);
}

}  // namespace repose
