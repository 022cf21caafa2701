// The calibration file's CSV targets: column mappings, units, and the errors for bad ones.
#include <catch2/catch.hpp>
#include <chrono>
#include <filesystem>
#include <fstream>

#include "calibration/calibration_spec.hpp"
#include "engine/config_error.hpp"

using namespace repose;

namespace {

// A calibration of friction_pp against a two-row table whose diameters are in mm.
nlohmann::json calibration_with_columns(const nlohmann::json& columns) {
    return {
        {"name", "units"},
        {"scene", {{"drum", {{"radius_m", 0.035}, {"length_m", 0.05}}}, {"grains", {{"diameter_m", 0.0025}}}}},
        {"parameters", {{{"key", "contact.friction_pp"}, {"min", 0.05}, {"max", 0.5}, {"start", 0.2}}}},
        {"targets", {{{"csv", "angles.csv"}, {"quantity", "theta_middle_deg"}, {"columns", columns}, {"error", 0.3}}}}};
}

std::string table_dir() {
    const auto dir = std::filesystem::temp_directory_path() / "repose_test_calibration_spec";
    std::filesystem::create_directories(dir);
    std::ofstream(dir / "angles.csv") << "# d in mm, rpm\nd_mm,rpm,theta,err\n2.5,10,31.0,0.2\n3.0,20,35.5,\n";
    return dir.string();
}

}  // namespace

TEST_CASE("calibration file: a CSV column with a scale converts its units", "[unit][calibration]") {
    const auto spec =
        parse_calibration(calibration_with_columns({{"grains.diameter_m", {{"column", "d_mm"}, {"scale", 0.001}}},
                                                    {"drum.omega_rpm", "rpm"},
                                                    {"value", "theta"},
                                                    {"error", "err"}}),
                          "units.json", table_dir());
    REQUIRE(spec.targets.size() == 2);
    CHECK(spec.targets[0].at["grains.diameter_m"].get<double>() == Approx(0.0025).epsilon(1e-12));
    CHECK(spec.targets[1].at["grains.diameter_m"].get<double>() == Approx(0.003).epsilon(1e-12));
    CHECK(spec.targets[0].at["drum.omega_rpm"].get<double>() == 10);
    CHECK(spec.targets[0].measured.value == 31.0);
    CHECK(spec.targets[0].measured.error == 0.2);
    CHECK(spec.targets[1].measured.error == 0.3);  // the row has none: the target's "error"
    CHECK(spec.groups.size() == 2);                // two conditions, two runs per evaluation
}

TEST_CASE("calibration file: a bad column mapping names its key", "[unit][calibration]") {
    const std::string dir = table_dir();
    auto message = [&](const nlohmann::json& columns) {
        try {
            parse_calibration(calibration_with_columns(columns), "units.json", dir);
        } catch (const ConfigError& e) {
            return std::string(e.what());
        }
        return std::string("(no error)");
    };
    using Catch::Matchers::Contains;
    CHECK_THAT(message({{"grains.diameter_m", {{"column", "d_mm"}, {"scale", 0}}}, {"value", "theta"}}),
               Contains("columns.grains.diameter_m.scale") && Contains("non-zero"));
    CHECK_THAT(message({{"grains.diameter_m", {{"scale", 0.001}}}, {"value", "theta"}}),
               Contains("columns.grains.diameter_m.column"));
    CHECK_THAT(message({{"grains.diameter_m", {{"column", "d_cm"}, {"scale", 0.01}}}, {"value", "theta"}}),
               Contains("d_cm") && Contains("d_mm"));
    CHECK_THAT(message({{"grains.diameter_m", 3}, {"value", "theta"}}), Contains("columns.grains.diameter_m"));
}

TEST_CASE("calibration file: a parameter on a log scale is searched in log10 and written to the scene as itself",
          "[unit][calibration]") {
    auto with_parameter = [](const nlohmann::json& extra) {
        nlohmann::json p = {{"key", "contact.tangential_damping_ratio"}, {"min", 0.003}, {"max", 0.3}, {"start", 0.03}};
        if (extra.is_object()) p.update(extra);
        nlohmann::json doc = calibration_with_columns({});
        doc["parameters"] = {p};
        doc["targets"] = {
            {{"quantity", "theta_middle_deg"}, {"at", {{"drum.omega_rpm", 20}}}, {"value", 35}, {"error", 0.3}}};
        return doc;
    };
    const auto spec = parse_calibration(with_parameter({{"scale", "log"}, {"step", 0.25}}), "log.json", "");
    REQUIRE(spec.parameters.size() == 1);
    const FreeParameter& p = spec.parameters[0];
    CHECK(p.log10_scale);
    CHECK(p.min == Approx(std::log10(0.003)).epsilon(1e-12));
    CHECK(p.max == Approx(std::log10(0.3)).epsilon(1e-12));
    CHECK(p.start == Approx(std::log10(0.03)).epsilon(1e-12));
    CHECK(p.step == 0.25);  // decades
    CHECK(p.name() == "log10(contact.tangential_damping_ratio)");
    // The scene gets the value itself: the search's -1 is a ratio of 0.1.
    const nlohmann::json scene = evaluation_scene(spec, spec.groups[0], {-1.0});
    CHECK(scene["contact"]["tangential_damping_ratio"].get<double>() == Approx(0.1).epsilon(1e-12));
    // Linear stays the default, the value as given.
    const auto linear = parse_calibration(with_parameter({}), "lin.json", "");
    CHECK_FALSE(linear.parameters[0].log10_scale);
    CHECK(linear.parameters[0].start == 0.03);

    auto message = [&](const nlohmann::json& extra) {
        try {
            parse_calibration(with_parameter(extra), "log.json", "");
        } catch (const ConfigError& e) {
            return std::string(e.what());
        }
        return std::string("(no error)");
    };
    using Catch::Matchers::Contains;
    CHECK_THAT(message({{"scale", "log"}, {"min", 0}}), Contains("parameters[0].min") && Contains("positive"));
    CHECK_THAT(message({{"scale", "log"}, {"step", 1.0}}), Contains("parameters[0].step") && Contains("decades"));
    CHECK_THAT(message({{"scale", "logarithmic"}}), Contains("parameters[0].scale") && Contains("log"));
}

