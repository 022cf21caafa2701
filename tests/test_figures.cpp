// Figure sets without running anything: parsing and its errors, the plan (points, keys,
// shared beds), the figures' fits on synthetic results with known answers, the paper's
// built-in data, and the charts against committed baselines.
#include <catch2/catch.hpp>
#include <cmath>
#include <fstream>
#include <iterator>
#include <map>

#include "analysis/curve_fits.hpp"
#include "analysis/profile_fit.hpp"
#include "scene/json_reader.hpp"
#include "image_baseline.hpp"
#include "io/atomic_file.hpp"
#include "render/chart_file.hpp"
#include "render/offscreen_canvas.hpp"
#include "report/campaign_summary.hpp"
#include "figures/figure_data.hpp"
#include "report/figure_plot.hpp"
#include "render/math_text.hpp"
#include "figures/figure_set.hpp"
#include "report/measured_presets.hpp"
#include "figures/paper_data.hpp"
#include "study/point_plan.hpp"
#include "report/report_document.hpp"
#include "figures/repeat_scatter.hpp"
#include "report/report_writer.hpp"
#include "figures/shortcut_bias.hpp"
#include "figures/figure_plan.hpp"

using namespace repose;
using Catch::Matchers::Contains;

namespace {

// A small drum that plans in milliseconds.
nlohmann::json tiny_set(const nlohmann::json& sweeps, const nlohmann::json& figures) {
    return {{"name", "t"},
            {"scene",
             {{"drum", {{"radius_m", 0.012}, {"length_m", 0.016}, {"omega_rpm", 40}}},
              {"grains", {{"diameter_m", 0.002}}},
              {"contact", {{"stiffness_n_m", 1000}}},
              {"phases", {{"settle_max_s", 0.2}, {"transient_rev", 0.1}, {"measure_rev", 0.2}}}}},
            {"sweeps", sweeps},
            {"figures", figures}};
}

FigureSet parse(const nlohmann::json& doc) { return parse_figure_set(doc, "", ""); }

std::string error_of(const nlohmann::json& doc) {
    try {
        const FigureSet fs = parse(doc);
        const Plan plan = plan_points(fs, "test");
        check_figure_needs(fs, plan);
    } catch (const ConfigError& e) {
        return e.what();
    }
    return "";
}

// A result.json as the angle meter writes it, with chosen angles and zeta.
// Outcomes written as result.json documents (as a run writes them, and edited here key by
// key), handed to the figures typed: each document read once, as the plan reads a result.
struct JsonOutcome {
    bool ok = false, cached = false, pending = false, not_needed = false;
    std::string message;
    double wall_s = 0;
    nlohmann::json result;
    std::string dir;
    operator PointOutcome() const {
        return {ok, cached, pending, not_needed, message, wall_s, read_run_result(result), dir};
    }
};
struct Outcomes : std::vector<JsonOutcome> {
    using std::vector<JsonOutcome>::vector;
    operator std::vector<PointOutcome>() const {
        std::vector<PointOutcome> typed;
        for (const JsonOutcome& o : *this) typed.push_back(o);
        return typed;
    }
};

nlohmann::json result_with(double endcap, double middle, double err, double zeta_m = NAN, double zeta_err_m = NAN) {
    nlohmann::json fit = {{"ok", std::isfinite(zeta_m)}};
    if (std::isfinite(zeta_m))
        fit["zeta_m"] = zeta_m, fit["zeta_err_m"] = zeta_err_m;
    else
        fit["zeta_note"] = "flat profile";
    return {{"theta_endcap_deg", {{"value", endcap}, {"err", err}}},
            {"theta_middle_deg", {{"value", middle}, {"err", err}}},
            {"regime", "flat"},
            {"fit", fit}};
}

const nlohmann::json kFit = nlohmann::json::array({{{"kind", "theta_omega"}}});

// A tradeoff figure's table rows by their "point" label.
std::map<std::string, nlohmann::json> rows_by_point(const nlohmann::json& table) {
    std::map<std::string, nlohmann::json> rows;
    for (const auto& row : table) rows[row["point"].get<std::string>()] = row;
    return rows;
}

// Writes the report into the tests' output folder NAME and returns its report.md.
std::string report_md(const ReportInput& in, const std::string& name) {
    const auto dir = test::output_dir() / name;
    std::filesystem::create_directories(dir);
    write_report(in, dir.string());
    std::ifstream file(dir / "report.md");
    return std::string((std::istreambuf_iterator<char>(file)), std::istreambuf_iterator<char>());
}

}  // namespace

TEST_CASE("figure set: sweeps become points, product and zip", "[unit][figures]") {
    const FigureSet product = parse(tiny_set(
        {{{"name", "a"}, {"vary", {{"drum.omega_rpm", {20, 30}}, {"grains.diameter_m", {0.002, 0.0025, 0.003}}}}}},
        kFit));
    const Plan p = plan_points(product, "r");
    CHECK(p.points.size() == 6);
    const FigureSet zip =
        parse(tiny_set({{{"name", "a"},
                         {"combine", "zip"},
                         {"vary", {{"drum.omega_rpm", {20, 30, 40}}, {"grains.diameter_m", {0.002, 0.0025, 0.003}}}}}},
                       kFit));
    const Plan z = plan_points(zip, "r");
    REQUIRE(z.points.size() == 3);
    CHECK(z.points[2].scene.drum.omega_rpm == 40);
    CHECK(z.points[2].scene.grains.diameter_m == 0.003);
}

TEST_CASE("figure set: keys follow the physics and the code, not the names", "[unit][figures]") {
    auto plan_of = [](const nlohmann::json& omegas, const std::string& rev, const std::string& name = "a") {
        return plan_points(parse(tiny_set({{{"name", name}, {"vary", {{"drum.omega_rpm", omegas}}}}}, kFit)), rev);
    };
    const Plan a = plan_of({20, 30}, "r1");
    const Plan b = plan_of({20, 35}, "r1");
    const Plan renamed = plan_of({20, 30}, "r1", "b");
    const Plan rebuilt = plan_of({20, 30}, "r2");
    CHECK(a.points[0].key == b.points[0].key);  // the unchanged value keeps its key: its run is reused
    CHECK(a.points[1].key != b.points[1].key);
    CHECK(a.points[0].key == renamed.points[0].key);
    CHECK(a.points[0].key != rebuilt.points[0].key);
    CHECK(a.points[0].key != a.points[1].key);
    // Omega does not change the settled bed: one bed for the sweep.
    CHECK(a.beds.size() == 1);
    CHECK(a.points[0].bed == 0);
    CHECK(a.points[1].bed == 0);
    // The diameter does.
    const Plan d =
        plan_points(parse(tiny_set({{{"name", "d"}, {"vary", {{"grains.diameter_m", {0.002, 0.0025}}}}}}, kFit)), "r1");
    CHECK(d.beds.size() == 2);
}

TEST_CASE("figure set: the same scene asked by two sweeps runs once", "[unit][figures]") {
    const FigureSet fs = parse(tiny_set({{{"name", "a"}, {"vary", {{"drum.omega_rpm", {30, 40}}}}},
                                         {{"name", "b"}, {"vary", {{"grains.diameter_m", {0.002, 0.0025}}}}}},
                                        kFit));
    const Plan p = plan_points(fs, "r");
    CHECK(p.points.size() == 3);  // b at d = 2 mm is a at 40 rpm
    bool shared = false;
    for (const auto& pt : p.points) shared = shared || pt.sweeps.size() == 2;
    CHECK(shared);
}

TEST_CASE("figure set: bad sets are refused with the key, before any run", "[unit][figures]") {
    const nlohmann::json omega = {{{"name", "a"}, {"vary", {{"drum.omega_rpm", {30, 40}}}}}};
    CHECK_THAT(error_of(tiny_set({{{"name", "a"}, {"vary", {{"drum.omega_rmp", {30}}}}}}, kFit)),
               Contains("drum.omega_rmp: unknown key"));
    CHECK_THAT(error_of(tiny_set({{{"name", "a"}, {"vary", {{"drum.omega_rpm", nlohmann::json::array()}}}}}, kFit)),
               Contains("expected a non-empty list of values"));
    CHECK_THAT(error_of(tiny_set(nlohmann::json::array(), kFit)), Contains("sweeps"));
    CHECK_THAT(error_of(tiny_set(omega, {{{"kind", "theta_omegaa"}}})), Contains("figures[0].kind"));
    CHECK_THAT(error_of(tiny_set(omega, {{{"kind", "theta_omega"}, {"sweep", "b"}}})),
               Contains("figures[0].sweep = \"b\""));
    CHECK_THAT(error_of(tiny_set(omega, {{{"kind", "theta_omega"}, {"views", {"endcap"}}}})),
               Contains("only an \"images\" figure"));
    CHECK_THAT(error_of(tiny_set(omega, {{{"kind", "images"}, {"views", {"top"}}}})), Contains("views"));
    CHECK_THAT(error_of(tiny_set(omega, {{{"kind", "theta_omega"}, {"at", {{"drum.omega_rpm", 31}}}}})),
               Contains("no point matches"));
    nlohmann::json periodic = tiny_set(omega, {{{"kind", "zeta_r_vs_d_r"}}});
    periodic["scene"]["drum"]["axial_boundary"] = "periodic";
    CHECK_THAT(error_of(periodic), Contains("needs zeta from the end-cap profile"));
    nlohmann::json off = tiny_set(omega, kFit);
    off["scene"]["analysis"] = {{"enabled", false}};
    CHECK_THAT(error_of(off), Contains("needs the angle meter"));
    nlohmann::json both = tiny_set(omega, kFit);
    both["base_scene"] = "x.json";
    CHECK_THAT(error_of(both), Contains("exactly one of"));
    CHECK_THAT(error_of(tiny_set({{{"name", "a"},
                                   {"combine", "zip"},
                                   {"vary", {{"drum.omega_rpm", {30, 40}}, {"grains.diameter_m", {0.002}}}}}},
                                 kFit)),
               Contains("lists of equal length"));
    CHECK(error_of(tiny_set(omega, kFit)).empty());
}

TEST_CASE("figure data: the quadratic fit of Theta(Omega) recovers a known law", "[unit][figures]") {
    const FigureSet fs = parse(tiny_set({{{"name", "a"}, {"vary", {{"drum.omega_rpm", {10, 20, 30, 40, 50}}}}}}, kFit));
    const Plan plan = plan_points(fs, "r");
    Outcomes out(plan.points.size());
    for (std::size_t i = 0; i < out.size(); ++i) {
        const double w = plan.points[i].scene.drum.omega_rpm;
        out[i].ok = true;
        out[i].result = result_with(34 + 0.004 * w * w, 30 + 0.003 * w * w, 0.2);
    }
    const FigureData d = figure_data(fs.figures[0], plan, out);
    CHECK_FALSE(d.empty);
    // quadratic at the caps and in the middle, Rajchenbach at the caps (Theta_c fixed, then free)
    REQUIRE(d.fits.size() == 4);
    CHECK(d.fits[2]["name"] == "Rajchenbach, end caps");
    CHECK(d.fits[3]["name"] == "Rajchenbach, end caps, Theta_c free");
    const auto& middle = d.fits[1];
    CHECK_THAT(middle["name"].get<std::string>(), Contains("middle"));
    CHECK(middle["params"]["Theta_c_deg"]["value"].get<double>() == Approx(30).margin(1e-6));
    CHECK(middle["params"]["alpha_deg_per_rpm2"]["value"].get<double>() == Approx(0.003).margin(1e-9));
    bool paper = false, theory = false;
    for (const auto& s : d.series) {
        paper = paper || (s.role == "paper" && s.name.rfind("paper", 0) == 0);
        theory = theory || s.role == "theory";
    }
    CHECK(paper);
    CHECK(theory);
}

