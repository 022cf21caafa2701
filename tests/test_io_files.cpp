// The files repose reads back: snapshots in every encoding VTK's own writer makes, and the
// refusals that keep a damaged or hostile file from allocating or being believed.
#include <catch2/catch.hpp>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <random>
#include <regex>

#include "io/snapshot_vtp.hpp"

namespace fs = std::filesystem;
using namespace repose;

namespace {

// 2,000 grains: the positions of a zlib-compressed file span two of VTK's 32 KiB blocks.
Snapshot sample_snapshot(std::size_t n = 2000) {
    Snapshot s;
    s.time_s = 1.25;
    s.drum_radius_m = 0.05;
    s.drum_length_m = 0.02;
    s.drum_angle_rad = 0.5;
    s.omega_rad_s = 0.9;
    s.gravity_m_s2 = {0, -9.81, 0};
    s.phase = "measure";
    s.step = 123456;
    std::mt19937_64 rng(7);
    std::uniform_real_distribution<double> u(-0.04, 0.04);
    for (std::size_t i = 0; i < n; ++i) {
        s.id.push_back(std::uint32_t(n - i));
        s.position_m.push_back({0.75 * u(rng), 0.75 * u(rng), 0.01 + u(rng) / 4});  // inside R = 0.05, L = 0.02
        s.velocity_m_s.push_back({u(rng), u(rng), u(rng)});
        s.diameter_m.push_back(0.0015 + u(rng) / 100);
    }
    return s;
}

std::string temp_path(const std::string& name) {
    const fs::path dir = fs::temp_directory_path() / "repose_test_io_files";
    fs::create_directories(dir);
    return (dir / name).string();
}

std::string slurp(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    return std::string((std::istreambuf_iterator<char>(in)), {});
}

void spit(const std::string& path, const std::string& text) { std::ofstream(path, std::ios::binary) << text; }

}  // namespace

TEST_CASE("snapshots written by VTK's own writer read back in every encoding", "[unit][io]") {
    const Snapshot s = sample_snapshot();
    const std::pair<VtpEncoding, const char*> encodings[] = {
        {VtpEncoding::appended_raw_zlib, "appended_raw_zlib"},
        {VtpEncoding::appended_raw, "appended_raw"},
        {VtpEncoding::appended_base64_zlib, "appended_base64_zlib"},
        {VtpEncoding::appended_base64, "appended_base64"},
        {VtpEncoding::inline_base64_zlib, "inline_base64_zlib"},
        {VtpEncoding::inline_base64, "inline_base64"},
        {VtpEncoding::ascii, "ascii"}};
    for (const auto& [encoding, name] : encodings) {
        INFO(name);
        const std::string path = temp_path(std::string(name) + ".vtp");
        write_snapshot_vtp(s, path, encoding);
        const Snapshot r = read_snapshot_vtp(path);
        REQUIRE(r.size() == s.size());
        CHECK(r.time_s == s.time_s);
        CHECK(r.drum_radius_m == s.drum_radius_m);
        CHECK(r.step == s.step);
        CHECK(r.phase == s.phase);
        // ASCII carries VTK's printed digits; every binary encoding is bit for bit.
        const double tolerance = encoding == VtpEncoding::ascii ? 1e-9 : 0.0;
        double worst = 0;
        for (std::size_t i = 0; i < s.size(); ++i) {
            CHECK(r.id[i] == s.id[i]);
            worst = std::max({worst, std::abs(r.position_m[i].x - s.position_m[i].x),
                              std::abs(r.position_m[i].z - s.position_m[i].z),
                              std::abs(r.velocity_m_s[i].y - s.velocity_m_s[i].y),
                              std::abs(r.diameter_m[i] - s.diameter_m[i])});
        }
        CHECK(worst <= tolerance);
    }
    // The default encoding of VTK (and ParaView) is the one the issue found refused.
    const std::string head = slurp(temp_path("appended_base64_zlib.vtp")).substr(0, 4096);
    CHECK(head.find("compressor=\"vtkZLibDataCompressor\"") != std::string::npos);
    CHECK(slurp(temp_path("appended_base64_zlib.vtp")).find("encoding=\"base64\"") != std::string::npos);
}

