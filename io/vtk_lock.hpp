// VTK keeps some process-wide state (object factories, the garbage collector) that is not
// safe to use from two threads at once. The snapshot writer (engine thread) and the renderer
// (its own thread) take this lock around their VTK work; each holds it for milliseconds
// per snapshot, so the overlap of rendering and stepping is kept.
#pragma once
#include <mutex>

namespace repose {

inline std::mutex& vtk_mutex() {
    static std::mutex m;
    return m;
}

}  // namespace repose