TEST_CASE("figure data: a point stands only for the angles its scene asks for", "[unit][figures]") {
    // The paper's sets: middle angles from periodic slabs, end caps from shortened half
    // drums, whose own middle slice (at the mirror) is no middle of the drum.
    const nlohmann::json sweeps = {
        {{"name", "middle"},
         {"vary", {{"drum.omega_rpm", {10, 20, 30}}}},
         {"set", {{"analysis.needs", {"theta_middle"}}}}},
        {{"name", "caps"},
         {"vary", {{"drum.omega_rpm", {10, 20, 30}}}},
         {"set", {{"drum.axial_boundary", "mirror"}, {"analysis.needs", {"theta_endcap", "profile"}}}}}};
    const FigureSet fs = parse(tiny_set(sweeps, {{{"kind", "theta_omega"}, {"sweep", {"middle", "caps"}}}}));
    const Plan plan = plan_points(fs, "r");
    REQUIRE(plan.points.size() == 6);
    Outcomes out(plan.points.size());
    for (std::size_t i = 0; i < out.size(); ++i) {
        out[i].ok = true;
        // Every point's result holds both angles; the slab's end cap and the half drum's
        // middle are values no figure may draw (99 deg, to be seen if drawn).
        const bool slab = plan.points[i].scene.drum.periodic_axis;
        out[i].result = result_with(slab ? 99 : 40, slab ? 35 : 99, 0.2);
    }
    const FigureData d = figure_data(fs.figures[0], plan, out);
    std::size_t endcap_points = 0, middle_points = 0;
    for (const auto& series : d.series) {
        if (series.role != "simulation") continue;
        for (double y : series.y) CHECK(y < 90);
        if (series.name.find("end caps") != std::string::npos) endcap_points += series.y.size();
        if (series.name.find("middle") != std::string::npos) middle_points += series.y.size();
    }
    CHECK(endcap_points == 3);
    CHECK(middle_points == 3);
}

TEST_CASE("figure data: arctan fit of Theta(d) and zeta/R per radius with the piecewise fit", "[unit][figures]") {
    nlohmann::json doc = tiny_set(
        {{{"name", "a"}, {"vary", {{"grains.diameter_m", {0.001, 0.0015, 0.002, 0.0025, 0.003}}}}},
         {{"name", "b"},
          {"vary", {{"drum.radius_m", {0.012, 0.016}}, {"grains.diameter_m", {0.001, 0.0015, 0.002, 0.0025}}}}}},
        {{{"kind", "theta_d"}, {"sweep", "a"}}, {{"kind", "zeta_r_vs_d_r"}, {"sweep", "b"}}});
    doc["set"] = {{"drum.length_m", 0.02}};
    const FigureSet fs = parse(doc);
    const Plan plan = plan_points(fs, "r");
    Outcomes out(plan.points.size());
    const std::vector<double> law = {0.25, 3.0, 0.12};  // zeta/R = 0.25 + 3 max(0, d/R - 0.12)
    for (std::size_t i = 0; i < out.size(); ++i) {
        const double dmm = 1000 * plan.points[i].scene.grains.diameter_m, r = plan.points[i].scene.drum.radius_m;
        const double theta = arctan_model(dmm, {20, 12, 1.5});
        const double zeta_over_r = zeta_piecewise_model(plan.points[i].scene.grains.diameter_m / r, law);
        out[i].ok = true;
        out[i].result = result_with(theta + 4, theta, 0.1, zeta_over_r * r, 0.01 * r);
    }
    const FigureData td = figure_data(fs.figures[0], plan, out);
    REQUIRE(td.fits.size() == 2);
    CHECK(td.fits[1]["params"]["a_deg"]["value"].get<double>() == Approx(20).margin(1e-4));
    CHECK(td.fits[1]["params"]["b_deg"]["value"].get<double>() == Approx(12).margin(1e-4));
    CHECK(td.fits[1]["params"]["d0_mm"]["value"].get<double>() == Approx(1.5).margin(1e-4));
    const FigureData zd = figure_data(fs.figures[1], plan, out);
    int per_radius = 0;
    for (const auto& s : zd.series) per_radius += s.role == "simulation";
    CHECK(per_radius == 2);
    REQUIRE(zd.fits.size() == 1);
    CHECK(zd.fits[0]["params"]["alpha"]["value"].get<double>() == Approx(0.25).margin(1e-4));
    CHECK(zd.fits[0]["params"]["beta"]["value"].get<double>() == Approx(3.0).margin(1e-3));
    CHECK(zd.fits[0]["params"]["dc_over_R"]["value"].get<double>() == Approx(0.12).margin(1e-4));
}

TEST_CASE("figure data: the paper's fits refitted on its own points, beside repose's, parameter by parameter",
          "[unit][figures]") {
    // zeta/R on the paper's own piecewise law (its text: alpha 0.28, beta 3.13, d_c 0.14 R):
    // repose's fit finds it, and the refit of the paper's digitized points finds about the same.
    nlohmann::json doc = tiny_set(
        {{{"name", "b"},
          {"vary", {{"drum.radius_m", {0.012, 0.016}}, {"grains.diameter_m", {0.001, 0.0015, 0.002, 0.0025, 0.003}}}}}},
        {{{"kind", "zeta_r_vs_d_r"}, {"sweep", "b"}}});
    doc["set"] = {{"drum.length_m", 0.02}};
    const FigureSet fs = parse(doc);
    const Plan plan = plan_points(fs, "r");
    Outcomes out(plan.points.size());
    for (std::size_t i = 0; i < out.size(); ++i) {
        const double r = plan.points[i].scene.drum.radius_m;
        const double zr = zeta_piecewise_model(plan.points[i].scene.grains.diameter_m / r, {0.28, 3.13, 0.14});
        out[i].ok = true;
        out[i].result = result_with(40, 36, 0.1, zr * r, 0.01 * r);
    }
    const FigureData zd = figure_data(fs.figures[0], plan, out);
    REQUIRE(zd.fit_comparisons.size() == 1);
    const auto& c = zd.fit_comparisons[0];
    CHECK(c["fit"] == "piecewise");
    REQUIRE(c["params"].size() == 3);
    std::map<std::string, nlohmann::json> by;
    for (const auto& p : c["params"]) by[p["name"].get<std::string>()] = p;
    CHECK(by["alpha"]["repose"].get<double>() == Approx(0.28).margin(1e-4));
    CHECK(by["alpha"]["paper_text"].get<double>() == 0.28);
    CHECK(by["beta"]["paper_text"].get<double>() == 3.13);
    INFO("paper refit: alpha " << by["alpha"]["paper"] << " +- " << by["alpha"]["paper_err"] << ", beta "
                               << by["beta"]["paper"] << " +- " << by["beta"]["paper_err"] << ", d_c/R "
                               << by["dc_over_R"]["paper"] << " +- " << by["dc_over_R"]["paper_err"]);
    // The refit is the paper's fit: within its errors of the printed values (alpha to 0.02).
    CHECK(by["alpha"]["paper"].get<double>() == Approx(0.28).margin(0.02));
    CHECK(std::abs(by["beta"]["paper"].get<double>() - 3.13) < 3 * by["beta"]["paper_err"].get<double>() + 0.3);
    CHECK(std::abs(by["dc_over_R"]["paper"].get<double>() - 0.14) <
          3 * by["dc_over_R"]["paper_err"].get<double>() + 0.02);
    // difference and sigma are repose - paper over both errors
    const double diff = by["alpha"]["repose"].get<double>() - by["alpha"]["paper"].get<double>();
    CHECK(by["alpha"]["difference"].get<double>() == Approx(diff));
}

TEST_CASE("figure data: Delta Theta as end cap minus middle, against the paper's, diameter by diameter",
          "[unit][figures]") {
    // The paper's fig. angle at 2 and 2.5 mm: end caps 38.600 and 39.611, middles 33.608 and
    // 35.004. repose's end caps 1 deg higher, middles the paper's: Delta Theta +1 at each d.
    const FigureSet fs = parse(tiny_set({{{"name", "a"}, {"vary", {{"grains.diameter_m", {0.002, 0.0025}}}}}},
                                        nlohmann::json::array({{{"kind", "theta_d"}, {"sweep", "a"}}})));
    const Plan plan = plan_points(fs, "r");
    Outcomes out(plan.points.size());
    for (std::size_t i = 0; i < out.size(); ++i) {
        const bool small = plan.points[i].scene.grains.diameter_m < 0.00225;
        out[i].ok = true;
        out[i].result = small ? result_with(39.600, 33.608, 0.3) : result_with(40.611, 35.004, 0.3);
    }
    const FigureData d = figure_data(fs.figures[0], plan, out);
    const nlohmann::json* delta = nullptr;
    for (const auto& c : d.comparisons)
        if (c["series"] == "simulation: end caps - middle") delta = &c;
    REQUIRE(delta != nullptr);
    REQUIRE((*delta)["rows"].size() == 2);
    for (const auto& row : (*delta)["rows"]) {
        CHECK(row["difference"].get<double>() == Approx(1.0).margin(1e-9));
        CHECK(row["repose_err"].get<double>() == Approx(0.3 * std::sqrt(2.0)));
        CHECK(row["paper_err"].get<double>() > 0);  // the paper's two bars in quadrature
    }
}

TEST_CASE("figure data: Rajchenbach's exponent on repose's end caps, the paper's way, against its 0.87",
          "[unit][figures]") {
    // End caps on Theta = 34.1 + a Omega^(1/m) with m = 0.87: the fit finds m, and the paper's
    // refitted end caps (fig. mustard) give its printed 0.87 back.
    const FigureSet fs = parse(tiny_set({{{"name", "a"}, {"vary", {{"drum.omega_rpm", {5, 10, 15, 20, 25, 30}}}}}},
                                        nlohmann::json::array({{{"kind", "theta_omega"}, {"sweep", "a"}}})));
    const Plan plan = plan_points(fs, "r");
    Outcomes out(plan.points.size());
    for (std::size_t i = 0; i < out.size(); ++i) {
        const double w = plan.points[i].scene.drum.omega_rpm;
        out[i].ok = true;
        out[i].result = result_with(34.1 + 0.2 * std::pow(w, 1 / 0.87), 33 + 0.003 * w * w, 0.1);
    }
    const FigureData d = figure_data(fs.figures[0], plan, out);
    const nlohmann::json* raj = nullptr;
    for (const auto& c : d.fit_comparisons)
        if (c["fit"] == "Rajchenbach, end caps") raj = &c;
    REQUIRE(raj != nullptr);
    const auto& m = (*raj)["params"][1];
    CHECK(m["name"] == "m");
    CHECK(m["repose"].get<double>() == Approx(0.87).margin(1e-3));
    CHECK(m["paper_text"].get<double>() == 0.87);
    CHECK(m["paper"].get<double>() == Approx(0.87).margin(0.05));
    // Seeds at one speed hold a level, not a quadratic nor Rajchenbach's law: no fit, and the
    // note says why (a fit of repeats at one x once reported Theta_c = 8214 +- 0.0000006 deg).
    {
        const FigureSet seeds = parse(tiny_set({{{"name", "a"}, {"vary", {{"seed", {1, 2, 3, 4, 5}}}}}},
                                               nlohmann::json::array({{{"kind", "theta_omega"}, {"sweep", "a"}}})));
        const Plan sp = plan_points(seeds, "r");
        Outcomes so(sp.points.size());
        for (std::size_t i = 0; i < so.size(); ++i)
            so[i].ok = true, so[i].result = result_with(40 + 0.1 * double(i), 34 + 0.1 * double(i), 0.2);
        const FigureData sd = figure_data(seeds.figures[0], sp, so);
        CHECK(sd.fits.empty());
        bool said = false;
        for (const auto& n : sd.notes)
            said = said || n.find("needs 3 speeds, has 1 speed (5 points)") != std::string::npos;
        CHECK(said);
    }
    // Unweighted on both sides (errors from the scatter already): no scaled sigma.
    CHECK_FALSE(raj->contains("scaled"));
    CHECK_FALSE(m.contains("sigma_scaled"));

    // The middle's quadratic: repose's points lie on it (reduced chi^2 far below 1, S = 1);
    // the paper's simulated points scatter about it far beyond their error bars, so its
    // refit's errors are scaled by S = sqrt(chi^2/dof) in the scaled sigma, and only there.
    const nlohmann::json* quad = nullptr;
    for (const auto& c : d.fit_comparisons)
        if (c["fit"] == "quadratic, middle") quad = &c;
    REQUIRE(quad != nullptr);
    REQUIRE(quad->contains("scaled"));
    CHECK((*quad)["scale_repose"].get<double>() == 1.0);
    const double s_paper = (*quad)["scale_paper"].get<double>();
    CHECK(s_paper > 3);
    for (const auto& p : (*quad)["params"]) {
        const double diff = p["difference"].get<double>(), e = p["repose_err"].get<double>(),
                     pe = p["paper_err"].get<double>();
        CHECK(p["sigma"].get<double>() == Approx(diff / std::hypot(e, pe)));
        CHECK(p["sigma_scaled"].get<double>() == Approx(diff / std::hypot(e, s_paper * pe)));
    }

    // With Theta_c free the six speeds give the threshold and the exponent back.
    const nlohmann::json* free_fit = nullptr;
    for (const auto& f : d.fits)
        if (f["name"] == "Rajchenbach, end caps, Theta_c free") free_fit = &f;
    REQUIRE(free_fit != nullptr);
    CHECK_FALSE(free_fit->value("degenerate", false));
    CHECK((*free_fit)["params"]["Theta_c_deg"]["value"].get<double>() == Approx(34.1).margin(1e-3));
    CHECK((*free_fit)["params"]["m"]["value"].get<double>() == Approx(0.87).margin(1e-4));
    const nlohmann::json* free_cmp = nullptr;
    for (const auto& c : d.fit_comparisons)
        if (c["fit"] == "Rajchenbach, end caps, Theta_c free") free_cmp = &c;
    REQUIRE(free_cmp != nullptr);
    CHECK((*free_cmp)["params"][0]["paper_text"].get<double>() == 34.1);
    // The paper's own end caps, refitted so: a threshold and an exponent each known (not degenerate).
    CHECK_FALSE(free_cmp->contains("note"));
    CHECK((*free_cmp)["params"][2]["paper_err"].get<double>() < (*free_cmp)["params"][2]["paper"].get<double>());

    // Angles that scatter about one level within their errors hold no threshold and no exponent:
    // the free fit is called degenerate and the report shows no values.
    Outcomes flat = out;
    for (std::size_t i = 0; i < flat.size(); ++i) flat[i].result = result_with(i % 2 ? 35.05 : 34.95, 33, 0.3);
    const FigureData fd = figure_data(fs.figures[0], plan, flat);
    bool degenerate = false;
    for (const auto& f : fd.fits)
        if (f["name"] == "Rajchenbach, end caps, Theta_c free") degenerate = f.value("degenerate", false);
    CHECK(degenerate);
}