TEST_CASE("a damaged base64 snapshot is refused with a reason, not misread", "[unit][io]") {
    const std::string path = temp_path("damaged_base64.vtp");
    write_snapshot_vtp(sample_snapshot(), path, VtpEncoding::appended_base64_zlib);
    const std::string good = slurp(path);
    const auto data = good.find('_', good.find("<AppendedData")) + 1;
    // A header that claims 2^30 blocks.
    std::string bad = good;
    bad.replace(data, 8, "AAAAQA==");
    spit(path, bad);
    CHECK_THROWS_WITH(read_snapshot_vtp(path), Catch::Contains("blocks") || Catch::Contains("base64"));
    // Text that is not base64.
    bad = good;
    bad[data + 2] = '#';
    spit(path, bad);
    CHECK_THROWS_WITH(read_snapshot_vtp(path), Catch::Contains("not base64"));
    // Cut short inside the data.
    spit(path, good.substr(0, data + 100));
    CHECK_THROWS(read_snapshot_vtp(path));
}

TEST_CASE("an ASCII snapshot must hold the values it declares, and no more points than it can", "[unit][io]") {
    const std::string path = temp_path("ascii_counts.vtp");
    write_snapshot_vtp(sample_snapshot(20), path, VtpEncoding::ascii);
    const std::string good = slurp(path);
    REQUIRE_NOTHROW(read_snapshot_vtp(path));
    // Fewer points declared than the arrays hold: VTK truncates silently.
    spit(path, std::regex_replace(good, std::regex("NumberOfPoints=\"20\""), "NumberOfPoints=\"12\""));
    CHECK_THROWS_WITH(read_snapshot_vtp(path), Catch::Contains("holds") && Catch::Contains("declares"));
    // A billion points declared in a file of a few kilobytes: refused before VTK allocates.
    spit(path, std::regex_replace(good, std::regex("NumberOfPoints=\"20\""), "NumberOfPoints=\"1000000000\""));
    CHECK_THROWS_WITH(read_snapshot_vtp(path), Catch::Contains("more than a file of"));
}

TEST_CASE("a snapshot that gives radius (LIGGGHTS' and LAMMPS' VTK dumps) in place of diameter is read", "[unit][io]") {
    const std::string path = temp_path("radius.vtp");
    const Snapshot s = sample_snapshot(20);
    write_snapshot_vtp(s, path, VtpEncoding::ascii);
    const std::string good = slurp(path);
    spit(path, std::regex_replace(good, std::regex("Name=\"diameter\""), "Name=\"radius\""));
    const Snapshot r = read_snapshot_vtp(path);
    REQUIRE(r.diameter_m.size() == s.diameter_m.size());
    for (std::size_t i = 0; i < s.diameter_m.size(); ++i) CHECK(r.diameter_m[i] == 2 * s.diameter_m[i]);
    // With neither, the message names the array repose looks for.
    spit(path, std::regex_replace(good, std::regex("Name=\"diameter\""), "Name=\"size\""));
    CHECK_THROWS_WITH(read_snapshot_vtp(path), Catch::Contains("no point array \"diameter\""));
}

