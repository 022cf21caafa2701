// `import repose`: scenes, runs, snapshots and run directories from Python (pybind11). A run
// is the same RunSession `repose run` drives: the same checks, files, checkpoints and result;
// Ctrl-C (KeyboardInterrupt) writes a checkpoint first, and `run(resume=DIR)` continues it.
#include <pybind11/functional.h>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <csignal>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <stdexcept>

#include "engine/config_error.hpp"
#include "io/snapshot_vtp.hpp"
#include "report/figure_set_session.hpp"
#include "run/run_session.hpp"
#include "scene/json_reader.hpp"
#include "scene/scene_json.hpp"
#include "study/mpi_world.hpp"
#include "version.hpp"

namespace py = pybind11;
namespace fs = std::filesystem;

namespace repose {

namespace {

// JSON <-> Python, through the json module: exact for every number JSON holds.
py::object to_python(const nlohmann::json& j) { return py::module_::import("json").attr("loads")(j.dump()); }
nlohmann::json to_json(const py::handle& o) {
    return nlohmann::json::parse(py::module_::import("json").attr("dumps")(o).cast<std::string>());
}

py::array_t<double> vectors(const std::vector<Vec3>& v) {
    py::array_t<double> a({py::ssize_t(v.size()), py::ssize_t(3)});
    auto m = a.mutable_unchecked<2>();
    for (std::size_t i = 0; i < v.size(); ++i) m(i, 0) = v[i].x, m(i, 1) = v[i].y, m(i, 2) = v[i].z;
    return a;
}

// A snapshot as a dict: the moment and the drum, and the grains as numpy arrays (SI units).
py::dict snapshot_dict(const Snapshot& s) {
    py::dict d;
    d["time_s"] = s.time_s;
    d["step"] = s.step;
    d["phase"] = s.phase;
    d["drum_radius_m"] = s.drum_radius_m;
    d["drum_length_m"] = s.drum_length_m;
    d["drum_angle_rad"] = s.drum_angle_rad;
    d["omega_rad_s"] = s.omega_rad_s;
    d["gravity_m_s2"] = py::make_tuple(s.gravity_m_s2.x, s.gravity_m_s2.y, s.gravity_m_s2.z);
    d["id"] = py::array_t<std::uint32_t>(py::ssize_t(s.id.size()), s.id.data());
    d["position_m"] = vectors(s.position_m);
    d["velocity_m_s"] = vectors(s.velocity_m_s);
    d["diameter_m"] = py::array_t<double>(py::ssize_t(s.diameter_m.size()), s.diameter_m.data());
    return d;
}

// A Python callable on the snapshot stream. An exception it raises stops the run (with a
// checkpoint) and is raised again when run() returns.
class PythonObserver : public SnapshotObserver {
public:
    PythonObserver(py::function fn, volatile std::sig_atomic_t& stop, std::exception_ptr& error)
        : fn_(std::move(fn)), stop_(stop), error_(error) {}
    void on_snapshot(const Snapshot& s) override {
        if (error_) return;
        try {
            fn_(snapshot_dict(s));
        } catch (...) {
            error_ = std::current_exception();
            stop_ = SIGINT;
        }
    }

private:
    py::function fn_;
    volatile std::sig_atomic_t& stop_;
    std::exception_ptr& error_;
};

struct PythonRun {
    volatile std::sig_atomic_t stop = 0;
    std::exception_ptr error;
    bool interrupted_by_user = false;
};

// The progress hook: the user's callable, and Ctrl-C noticed (Python only sets a flag while
// C++ runs), both turned into a stop at the next step boundary with a checkpoint.
std::function<void(const Progress&)> progress_hook(PythonRun& r, py::object progress) {
    return [&r, progress](const Progress& p) {
        if (PyErr_CheckSignals() != 0) {
            PyErr_Clear();
            r.interrupted_by_user = true;
            r.stop = SIGINT;
            return;
        }
        if (progress.is_none() || r.error) return;
        try {
            progress(py::dict(py::arg("phase") = p.phase, py::arg("phase_time_s") = p.phase_time_s,
                              py::arg("phase_duration_s") = p.phase_duration_s,
                              py::arg("steps_per_second") = p.steps_per_second, py::arg("eta_s") = p.eta_s));
        } catch (...) {
            r.error = std::current_exception();
            r.stop = SIGINT;
        }
    };
}

RunSessionOptions session_options(const py::object& scene, const std::string& out, const std::string& resume,
                                  const std::vector<std::string>& overrides, int threads, bool force) {
    RunSessionOptions so;
    if (resume.empty()) {
        if (scene.is_none()) throw std::invalid_argument("run: give a scene (a path or a dict), or resume=DIR");
        if (out.empty()) throw std::invalid_argument("run: give out=DIR for a new run");
        if (py::isinstance<py::dict>(scene))
            so.scene_document = to_json(scene);
        else
            so.scene_path = py::str(scene).cast<std::string>();
    }
    so.out_dir = out;
    so.resume_dir = resume;
    so.overrides = overrides;
    so.threads = threads;
    so.force = force;
    return so;
}

py::object run_scene(const py::object& scene, const std::string& out, const std::string& resume,
                     const std::vector<std::string>& overrides, int threads, bool force, py::object progress,
                     py::object observer, double checkpoint_every_minutes) {
    PythonRun r;
    RunSessionOptions so = session_options(scene, out, resume, overrides, threads, force);
    so.checkpoint_every_minutes = checkpoint_every_minutes;
    so.progress = progress_hook(r, progress);
    so.stop_request = &r.stop;
    std::unique_ptr<PythonObserver> own;
    if (!observer.is_none()) {
        own = std::make_unique<PythonObserver>(observer.cast<py::function>(), r.stop, r.error);
        so.observers.push_back(own.get());
    }
    RunSession session(so);
    if (!session.scene().output.renders.empty())
        throw ConfigError(
            "output.renders: the Python module does not render (VTK's headless OpenGL needs the repose "
            "program); run the scene with `repose run`, or render the run afterwards with `repose render`");
    session.claim_directory();
    const RunSessionOutcome done = session.run();
    if (r.error) std::rethrow_exception(r.error);
    switch (done.status) {
        case RunSessionOutcome::complete:
        case RunSessionOutcome::no_angle: return to_python(done.result);
        case RunSessionOutcome::interrupted:
            if (r.interrupted_by_user) {
                PyErr_SetString(PyExc_KeyboardInterrupt, ("a checkpoint was written; continue with run(resume=\"" +
                                                          (resume.empty() ? out : resume) + "\")")
                                                             .c_str());
                throw py::error_already_set();
            }
            throw std::runtime_error("the run was stopped");
        default: throw std::runtime_error(done.message);
    }
}

// A run directory: its result.json as a dict, with the snapshot files in time order.
py::dict read_run(const std::string& dir) {
    const fs::path result = fs::path(dir) / "result.json";
    if (!fs::exists(result))
        throw std::runtime_error(dir +
                                 ": no result.json (not a complete run directory; a run that was stopped "
                                 "continues with run(resume=DIR))");
    py::dict d = to_python(read_json_file(result.string()));
    py::list snapshots;
    for (const auto& [time_s, file] : read_pvd((fs::path(dir) / "snapshots.pvd").string()))
        snapshots.append(py::make_tuple(time_s, (fs::path(dir) / file).string()));
    d["snapshot_files"] = snapshots;
    return d;
}

// The `repose` program a figure set's runs are: $REPOSE_PROGRAM, this build's, or the installed one.
std::string repose_program() {
    if (const char* p = std::getenv("REPOSE_PROGRAM")) return p;
    if (fs::exists(REPOSE_BUILD_PROGRAM)) return REPOSE_BUILD_PROGRAM;
    return REPOSE_INSTALLED_PROGRAM;
}

int run_figure_set_files(const std::vector<std::string>& paths, const std::string& out, const std::string& cache,
                         int jobs, bool dry_run, const std::string& program) {
    FigureSetSessionOptions o;
    o.out_dir = out;
    o.cache_dir = cache;
    o.jobs = jobs;
    o.dry_run = dry_run;
    o.program = program.empty() ? repose_program() : program;
    py::gil_scoped_release free;  // the runs are processes of their own
    return run_figure_sets(paths, o, MpiWorld{});
}

}  // namespace

}  // namespace repose