TEST_CASE("figure data: a figure whose points all failed says so", "[unit][figures]") {
    const FigureSet fs = parse(tiny_set({{{"name", "a"}, {"vary", {{"drum.omega_rpm", {30, 40}}}}}}, kFit));
    const Plan plan = plan_points(fs, "r");
    Outcomes out(plan.points.size());
    for (auto& o : out) o.message = "simulation stopped: grain 3 left the drum";
    const FigureData d = figure_data(fs.figures[0], plan, out);
    CHECK(d.empty);
    CHECK(d.points_failed == 2);
    REQUIRE_FALSE(d.notes.empty());
    CHECK_THAT(d.notes[0], Contains("every point of this figure failed"));
    CHECK_THAT(figure_chart(d).title, Contains("NO SIMULATED DATA"));
    // One good point: drawn, the failure noted.
    out[1].ok = true;
    out[1].result = result_with(40, 36, 0.5);
    const FigureData half = figure_data(fs.figures[0], plan, out);
    CHECK_FALSE(half.empty);
    CHECK(half.points_failed == 1);
}

TEST_CASE("figure data: points not finished yet are left out, counted apart from failures", "[unit][figures]") {
    const FigureSet fs = parse(tiny_set({{{"name", "a"}, {"vary", {{"drum.omega_rpm", {30, 40, 50}}}}}}, kFit));
    const Plan plan = plan_points(fs, "r");
    Outcomes out(plan.points.size());
    for (auto& o : out) o.pending = true, o.message = "not run yet";
    out[1].message = "checkpoint: measure 40 % (1.2 of 3 s)";
    const FigureData none = figure_data(fs.figures[0], plan, out);
    CHECK(none.empty);
    CHECK(none.points_pending == 3);
    CHECK(none.points_failed == 0);
    REQUIRE_FALSE(none.notes.empty());
    CHECK_THAT(none.notes[0], Contains("no point of this figure has finished yet"));
    // One finished, one failed, one pending: the finished point alone is drawn, the pending
    // one named with how far it is.
    out[0] = JsonOutcome{};
    out[0].ok = true;
    out[0].result = result_with(40, 36, 0.5);
    out[2] = JsonOutcome{};
    out[2].message = "simulation stopped";
    const FigureData some = figure_data(fs.figures[0], plan, out);
    CHECK_FALSE(some.empty);
    CHECK(some.points_pending == 1);
    CHECK(some.points_failed == 1);
    bool named = false;
    for (const auto& n : some.notes)
        named |=
            n.find("not finished yet, not drawn") != std::string::npos && n.find("measure 40 %") != std::string::npos;
    CHECK(named);
    const nlohmann::json v = point_values(plan.points[1], out[1]);
    CHECK(v["pending"] == "checkpoint: measure 40 % (1.2 of 3 s)");
    CHECK_FALSE(v.contains("error"));
}

namespace {

// Three sweeps: the full model at two speeds, the shortcut (softer contacts) at one, and the
// points that take it.
nlohmann::json shortcut_set(const nlohmann::json& shortcut) {
    nlohmann::json doc =
        tiny_set({{{"name", "full"}, {"vary", {{"drum.omega_rpm", {30, 40}}}}},
                  {{"name", "soft"}, {"vary", {{"drum.omega_rpm", {40}}}}, {"set", {{"contact.stiffness_n_m", 500}}}},
                  {{"name", "soft_small"},
                   {"vary", {{"grains.diameter_m", {0.0015}}}},
                   {"set", {{"contact.stiffness_n_m", 300}}}}},
                 {{{"kind", "theta_omega"}, {"sweep", "full"}, {"id", "plain"}},
                  {{"kind", "theta_d"}, {"sweep", {"full", "soft_small"}}, {"id", "with_soft"}}});
    doc["shortcuts"] = nlohmann::json::array({shortcut});
    return doc;
}

const nlohmann::json kSoftShortcut = {{"name", "softened contacts"},
                                      {"quantity", "theta_endcap"},
                                      {"shortcut", {{"sweep", "soft"}}},
                                      {"reference", {{"sweep", "full"}, {"at", {{"drum.omega_rpm", 40}}}}},
                                      {"affects", "soft_small"}};

std::size_t point_of(const Plan& plan, const std::string& sweep, double omega) {
    for (std::size_t i = 0; i < plan.points.size(); ++i)
        if (plan.points[i].sweeps[0] == sweep && plan.points[i].scene.drum.omega_rpm == omega) return i;
    FAIL("no point of " << sweep << " at " << omega);
    return 0;
}

}  // namespace

TEST_CASE("shortcuts: the bias of a shortcut is measured from its two points and noted beside its takers",
          "[unit][figures]") {
    const FigureSet fs = parse(shortcut_set(kSoftShortcut));
    const Plan plan = plan_points(fs, "r");
    CHECK(check_figure_needs(fs, plan).empty());
    Outcomes out(plan.points.size());
    for (auto& o : out) o.ok = true, o.result = result_with(30, 28, 0.2);
    out[point_of(plan, "soft", 40)].result = result_with(41.0, 30, 0.3);
    out[point_of(plan, "full", 40)].result = result_with(40.0, 30, 0.4);
    const auto biases = shortcut_biases(fs, plan, out);
    REQUIRE(biases.size() == 1);
    CHECK(biases[0].state == "measured");
    CHECK(biases[0].bias == Approx(1.0));
    CHECK(biases[0].bias_err == Approx(0.5));  // sqrt(0.3^2 + 0.4^2)
    CHECK(biases[0].sigma == Approx(2.0));
    CHECK(biases[0].unit == "deg");
    // The figure that draws soft_small's point says so; the one that does not, says nothing.
    CHECK(shortcut_notes(fs.figures[0], plan, biases).empty());
    const auto notes = shortcut_notes(fs.figures[1], plan, biases);
    REQUIRE(notes.size() == 1);
    CHECK_THAT(notes[0], Contains("softened contacts") && Contains("+1 +- 0.5 deg") && Contains("+2.0 sigma"));
    const nlohmann::json j = shortcut_json(biases[0]);
    CHECK(j["bias"].get<double>() == Approx(1.0));
    CHECK(j["reference"]["value"].get<double>() == Approx(40.0));

    // A reference not finished yet: no number, and the note says why.
    out[point_of(plan, "full", 40)] = JsonOutcome{};
    out[point_of(plan, "full", 40)].pending = true;
    out[point_of(plan, "full", 40)].message = "not run yet";
    const auto pending = shortcut_biases(fs, plan, out);
    CHECK_FALSE(std::isfinite(pending[0].bias));
    CHECK_THAT(pending[0].state, Contains("not finished yet"));
    CHECK_THAT(shortcut_notes(fs.figures[1], plan, pending)[0], Contains("not measured yet"));

    // One shortcut whose reference is ill-defined: the number stands, with the caution beside it.
    out[point_of(plan, "full", 40)] = JsonOutcome{};
    out[point_of(plan, "full", 40)].ok = true;
    out[point_of(plan, "full", 40)].result = result_with(40.0, 30, 0.4);
    out[point_of(plan, "full", 40)].result["regime"] = "ill-defined";
    const auto cautious = shortcut_biases(fs, plan, out);
    CHECK(cautious[0].bias == Approx(1.0));
    CHECK_THAT(cautious[0].caution, Contains("its reference is ill-defined"));
    CHECK_THAT(shortcut_notes(fs.figures[1], plan, cautious)[0], Contains("not a dynamic angle of repose"));
    CHECK(shortcut_json(cautious[0])["caution"].is_string());

    // zeta in cm: 1.0 against 1.2 cm.
    nlohmann::json zeta = kSoftShortcut;
    zeta["quantity"] = "zeta";
    const FigureSet fz = parse(shortcut_set(zeta));
    Outcomes oz(plan.points.size());
    for (auto& o : oz) o.ok = true, o.result = result_with(30, 28, 0.2, 0.011, 0.001);
    oz[point_of(plan, "soft", 40)].result = result_with(30, 28, 0.2, 0.010, 0.0003);
    oz[point_of(plan, "full", 40)].result = result_with(30, 28, 0.2, 0.012, 0.0004);
    const auto bz = shortcut_biases(fz, plan, oz);
    CHECK(bz[0].unit == "cm");
    CHECK(bz[0].bias == Approx(-0.2));
    CHECK(bz[0].bias_err == Approx(0.05));

    // A middle angle against the full model's fitted plateau: 33.8 +- 0.15 against Theta_inf
    // 34.1 +- 0.2 (its middle slice, 34.6, is not what is compared).
    nlohmann::json plateau = kSoftShortcut;
    plateau["quantity"] = "theta_middle";
    plateau["reference_quantity"] = "theta_inf";
    const FigureSet fp = parse(shortcut_set(plateau));
    Outcomes op(plan.points.size());
    for (auto& o : op) o.ok = true, o.result = result_with(40, 34.6, 0.3, 0.01, 0.001);
    op[point_of(plan, "soft", 40)].result = result_with(40, 33.8, 0.15);
    op[point_of(plan, "full", 40)].result["fit"]["theta_inf_deg"] = 34.1;
    op[point_of(plan, "full", 40)].result["fit"]["theta_inf_err_deg"] = 0.2;
    const auto bp = shortcut_biases(fp, plan, op);
    CHECK(bp[0].quantity == "theta_middle against theta_inf");
    CHECK(bp[0].bias == Approx(-0.3));
    CHECK(bp[0].bias_err == Approx(0.25));
    // Without a fitted plateau the reference gives no number, and says so.
    op[point_of(plan, "full", 40)].result["fit"].erase("theta_inf_deg");
    CHECK_THAT(shortcut_biases(fp, plan, op)[0].state, Contains("the reference") && Contains("theta_inf"));
}