TEST_CASE("what VTK would allocate for an array is held to what the file stores", "[unit][io]") {
    // Found by CI's fuzzing: VTK allocates tuples x components for an array before it reads a
    // value, so a self-closing ASCII element on a few points could claim gigabytes.
    const std::string path = temp_path("array_sizes.vtp");
    write_snapshot_vtp(sample_snapshot(20), path, VtpEncoding::ascii);
    const std::string good = slurp(path);
    const std::regex diameter("<DataArray type=\"Float64\" Name=\"diameter\" format=\"ascii\"[^>]*>[^<]*</DataArray>");
    REQUIRE(std::regex_search(good, diameter));
    // Components past any field VTK stores.
    spit(path, std::regex_replace(good, diameter,
                                  "<DataArray type=\"Float64\" Name=\"diameter\" NumberOfComponents=\"50000000\" "
                                  "format=\"ascii\"/>"));
    CHECK_THROWS_WITH(read_snapshot_vtp(path), Catch::Contains("NumberOfComponents") && Catch::Contains("1 to 4096"));
    // A self-closing ASCII element stores no value for what its section declares.
    spit(path, std::regex_replace(good, diameter,
                                  "<DataArray type=\"Float64\" Name=\"diameter\" NumberOfComponents=\"4000\" "
                                  "format=\"ascii\"/>"));
    CHECK_THROWS_WITH(read_snapshot_vtp(path), Catch::Contains("holds 0 values") && Catch::Contains("80000"));
    // Cells, like points, cannot outnumber what the file could hold.
    spit(path, std::regex_replace(good, std::regex("NumberOfVerts=\"20\""), "NumberOfVerts=\"1000000000\""));
    CHECK_THROWS_WITH(read_snapshot_vtp(path),
                      Catch::Contains("NumberOfVerts") && Catch::Contains("more than a file of"));
    // VTK reads appended data from the character after the first non-blank one that follows
    // <AppendedData ...>, '_' or not: anything else there is refused (found by fuzzing: an
    // element's text read as a block table of 1.9e9 entries).
    write_snapshot_vtp(sample_snapshot(20), path, VtpEncoding::appended_raw_zlib);
    std::string appended = slurp(path);
    const auto tag = appended.find("<AppendedData");
    REQUIRE(tag != std::string::npos);
    appended.insert(appended.find('>', tag) + 1, "\n  <DataArray type=\"Int64\" Name=\"connectivity\"/>");
    spit(path, appended);
    CHECK_THROWS_WITH(read_snapshot_vtp(path), Catch::Contains("'_' marker"));
    // Many pieces, each within bounds, that VTK would allocate together.
    std::string pieces;
    for (int k = 0; k < 300; ++k) pieces += "<Piece NumberOfPoints=\"4000\"></Piece>";
    std::string many = good;
    many.insert(many.find("<Piece"), pieces);
    spit(path, many);
    CHECK_THROWS_WITH(read_snapshot_vtp(path), Catch::Contains("in all pieces so far"));
    // A string array cannot hold more strings than it has characters.
    const std::regex phase("<Array type=\"String\" Name=\"phase\" NumberOfTuples=\"1\"");
    REQUIRE(std::regex_search(good, phase));
    spit(path, std::regex_replace(good, phase, "<Array type=\"String\" Name=\"phase\" NumberOfTuples=\"100000000\""));
    CHECK_THROWS_WITH(read_snapshot_vtp(path), Catch::Contains("phase") && Catch::Contains("declares"));
    // VTK 9.1 dereferences a null array for an IdType array in field data (found by fuzzing);
    // VTK's own writer stores ids as Int64, so the type is refused wherever it stands.
    const std::regex step("<DataArray type=\"[A-Za-z0-9]+\" Name=\"step\"");
    REQUIRE(std::regex_search(good, step));
    spit(path, std::regex_replace(good, step, "<DataArray type=\"IdType\" Name=\"step\""));
    CHECK_THROWS_WITH(read_snapshot_vtp(path), Catch::Contains("IdType") && Catch::Contains("not a VTK data type"));
}

TEST_CASE("a snapshot path that is not a regular file is refused without reading it", "[unit][io]") {
    CHECK_THROWS_WITH(read_snapshot_vtp("/dev/zero"), Catch::Contains("not a regular file"));
    CHECK_THROWS_WITH(read_snapshot_vtp(fs::temp_directory_path().string()), Catch::Contains("not a regular file"));
}

// ---- cached results ----------------------------------------------------------------------

#include "scene/json_reader.hpp"
#include "results/cached_result.hpp"

// Cached results of the kept studies, copied into tests/fixtures/ (SOURCES.txt says whence):
// slabs and half drums, resumed runs, from 18 builds, with the scene each was planned for.
const fs::path kFixtures = fs::path(REPOSE_SOURCE_DIR) / "tests" / "fixtures";

TEST_CASE("every cached result kept as a fixture passes the cache check against the scene it was run for",
          "[unit][io]") {
    // The runner writes the scene it runs as scene.json beside result.json, in DIR/points/KEY
    // or DIR/beds/KEY.
    std::size_t checked = 0;
    for (const auto& entry : fs::recursive_directory_iterator(kFixtures)) {
        const auto kind = entry.path().parent_path().parent_path().filename();
        if (entry.path().filename() != "result.json" || (kind != "points" && kind != "beds") ||
            !fs::exists(entry.path().parent_path() / "scene.json"))
            continue;
        INFO(entry.path().string());
        const auto scene = read_json_file((entry.path().parent_path() / "scene.json").string());
        CHECK(cached_result_file_problem(entry.path().string(), scene) == "");
        ++checked;
    }
    CHECK(checked >= 20);
}

