// The subcommands of `repose`; each returns the process exit code.
#pragma once
#include <string>
#include <vector>

namespace repose {

struct RunOptions {
    std::string scene_path;
    std::string out_dir;
    bool quiet = false;
    bool force = false;
    std::vector<std::string> overrides;  // "key.path=JSON value", applied before checking
};
int run_command(const RunOptions& options);

struct BenchOptions {
    long grains = 0;  // 0: the two fixed scenes
    int threads = 1;
    long steps = 2000;
    bool json = false;
    std::string cache_dir;
};
int bench_command(const BenchOptions& options);

}  // namespace repose