TEST_CASE("repeats: the seeds' scatter about their weighted mean tests the runs' error bars", "[unit][figures]") {
    // Three seeds at 30.0, 30.4 and 29.6 +- 0.2: weighted mean 30.0 +- 0.2 / sqrt(3), chi^2 =
    // (0 + 4 + 4) / 2 = 4, sample sd 0.4 against the rms bar 0.2: the bars are half the scatter.
    nlohmann::json doc = tiny_set({{{"name", "seeds"}, {"vary", {{"seed", {1, 2, 3}}}}},
                                   {{"name", "other"}, {"vary", {{"drum.omega_rpm", {30, 50}}}}}},
                                  {{{"kind", "theta_omega"}, {"sweep", "other"}}});
    doc["repeats"] =
        nlohmann::json::array({{{"name", "three seeds"}, {"quantity", "theta_middle"}, {"sweep", "seeds"}}});
    const FigureSet fs = parse(doc);
    const Plan plan = plan_points(fs, "r");
    CHECK_NOTHROW(check_figure_needs(fs, plan));
    Outcomes out(plan.points.size());
    const double values[] = {30.0, 30.4, 29.6};
    for (std::size_t i = 0, k = 0; i < plan.points.size(); ++i) {
        out[i].ok = true;
        out[i].result = result_with(40, plan.points[i].sweeps[0] == "seeds" ? values[k++] : 99, 0.2);
    }
    auto r = repeat_scatters(fs, plan, out);
    REQUIRE(r.size() == 1);
    CHECK(r[0].state == "measured");
    CHECK(r[0].measured == 3);
    CHECK(r[0].weighted_mean == Approx(30.0));
    CHECK(r[0].weighted_err == Approx(0.2 / std::sqrt(3.0)));
    CHECK(r[0].chi2_per_dof == Approx(4.0));
    CHECK(r[0].sample_sd == Approx(0.4));
    CHECK(r[0].rms_err == Approx(0.2));
    CHECK(repeat_json(r[0])["runs"].size() == 3);
    // A seed whose angle is not a dynamic angle of repose is left out, and one left is too few.
    for (std::size_t i = 0, k = 0; i < plan.points.size(); ++i)
        if (plan.points[i].sweeps[0] == "seeds" && k++ < 2) out[i].result["regime"] = "ill-defined";
    r = repeat_scatters(fs, plan, out);
    CHECK(r[0].measured == 1);
    CHECK_THAT(r[0].state, Contains("2 needed"));
    CHECK_THAT(r[0].runs[0].state, Contains("ill-defined"));

    // Points that differ in more than their seed are not repeats; one point is not either.
    nlohmann::json mixed = doc;
    mixed["repeats"][0]["sweep"] = "other";
    CHECK_THAT(error_of(mixed), Contains("repeats[0]") && Contains("in more than its seed"));
    nlohmann::json lonely = doc;
    lonely["sweeps"][0]["vary"]["seed"] = {1};
    CHECK_THAT(error_of(lonely), Contains("repeats[0]") && Contains("expected 2 or more seeds"));
    nlohmann::json unknown = doc;
    unknown["repeats"][0]["sweep"] = "nope";
    CHECK_THAT(error_of(unknown), Contains("repeats[0].sweep") && Contains("nope"));
    nlohmann::json slab_cap = doc;
    slab_cap["repeats"][0]["quantity"] = "zeta";
    slab_cap["sweeps"][0]["set"] = {{"drum.axial_boundary", "periodic"}};
    CHECK_THAT(error_of(slab_cap), Contains("periodic slab"));
}

TEST_CASE("report cells quote a measurement to the error's two significant digits", "[unit][figures]") {
    CHECK(measured_text(-0.3582, 0.4331) == "-0.36 ± 0.43");
    CHECK(measured_text(33.78, 3.621) == "33.8 ± 3.6");
    CHECK(measured_text(30.76, 0.7176) == "30.76 ± 0.72");
    CHECK(measured_text(0.1234, 0.2649, true) == "+0.12 ± 0.26");
    CHECK(measured_text(-0.001, 0.16, true) == "0.00 ± 0.16");  // no sign on a value that rounds to zero
    CHECK(measured_text(1234.0, 150.0) == "1234 ± 150");
    CHECK(measured_text(31.26, 0.06185) == "31.260 ± 0.062");
    CHECK(measured_text(2.5, NAN) == "2.5");
    CHECK(measured_text(NAN, 0.1) == "-");
}

TEST_CASE("shortcuts: matched pairs give each pair's bias and their inverse-variance mean", "[unit][figures]") {
    // The shortcut at 30 and 40 rpm against the full model at the same speeds: biases +1 +- 0.5
    // and +2 +- 0.5 average to +1.5 +- 0.354, chi^2 / (n - 1) = 2.
    nlohmann::json doc = tiny_set(
        {{{"name", "full"}, {"vary", {{"drum.omega_rpm", {30, 40}}}}},
         {{"name", "soft"}, {"vary", {{"drum.omega_rpm", {30, 40}}}}, {"set", {{"contact.stiffness_n_m", 500}}}}},
        {{{"kind", "theta_omega"}, {"sweep", "full"}, {"id", "plain"}}});
    doc["shortcuts"] = nlohmann::json::array({{{"name", "softened contacts"},
                                               {"quantity", "theta_middle"},
                                               {"shortcut", {{"sweep", "soft"}}},
                                               {"reference", {{"sweep", "full"}}},
                                               {"match", {"drum.omega_rpm"}},
                                               {"affects", "soft"}}});
    const FigureSet fs = parse(doc);
    const Plan plan = plan_points(fs, "r");
    CHECK(check_figure_needs(fs, plan).empty());
    Outcomes out(plan.points.size());
    for (auto& o : out) o.ok = true;
    out[point_of(plan, "full", 30)].result = result_with(40, 30.0, 0.3);
    out[point_of(plan, "soft", 30)].result = result_with(40, 31.0, 0.4);
    out[point_of(plan, "full", 40)].result = result_with(40, 32.0, 0.4);
    out[point_of(plan, "soft", 40)].result = result_with(40, 34.0, 0.3);
    const auto b = shortcut_biases(fs, plan, out);
    REQUIRE(b.size() == 1);
    REQUIRE(b[0].pairs.size() == 2);
    CHECK(b[0].state == "measured");
    CHECK(b[0].pairs_measured == 2);
    CHECK(b[0].bias == Approx(1.5));
    CHECK(b[0].bias_err == Approx(0.5 / std::sqrt(2.0)));
    CHECK(b[0].chi2_per_pair == Approx(2.0));
    const nlohmann::json j = shortcut_json(b[0]);
    CHECK(j["pairs"].size() == 2);
    CHECK(j["pairs_measured"] == 2);
    // One pair not finished: the mean is the other's, and the label says so.
    out[point_of(plan, "soft", 40)] = JsonOutcome{};
    out[point_of(plan, "soft", 40)].pending = true;
    out[point_of(plan, "soft", 40)].message = "not run yet";
    const auto partial = shortcut_biases(fs, plan, out);
    CHECK(partial[0].bias == Approx(1.0));
    CHECK_THAT(partial[0].shortcut_label, Contains("1 measured so far"));
    CHECK_THAT(partial[0].pairs[1].state, Contains("not finished yet"));

    // A pair whose angle is not a dynamic angle of repose (regime "ill-defined", as at R/d = 5)
    // keeps its number and a caution, and stays out of the mean, as such points stay out of fits.
    out[point_of(plan, "soft", 40)] = JsonOutcome{};
    out[point_of(plan, "soft", 40)].ok = true;
    out[point_of(plan, "soft", 40)].result = result_with(40, 34.0, 0.3);
    out[point_of(plan, "soft", 40)].result["regime"] = "ill-defined";
    const auto cautious = shortcut_biases(fs, plan, out);
    CHECK(cautious[0].state == "measured");
    CHECK(cautious[0].bias == Approx(1.0));
    CHECK(cautious[0].pairs_measured == 1);
    CHECK(cautious[0].pairs_left_out == 1);
    CHECK(cautious[0].pairs[1].bias == Approx(2.0));
    CHECK_THAT(cautious[0].pairs[1].caution, Contains("shortcut's point is ill-defined"));
    CHECK_THAT(cautious[0].caution, Contains("1 measured pair left out"));
    CHECK(shortcut_json(cautious[0])["pairs"][1]["caution"].is_string());
    // A slipping bed (the wall does not carry it) is left out in the same way.
    out[point_of(plan, "soft", 40)].result["regime"] = "slipping";
    const auto slipping = shortcut_biases(fs, plan, out);
    CHECK(slipping[0].pairs_left_out == 1);
    CHECK_THAT(slipping[0].pairs[1].caution, Contains("shortcut's point is slipping"));
    // Both pairs so: no mean, and the state says why.
    out[point_of(plan, "full", 30)].result["regime"] = "centrifugal";
    const auto none = shortcut_biases(fs, plan, out);
    CHECK_FALSE(std::isfinite(none[0].bias));
    CHECK_THAT(none[0].state, Contains("every finished pair is left out"));

    // A point without its partner, or a key the scene lacks, is refused before anything runs.
    nlohmann::json lonely = doc;
    lonely["sweeps"][1]["vary"]["drum.omega_rpm"] = {30, 50};
    CHECK_THAT(error_of(lonely), Contains("shortcuts[0]") && Contains("0 points with the drum.omega_rpm") &&
                                     Contains("expected exactly one"));
    nlohmann::json unknown_key = doc;
    unknown_key["shortcuts"][0]["match"] = {"drum.spin"};
    CHECK_THAT(error_of(unknown_key), Contains("match") && Contains("drum.spin"));
    nlohmann::json anchored = doc;
    anchored["shortcuts"][0]["quantity"] = "zeta_anchored";
    CHECK_THAT(error_of(anchored), Contains("match") && Contains("zeta_anchored"));
}

TEST_CASE("campaign summary: a shortcut measured pair by pair shows its mean and how many pairs, a repeat its scatter",
          "[unit][figures]") {
    ShortcutBias b;
    b.name = "preset fast", b.quantity = "theta_middle", b.unit = "deg", b.state = "measured";
    b.bias = -0.25, b.bias_err = 0.125, b.sigma = -2, b.match = {"grains.diameter_m"};
    b.pairs.resize(3);
    b.pairs_measured = 2, b.chi2_per_pair = 0.5;
    RepeatScatter r;
    r.name = "three seeds", r.quantity = "theta_middle", r.unit = "deg", r.state = "measured";
    r.runs.resize(4);
    r.measured = 3, r.weighted_mean = 30.0, r.weighted_err = 0.1155, r.sample_sd = 0.4, r.rms_err = 0.2;
    r.chi2_per_dof = 4;
    const auto dir = test::output_dir() / "campaign_pairs";
    std::filesystem::create_directories(dir / "set");
    write_file_atomic((dir / "set" / "values.json").string(),
                      nlohmann::json({{"points", nlohmann::json::array()},
                                      {"cost", {{"points", nlohmann::json::array()}}},
                                      {"shortcuts", nlohmann::json::array({shortcut_json(b)})},
                                      {"repeats", nlohmann::json::array({repeat_json(r)})}})
                          .dump());
    write_file_atomic((dir / "set" / "report.html").string(), "<html></html>\n");
    write_campaign_summary({{"set", (dir / "set").string()}}, dir.string());
    std::ifstream file(dir / "campaign.md");
    const std::string md((std::istreambuf_iterator<char>(file)), std::istreambuf_iterator<char>());
    CHECK_THAT(md, Contains("preset fast") && Contains("mean of 2 of 3 pairs") && Contains("chi^2 / (n - 1) 0.5") &&
                       Contains("-0.25"));
    // The repeat's row: 3 of 4 runs, its weighted mean, sd / bar 2, chi^2 / (n - 1) 4.
    CHECK_THAT(md, Contains("| three seeds | theta_middle | 3 of 4 | 30.00 ± 0.12 deg | 2 | 4 |"));

    // A second call on the same OUT with another set (a side process) still sums up both.
    std::filesystem::create_directories(dir / "side" / "so_far");
    write_file_atomic(
        (dir / "side" / "so_far" / "values.json").string(),
        nlohmann::json({{"points", nlohmann::json::array()}, {"cost", {{"points", nlohmann::json::array()}}}}).dump());
    write_file_atomic((dir / "side" / "so_far" / "report.html").string(), "<html></html>\n");
    const CampaignCounts counts = write_campaign_summary({{"side", (dir / "side").string()}}, dir.string());
    CHECK(counts.sets == 2);
    CHECK(counts.complete == 1);
    std::ifstream again(dir / "campaign.md");
    const std::string both((std::istreambuf_iterator<char>(again)), std::istreambuf_iterator<char>());
    CHECK_THAT(both, Contains("| side | so far") && Contains("| set | complete") && Contains("three seeds"));
}