TEST_CASE("a cached result that is empty, misshapen or another scene's is rejected with the reason", "[unit][io]") {
    // Two points of the calibration screen (data/studies/paper_calibration/screen/cache).
    const std::vector<fs::path> dirs = {kFixtures / "cache" / "points" / "28da42f3763503aa",
                                        kFixtures / "cache" / "points" / "f4f5b9e1184d2467"};
    const auto scene_a = read_json_file((dirs[0] / "scene.json").string());
    const auto result_a = read_json_file((dirs[0] / "result.json").string());
    const auto result_b = read_json_file((dirs[1] / "result.json").string());
    REQUIRE(cached_result_problem(result_a, scene_a) == "");
    CHECK_THAT(cached_result_problem(nlohmann::json::object(), scene_a), Catch::Contains("no \"repose_version\""));
    CHECK_THAT(cached_result_problem(nlohmann::json::array(), scene_a), Catch::Contains("not a JSON object"));
    auto no_scene = result_a;
    no_scene.erase("scene");
    CHECK_THAT(cached_result_problem(no_scene, scene_a), Catch::Contains("no \"scene\""));
    auto bad_type = result_a;
    bad_type["observed"] = "fast";
    CHECK_THAT(cached_result_problem(bad_type, scene_a), Catch::Contains("observed"));
    // Another point's result.json copied into this point's directory.
    CHECK_THAT(cached_result_problem(result_b, scene_a), Catch::Contains("another scene"));
    // One number of the scene changed in the result.
    auto nudged = result_a;
    nudged["scene"]["drum"]["omega_rpm"] = nudged["scene"]["drum"]["omega_rpm"].get<double>() * 1.01;
    CHECK_THAT(cached_result_problem(nudged, scene_a), Catch::Contains("/drum/omega_rpm"));
    // A file that is not JSON, and one nested past the reader's cap.
    const std::string path = temp_path("result.json");
    spit(path, "{\"repose_version\": ");
    CHECK_THAT(cached_result_file_problem(path, scene_a), Catch::Contains("not readable JSON"));
    spit(path, std::string(100000, '[') + std::string(100000, ']'));
    CHECK_THAT(cached_result_file_problem(path, scene_a), Catch::Contains("not readable JSON"));
}

TEST_CASE("a snapshot whose drum or grains cannot be a run's is refused, and a series must be one run", "[unit][io]") {
    const std::string path = temp_path("implausible.vtp");
    auto refused = [&](Snapshot s, const char* why) {
        write_snapshot_vtp(s, path);
        CHECK_THROWS_WITH(read_snapshot_vtp(path), Catch::Contains(why));
    };
    Snapshot s = sample_snapshot(50);
    write_snapshot_vtp(s, path);
    REQUIRE_NOTHROW(read_snapshot_vtp(path));
    Snapshot t = s;
    t.drum_length_m = 1e300;
    refused(t, "expected lengths between");
    t = s;
    t.drum_length_m = 1e-300;
    refused(t, "expected lengths between");
    t = s;
    t.diameter_m[3] = 1e300;
    refused(t, "less than the drum's diameter");
    t = s;
    t.position_m[7] = {5.0, 0, 0.01};
    refused(t, "lies outside the drum");
    t = s;
    t.time_s = NAN;
    refused(t, "must be finite");
    // Another drum's snapshot mixed into a series.
    Snapshot other = s;
    other.drum_radius_m = 0.02;
    CHECK_THROWS_WITH(check_same_series(s, other, "a.vtp", "b.vtp"),
                      Catch::Contains("b.vtp: not of the same run as a.vtp"));
    Snapshot fewer = sample_snapshot(40);
    CHECK_THROWS_WITH(check_same_series(s, fewer, "a.vtp", "c.vtp"), Catch::Contains("40 grains"));
    CHECK_NOTHROW(check_same_series(s, s, "a.vtp", "a.vtp"));
}

// ---- result.json as its readers see it ---------------------------------------------------