PYBIND11_MODULE(repose, m) {
    using namespace repose;
    m.doc() = "repose: DEM of granular flow in rotating drums (the Python module: docs/python.md)";
    m.attr("__version__") = REPOSE_VERSION;
    m.def(
        "load_scene",
        [](const py::object& scene, const std::vector<std::string>& overrides) {
            nlohmann::json doc =
                py::isinstance<py::dict>(scene) ? to_json(scene) : read_json_file(py::str(scene).cast<std::string>());
            for (const auto& change : overrides) apply_override(doc, change);
            return to_python(scene_to_json(parse_scene(doc)));
        },
        py::arg("scene"), py::arg("overrides") = std::vector<std::string>(),
        "The scene (a path or a dict) checked as `repose run` checks it, every default filled in, as a dict; "
        "a bad value raises ValueError naming the key");
    m.def("run", &run_scene, py::arg("scene") = py::none(), py::arg("out") = "", py::arg("resume") = "",
          py::arg("overrides") = std::vector<std::string>(), py::arg("threads") = 1, py::arg("force") = false,
          py::arg("progress") = py::none(), py::arg("observer") = py::none(),
          py::arg("checkpoint_every_minutes") = 10.0,
          "Run a scene (a path or a dict) into out, or continue resume=DIR; returns result.json as a dict. "
          "progress(dict) is called about twice a second, observer(snapshot) on each measured snapshot; "
          "Ctrl-C writes a checkpoint, then raises KeyboardInterrupt");
    m.def(
        "read_snapshot", [](const std::string& path) { return snapshot_dict(read_snapshot_vtp(path)); },
        py::arg("path"), "A snapshot or bed .vtp: grains as numpy arrays (id, position_m, velocity_m_s, diameter_m)");
    m.def("read_pvd", &read_pvd, py::arg("path"), "A .pvd index: [(time_s, file)] in its order");
    m.def("read_run", &read_run, py::arg("dir"),
          "A run directory: result.json as a dict, with snapshot_files [(time_s, path)]");
    m.def("figures", &run_figure_set_files, py::arg("paths"), py::arg("out"), py::arg("cache") = "",
          py::arg("jobs") = 0, py::arg("dry_run") = false, py::arg("program") = "",
          "Run figure sets as `repose figures` does; returns its exit status");
    py::register_exception<ConfigError>(m, "ConfigError", PyExc_ValueError);
}