TEST_CASE("shortcuts: a selection of more or less than one point, or a slab for an end-cap bias, is refused",
          "[unit][figures]") {
    nlohmann::json two = kSoftShortcut;
    two["reference"] = {{"sweep", "full"}};
    CHECK_THAT(error_of(shortcut_set(two)), Contains("shortcuts[0]") && Contains(".reference") &&
                                                Contains("selects 2 points") && Contains("expected exactly one"));
    nlohmann::json none = kSoftShortcut;
    none["shortcut"] = {{"sweep", "soft"}, {"at", {{"drum.omega_rpm", 99}}}};
    CHECK_THAT(error_of(shortcut_set(none)), Contains("shortcuts[0]") && Contains("selects 0 points"));
    nlohmann::json unknown = kSoftShortcut;
    unknown["affects"] = "nope";
    CHECK_THAT(error_of(shortcut_set(unknown)), Contains("shortcuts[0].affects = \"nope\""));
    nlohmann::json self = kSoftShortcut;
    self["reference"] = {{"sweep", "soft"}};
    CHECK_THAT(error_of(shortcut_set(self)), Contains("the shortcut's own point"));
    nlohmann::json slab = shortcut_set(kSoftShortcut);
    slab["sweeps"][1]["set"]["drum.axial_boundary"] = "periodic";
    CHECK_THAT(error_of(slab), Contains("periodic slab") && Contains("theta_endcap"));
    nlohmann::json anchorless = kSoftShortcut;
    anchorless["quantity"] = "zeta_anchored";
    CHECK_THAT(error_of(shortcut_set(anchorless)), Contains("anchor"));
    nlohmann::json free_fit = kSoftShortcut;
    free_fit["reference_quantity"] = "zeta";
    CHECK_THAT(error_of(shortcut_set(free_fit)), Contains("reference_quantity") && Contains("zeta_anchored"));
    nlohmann::json slab_plateau = kSoftShortcut;
    slab_plateau["quantity"] = "theta_middle";
    slab_plateau["reference_quantity"] = "theta_inf";
    nlohmann::json slab_reference = shortcut_set(slab_plateau);
    slab_reference["sweeps"][0]["set"]["drum.axial_boundary"] = "periodic";
    CHECK_THAT(error_of(slab_reference), Contains(".reference") && Contains("periodic slab") && Contains("theta_inf"));
}

TEST_CASE("paper data: the built-in CSVs hold the paper's series", "[unit][figures]") {
    const auto fit = paper_series("fig_fit");
    std::size_t sim = 0;
    for (const auto& s : fit)
        if (s.name == "simulation") sim = s.x.size();
    CHECK(sim == 7);
    const auto g = paper_gravity_table();
    REQUIRE(g.size() == 6);
    CHECK(g[2].g_m_s2 == 9.81);
    CHECK(g[2].theta_deg == 35.0);
    CHECK_THAT(paper_provenance("fig_range"), Contains("zeta/R"));
    CHECK_THROWS(paper_series("fig_nothing"));
}

TEST_CASE("figure charts match their baselines", "[render][figures]") {
    // Fixed numbers (no runs, no fits): a Theta(Omega) figure with error bars, a fit curve and
    // the paper's points, and a zeta/R figure with two radii.
    FigureData t;
    t.id = "figure_theta_omega";
    t.title = "Dynamic angle of repose against rotation speed";
    t.x_title = "Omega (rpm)";
    t.y_title = "Theta (deg)";
    t.empty = false;
    t.series.push_back({"simulation: end caps",
                        "simulation",
                        {10, 20, 30, 40},
                        {36.5, 38.2, 40.9, 44.0},
                        {0.4, 0.5, 0.6, 0.9},
                        false,
                        {0.8, 0.2, 0.12}});
    t.series.push_back({"simulation: middle",
                        "simulation",
                        {10, 20, 30, 40},
                        {32.1, 34.0, 36.8, 40.2},
                        {0.3, 0.3, 0.4, 0.5},
                        false,
                        {0.12, 0.35, 0.75}});
    FigureSeries fit{"fit: Theta_c + alpha Omega^2, middle", "fit", {}, {}, {}, true, {0.56, 0.67, 0.87}};
    for (int k = 0; k <= 40; ++k)
        fit.x.push_back(10 + 0.75 * k), fit.y.push_back(31.5 + 0.0053 * std::pow(10 + 0.75 * k, 2));
    t.series.push_back(fit);
    for (const auto& ps : paper_series("fig_fit"))
        if (ps.name == "simulation")
            t.series.push_back(
                {"paper: simulation (fig. fit)", "paper", ps.x, ps.y, ps.err, false, {0.45, 0.45, 0.45}});
    FigureData z;
    z.id = "figure_zeta";
    z.title = "Boundary range zeta / R against d / R";
    z.x_title = "d / R";
    z.y_title = "zeta / R";
    z.empty = false;
    z.series.push_back({"simulation: R = 1.5 cm",
                        "simulation",
                        {0.1, 0.133, 0.167, 0.2},
                        {0.27, 0.3, 0.36, 0.45},
                        {0.03, 0.04, 0.05, 0.07},
                        false,
                        {0.12, 0.35, 0.75}});
    z.series.push_back({"simulation: R = 2 cm",
                        "simulation",
                        {0.1, 0.125, 0.15},
                        {0.26, 0.29, 0.33},
                        {0.02, 0.03, 0.04},
                        false,
                        {0.8, 0.2, 0.12}});
    for (const auto& ps : paper_series("fig_range"))
        if (ps.name == "R_3.5cm")
            z.series.push_back({"paper: R = 3.5 cm", "paper", ps.x, ps.y, ps.err, false, {0.45, 0.45, 0.45}});
    // A logarithmic x axis (g over two decades), with the paper's gravity table.
    FigureData g;
    g.id = "figure_gravity_log";
    g.title = "Boundary range zeta / R against gravity";
    g.x_title = "g (m/s^2)";
    g.y_title = "zeta / R";
    g.empty = false;
    g.x_log = true;
    g.series.push_back({"simulation",
                        "simulation",
                        {1.62, 3.73, 9.81, 13.6, 25.1, 274},
                        {0.33, 0.28, 0.26, 0.22, 0.22, 0.20},
                        {0.04, 0.03, 0.04, 0.03, 0.03, 0.05},
                        false,
                        {0.12, 0.35, 0.75}});
    FigureSeries table{"paper: table gravity", "paper", {}, {}, {}, false, {0.45, 0.45, 0.45}};
    for (const auto& row : paper_gravity_table()) table.x.push_back(row.g_m_s2), table.y.push_back(row.zeta_over_r);
    g.series.push_back(table);
    OffscreenCanvas canvas(640, 420);
    for (const FigureData* f : {&t, &z, &g}) {
        const Image image = render_chart(canvas, figure_chart(*f));
        test::check_against_baseline(f->id, image);
        // The same chart twice: the same pixels.
        CHECK(test::compare_images_equal(image, render_chart(canvas, figure_chart(*f))));
    }
    // A moved point changes the image beyond the tolerance: the comparison can fail.
    FigureData moved = t;
    moved.series[1].y[2] += 1.0;
    const Image a = render_chart(canvas, figure_chart(t)), b = render_chart(canvas, figure_chart(moved));
    const auto diff = compare_images(a, b, test::kPixelThreshold);
    CHECK(diff.bad_fraction > test::kMaxBadFraction);
    // The log axis is drawn as one: the same data on a linear axis differ.
    FigureData linear = g;
    linear.x_log = false;
    CHECK(compare_images(render_chart(canvas, figure_chart(g)), render_chart(canvas, figure_chart(linear)),
                         test::kPixelThreshold)
              .bad_fraction > test::kMaxBadFraction);
    // A long legend goes under the plot, on a canvas grown by its lines: the plot keeps
    // the height it has with a short legend inside, and no room above the data is kept.
    FigureData many = t;
    many.id = "figure_long_legend";
    for (int k = 0; k < 4; ++k)
        many.series.push_back({"paper: series " + std::to_string(k + 2),
                               "paper",
                               {10.0 + k, 20.0 + k, 30.0 + k},
                               {31.0 + k, 34.0 + k, 37.0 + k},
                               {},
                               false,
                               {0.3 + 0.1 * k, 0.5, 0.6}});
    ChartSpec long_spec = figure_chart(many), short_spec = figure_chart(t);
    CHECK(long_spec.legend_below);
    CHECK_FALSE(short_spec.legend_below);
    CHECK(fit_legend(short_spec, 420) == 420);
    const int tall = fit_legend(long_spec, 420);
    CHECK(tall > 420 + 8 * long_spec.font_px);
    OffscreenCanvas tall_canvas(640, tall);
    test::check_against_baseline(many.id, render_chart(tall_canvas, long_spec));
    // The SVG is written, and holds the drawing.
    const auto svg = test::output_dir() / "figure_theta_omega.svg";
    render_chart(canvas, figure_chart(t), svg.string());
    CHECK(std::filesystem::file_size(svg) > 10000);
}

TEST_CASE("tradeoff figure: errors against the reference and the Pareto front", "[unit][figures]") {
    nlohmann::json doc =
        tiny_set({{{"name", "reference"}, {"set", {{"phases.measure_rev", 2}}}, {"vary", {{"seed", {1}}}}},
                  {{"name", "measure"}, {"vary", {{"phases.measure_rev", {0.1, 0.2, 0.4}}}}}},
                 {{{"kind", "tradeoff"}, {"reference", "reference"}, {"sweep", "measure"}}});
    const FigureSet fs = parse(doc);
    const Plan plan = plan_points(fs, "r");
    REQUIRE(plan.points.size() == 4);
    // Cost grows with the measurement; the error falls, except for the middle point, which
    // costs more than the first and is no better: off the front.
    const std::map<double, std::pair<double, double>> by_rev = {
        {2, {40.0, 0.1}}, {0.1, {42.0, 0.5}}, {0.2, {42.5, 0.4}}, {0.4, {40.5, 0.2}}};
    Outcomes out(plan.points.size());
    for (std::size_t i = 0; i < out.size(); ++i) {
        const double rev = plan.points[i].scene.phases.measure_rev;
        out[i].ok = true;
        out[i].result = result_with(45, by_rev.at(rev).first, by_rev.at(rev).second);
        out[i].result["derived"] = {{"particles", 1000}};
        out[i].result["observed"] = {{"steps", 1e6 * rev}};
    }
    const FigureData d = figure_data(fs.figures[0], plan, out);
    CHECK_FALSE(d.empty);
    REQUIRE(d.table.size() == 4);
    std::map<std::string, nlohmann::json> rows = rows_by_point(d.table);
    const auto& cheap = rows.at("measure: phases.measure_rev = 0.1");
    CHECK(cheap["error_vs_reference"].get<double>() == Approx(2.0));
    CHECK(cheap["error_err"].get<double>() == Approx(std::sqrt(0.25 + 0.01)));
    CHECK(cheap["particle_steps"].get<double>() == Approx(1e8));
    CHECK(cheap["pareto"].get<bool>());
    CHECK_FALSE(rows.at("measure: phases.measure_rev = 0.2")["pareto"].get<bool>());
    CHECK(rows.at("measure: phases.measure_rev = 0.4")["pareto"].get<bool>());
    // A reference sweep of two points is refused before anything runs.
    doc["sweeps"][0]["vary"]["seed"] = {1, 2};
    CHECK_THAT(error_of(doc), Contains("expected a sweep of exactly one point"));
}

TEST_CASE("report: the tradeoff figures side by side in one table, every quantity a column", "[unit][figures]") {
    nlohmann::json doc =
        tiny_set({{{"name", "reference"}, {"set", {{"phases.measure_rev", 2}}}, {"vary", {{"seed", {1}}}}},
                  {{"name", "measure"}, {"vary", {{"phases.measure_rev", {0.1, 0.4}}}}}},
                 {{{"id", "middle"},
                   {"kind", "tradeoff"},
                   {"reference", "reference"},
                   {"sweep", "measure"},
                   {"quantity", "theta_middle"}},
                  {{"id", "endcap"},
                   {"kind", "tradeoff"},
                   {"reference", "reference"},
                   {"sweep", "measure"},
                   {"quantity", "theta_endcap"}}});
    const FigureSet fs = parse(doc);
    const Plan plan = plan_points(fs, "r");
    REQUIRE(plan.points.size() == 3);
    // middle: reference 40.0 +- 0.1; 0.1 rev 42.0 +- 0.5, 0.4 rev 40.5 +- 0.2. End caps 45 +- the same, +1 at 0.1 rev.
    const std::map<double, std::pair<double, double>> by_rev = {
        {2, {40.0, 0.1}}, {0.1, {42.0, 0.5}}, {0.4, {40.5, 0.2}}};
    Outcomes out(plan.points.size());
    for (std::size_t i = 0; i < out.size(); ++i) {
        const double rev = plan.points[i].scene.phases.measure_rev;
        out[i].ok = true;
        out[i].wall_s = 100 * rev;
        out[i].result = result_with(rev == 0.1 ? 46 : 45, by_rev.at(rev).first, by_rev.at(rev).second);
        out[i].result["derived"] = {{"particles", 1000}};
        out[i].result["observed"] = {{"steps", 1e6 * rev}};
        out[i].result["scene"] = plan.points[i].resolved;
        out[i].result["derived"]["dt_over_contact_time"] = 0.05;
    }
    ReportInput in;
    in.set = &fs;
    in.plan = &plan;
    in.points = out;
    for (const auto& f : fs.figures) in.figures.push_back(figure_data(f, plan, out));
    in.files.resize(in.figures.size());
    in.beds.resize(plan.beds.size());
    const std::string md = report_md(in, "tradeoff_summary");
    CHECK_THAT(md, Contains("| entry | cost (1e9 particle-steps) | cost (x reference) | wall (s per run) | "
                            "Theta_middle (deg) | Theta_endcap (deg) |"));
    // |42 - 40| +- sqrt(0.5^2 + 0.1^2); on both fronts (the cheapest entry); 1e8 particle-steps, 0.05 of the reference.
    CHECK_THAT(md, Contains("| measure: phases.measure_rev = 0.1 | 0.1 | 0.05 | 10 | 2.00 ± 0.51 * | 1.00 ± 0.51 * |"));
    CHECK_THAT(md, Contains("| measure: phases.measure_rev = 0.4 | 0.4 | 0.2 | 40 | 0.50 ± 0.22 * | 0.00 ± 0.22 * |"));
    CHECK_THAT(
        md, Contains("| reference: reference: seed = 1 | 2 | 1 | 200 | 40.00 ± 0.10 (value) | 45.00 ± 0.10 (value) |"));
    // The references come last, after every entry.
    CHECK(md.find("reference: reference: seed = 1 | 2 |") > md.find("measure: phases.measure_rev = 0.4 | 0.4 |"));
}