#include "results/run_result.hpp"

// Every result.json kept as a fixture (slabs, half drums, resumed runs, a run with windows, from
// several builds) reads and writes back as the same document: the reader and the writer name
// the same paths. Files from before result_version existed gain only that key.
TEST_CASE("run_result_json(read_run_result(j)) == j for every result.json kept as a fixture", "[unit][io]") {
    std::size_t files = 0, with_renders = 0, with_windows = 0, resumed = 0;
    for (const auto& e : fs::recursive_directory_iterator(kFixtures)) {
        if (e.path().filename() != "result.json") continue;
        nlohmann::json doc = read_json_file(e.path().string());
        if (!doc.is_object() || run_result_shape_problem(doc) != "") continue;
        if (!doc.contains("result_version")) doc["result_version"] = 1;
        if (!doc["cost"].contains("rendering")) doc["cost"]["rendering"] = nullptr;  // before 2026-12-08
        const RunResult r = read_run_result(doc);
        const nlohmann::json back = run_result_json(r);
        INFO(e.path().string() << "\n" << nlohmann::json::diff(doc, back).dump(1));
        CHECK(back == doc);
        CHECK(back.dump() == doc.dump());         // the bytes the checksum is taken over
        CHECK(result_values_problem(doc) == "");  // every kept result passes the cache's check of its numbers
        ++files;
        with_renders += r.outputs.has_renders && !r.renders.empty();
        with_windows += !r.outputs.windows.empty();
        resumed += r.cost.resumed;
    }
    INFO(files << " files, " << with_renders << " with renders, " << with_windows << " with windows, " << resumed
               << " resumed");
    CHECK(files >= 20);
    CHECK(resumed >= 1);
    CHECK(with_windows >= 1);
    // None committed has renders (their images are not kept): one as the renderer lists them.
    nlohmann::json doc = read_json_file((kFixtures / "cache" / "points" / "527961a93d352e43" / "result.json").string());
    doc["outputs"]["renders"] = {{{"view", "endcap"},
                                  {"files", {"renders/endcap.png", "renders/endcap.mp4"}},
                                  {"frames", 12},
                                  {"video_frames", 12},
                                  {"width_px", 640},
                                  {"height_px", 480}}};
    doc["cost"]["rendering"] = {{"render_seconds", 1.5}, {"engine_wait_seconds", 0.25}};
    const RunResult r = read_run_result(doc);
    REQUIRE(r.renders.size() == 1);
    CHECK(r.renders[0].files.size() == 2);
    CHECK(run_result_json(r) == doc);
}

TEST_CASE("read_run_result reads a committed result.json's numbers, and refuses a newer format", "[unit][io]") {
    const fs::path dir = kFixtures / "cache" / "points" / "f82953e0f2625345";  // a screen slab
    const nlohmann::json doc = read_json_file((dir / "result.json").string());
    const RunResult r = read_run_result(doc);
    CHECK(r.present);
    CHECK(r.version == 1);  // written before result_version existed
    CHECK(r.scene_hash == doc["scene_hash"].get<std::string>());
    CHECK(r.theta_middle_deg.value == doc["theta_middle_deg"]["value"].get<double>());
    CHECK(r.theta_middle_deg.err == doc["theta_middle_deg"]["err"].get<double>());
    CHECK(r.particles == doc["derived"]["particles"]);
    CHECK(r.steps_number() == doc["observed"]["steps"].get<double>());
    CHECK(r.drum_radius_m == doc["scene"]["drum"]["radius_m"].get<double>());
    CHECK(r.regime == doc["regime"]);
    CHECK(run_result_shape_problem(doc) == "");
    // A slab has no end caps: no end-cap angle, NaN rather than a number.
    CHECK(std::isnan(r.theta_endcap_deg.value));
    // A failed run (null) has no numbers; a run that measured no angle has a null regime.
    const RunResult none = read_run_result(nullptr);
    CHECK(!none.present);
    CHECK(std::isnan(none.theta_middle_deg.value));
    auto no_angle = doc;
    no_angle["regime"] = nullptr;
    CHECK(read_run_result(no_angle).regime_text() == "");
    // A format from a newer build is refused, by the reader and by the cache check.
    auto newer = doc;
    newer["result_version"] = kResultVersion + 1;
    CHECK_THROWS_WITH(read_run_result(newer), Catch::Contains("newer than the format"));
    CHECK_THAT(run_result_shape_problem(newer), Catch::Contains("newer than this build reads"));
}

