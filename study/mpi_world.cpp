#include "mpi_world.hpp"

// The C API only: OpenMPI's deprecated C++ bindings would need libmpi_cxx.
#define OMPI_SKIP_MPICXX 1
#define MPICH_SKIP_MPICXX 1
#include <mpi.h>

#include <algorithm>
#include <cstdlib>

namespace repose {

MpiWorld mpi_start(int* argc, char*** argv) {
    MpiWorld w;
    // OpenMPI's mpirun, PMIx (Slurm's srun --mpi=pmix) and PMI-1/2 launchers each set one of these.
    const bool launched = std::getenv("OMPI_COMM_WORLD_SIZE") || std::getenv("PMIX_RANK") || std::getenv("PMI_SIZE");
    if (!launched) return w;
    MPI_Init(argc, argv);
    w.active = true;
    MPI_Comm_rank(MPI_COMM_WORLD, &w.rank);
    MPI_Comm_size(MPI_COMM_WORLD, &w.size);
    MPI_Comm node;
    MPI_Comm_split_type(MPI_COMM_WORLD, MPI_COMM_TYPE_SHARED, w.rank, MPI_INFO_NULL, &node);
    MPI_Comm_size(node, &w.local_size);
    MPI_Comm_free(&node);
    return w;
}

void mpi_barrier(const MpiWorld& w) {
    if (w.active) MPI_Barrier(MPI_COMM_WORLD);
}

std::vector<std::string> mpi_gather(const MpiWorld& w, const std::string& mine) {
    if (!w.active) return {mine};
    int length = int(mine.size());
    std::vector<int> lengths(w.rank == 0 ? w.size : 0), offsets;
    MPI_Gather(&length, 1, MPI_INT, lengths.data(), 1, MPI_INT, 0, MPI_COMM_WORLD);
    std::vector<char> all;
    if (w.rank == 0) {
        int total = 0;
        for (int l : lengths) offsets.push_back(total), total += l;
        all.resize(std::size_t(total) + 1);
    }
    MPI_Gatherv(mine.data(), length, MPI_CHAR, all.data(), lengths.data(), offsets.data(), MPI_CHAR, 0, MPI_COMM_WORLD);
    std::vector<std::string> out;
    for (int r = 0; w.rank == 0 && r < w.size; ++r) out.emplace_back(all.data() + offsets[r], std::size_t(lengths[r]));
    return out;
}

int mpi_broadcast(const MpiWorld& w, int value) {
    if (w.active) MPI_Bcast(&value, 1, MPI_INT, 0, MPI_COMM_WORLD);
    return value;
}

std::string mpi_broadcast_text(const MpiWorld& w, const std::string& text) {
    if (!w.active) return text;
    long long length = (long long)text.size();
    MPI_Bcast(&length, 1, MPI_LONG_LONG, 0, MPI_COMM_WORLD);
    std::string out = w.rank == 0 ? text : std::string(std::size_t(length), '\0');
    // In pieces: MPI counts are ints.
    for (long long off = 0; off < length; off += 1 << 30) {
        const int n = int(std::min<long long>(length - off, 1 << 30));
        MPI_Bcast(out.data() + off, n, MPI_CHAR, 0, MPI_COMM_WORLD);
    }
    return out;
}

void mpi_finish(const MpiWorld& w) {
    if (w.active) MPI_Finalize();
}

}  // namespace repose