TEST_CASE("tradeoff figure against a kept reference run's result.json", "[unit][figures]") {
    const auto path = test::output_dir() / "kept_reference_result.json";
    std::filesystem::remove(path);
    nlohmann::json doc = tiny_set({{{"name", "measure"}, {"vary", {{"phases.measure_rev", {0.1, 0.2, 0.4}}}}}},
                                  {{{"kind", "tradeoff"}, {"reference_result", path.string()}, {"sweep", "measure"}}});
    const FigureSet fs = parse(doc);
    const Plan plan = plan_points(fs, "r");
    REQUIRE(plan.points.size() == 3);
    Outcomes out(plan.points.size());
    for (std::size_t i = 0; i < out.size(); ++i) {
        const double rev = plan.points[i].scene.phases.measure_rev;
        out[i].ok = true;
        out[i].result = result_with(45, 40.0 + 1.0 / rev / 10, 0.2);
        out[i].result["derived"] = {{"particles", 1000}};
        out[i].result["observed"] = {{"steps", 1e6 * rev}};
    }
    // Not run yet: a warning before the set runs, and a figure that says so.
    auto warnings = check_figure_needs(fs, plan);
    REQUIRE(warnings.size() == 1);
    CHECK_THAT(warnings[0], Contains("not there yet"));
    FigureData d = figure_data(fs.figures[0], plan, out);
    CHECK(d.empty);
    REQUIRE_FALSE(d.notes.empty());
    CHECK_THAT(d.notes[0], Contains("not there yet"));
    // A file that is not a result is refused, naming the key.
    write_file_atomic(path.string(), "{\"theta_middle_deg\": 1}");
    CHECK_THAT(error_of(doc), Contains("reference_result") && Contains("expected a repose result.json"));
    // The kept reference: the points' own physics at t_c/40 and longer, 40.0 +- 0.1 deg.
    nlohmann::json kept = result_with(45, 40.0, 0.1);
    kept["scene"] = plan.points[0].resolved;
    kept["scene"]["time"]["steps_per_contact"] = 40;
    kept["derived"] = {{"particles", 1000}};
    kept["observed"] = {{"steps", 8e6}};
    kept["git_revision"] = "abc";
    kept["scene_hash"] = "123";
    write_file_atomic(path.string(), kept.dump());
    CHECK(check_figure_needs(fs, plan).empty());
    d = figure_data(fs.figures[0], plan, out);
    CHECK_FALSE(d.empty);
    REQUIRE(d.table.size() == 4);
    std::map<std::string, nlohmann::json> rows = rows_by_point(d.table);
    const auto& cheap = rows.at("measure: phases.measure_rev = 0.1");
    CHECK(cheap["error_vs_reference"].get<double>() == Approx(1.0));
    CHECK(cheap["error_err"].get<double>() == Approx(std::sqrt(0.04 + 0.01)));
    CHECK(cheap["relative_cost"].get<double>() == Approx(1e5 / 8e6));
    const auto& ref = rows.at(path.lexically_normal().string());
    CHECK(ref["reference"].get<bool>());
    CHECK(ref["particle_steps"].get<double>() == Approx(8e9));
    // Windows of the kept run's snapshots (repose measure --window-rev) are entries too; a
    // missing one is a warning and a note, a malformed one an error.
    const auto window = test::output_dir() / "kept_window_1rev.json",
               missing = test::output_dir() / "kept_window_none.json";
    std::filesystem::remove(missing);
    nlohmann::json w = result_with(45, 41.5, 0.3);
    w["derived"] = {{"particles", 1000}};
    w["observed"] = {{"steps", 2e6}};
    w["window"] = {{"skip_rev", 0}, {"length_rev", 1}};
    write_file_atomic(window.string(), w.dump());
    nlohmann::json with_windows = doc;
    with_windows["figures"][0]["kept_results"] = {{"measure_rev", {window.string(), missing.string()}}};
    const FigureSet fw = parse(with_windows);
    warnings = check_figure_needs(fw, plan);
    REQUIRE(warnings.size() == 1);
    CHECK_THAT(warnings[0], Contains("kept_results.measure_rev") && Contains("not there yet"));
    d = figure_data(fw.figures[0], plan, out);
    REQUIRE(d.table.size() == 5);
    rows = rows_by_point(d.table);
    const auto& win = rows.at("measure_rev: 1 rev averaged after 0 more of transient");
    CHECK(win["error_vs_reference"].get<double>() == Approx(1.5));
    CHECK(win["relative_cost"].get<double>() == Approx(0.25));
    CHECK(win["kept_result"] == window.lexically_normal().string());
    bool noted = false;
    for (const auto& n : d.notes)
        noted = noted || n.find("kept_window_none.json is not there yet") != std::string::npos;
    CHECK(noted);
    write_file_atomic(missing.string(), "[1, 2]");
    CHECK_THAT(error_of(with_windows),
               Contains("kept_results.measure_rev") && Contains("expected a repose result.json or angles.json"));
    // A reference of other physics is flagged.
    kept["scene"]["drum"]["radius_m"] = 0.02;
    write_file_atomic(path.string(), kept.dump());
    warnings = check_figure_needs(fs, plan);
    REQUIRE(warnings.size() == 1);
    CHECK_THAT(warnings[0], Contains("drum.radius_m = 0.02") && Contains("different physics"));
    // A reference sweep and a kept reference at once are refused.
    doc["figures"][0]["reference"] = "measure";
    CHECK_THAT(error_of(doc), Contains("exactly one of \"reference\""));
}

TEST_CASE("tradeoff figure averaged over seeds: means, their errors, and the preset table", "[unit][figures]") {
    nlohmann::json doc =
        tiny_set({{{"name", "reference"}, {"set", {{"phases.measure_rev", 2}}}, {"vary", {{"seed", {1, 2}}}}},
                  {{"name", "fast"},
                   {"set", {{"preset", "fast"}, {"phases.measure_rev", 0.1}}},
                   {"vary", {{"seed", {1, 2, 3}}}}}},
                 {{{"kind", "tradeoff"}, {"reference", "reference"}, {"sweep", "fast"}, {"average_each_sweep", true}}});
    const FigureSet fs = parse(doc);
    const Plan plan = plan_points(fs, "r");
    REQUIRE(plan.points.size() == 5);
    Outcomes out(plan.points.size());
    for (std::size_t i = 0; i < out.size(); ++i) {
        const Scene& s = plan.points[i].scene;
        const bool ref = s.phases.measure_rev == 2;
        // Reference seeds 40.0 and 40.2 (block errors 0.05); fast seeds 41, 42, 43 (block errors 0.1).
        const double middle = ref ? 40.0 + 0.2 * double(s.seed - 1) : 40.0 + double(s.seed);
        out[i].ok = true;
        out[i].result = result_with(45, middle, ref ? 0.05 : 0.1);
        out[i].result["derived"] = {{"particles", 1000}};
        out[i].result["observed"] = {{"steps", ref ? 2e6 : 1e5}};
    }
    const FigureData d = figure_data(fs.figures[0], plan, out);
    REQUIRE(d.table.size() == 2);
    const auto& fast = d.table[0];
    CHECK(fast["sweep"] == "fast");
    CHECK(fast["runs"] == 3);
    CHECK(fast["preset"] == "fast");
    CHECK(fast["value"].get<double>() == Approx(42.0));
    // The seeds' scatter (sd 1, standard error 1/sqrt(3)) beats the blocks' sqrt(3 * 0.01)/3.
    CHECK(fast["err"].get<double>() == Approx(1.0 / std::sqrt(3.0)));
    CHECK(fast["bias"].get<double>() == Approx(42.0 - 40.1));
    // Reference: scatter sd 0.1414, standard error 0.1; blocks sqrt(2 * 0.0025)/2 = 0.035.
    CHECK(fast["error_err"].get<double>() == Approx(std::sqrt(1.0 / 3.0 + 0.01)));
    CHECK(fast["relative_cost"].get<double>() == Approx(1e5 / 2e6));
    CHECK(d.table[1]["reference"].get<bool>());
    CHECK(d.table[1]["runs"] == 2);

    // The report side turns the table into what result.json quotes.
    ReportInput in;
    in.set = &fs;
    in.plan = &plan;
    in.points = out;
    in.figures = {d};
    const nlohmann::json m = measured_presets(in);
    REQUIRE(m["entries"].contains("fast"));
    const auto& e = m["entries"]["fast"];
    CHECK(e["preset"] == "fast");
    CHECK(e["axial_boundary"] == "caps");
    CHECK(e["settings"]["time.steps_per_contact"] == 10);
    CHECK(e["errors"]["theta_middle_deg"]["bias"].get<double>() == Approx(1.9));
    CHECK(m["reference"]["runs"] == 2);
    CHECK(m["reference"]["values"]["theta_middle_deg"]["value"].get<double>() == Approx(40.1));
}