#include "study/plan_runs.hpp"

// A run's core-seconds: its CPU seconds where every phase has them, else wall x threads.
TEST_CASE("result_core_s counts CPU time where the record has it for every phase, else wall time x threads",
          "[unit][io]") {
    RunResult r;
    r.cost.threads = 2;
    r.cost.wall_seconds = std::map<std::string, double>{{"settle", 10.0}, {"transient", 20.0}, {"measure", 30.0}};
    CHECK(result_core_s(r) == 120.0);  // a record from before CPU time: wall x threads
    r.cost.cpu_seconds = std::map<std::string, double>{{"settle", 9.0}, {"transient", 18.0}, {"measure", 28.0}};
    CHECK(result_core_s(r) == 55.0);
    (*r.cost.cpu_seconds)["transient"] = NAN;  // resumed from an older checkpoint (null in the file)
    CHECK(result_core_s(r) == 120.0);
    r.cost.cpu_seconds->erase("transient");
    CHECK(result_core_s(r) == 120.0);
    r.cost.wall_seconds.reset();
    CHECK(std::isnan(result_core_s(r)));
}

#include "io/lammps_files.hpp"

TEST_CASE("a LAMMPS data file of atom_style sphere reads back the bed it was written from, bit for bit", "[unit][io]") {
    Snapshot bed = sample_snapshot(30);
    const std::string path = temp_path("bed.data");
    spit(path, lammps_data_text(bed, 1300, "a test bed"));
    const Snapshot back = read_lammps_grains(path, {});
    REQUIRE(back.size() == bed.size());
    for (std::size_t i = 0; i < bed.size(); ++i) {
        CHECK(back.id[i] == bed.id[i]);
        CHECK(back.diameter_m[i] == bed.diameter_m[i]);
        CHECK((back.position_m[i].x == bed.position_m[i].x && back.position_m[i].y == bed.position_m[i].y &&
               back.position_m[i].z == bed.position_m[i].z));
        CHECK((back.velocity_m_s[i].x == bed.velocity_m_s[i].x && back.velocity_m_s[i].z == bed.velocity_m_s[i].z));
    }
    // The header's count and the section's must agree; atom styles without a diameter are refused.
    const std::string text = slurp(path);
    spit(path, std::regex_replace(text, std::regex("30 atoms"), "31 atoms"));
    CHECK_THROWS_WITH(read_lammps_grains(path, {}),
                      Catch::Contains("declares 31 atoms") && Catch::Contains("lists 30"));
    spit(path, std::regex_replace(text, std::regex("Atoms # sphere"), "Atoms # atomic"));
    CHECK_THROWS_WITH(read_lammps_grains(path, {}), Catch::Contains("expected atom_style sphere"));
}

