#include "force_kernel.hpp"

#include <cstdlib>
#include <cstring>
#include <stdexcept>

namespace repose {

bool cpu_runs(ForceKernel kernel) {
    if (kernel == ForceKernel::portable) return true;
    if (kernel == ForceKernel::avx2) return __builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma");
    return __builtin_cpu_supports("avx512f") && __builtin_cpu_supports("avx512vl") &&
           __builtin_cpu_supports("avx512dq") && __builtin_cpu_supports("fma");
}

const char* kernel_name(ForceKernel kernel) {
    switch (kernel) {
        case ForceKernel::avx2: return "avx2";
        case ForceKernel::avx512: return "avx512";
        default: return "portable";
    }
}

ForceKernel default_force_kernel() {
    const char* asked = std::getenv("REPOSE_KERNEL");
    if (asked && *asked) {
        for (ForceKernel k : {ForceKernel::portable, ForceKernel::avx2, ForceKernel::avx512})
            if (std::strcmp(asked, kernel_name(k)) == 0) {
                if (!cpu_runs(k))
                    throw std::runtime_error(std::string("REPOSE_KERNEL=") + asked + ": this CPU cannot run it");
                return k;
            }
        throw std::runtime_error(std::string("REPOSE_KERNEL=") + asked + ": expected portable, avx2 or avx512");
    }
    if (cpu_runs(ForceKernel::avx512)) return ForceKernel::avx512;
    return cpu_runs(ForceKernel::avx2) ? ForceKernel::avx2 : ForceKernel::portable;
}

}  // namespace repose