TEST_CASE("tradeoff figure averaged over seeds: a run that knows little counts for little", "[unit][figures]") {
    // The mirrored half drum of presets_small, balanced preset: two seeds held dTheta to about
    // 1 deg, the third's fit let zeta run away and gave 5.96 +- 28.68. The plain mean and its
    // combined error (28.7 / 3 = 9.6 deg) let that run swamp the other two.
    nlohmann::json doc =
        tiny_set({{{"name", "reference"}, {"set", {{"phases.measure_rev", 2}}}, {"vary", {{"seed", {1, 2}}}}},
                  {{"name", "half"}, {"set", {{"phases.measure_rev", 0.1}}}, {"vary", {{"seed", {1, 2, 3}}}}}},
                 {{{"kind", "tradeoff"}, {"reference", "reference"}, {"sweep", "half"}, {"average_each_sweep", true}}});
    const FigureSet fs = parse(doc);
    const Plan plan = plan_points(fs, "r");
    REQUIRE(plan.points.size() == 5);
    const double value[] = {5.62, 4.66, 5.96}, err[] = {0.90, 0.96, 28.68};
    Outcomes out(plan.points.size());
    for (std::size_t i = 0; i < out.size(); ++i) {
        const Scene& s = plan.points[i].scene;
        const bool ref = s.phases.measure_rev == 2;
        out[i].ok = true;
        out[i].result = ref ? result_with(45, 40.0, 0.1) : result_with(45, value[s.seed - 1], err[s.seed - 1]);
        out[i].result["derived"] = {{"particles", 1000}};
        out[i].result["observed"] = {{"steps", ref ? 2e6 : 1e5}};
    }
    const FigureData d = figure_data(fs.figures[0], plan, out);
    REQUIRE(d.table.size() == 2);
    const auto& half = d.table[0];
    CHECK(half["runs"] == 3);
    double sum_w = 0, sum_wv = 0;
    for (int k = 0; k < 3; ++k) sum_w += 1 / (err[k] * err[k]), sum_wv += value[k] / (err[k] * err[k]);
    const double mean = sum_wv / sum_w;  // 5.158: the third run moves it by less than 0.001 deg
    CHECK(half["value"].get<double>() == Approx(mean));
    CHECK(std::abs(mean - (5.62 / 0.81 + 4.66 / 0.9216) / (1 / 0.81 + 1 / 0.9216)) < 1e-3);
    double chi2 = 0;
    for (int k = 0; k < 3; ++k) chi2 += (value[k] - mean) * (value[k] - mean) / (err[k] * err[k]);
    REQUIRE(chi2 < 2);  // the seeds agree within their errors: no Birge scaling
    CHECK(half["err"].get<double>() == Approx(1 / std::sqrt(sum_w)));
    CHECK(half["err"].get<double>() < 0.7);

    // The same seeds scattering far beyond their errors: the error grows to the scatter's.
    const double tight[] = {0.05, 0.05, 0.05};
    for (std::size_t i = 0; i < out.size(); ++i) {
        const Scene& s = plan.points[i].scene;
        if (s.phases.measure_rev == 2) continue;
        out[i].result = result_with(45, value[s.seed - 1], tight[s.seed - 1]);
        out[i].result["derived"] = {{"particles", 1000}};
        out[i].result["observed"] = {{"steps", 1e5}};
    }
    const FigureData scattered = figure_data(fs.figures[0], plan, out);
    const double plain_mean = (5.62 + 4.66 + 5.96) / 3;
    double sd_sq = 0;
    for (double v : value) sd_sq += (v - plain_mean) * (v - plain_mean) / 2;
    CHECK(scattered.table[0]["value"].get<double>() == Approx(plain_mean));
    CHECK(scattered.table[0]["err"].get<double>() == Approx(std::sqrt(sd_sq / 3)));
    CHECK(scattered.table[0]["measured_runs"] == 3);

    // A run whose analysis left the quantity out (a fit that did not hold zeta): the mean is
    // of the other two, and every output says it is 2 of 3 runs.
    for (std::size_t i = 0; i < out.size(); ++i) {
        out[i].result["scene"] = plan.points[i].resolved;
        out[i].wall_s = 10.0 * double(plan.points[i].scene.seed);
        if (plan.points[i].scene.phases.measure_rev != 2 && plan.points[i].scene.seed == 3)
            out[i].result["theta_middle_deg"] = nullptr;
    }
    const FigureData two = figure_data(fs.figures[0], plan, out);
    CHECK(two.table[0]["runs"] == 3);
    CHECK(two.table[0]["measured_runs"] == 2);
    CHECK(two.table[0]["value"].get<double>() == Approx((5.62 + 4.66) / 2));
    CHECK(two.table[1]["measured_runs"] == 2);  // the reference's two seeds
    ReportInput in;
    in.set = &fs;
    in.plan = &plan;
    in.points = out;
    in.figures = {two};
    in.files.resize(1);
    in.beds.resize(plan.beds.size());
    const nlohmann::json m = measured_presets(in);
    CHECK(m["entries"]["half"]["runs"] == 3);
    CHECK(m["entries"]["half"]["errors"]["theta_middle_deg"]["runs"] == 2);
    CHECK(m["reference"]["values"]["theta_middle_deg"]["runs"] == 2);
    const std::string md = report_md(in, "tradeoff_two_of_three");
    CHECK_THAT(md, Contains(" (2 of 3 runs) |"));
    CHECK_THAT(md, Contains("| half (mean of 3) | 0.1 | 0.05 | 20 |"));  // the seeds' mean wall time: 10, 20, 30 s
}

TEST_CASE("figure data: each point compared with the paper's at the same x, in sigma of both errors",
          "[unit][figures]") {
    const FigureSet fs = parse(tiny_set({{{"name", "a"}, {"vary", {{"grains.diameter_m", {0.001, 0.0012, 0.0025}}}}}},
                                        {{{"kind", "theta_d"}, {"sweep", "a"}}}));
    const Plan plan = plan_points(fs, "r");
    std::map<std::string, const PaperSeries*> paper;
    const auto angle = paper_series("fig_angle");
    for (const auto& s : angle) paper[s.name] = &s;
    REQUIRE(paper.count("end_cap"));
    REQUIRE(paper.count("middle"));
    // The paper's value at the nearest d (within 1 %) plus a known offset; 1.2 mm has no paper point.
    auto paper_at = [&](const PaperSeries& s, double dmm, double* err) {
        for (std::size_t j = 0; j < s.x.size(); ++j)
            if (std::abs(s.x[j] - dmm) <= 0.01 * s.x[j]) {
                *err = s.err[j];
                return s.y[j];
            }
        *err = 0;
        return 40.0;
    };
    Outcomes out(plan.points.size());
    std::vector<double> cap_err(out.size());
    for (std::size_t i = 0; i < out.size(); ++i) {
        const double dmm = 1000 * plan.points[i].scene.grains.diameter_m;
        double middle_err = 0;
        const double cap = paper_at(*paper["end_cap"], dmm, &cap_err[i]);
        const double middle = paper_at(*paper["middle"], dmm, &middle_err);
        out[i].ok = true;
        out[i].result = result_with(cap + 0.5, middle, 0.2);
        out[i].result["derived"] = {{"particles", 1000}, {"dt_over_contact_time", 0.05}};
        out[i].result["observed"] = {{"steps", 1e6}};
        out[i].result["scene"] = plan.points[i].resolved;
    }
    const FigureData d = figure_data(fs.figures[0], plan, out);
    REQUIRE(d.comparisons.size() == 3);  // end caps, middle, and end cap - middle
    const nlohmann::json& caps = d.comparisons[0];
    CHECK(caps["series"] == "simulation: end caps");
    REQUIRE(caps["rows"].size() == 2);  // 1 and 2.5 mm; 1.2 mm lies 20 % from the nearest paper d
    CHECK(caps["paper_unmatched"].get<int>() == int(paper["end_cap"]->x.size()) - 2);
    double chi2 = 0;
    for (const auto& row : caps["rows"]) {
        const double pe = row["paper_err"].is_number() ? row["paper_err"].get<double>() : 0.0;
        CHECK(row["difference"].get<double>() == Approx(0.5).margin(1e-9));
        const double sigma = 0.5 / std::sqrt(0.04 + pe * pe);
        CHECK(row["sigma"].get<double>() == Approx(sigma).epsilon(1e-9));
        chi2 += sigma * sigma;
    }
    CHECK(caps["chi2"].get<double>() == Approx(chi2).epsilon(1e-9));
    const nlohmann::json& middle = d.comparisons[1];
    CHECK(middle["series"] == "simulation: middle");
    for (const auto& row : middle["rows"]) CHECK(row["difference"].get<double>() == Approx(0).margin(1e-9));
    CHECK(middle["chi2"].get<double>() == Approx(0).margin(1e-12));

    ReportInput in;
    in.set = &fs;
    in.plan = &plan;
    in.points = out;
    in.figures.push_back(d);
    in.files.resize(1);
    in.beds.resize(plan.beds.size());
    const std::string md = report_md(in, "paper_comparison");
    char caption[160];
    std::snprintf(caption, sizeof caption,
                  "Point by point: simulation: end caps against paper: simulation, end cap (fig. angle): chi^2 = %.3g "
                  "over 2 points",
                  chi2);
    CHECK_THAT(md, Contains(caption));
    CHECK_THAT(md, Contains("| d, grain diameter (mm) | paper | repose | repose - paper | sigma |"));
    CHECK_THAT(md, Contains("| 2.5 (paper 2.499) |"));
}

TEST_CASE("report: a degenerate fit shows no parameter values", "[unit][figures]") {
    // Theta linear in d: no saturation, so the arctan's knee runs off and its parameters mean nothing.
    const FigureSet fs =
        parse(tiny_set({{{"name", "a"}, {"vary", {{"grains.diameter_m", {0.001, 0.0015, 0.002, 0.0025, 0.003}}}}}},
                       {{{"kind", "theta_d"}, {"sweep", "a"}}}));
    const Plan plan = plan_points(fs, "r");
    Outcomes out(plan.points.size());
    for (std::size_t i = 0; i < out.size(); ++i) {
        const double dmm = 1000 * plan.points[i].scene.grains.diameter_m;
        out[i].ok = true;
        out[i].result = result_with(30 + 2 * dmm, 26 + 2 * dmm, 0.05);
        out[i].result["derived"] = {{"particles", 1000}, {"dt_over_contact_time", 0.05}};
        out[i].result["observed"] = {{"steps", 1e6}};
        out[i].result["scene"] = plan.points[i].resolved;
    }
    ReportInput in;
    in.set = &fs;
    in.plan = &plan;
    in.points = out;
    in.figures.push_back(figure_data(fs.figures[0], plan, out));
    REQUIRE(!in.figures[0].fits.empty());
    bool any_degenerate = false;
    for (const auto& fit : in.figures[0].fits) any_degenerate = any_degenerate || fit.value("degenerate", false);
    REQUIRE(any_degenerate);
    in.files.resize(1);
    in.beds.resize(plan.beds.size());
    const std::string md = report_md(in, "degenerate_fit");
    CHECK_THAT(md, Contains("degenerate: no meaningful parameters"));
    CHECK(md.find("a_deg =") == std::string::npos);
}

TEST_CASE("figure data: zeta with Theta_inf anchored at the slab of the same physics", "[unit][figures]") {
    nlohmann::json doc =
        tiny_set({{{"name", "caps"},
                   {"vary", {{"grains.diameter_m", {0.001, 0.0015}}}},
                   {"set", {{"drum.axial_boundary", "mirror"}, {"analysis.needs", {"theta_endcap", "profile"}}}}},
                  {{"name", "slabs"},
                   {"vary", {{"grains.diameter_m", {0.001}}}},
                   {"set", {{"drum.axial_boundary", "periodic"}, {"analysis.needs", {"theta_middle"}}}}}},
                 {{{"kind", "zeta_r_vs_d_r"}, {"sweep", "caps"}, {"theta_inf_from", "slabs"}}});
    const FigureSet fs = parse(doc);
    const Plan plan = plan_points(fs, "r");
    REQUIRE(plan.points.size() == 3);
    const double law_l = 0.032, zeta = 0.004, theta_inf = 38.0;
    Outcomes out(plan.points.size());
    for (std::size_t i = 0; i < out.size(); ++i) {
        out[i].ok = true;
        // The free fit's zeta is wrong on purpose (half the truth): the figure must not use it.
        out[i].result = result_with(44, theta_inf, 0.1, zeta / 2, 0.0001);
        out[i].result["fit"]["length_m"] = law_l;
        nlohmann::json raw = nlohmann::json::array();
        for (int k = 0; k < 8; ++k) {
            const double z = 0.001 + 0.002 * k;
            raw.push_back({{"z_m", z}, {"theta_deg", profile_model(z, law_l, theta_inf, 5.0, zeta)}, {"err_deg", 0.2}});
        }
        out[i].result["theta_profile"] = {{"raw", raw}};
    }
    const FigureData d = figure_data(fs.figures[0], plan, out);
    std::vector<const FigureSeries*> sim;
    for (const auto& s : d.series)
        if (s.role == "simulation") sim.push_back(&s);
    REQUIRE(sim.size() == 1);
    REQUIRE(sim[0]->y.size() == 1);                             // the 1.5 mm half drum has no slab of its physics
    CHECK(sim[0]->y[0] * 0.012 == Approx(zeta).epsilon(1e-5));  // zeta / R, R = 1.2 cm
    bool says_anchored = false, says_missing = false;
    for (const auto& n : d.notes) {
        says_anchored = says_anchored || n.find("anchored at the middle angle of sweep \"slabs\"") != std::string::npos;
        says_missing = says_missing || n.find("no point of sweep \"slabs\" has its physics") != std::string::npos;
    }
    CHECK(says_anchored);
    CHECK(says_missing);
    // A slab of the same physics at another time step (another preset's t_c/N) is no anchor.
    {
        nlohmann::json other = doc;
        other["sweeps"][1]["set"]["time.steps_per_contact"] = 10;
        const FigureSet fs2 = parse(other);
        const Plan plan2 = plan_points(fs2, "r");
        REQUIRE(plan2.points.size() == 3);
        const FigureData d2 = figure_data(fs2.figures[0], plan2, out);
        std::size_t drawn = 0;
        for (const auto& s : d2.series)
            if (s.role == "simulation") drawn += s.y.size();
        CHECK(drawn == 0);
        bool says_time_step = false;
        for (const auto& n : d2.notes) says_time_step = says_time_step || n.find("its time step") != std::string::npos;
        CHECK(says_time_step);
    }
    // An anchor sweep that does not measure the middle, and the key on a figure that has no zeta.
    doc["sweeps"][1]["set"] = {{"drum.axial_boundary", "mirror"}, {"analysis.needs", {"theta_endcap"}}};
    CHECK_THAT(error_of(doc), Contains("theta_inf_from = \"slabs\"") && Contains("does not measure theta_middle"));
    doc["sweeps"][1]["set"] = {{"drum.axial_boundary", "periodic"}, {"analysis.needs", {"theta_middle"}}};
    doc["figures"][0]["kind"] = "theta_d";
    CHECK_THAT(error_of(doc), Contains("theta_inf_from") && Contains("only a zeta figure"));
    doc["figures"][0]["kind"] = "zeta_r_vs_d_r";
    doc["figures"][0]["theta_inf_from"] = "slab";
    CHECK_THAT(error_of(doc),
               Contains("figures[0].theta_inf_from = \"slab\"") && Contains("expected the name of a sweep"));
}

