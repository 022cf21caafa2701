// The few MPI calls a figure set needs, and none when the program was not started by
// mpirun/srun: a plain `repose figures` is one rank of one.
#pragma once
#include <string>
#include <vector>

namespace repose {

struct MpiWorld {
    int rank = 0, size = 1, local_size = 1;
    bool active = false;  // MPI was initialised
};

// Initialises MPI when the environment says a launcher started this process.
MpiWorld mpi_start(int* argc, char*** argv);
void mpi_barrier(const MpiWorld& world);
// Every rank's string, in rank order, on rank 0 (empty elsewhere).
std::vector<std::string> mpi_gather(const MpiWorld& world, const std::string& mine);
// rank 0's value of a number, on every rank.
int mpi_broadcast(const MpiWorld& world, int value);
// Rank 0's text on every rank.
std::string mpi_broadcast_text(const MpiWorld& world, const std::string& text);
void mpi_finish(const MpiWorld& world);

}  // namespace repose