namespace {

// The calibration above against a table written as `text` (in its own directory).
std::string csv_refusal(const std::string& text,
                        const nlohmann::json& columns = {{"drum.omega_rpm", "rpm"}, {"value", "theta"}}) {
    const auto dir = std::filesystem::temp_directory_path() / "repose_test_calibration_csv";
    std::filesystem::create_directories(dir);
    std::ofstream(dir / "angles.csv", std::ios::binary | std::ios::trunc) << text;
    try {
        parse_calibration(calibration_with_columns(columns), "units.json", dir.string());
    } catch (const ConfigError& e) {
        return e.what();
    }
    return "";
}

}  // namespace

TEST_CASE("calibration CSVs: a byte-order mark and quoted headers are read as plain names", "[unit][calibration]") {
    CHECK(csv_refusal("\xEF\xBB\xBFrpm,theta\n10,31\n20,35\n") == "");
    CHECK(csv_refusal("\"rpm\", \"theta\"\n10,31\n\"20\",\"35\"\n") == "");
    // A quoted cell keeps its comma.
    CHECK(csv_refusal("rpm,note,theta\n10,\"dry, sieved\",31\n20,x,35\n") == "");
}

TEST_CASE("calibration CSVs: a repeated or unnamed column is refused, naming it", "[unit][calibration]") {
    using Catch::Matchers::Contains;
    CHECK_THAT(csv_refusal("rpm,theta,rpm\n10,31,12\n"),
               Contains("column \"rpm\" appears twice (columns 1 and 3)") && Contains("angles.csv line 1"));
    CHECK_THAT(csv_refusal("rpm,,theta\n10,1,31\n"), Contains("column 2 of the header has no name"));
}

TEST_CASE("calibration CSVs: too many targets are refused in calibration words, in linear time",
          "[unit][calibration]") {
    std::string big = "rpm,theta\n";
    for (int k = 0; k < 60000; ++k) big += std::to_string(1 + k * 1e-4) + ",30\n";
    const auto start = std::chrono::steady_clock::now();
    const std::string e = csv_refusal(big);
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    CHECK_THAT(e, Catch::Matchers::Contains("gives more than 1000 targets") &&
                      Catch::Matchers::Contains("choose rows with \"rows\" or \"range\""));
    CHECK_THAT(e, !Catch::Matchers::Contains("sweeps"));
    CHECK(seconds < 2.0);  // was 43 s for 60,000 rows (a quadratic grouping)
    std::string rows = "rpm,theta\n";
    for (int k = 0; k < 100001; ++k) rows += "#\n";
    CHECK_THAT(csv_refusal(rows + "10,31\n"), Catch::Matchers::Contains("more than 100000 lines"));
}

TEST_CASE("calibration file: a free parameter may not also be a target's condition", "[unit][calibration]") {
    using Catch::Matchers::Contains;
    nlohmann::json doc = calibration_with_columns({{"drum.omega_rpm", "rpm"}, {"value", "theta"}});
    doc["parameters"][0]["key"] = "drum.omega_rpm";
    doc["parameters"][0]["min"] = 1;
    doc["parameters"][0]["max"] = 40;
    doc["parameters"][0]["start"] = 20;
    const auto dir = std::filesystem::temp_directory_path() / "repose_test_calibration_csv";
    std::filesystem::create_directories(dir);
    std::ofstream(dir / "angles.csv", std::ios::trunc) << "rpm,theta\n10,31\n20,35\n";
    CHECK_THROWS_WITH(parse_calibration(doc, "units.json", dir.string()),
                      Contains("its condition drum.omega_rpm = 10.0 is also a free parameter (parameters[0])"));
    // Inline, on the friction it calibrates.
    nlohmann::json inline_doc = calibration_with_columns({{"value", "theta"}});
    inline_doc["targets"] = {
        {{"quantity", "theta_middle_deg"}, {"at", {{"contact.friction_pp", 0.2}}}, {"value", 35}, {"error", 0.5}}};
    CHECK_THROWS_WITH(parse_calibration(inline_doc, "units.json", dir.string()),
                      Contains("contact.friction_pp = 0.2 is also a free parameter"));
}
