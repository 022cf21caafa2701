// The results revision (cmake/revision.cmake) keys the figure-set cache by the code that
// decides a run's numbers. CMakeLists.txt is not in it (its source lists change with every new
// file), so it must not set anything that changes numbers: those settings live in
// cmake/results_flags.cmake, which is.
#include <catch2/catch.hpp>

#include <fstream>
#include <regex>
#include <sstream>
#include <string>

namespace {

std::string source_file(const std::string& relative) {
    std::ifstream in(std::string(REPOSE_SOURCE_DIR) + "/" + relative);
    REQUIRE(in.good());
    std::ostringstream s;
    s << in.rdbuf();
    return s.str();
}

}  // namespace

TEST_CASE("results revision: CMakeLists.txt sets no flag that changes results; results_flags.cmake is hashed",
          "[unit][io]") {
    // Optimisation levels, floating-point and target flags, the build type and raw flag
    // variables: any of these in CMakeLists.txt would change results without moving the key.
    const std::regex forbidden(
        R"((^|[^A-Za-z_])(-O[0-3sgz]?\b|-ffast-math|-ffp-contract|-funsafe-math|-march=|-mtune=|-mavx|-mfma|CMAKE_CXX_FLAGS|CMAKE_C_FLAGS|CMAKE_BUILD_TYPE|CMAKE_INTERPROCEDURAL_OPTIMIZATION))");
    std::istringstream lists(source_file("CMakeLists.txt"));
    std::string line;
    int n = 0;
    while (std::getline(lists, line)) {
        ++n;
        const std::string code = line.substr(0, line.find('#'));
        INFO("CMakeLists.txt:" << n << ": " << line);
        CHECK_FALSE(std::regex_search(code, forbidden));
    }
    CHECK(source_file("CMakeLists.txt").find("include(cmake/results_flags.cmake)") != std::string::npos);
    const std::string revision = source_file("cmake/revision.cmake");
    const std::regex paths(R"(set\(results_paths ([^)]*)\))");
    std::smatch m;
    REQUIRE(std::regex_search(revision, m, paths));
    for (const char* p : {"engine", "scene", "analysis", "io", "render", "run", "cmake/results_flags.cmake"})
        CHECK(m[1].str().find(p) != std::string::npos);
    CHECK(m[1].str().find("CMakeLists.txt") == std::string::npos);
    CHECK(source_file("cmake/results_flags.cmake").find("-ffp-contract=off") != std::string::npos);
}