TEST_CASE("figure data: Theta against the wall friction, a slipping point drawn and left out of the fits",
          "[unit][figures]") {
    const nlohmann::json sweeps = {{{"name", "scan"},
                                    {"vary", {{"contact.friction_pw", {0.2, 0.3, 0.45}}}},
                                    {"set", {{"analysis.needs", {"theta_middle"}}}}}};
    const FigureSet fs = parse(tiny_set(sweeps, {{{"kind", "theta_wall_friction"}, {"sweep", "scan"}}}));
    const Plan plan = plan_points(fs, "r");
    REQUIRE(plan.points.size() == 3);
    CHECK(check_figure_needs(fs, plan).empty());
    Outcomes out(plan.points.size());
    for (std::size_t i = 0; i < out.size(); ++i) {
        out[i].ok = true;
        const double mu_w = plan.points[i].scene.contact.friction_pw;
        out[i].result = result_with(NAN, 30 + 10 * mu_w, 0.2);
        if (mu_w < 0.25) out[i].result["regime"] = "slipping";
    }
    const FigureData d = figure_data(fs.figures[0], plan, out);
    const FigureSeries* middle = nullptr;
    for (const auto& s : d.series)
        if (s.name == "simulation: middle") middle = &s;
    REQUIRE(middle);
    REQUIRE(middle->x.size() == 3);
    std::map<double, std::pair<double, bool>> by_x;
    for (std::size_t k = 0; k < 3; ++k) by_x[middle->x[k]] = {middle->y[k], bool(middle->in_fit[k])};
    CHECK(by_x.at(0.3).first == Approx(33.0));
    CHECK(by_x.at(0.45).second);
    CHECK_FALSE(by_x.at(0.2).second);
    bool noted = false;
    for (const auto& n : d.notes) noted = noted || n.find("regime \"slipping\"") != std::string::npos;
    CHECK(noted);
    CHECK(d.x_title.find("friction") != std::string::npos);
}

TEST_CASE("figure charts draw the points left out of the fits apart, with their own legend entry", "[unit][figures]") {
    FigureData d;
    d.title = "t";
    FigureSeries s{"simulation: middle", "simulation", {0.2, 0.3, 0.4}, {28, 33, 34},
                   {0.3, 0.2, 0.2},      false,        {0, 0, 1}};
    s.in_fit = {false, true, true};
    d.series.push_back(s);
    const ChartSpec spec = figure_chart(d);
    REQUIRE(spec.series.size() == 2);
    CHECK(spec.series[0].name == "simulation: middle");
    CHECK(spec.series[0].x == std::vector<double>{0.3, 0.4});
    CHECK(spec.series[0].err == std::vector<double>{0.2, 0.2});
    CHECK_THAT(spec.series[1].name, Contains("left out of fits"));
    CHECK(spec.series[1].x == std::vector<double>{0.2});
    CHECK(spec.series[1].y == std::vector<double>{28});
    CHECK(spec.series[1].diamond);
    // Every point in the fits: one series, as before.
    d.series[0].in_fit = {true, true, true};
    CHECK(figure_chart(d).series.size() == 1);
}

TEST_CASE("figure data: zeta/R against Omega and g, a level and its change per decade, against the paper's",
          "[unit][figures]") {
    // zeta/R = 0.25 + 0.05 log10(Omega / 20 rpm) at 10, 20, 40 rpm (geometric mean 20), each +- 0.01.
    const FigureSet fs = parse(
        tiny_set({{{"name", "w"}, {"vary", {{"drum.omega_rpm", {10, 20, 40}}}}},
                  {{"name", "g"}, {"vary", {{"gravity_m_s2", {1.62, 9.81, 274}}}}, {"set", {{"drum.omega_rpm", 30}}}}},
                 {{{"kind", "zeta_r_vs_omega"}, {"sweep", "w"}}, {{"kind", "zeta_r_vs_g"}, {"sweep", "g"}}}));
    const Plan plan = plan_points(fs, "r");
    Outcomes out(plan.points.size());
    for (std::size_t i = 0; i < out.size(); ++i) {
        const Scene& s = plan.points[i].scene;
        const bool by_omega = plan.points[i].sweeps.front() == "w";
        const double zeta_over_r = by_omega ? 0.25 + 0.05 * std::log10(s.drum.omega_rpm / 20.0) : 0.26;
        out[i].ok = true;
        out[i].result = result_with(40, 35, 0.1, zeta_over_r * s.drum.radius_m, 0.01 * s.drum.radius_m);
    }
    const FigureData w = figure_data(fs.figures[0], plan, out);
    const nlohmann::json* trend = nullptr;
    for (const auto& f : w.fits)
        if (f["name"] == "trend") trend = &f;
    REQUIRE(trend);
    CHECK((*trend)["x0"].get<double>() == Approx(20).epsilon(1e-12));
    CHECK((*trend)["params"]["c"]["value"].get<double>() == Approx(0.25).margin(1e-9));
    CHECK((*trend)["params"]["s_per_decade"]["value"].get<double>() == Approx(0.05).margin(1e-9));
    // A straight line's slope error: sigma / sqrt(sum (u - mean u)^2), u = log10 Omega.
    const double s_err = 0.01 / std::sqrt(2 * std::pow(std::log10(2.0), 2));
    CHECK((*trend)["params"]["s_per_decade"]["err"].get<double>() == Approx(s_err).epsilon(1e-4));
    bool noted = false;
    for (const auto& n : w.notes) noted = noted || n.find("sigma from no change") != std::string::npos;
    CHECK(noted);
    bool paper_line = false;
    for (const auto& s : w.series) paper_line = paper_line || (s.role == "paper" && s.line && s.y.front() > 0.27);
    CHECK(paper_line);
    // No paper points: compared with its text, zeta = 0.28 R and no change.
    REQUIRE(w.fit_comparisons.size() == 1);
    const nlohmann::json& wc = w.fit_comparisons[0];
    CHECK(wc["params"][0]["paper"].is_null());
    CHECK(wc["params"][0]["difference"].get<double>() == Approx(0.25 - 0.28).margin(1e-9));
    CHECK(wc["params"][1]["sigma"].get<double>() == Approx(0.05 / s_err).epsilon(1e-4));

    // One level of zeta/R over g: no change, chi^2 0; the paper's table refitted the same way.
    const FigureData g = figure_data(fs.figures[1], plan, out);
    const nlohmann::json *gt = nullptr, *level = nullptr;
    for (const auto& f : g.fits) {
        if (f["name"] == "trend") gt = &f;
        if (f["name"] == "one level") level = &f;
    }
    REQUIRE(gt);
    REQUIRE(level);
    CHECK(std::abs((*gt)["params"]["s_per_decade"]["value"].get<double>()) < 1e-9);
    CHECK((*level)["params"]["c"]["value"].get<double>() == Approx(0.26).margin(1e-9));
    CHECK((*level)["reduced_chi2"].get<double>() == Approx(0).margin(1e-12));
    const double x0 = (*gt)["x0"].get<double>();
    CHECK(x0 == Approx(std::cbrt(1.62 * 9.81 * 274)).epsilon(1e-12));
    // The table's ordinary least-squares line in u = log10(g / x0), computed here by hand.
    double su = 0, sy = 0, n = 0;
    for (const auto& row : paper_gravity_table()) su += std::log10(row.g_m_s2 / x0), sy += row.zeta_over_r, ++n;
    double suu = 0, suy = 0;
    for (const auto& row : paper_gravity_table()) {
        const double u = std::log10(row.g_m_s2 / x0) - su / n;
        suu += u * u, suy += u * (row.zeta_over_r - sy / n);
    }
    const double slope = suy / suu, at_x0 = sy / n - slope * su / n;
    REQUIRE(g.fit_comparisons.size() == 1);
    const nlohmann::json& gc = g.fit_comparisons[0];
    CHECK(gc["params"][0]["paper"].get<double>() == Approx(at_x0).epsilon(1e-6));
    CHECK(gc["params"][1]["paper"].get<double>() == Approx(slope).margin(1e-6));
    CHECK(gc["params"][1]["difference"].get<double>() == Approx(-slope).margin(1e-6));
}

TEST_CASE("every fit is checked for degeneracy the same way, whatever its model", "[unit][figures]") {
    Series in;
    in.x = {1, 2, 3, 4};
    in.y = {1.0, 2.1, 2.9, 4.2};
    in.err = {0.1, 0.1, 0.1, 0.1};
    FitResult ok;
    ok.value = {0.1, 1.0}, ok.error = {0.05, 0.02}, ok.converged = true, ok.weighted = true, ok.dof = 2, ok.chi2 = 2.5;
    ok.reduced_chi2 = 1.25;
    const auto plain = fit_json("line", "y = a + b x", {"a", "b"}, ok, in);
    CHECK_FALSE(plain.value("degenerate", false));
    CHECK_FALSE(plain.value("poor_fit", false));
    CHECK(plain["p_value"].get<double>() == Approx(std::exp(-1.25)).epsilon(1e-9));
    // Three parameters through 3 distinct x; an error of 0 (Rajchenbach's m = 1.27e8 +- 0.0);
    // a runaway value.
    Series three = in;
    three.x = {1, 2, 3, 3};
    FitResult three_params = ok;
    three_params.value = {0.1, 1.0, 0.5}, three_params.error = {0.1, 0.1, 0.1};
    CHECK(fit_json("q", "", {"a", "b", "c"}, three_params, three)["degenerate_why"] ==
          "3 parameters through 3 distinct x");
    FitResult no_error = ok;
    no_error.value = {1.0, 126784501.8}, no_error.error = {0.3, 0.0};
    CHECK(fit_json("r", "", {"a", "m"}, no_error, in)["degenerate_why"] ==
          "m has no error: the points cannot place it");
    FitResult runaway = ok;
    runaway.value = {3e7, 1.0};
    CHECK(fit_json("r", "", {"a", "b"}, runaway, in)["degenerate_why"] == "a = 3e+07 ran away");
    // A degenerate fit gets no curve and a note; a poor one (chi^2/dof 23.5 on 1 dof) is drawn,
    // labelled and noted.
    FigureData d;
    CHECK_FALSE(add_fit(d, fit_json("r", "", {"a", "m"}, no_error, in), "the test fit").has_value());
    REQUIRE(d.notes.size() == 1);
    CHECK_THAT(d.notes[0], Contains("the test fit is degenerate (m has no error"));
    FitResult poor = ok;
    poor.dof = 1, poor.chi2 = 23.5, poor.reduced_chi2 = 23.5;
    const auto label = add_fit(d, fit_json("q", "", {"a", "b"}, poor, in), "the poor fit");
    REQUIRE(label.has_value());
    CHECK_THAT(*label, Contains("poor: chi^2/dof = 23.5 on 1 dof, p = 1.2e-06"));
    CHECK(d.fits.back().value("poor_fit", false));
}

TEST_CASE("plots print Greek names and symbols, whole words only", "[unit][figures]") {
    CHECK(math_text("Theta_middle(Omega) (deg)") == "Θ middle(Ω) (°)");
    CHECK(math_text("fit: Theta_c + alpha Omega^2, middle") == "fit: Θc + α Ω², middle");
    CHECK(math_text("zeta / R against d / R") == "ζ / R against d / R");
    CHECK(math_text("dTheta = 4.1 +- 0.3 deg") == "ΔΘ = 4.1 ± 0.3°");
    CHECK(math_text("Theta_inf and mu_w") == "Θ∞ and μw");
    CHECK(math_text("mustard seeds, the paper's c and mu, Thetas") == "mustard seeds, the paper's c and μ, Thetas");
    CHECK(math_text("degrees of freedom, 3 degrees") == "degrees of freedom, 3 degrees");
}