TEST_CASE("a LAMMPS text dump is read from its last frame, in the drum's frame its axis and origin give",
          "[unit][io]") {
    const std::string path = temp_path("drum.dump");
    // Two frames; the drum along the file's y, its first cap at y = 2 (cm); sizes as radii.
    const std::string frame0 =
        "ITEM: TIMESTEP\n0\nITEM: NUMBER OF ATOMS\n2\nITEM: BOX BOUNDS ff ff ff\n-5 5\n0 10\n-5 5\n"
        "ITEM: ATOMS id type x y z vx vy vz radius\n"
        "1 1 0 0 0 0 0 0 0.1\n2 1 0 0 0 0 0 0 0.1\n";
    const std::string frame1 =
        "ITEM: TIMESTEP\n100\nITEM: NUMBER OF ATOMS\n2\nITEM: BOX BOUNDS ff ff ff\n-5 5\n0 10\n-5 5\n"
        "ITEM: ATOMS id radius x y z vx vy vz\n"
        "7 0.1 1 3 2 10 20 30\n3 0.2 -1 5 0.5 0 0 0\n";
    spit(path, frame0 + frame1);
    LammpsFrame f;
    f.axis = 'y';
    f.origin = {0, 2, 0};
    f.metres_per_unit = 0.01;
    const Snapshot s = read_lammps_grains(path, f);
    REQUIRE(s.size() == 2);
    CHECK(s.id[0] == 6);
    CHECK(s.id[1] == 2);
    // axis y: the file's (z, x) are the drum's (x, y), and y - 2 its z.
    CHECK(s.position_m[0].x == Approx(0.02));
    CHECK(s.position_m[0].y == Approx(0.01));
    CHECK(s.position_m[0].z == Approx(0.01));
    CHECK(s.velocity_m_s[0].x == Approx(0.30));
    CHECK(s.velocity_m_s[0].y == Approx(0.10));
    CHECK(s.velocity_m_s[0].z == Approx(0.20));
    CHECK(s.diameter_m[1] == Approx(0.004));
    // Scaled coordinates are placed in the box.
    spit(path, std::regex_replace(frame1, std::regex("x y z vx"), "xs ys zs vx"));
    const Snapshot scaled = read_lammps_grains(path, {});
    CHECK(scaled.position_m[0].x == Approx(5.0));  // -5 + 1 x 10
    CHECK(scaled.position_m[0].y == Approx(30.0));
    // What a dump must give, named.
    spit(path, std::regex_replace(frame1, std::regex(" radius"), ""));
    CHECK_THROWS_WITH(read_lammps_grains(path, {}), Catch::Contains("radius or diameter"));
    spit(path, std::regex_replace(frame1, std::regex("\n3 0.2 -1 5 0.5 0 0 0\n"), "\n"));
    CHECK_THROWS_WITH(read_lammps_grains(path, {}), Catch::Contains("the file ends before them"));
    spit(path, std::regex_replace(frame1, std::regex("\n3 0.2"), "\n7 0.2"));
    CHECK_THROWS_WITH(read_lammps_grains(path, {}), Catch::Contains("atom id 7 appears twice"));
}

TEST_CASE("a .pvd index reads back what write_pvd wrote, in any attribute order", "[unit][io]") {
    const std::string path = temp_path("index.pvd");
    const std::vector<std::pair<double, std::string>> entries = {{0.1, "snapshots/a.vtp"},
                                                                 {0.30000000000000004, "b.vtp"}};
    write_pvd(path, entries);
    CHECK(read_pvd(path) == entries);
    spit(path,
         "<VTKFile type='Collection'><Collection>\n<DataSet part=\"0\" file='x.vtp' timestep=\"2.5\"/>\n"
         "</Collection></VTKFile>\n");
    const auto swapped = read_pvd(path);
    REQUIRE(swapped.size() == 1);
    CHECK(swapped[0] == std::make_pair(2.5, std::string("x.vtp")));
    spit(path, "<VTKFile><Collection><DataSet timestep=\"1\"/></Collection></VTKFile>");
    CHECK_THROWS_WITH(read_pvd(path), Catch::Contains("without timestep or file"));
    spit(path, "<VTKFile><Collection><DataSet timestep=\"soon\" file=\"a.vtp\"/></Collection></VTKFile>");
    CHECK_THROWS_WITH(read_pvd(path), Catch::Contains("\"soon\" is not a number"));
}

#include <vtkPolyData.h>
#include <vtkXMLPolyDataReader.h>

#include "io/drum_geometry.hpp"

TEST_CASE("the drum's geometry for ParaView: the wall, and the caps the scene has", "[unit][io]") {
    auto cells = [](const DrumGeometry& g) {
        const std::string path = temp_path("drum.vtp");
        write_drum_vtp(g, path);
        vtkNew<vtkXMLPolyDataReader> reader;
        reader->SetFileName(path.c_str());
        reader->Update();
        vtkPolyData* poly = reader->GetOutput();
        double bounds[6];
        poly->GetBounds(bounds);
        CHECK(bounds[1] == Approx(g.radius_m));
        CHECK(bounds[5] == Approx(g.length_m));
        return poly->GetNumberOfPolys();
    };
    CHECK(cells({0.035, 0.1, true, true}) == 98);     // 96 quads of wall, two caps
    CHECK(cells({0.035, 0.05, true, false}) == 97);   // a half drum: its z = L is a mirror
    CHECK(cells({0.035, 0.02, false, false}) == 96);  // a periodic slab
}
