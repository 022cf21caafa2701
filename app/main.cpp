// repose: rotating-drum DEM, from a JSON scene to snapshots and results.
#include <CLI/CLI.hpp>
#include <cstdio>
#include <exception>

#include "commands.hpp"
#include "version.hpp"

int main(int argc, char** argv) {
    CLI::App app{"repose: granular flow in rotating drums (DEM), headless.\n"
                 "Reproduces Dury, Ristow, Moss & Nakagawa, Boundary effects on the angle of repose."};
    app.set_version_flag("--version", std::string(REPOSE_VERSION " (" REPOSE_GIT_REVISION ")"));
    app.require_subcommand(1);

    repose::RunOptions run;
    auto* run_cmd = app.add_subcommand("run", "Fill, settle and spin a drum scene; write snapshots and result.json");
    run_cmd->add_option("scene", run.scene_path, "Scene JSON file")->required()->check(CLI::ExistingFile);
    run_cmd->add_option("--out", run.out_dir, "Output directory")->required();
    run_cmd->add_flag("--quiet,-q", run.quiet, "No progress line and no summary on stderr");
    run_cmd->add_option("--set", run.overrides,
                        "Override a scene value before it is checked, e.g. --set phases.measure_rev=0.1 "
                        "(the value is JSON; repeatable)");
    run_cmd->add_flag("--force", run.force, "Overwrite a directory that holds another scene's results");

    repose::BenchOptions bench;
    auto* bench_cmd = app.add_subcommand("bench", "Time the rotating phase of fixed drum scenes (2.5 mm grains, R = 3.5 cm)");
    bench_cmd->add_option("--grains", bench.grains, "Grain count (the drum length follows); default: 3,500 and 29,000")
        ->check(CLI::Range(1000L, 100000000L));
    bench_cmd->add_option("--threads", bench.threads, "Threads")->check(CLI::Range(1, 1024));
    bench_cmd->add_option("--steps", bench.steps, "Timed steps")->check(CLI::Range(1L, 100000000L));
    bench_cmd->add_flag("--json", bench.json, "Print one JSON object per scene");
    bench_cmd->add_option("--cache", bench.cache_dir, "Directory for settled benchmark beds (default ~/.cache/repose)");

    try {
        app.parse(argc, argv);
    } catch (const CLI::ParseError& e) {
        return app.exit(e);
    }
    try {
        if (*run_cmd) return repose::run_command(run);
        if (*bench_cmd) return repose::bench_command(bench);
    } catch (const std::exception& e) {
        std::fprintf(stderr, "repose: error: %s\n", e.what());
        return 1;
    }
    return 0;
}
