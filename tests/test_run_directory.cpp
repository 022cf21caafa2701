// A run directory's bookkeeping: the lock that admits one writer, and the manifest that says,
// by record (size, CRC-32, Adler-32), which files are repose's; a result.json's own checksum.
#include <catch2/catch.hpp>

#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <zlib.h>

#include "io/atomic_file.hpp"
#include "io/dir_lock.hpp"
#include "io/out_dir_guard.hpp"
#include "io/run_manifest.hpp"
#include "results/run_result.hpp"

using namespace repose;
namespace fs = std::filesystem;

namespace {

fs::path fresh_dir(const std::string& name) {
    const fs::path dir = fs::temp_directory_path() / ("repose_test_run_directory_" + name);
    fs::remove_all(dir);
    fs::create_directories(dir);
    return dir;
}

void write(const fs::path& p, const std::string& text) { std::ofstream(p, std::ios::binary | std::ios::trunc) << text; }

// Bytes followed by their own CRC-32, as a checkpoint ends: every such file has one CRC-32.
std::string with_own_crc(const std::string& body) {
    const uLong crc = crc32(crc32(0L, Z_NULL, 0), reinterpret_cast<const Bytef*>(body.data()), uInt(body.size()));
    std::string out = body;
    const std::uint32_t c = std::uint32_t(crc);
    out.append(reinterpret_cast<const char*>(&c), 4);
    return out;
}

}  // namespace

TEST_CASE("a directory lock admits one writer and names it to the next", "[unit][io]") {
    const fs::path dir = fresh_dir("lock");
    DirLock first = DirLock::acquire(dir.string(), kRunLockName, "repose run", false);
    REQUIRE(first.held());
    CHECK(first.stale_holder().empty());
    // flock(2) locks belong to an open file: a second open in this process is a second writer.
    try {
        DirLock::acquire(dir.string(), kRunLockName, "repose run", false);
        FAIL("a second writer took the lock");
    } catch (const LockBusy& e) {
        CHECK_THAT(e.what(),
                   Catch::Contains("is being written by another repose process: pid " + std::to_string(::getpid())) &&
                       Catch::Contains("(repose run)"));
    }
    CHECK(is_repose_lock_file((dir / kRunLockName).string()));
    first.release();
    CHECK(!fs::exists(dir / kRunLockName));  // removed as it is let go
    // A lock file whose holder died (the kernel dropped its lock) is taken over, and said to be.
    write(dir / kRunLockName,
          R"({"repose_lock": 1, "pid": 999999, "host": "h", "started_utc": "2026-12-24T00:00:00Z", "command": "x"})");
    DirLock second = DirLock::acquire(dir.string(), kRunLockName, "repose run --resume", false);
    CHECK_THAT(second.stale_holder(), Catch::Contains("pid 999999 on host h"));
    // A file of the user's named like a lock is not one of repose's.
    write(dir / "other.lock", "my notes");
    CHECK(!is_repose_lock_file((dir / "other.lock").string()));
}

TEST_CASE("the manifest owns what repose wrote, by content, and nothing else", "[unit][io]") {
    const fs::path dir = fresh_dir("manifest");
    write(dir / "notes.txt", "the user's");
    open_manifest(dir.string());
    manifest_start_run(dir.string(), "0123456789abcdef", "scenehash");
    write_file_atomic((dir / "result.json").string(), "{}\n");
    fs::create_directories(dir / "snapshots");
    write_file_atomic((dir / "snapshots" / "snapshot_00000.vtp").string(), "snapshot");
    const std::string tmp = temporary_path_for((dir / "theta_profile.csv").string());
    write(tmp, "half-written");  // killed before its commit
    write(dir / "log.txt", "");
    manifest_note_growing((dir / "log.txt").string());
    close_manifest(dir.string());

    RunManifest m = RunManifest::read(dir.string());
    REQUIRE(m.present());
    CHECK(m.run_id() == "0123456789abcdef");
    CHECK(m.scene_hash() == "scenehash");
    CHECK(m.owned("result.json") == RunManifest::Owned::intact);
    CHECK(m.owned("snapshots/snapshot_00000.vtp") == RunManifest::Owned::intact);
    CHECK(m.owned(fs::relative(tmp, dir).string()) == RunManifest::Owned::any_content);
    CHECK(m.owned("notes.txt") == RunManifest::Owned::no);
    write(dir / "log.txt", "grown since");
    CHECK(m.owned("log.txt") == RunManifest::Owned::any_content);
    // Changed after repose wrote it: no longer repose's.
    write(dir / "result.json", "{\"edited\": 1}\n");
    CHECK(m.owned("result.json") == RunManifest::Owned::changed);
    // Removal is recorded; a file closed to recording is not recorded.
    open_manifest(dir.string());
    fs::remove(dir / "snapshots" / "snapshot_00000.vtp");
    manifest_note_removed((dir / "snapshots" / "snapshot_00000.vtp").string());
    close_manifest(dir.string());
    write_file_atomic((dir / "after.txt").string(), "written while the directory was closed");
    m = RunManifest::read(dir.string());
    CHECK(m.owned("snapshots/snapshot_00000.vtp") == RunManifest::Owned::no);
    CHECK(m.owned("after.txt") == RunManifest::Owned::no);
    // Compaction keeps what is still repose's, and the run.
    compact_manifest(dir.string());
    m = RunManifest::read(dir.string());
    CHECK(m.run_id() == "0123456789abcdef");
    CHECK(m.owned("result.json") == RunManifest::Owned::no);  // the edited one is not carried over
    CHECK(m.owned("log.txt") == RunManifest::Owned::any_content);
    CHECK(is_bookkeeping_file((dir / kManifestName).string()));
}

