// `repose check FILE`: a scene, figure set or calibration file checked as the command that
// takes it would check it, its derived constants and estimated cost printed, nothing run.
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>

#include "commands.hpp"
#include "run/describe.hpp"
#include "run/preset_report.hpp"
#include "run/run_session.hpp"
#include "scene/json_reader.hpp"
#include "scene/scene_json.hpp"

namespace fs = std::filesystem;

namespace repose {

namespace {

// A figure set has figures; a calibration has targets and parameters; anything else is a scene.
std::string kind_of(const nlohmann::json& doc) {
    if (doc.is_object() && doc.contains("figures")) return "figure set";
    if (doc.is_object() && doc.contains("targets") && doc.contains("parameters")) return "calibration";
    return "scene";
}

int check_scene(const CheckOptions& o) {
    RunSessionOptions so;
    so.scene_path = o.path;
    so.overrides = o.overrides;
    so.note = [](const std::string& line) { std::fprintf(stderr, "repose: %s\n", line.c_str()); };
    try {
        const RunSession session(so);  // parses, estimates, fills the drum: writes nothing
        print_constants(session.engine(), stderr);
        print_preset_and_model(preset_json(session.scene()), model_json(session.scene()), stderr);
    } catch (const std::exception& e) {
        const std::string what = e.what();
        std::fprintf(stderr, "repose check: %s\n", (what.rfind(o.path, 0) == 0 ? what : o.path + ": " + what).c_str());
        return 2;
    }
    std::printf("repose check: %s is a valid scene; nothing was run\n", o.path.c_str());
    return 0;
}

// The dry run of `repose figures` or `repose calibrate`, into a directory of its own that is
// removed after: what the cache (--cache) holds is counted, everything else estimated.
template <class Options, class Command>
int check_by_dry_run(const CheckOptions& o, Options options, Command command, int* argc, char*** argv) {
    char tmpl[] = "/tmp/repose-check-XXXXXX";
    const char* dir = mkdtemp(tmpl);
    if (!dir) {
        std::fprintf(stderr, "repose check: cannot make a temporary directory\n");
        return 1;
    }
    options.out_dir = dir;
    options.cache_dir = o.cache_dir;
    options.dry_run = true;
    const int status = command(options, argc, argv);
    std::error_code ignored;
    fs::remove_all(dir, ignored);
    return status;
}

}  // namespace

int check_command(const CheckOptions& o, int* argc, char*** argv) {
    nlohmann::json doc;
    try {
        doc = read_json_file(o.path);
    } catch (const std::exception& e) {
        std::fprintf(stderr, "repose check: %s\n", e.what());
        return 2;
    }
    const std::string kind = kind_of(doc);
    std::fprintf(stderr, "repose check: %s read as a %s\n", o.path.c_str(), kind.c_str());
    if (kind == "scene") return check_scene(o);
    if (!o.overrides.empty() && kind == "calibration") {
        std::fprintf(stderr, "repose check: --set applies to scenes and figure sets, not to a calibration file\n");
        return 2;
    }
    if (kind == "figure set") {
        FiguresOptions f;
        f.paths = {o.path};
        f.overrides = o.overrides;
        return check_by_dry_run(o, f, figures_command, argc, argv);
    }
    CalibrateOptions c;
    c.path = o.path;
    return check_by_dry_run(o, c, calibrate_command, argc, argv);
}

}  // namespace repose