TEST_CASE("the manifest tells apart two files that end with their own CRC-32", "[unit][io]") {
    const fs::path dir = fresh_dir("manifest_crc");
    const std::string a = with_own_crc("checkpoint A....."), b = with_own_crc("checkpoint B.....");
    std::uint64_t size = 0;
    std::uint32_t crc_a = 0, crc_b = 0;
    write(dir / "a", a);
    write(dir / "b", b);
    REQUIRE(file_crc32((dir / "a").string(), size, crc_a));
    REQUIRE(file_crc32((dir / "b").string(), size, crc_b));
    CHECK(crc_a == crc_b);  // the CRC-32 residue: the same for any such file
    open_manifest(dir.string());
    write_file_atomic((dir / "state.ckpt").string(), a);
    close_manifest(dir.string());
    write(dir / "state.ckpt", b);  // another run's checkpoint of the same size, copied in
    CHECK(RunManifest::read(dir.string()).owned("state.ckpt") == RunManifest::Owned::changed);
}

TEST_CASE("a file that is not a manifest is refused, not overwritten", "[unit][io]") {
    const fs::path dir = fresh_dir("not_manifest");
    write(dir / kManifestName, "my own notes\n");
    CHECK_THROWS_WITH(RunManifest::read(dir.string()), Catch::Contains("not a repose manifest"));
    CHECK_THROWS(open_manifest(dir.string()));
    std::ifstream in(dir / kManifestName);
    std::string line;
    std::getline(in, line);
    CHECK(line == "my own notes");
}

TEST_CASE("a result.json's checksum shows an edit, and its numbers are validated", "[unit][io]") {
    nlohmann::json r = {{"scene", {{"analysis", {{"enabled", true}}}}},
                        {"theta_middle_deg", {{"value", 35.2}, {"err", 0.2}}},
                        {"theta_endcap_deg", nullptr},
                        {"regime", "flat"}};
    r["checksum"] = result_checksum(r);
    CHECK(result_checksum_problem(r, "") == "");
    CHECK(result_values_problem(r) == "");
    nlohmann::json edited = r;
    edited["theta_middle_deg"]["value"] = 77.7;
    CHECK_THAT(result_checksum_problem(edited, ""), Catch::Contains("changed after repose wrote it"));
    CHECK(result_values_problem(edited) == "");  // in range: only the checksum tells
    edited["theta_middle_deg"]["value"] = 1e200;
    CHECK_THAT(result_values_problem(edited), Catch::Contains("theta_middle_deg.value = 1e+200 lies outside [0, 90]"));
    edited["theta_middle_deg"]["value"] = "35";
    CHECK_THAT(result_values_problem(edited), Catch::Contains("theta_middle_deg.value is a string"));
    edited.erase("theta_middle_deg");
    CHECK_THAT(result_values_problem(edited), Catch::Contains("its theta_middle_deg is missing"));
    edited = r;
    edited["theta_middle_deg"]["err"] = -1;
    CHECK_THAT(result_values_problem(edited), Catch::Contains("theta_middle_deg.err"));
    // A result written before checksums carries none: not refused on that ground.
    r.erase("checksum");
    CHECK(result_checksum_problem(r, "") == "");
}
