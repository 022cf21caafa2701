#include "scene_json.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "materials.hpp"
#include "presets.hpp"

namespace repose {

double GrainSpec::min_diameter_m() const {
    switch (spread) {
        case SpreadType::uniform: return diameter_m - half_width_m;
        case SpreadType::normal: return std::max(diameter_m - truncate_sigma * std_m, 0.0);
        default: return diameter_m;
    }
}

double GrainSpec::max_diameter_m() const {
    switch (spread) {
        case SpreadType::uniform: return diameter_m + half_width_m;
        case SpreadType::normal: return diameter_m + truncate_sigma * std_m;
        default: return diameter_m;
    }
}

namespace {

nlohmann::json vec_json(Vec3 v) { return nlohmann::json::array({v.x, v.y, v.z}); }

// Returns the axial boundary as asked ("auto" until resolve_axial_boundary decides).
std::string parse_drum(const JsonReader& r, DrumSpec& d) {
    d.radius_m = r.positive("radius_m", d.radius_m);
    if (d.radius_m > 1e3) r.fail("radius_m", "a radius in metres in (0, 1000]");
    d.length_m = r.positive("length_m", d.length_m);
    if (d.length_m > 1e3) r.fail("length_m", "a length in metres in (0, 1000]");
    d.omega_rpm = r.in_range("omega_rpm", d.omega_rpm, -1e7, 1e7, "a rotation rate in rpm in [-1e7, 1e7]");
    const std::string axis = r.choice("axial_boundary", "auto", {"auto", "caps", "periodic", "mirror"});
    d.periodic_axis = axis == "periodic";
    d.mirror_axis = axis == "mirror";
    d.requested_length_m = d.length_m;
    r.reject_unknown_keys();
    return axis;
}

const std::vector<std::string> kNeeds = {"theta_middle", "theta_endcap", "profile", "both_caps"};

// Returns whether the scene listed its needs.
bool parse_needs(const JsonReader& an, AnalysisSpec& a) {
    if (!an.has("needs")) return false;
    const auto& list = an.raw("needs");
    std::string names;
    for (const auto& n : kNeeds) names += (names.empty() ? "\"" : ", \"") + n + "\"";
    if (!list.is_array() || list.empty()) an.fail("needs", "a non-empty array of " + names);
    a.needs_theta_middle = a.needs_theta_endcap = a.needs_profile = a.needs_both_caps = false;
    for (std::size_t i = 0; i < list.size(); ++i) {
        const std::string n = list[i].is_string() ? list[i].get<std::string>() : "";
        if (std::find(kNeeds.begin(), kNeeds.end(), n) == kNeeds.end())
            throw ConfigError(an.path_of("needs") + "[" + std::to_string(i) + "] = " + describe_value(list[i]) +
                              ": expected one of " + names);
        a.needs_theta_middle |= n == "theta_middle";
        a.needs_theta_endcap |= n == "theta_endcap";
        a.needs_profile |= n == "profile";
        a.needs_both_caps |= n == "both_caps";
    }
    return true;
}

// Models only what the analysis needs (the speed issue's "model only what a scene requires").
// The slab length, 8 largest diameters, is 2.4 times the 3.3 d_max the periodic neighbour grid
// needs; the speed-accuracy study measured a slab of 5 d against a 25 d drum (docs/presets-and-accuracy.md).
void resolve_axial_boundary(Scene& s, const std::string& asked, bool needs_given) {
    DrumSpec& d = s.drum;
    AnalysisSpec& a = s.analysis;
    const bool caps_needed = a.needs_theta_endcap || a.needs_profile || a.needs_both_caps;
    if (asked == "periodic") {
        if (needs_given && caps_needed)
            throw ConfigError(
                "analysis.needs: a periodic drum (drum.axial_boundary = \"periodic\") has no end caps, so "
                "\"theta_endcap\", \"profile\" and \"both_caps\" cannot be measured; expected only \"theta_middle\", "
                "or "
                "drum.axial_boundary \"auto\"");
        a.needs_theta_endcap = a.needs_profile = a.needs_both_caps = false;
        a.needs_theta_middle = true;
        return;
    }
    if (asked == "mirror") {
        if (needs_given && a.needs_both_caps)
            throw ConfigError(
                "analysis.needs: half a drum (drum.axial_boundary = \"mirror\") has one end cap, so "
                "\"both_caps\" cannot be measured; leave it out, or use drum.axial_boundary \"auto\"");
        a.needs_both_caps = false;
        return;
    }
    if (asked == "caps") return;
    if (s.explicit_particles() || !a.enabled) {
        d.auto_choice = s.explicit_particles()
                            ? "the whole drum: the scene lists its particles"
                            : "the whole drum: the analysis is off, so it asks for nothing to shorten";
        return;
    }
    if (!caps_needed) {
        d.periodic_axis = true;
        d.length_m = std::min(d.length_m, 8.0 * s.grains.max_diameter_m());
        a.needs_both_caps = false;
        d.auto_choice = "a periodic slab of 8 grain diameters: analysis.needs asks only for theta_middle";
        return;
    }
    if (!a.needs_both_caps) {
        d.mirror_axis = true;
        d.length_m = 0.5 * d.length_m;
        d.auto_choice =
            "half the drum with a mirror cap at L/2: analysis.needs asks for no more than a symmetric profile";
        return;
    }
    d.auto_choice = "the whole drum: analysis.needs asks for both end caps";
}

void parse_grains(const JsonReader& r, GrainSpec& g) {
    g.diameter_m = r.positive("diameter_m", g.diameter_m);
    g.density_kg_m3 = r.in_range("density_kg_m3", g.density_kg_m3, 1.0, 1e6, "a density in kg/m^3 in [1, 1e6]");
    if (r.has("spread")) {
        JsonReader s = r.object("spread");
        std::string type = s.choice("type", "none", {"none", "uniform", "normal"});
        if (type == "uniform") {
            g.spread = SpreadType::uniform;
            if (!s.has("half_width_m")) s.fail("half_width_m", "a half width in metres for a uniform spread");
            g.half_width_m = s.positive("half_width_m", 0.0);
            if (g.half_width_m >= g.diameter_m) s.fail("half_width_m", "a half width smaller than grains.diameter_m");
        } else if (type == "normal") {
            g.spread = SpreadType::normal;
            if (!s.has("std_m")) s.fail("std_m", "a standard deviation in metres for a normal spread");
            g.std_m = s.positive("std_m", 0.0);
            g.truncate_sigma =
                s.in_range("truncate_sigma", g.truncate_sigma, 0.1, 5.0, "a number of standard deviations in [0.1, 5]");
            if (g.diameter_m - g.truncate_sigma * g.std_m <= 0.0)
                s.fail("std_m",
                       "a spread whose truncated range stays above zero diameter (diameter_m - truncate_sigma * std_m "
                       "> 0)");
        }
        s.reject_unknown_keys();
    }
    r.reject_unknown_keys();
}

// The keys every law shares: restitution and sliding friction.
void parse_shared_contact(const JsonReader& r, ContactSpec& c) {
    c.restitution_pp =
        r.in_range("restitution_pp", c.restitution_pp, 0.01, 1.0, "a restitution coefficient in [0.01, 1]");
    c.restitution_pw =
        r.in_range("restitution_pw", c.restitution_pw, 0.01, 1.0, "a restitution coefficient in [0.01, 1]");
    c.friction_pp = r.in_range("friction_pp", c.friction_pp, 0.0, 10.0, "a friction coefficient in [0, 10]");
    c.friction_pw = r.in_range("friction_pw", c.friction_pw, 0.0, 10.0, "a friction coefficient in [0, 10]");
}

// The paper's law (Eqs. 1-3).
void parse_linear_dashpot(const JsonReader& r, ContactSpec& c) {
    bool has_k = r.has("stiffness_n_m"), has_t = r.has("contact_time_s");
    if (has_k && has_t) r.fail("contact_time_s", "either contact.stiffness_n_m or contact.contact_time_s, not both");
    if (has_t) {
        c.stiffness_n_m.reset();
        c.contact_time_s = r.in_range("contact_time_s", 1.0, 1e-9, 10.0, "a contact time in seconds in [1e-9, 10]");
    } else {
        c.stiffness_n_m =
            r.in_range("stiffness_n_m", *c.stiffness_n_m, 1e-6, 1e12, "a stiffness in N/m in [1e-6, 1e12]");
    }
    c.tangential_damping_ratio = r.in_range("tangential_damping_ratio", c.tangential_damping_ratio, 0.0, 10.0,
                                            "a ratio to critical damping in [0, 10]");
    c.normal_to_wall_spring_ratio = r.in_range("normal_to_wall_spring_ratio", c.normal_to_wall_spring_ratio, 0.5, 100.0,
                                               "a ratio k_n/k_s in [0.5, 100]");
}

void parse_hertz_mindlin(const JsonReader& r, ContactSpec& c) {
    for (const char* key :
         {"stiffness_n_m", "contact_time_s", "tangential_damping_ratio", "normal_to_wall_spring_ratio"})
        if (r.has(key))
            r.fail(key,
                   "no such key for contact.law \"hertz_mindlin\" (it belongs to \"linear_dashpot\"; Hertz-Mindlin "
                   "takes youngs_modulus_pa and poisson_ratio)");
    HertzMindlinSpec& h = c.hertz;
    h.youngs_modulus_pa =
        r.in_range("youngs_modulus_pa", h.youngs_modulus_pa, 1e3, 1e12, "a Young's modulus in Pa in [1e3, 1e12]");
    h.poisson_ratio = r.in_range("poisson_ratio", h.poisson_ratio, 0.0, 0.49, "a Poisson ratio in [0, 0.49]");
    if (!r.has("rolling_resistance")) return;
    const JsonReader rr = r.object("rolling_resistance");
    const std::string model = rr.choice("model", "none", {"none", "constant", "epsd"});
    h.rolling = model == "constant" ? RollingModel::constant
                : model == "epsd"   ? RollingModel::epsd
                                    : RollingModel::none;
    h.rolling_friction_pp = rr.in_range("friction_pp", 0.0, 0.0, 1.0, "a rolling friction coefficient in [0, 1]");
    h.rolling_friction_pw = rr.in_range("friction_pw", 0.0, 0.0, 1.0, "a rolling friction coefficient in [0, 1]");
    h.rolling_damping_ratio = rr.in_range("damping_ratio", h.rolling_damping_ratio, 0.0, 1.0,
                                          "a ratio to critical damping of the rolling spring in [0, 1]");
    if (h.rolling == RollingModel::none && (h.rolling_friction_pp > 0 || h.rolling_friction_pw > 0))
        rr.fail("model", "\"constant\" or \"epsd\" when a rolling friction is given");
    if (h.rolling != RollingModel::none && h.rolling_friction_pp == 0 && h.rolling_friction_pw == 0)
        rr.fail("friction_pp", "a rolling friction above 0 for the " + model + " model");
    rr.reject_unknown_keys();
}

void parse_contact(const JsonReader& r, ContactSpec& c) {
    const std::string law = r.choice("law", "linear_dashpot", {"linear_dashpot", "hertz_mindlin"});
    c.law = law == "hertz_mindlin" ? ContactLaw::hertz_mindlin : ContactLaw::linear_dashpot;
    parse_shared_contact(r, c);
    if (c.law == ContactLaw::hertz_mindlin) {
        c.stiffness_n_m.reset();
        parse_hertz_mindlin(r, c);
    } else {
        for (const char* key : {"youngs_modulus_pa", "poisson_ratio", "rolling_resistance"})
            if (r.has(key))
                r.fail(key,
                       "no such key for contact.law \"linear_dashpot\" (set contact.law to \"hertz_mindlin\" for "
                       "it)");
        parse_linear_dashpot(r, c);
    }
    r.reject_unknown_keys();
}

void parse_time(const JsonReader& r, TimeSpec& t) {
    bool has_n = r.has("steps_per_contact"), has_dt = r.has("dt_s");
    if (has_n && has_dt) r.fail("dt_s", "either time.steps_per_contact or time.dt_s, not both");
    if (has_dt) {
        t.steps_per_contact.reset();
        t.dt_s = r.in_range("dt_s", 1.0, 1e-12, 1.0, "a time step in seconds in [1e-12, 1]");
    } else {
        t.steps_per_contact = r.in_range("steps_per_contact", *t.steps_per_contact, 5.0, 10000.0,
                                         "a number of steps per contact time in [5, 10000]");
    }
    r.reject_unknown_keys();
}

void parse_renders(const JsonReader& out, std::vector<RenderRequest>& renders) {
    const auto& list = out.raw("renders");
    if (!list.is_array())
        out.fail("renders", "an array of render requests, e.g. [{\"view\": \"endcap\", \"video\": true}]");
    for (std::size_t i = 0; i < list.size(); ++i) {
        JsonReader r(list[i], out.path_of("renders") + "[" + std::to_string(i) + "]");
        RenderRequest q;
        q.view = r.choice("view", q.view, render_view_names());
        for (const char* key : {"width_px", "height_px"}) {
            const auto v = r.unsigned_integer(key, key[0] == 'w' ? q.width_px : q.height_px);
            if (v < 16 || v > 8192) r.fail(key, "a whole number of pixels in [16, 8192]");
            (key[0] == 'w' ? q.width_px : q.height_px) = int(v);
        }
        if (q.width_px % 2 || q.height_px % 2) {
            if (r.boolean("video", false))
                r.fail(q.width_px % 2 ? "width_px" : "height_px",
                       "an even number of pixels (H.264 video needs even sizes)");
        }
        q.images = r.choice("images", q.images, {"every", "last", "none"});
        q.video = r.boolean("video", q.video);
        q.fps = r.in_range("fps", q.fps, 0.1, 240, "frames per second in [0.1, 240]");
        q.caption = r.boolean("caption", q.caption);
        if (q.images == "none" && !q.video)
            r.fail("images", "\"every\" or \"last\" when video is false (else nothing is made)");
        r.reject_unknown_keys();
        renders.push_back(q);
    }
}

void parse_windows(const JsonReader& an, const PhaseSpec& phases, std::vector<AnalysisWindow>& windows) {
    const auto& list = an.raw("windows");
    if (!list.is_array())
        an.fail("windows", "an array of measurement windows, e.g. [{\"name\": \"measure_2rev\", \"window_rev\": 2}]");
    for (std::size_t i = 0; i < list.size(); ++i) {
        JsonReader r(list[i], an.path_of("windows") + "[" + std::to_string(i) + "]");
        AnalysisWindow w;
        w.name = r.string("name", "");
        const bool plain =
            !w.name.empty() &&
            w.name.find_first_not_of("abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ0123456789._-") ==
                std::string::npos;
        if (!plain || w.name[0] == '.')
            r.fail("name", "a file name of letters, digits, '.', '_' and '-' (its results go to windows/<name>.json)");
        for (const auto& other : windows)
            if (other.name == w.name) r.fail("name", "a name no other window has");
        w.skip_rev = r.non_negative("skip_rev", w.skip_rev);
        w.window_rev = r.non_negative("window_rev", w.window_rev);
        w.slice_width_m = r.non_negative("slice_width_m", w.slice_width_m);
        const double span = w.skip_rev + w.window_rev;
        if (span > phases.measure_rev * (1 + 1e-9) || (w.window_rev == 0 && w.skip_rev >= phases.measure_rev)) {
            char expected[200];
            std::snprintf(expected, sizeof expected,
                          "a window inside the measurement: skip_rev + window_rev at most phases.measure_rev = %g "
                          "(and skip_rev below it)",
                          phases.measure_rev);
            r.fail(w.window_rev > 0 ? "window_rev" : "skip_rev", expected);
        }
        r.reject_unknown_keys();
        windows.push_back(w);
    }
}

void parse_particles(const JsonReader& top, std::vector<ExplicitParticle>& out) {
    const auto& list = top.raw("particles");
    if (!list.is_array()) top.fail("particles", "an array of {\"position_m\", \"velocity_m_s\", \"diameter_m\"}");
    if (list.empty()) top.fail("particles", "at least one particle (leave the key out to fill the drum)");
    for (std::size_t i = 0; i < list.size(); ++i) {
        JsonReader p(list[i], "particles[" + std::to_string(i) + "]");
        ExplicitParticle e;
        if (!p.has("position_m")) p.fail("position_m", "a position [x, y, z] in metres");
        e.position_m = p.vec3("position_m", {});
        e.velocity_m_s = p.vec3("velocity_m_s", {});
        if (!p.has("diameter_m")) p.fail("diameter_m", "a diameter in metres");
        e.diameter_m = p.positive("diameter_m", 0.0);
        p.reject_unknown_keys();
        out.push_back(e);
    }
}

// A number as the scene would write it: full precision, shortest form (1e-300, not 0.000000).
std::string num(double v) { return nlohmann::json(v).dump(); }

void check_geometry(const Scene& s) {
    const double d_max = s.explicit_particles() ? 0.0 : s.grains.max_diameter_m();
    double d_big = d_max;
    for (const auto& p : s.particles) d_big = std::max(d_big, p.diameter_m);
    if (s.drum.length_m < 2.0 * d_big)
        throw ConfigError("drum.length_m = " + num(s.drum.length_m) +
                          ": expected at least two of the largest grain diameters (" + num(2 * d_big) + " m)");
    if (d_big > s.drum.radius_m)
        throw ConfigError("drum.radius_m = " + num(s.drum.radius_m) +
                          ": expected a radius larger than the largest grain diameter (" + num(d_big) + " m)");
    for (std::size_t i = 0; i < s.particles.size(); ++i) {
        const auto& p = s.particles[i];
        double r = 0.5 * p.diameter_m;
        double rxy = std::hypot(p.position_m.x, p.position_m.y);
        const bool z_out = s.drum.periodic_axis ? (p.position_m.z < 0 || p.position_m.z >= s.drum.length_m)
                                                : (p.position_m.z - r < 0 || p.position_m.z + r > s.drum.length_m);
        if (rxy + r > s.drum.radius_m || z_out)
            throw ConfigError(
                "particles[" + std::to_string(i) + "].position_m = " + describe_value(vec_json(p.position_m)) +
                ": expected a grain wholly inside the drum (0 <= z -/+ r <= L, or 0 <= z < L on a periodic axis; "
                "sqrt(x^2+y^2) + r <= R)");
    }
}

// The slices and columns the angle meter will cut the bed into, against the grains and the
// drum as modelled, so that no setting yields a degenerate answer (one slice standing for end
// cap and middle alike, a vector sized by L / 1e-300) long after the run has started.
void check_slice_width(const std::string& key, double w, double d, const Scene& s) {
    const double L = s.drum.length_m;
    if (w < 0.5 * d)
        throw ConfigError(key + " = " + num(w) + ": expected a slice at least half a mean grain diameter wide (>= " +
                          num(0.5 * d) + " m); a narrower slice holds too few grain centres to find a surface");
    const AnalysisSpec& a = s.analysis;
    if (s.drum.periodic_axis) return;  // a slab's one slice is the slab: its middle, with no caps
    if (w > L)
        throw ConfigError(key + " = " + num(w) + ": expected at most the modelled drum length (" + num(L) + " m)");
    if (!a.enabled) return;
    const int slices = int(std::floor(L / w + 1e-9));
    // The angle meter keeps the end-cap slices out of the middle (analysis/angle_meter.cpp):
    // with fewer slices than this, there is no middle apart from them.
    const int needed = least_slices(s.drum.mirror_axis, false);
    if (slices < needed)
        throw ConfigError(key + " = " + num(w) + ": a drum modelled " + num(L) + " m long (" +
                          (s.drum.mirror_axis ? "half a drum" : "the whole drum") + ") cuts into " +
                          std::to_string(slices) +
                          " slice(s) of this width, so its middle would be its end-cap slice; " + "expected at least " +
                          std::to_string(needed) + " slices: a slice width at most " + num(L / needed) +
                          " m, or a longer drum.length_m");
}

// The phases; returns whether the run length is accuracy-driven (phases.length "accuracy":
// transient_rev and measure_rev are then floors, the *_max_rev keys ceilings).
bool parse_phases(const JsonReader& ph, PhaseSpec& p) {
    p.settle_max_s = ph.in_range("settle_max_s", p.settle_max_s, 0.0, 1e6, "seconds in [0, 1e6]");
    p.settle_rms_speed_m_s =
        ph.in_range("settle_rms_speed_m_s", p.settle_rms_speed_m_s, 0.0, 1e3, "a speed in m/s in [0, 1000]");
    p.transient_rev = ph.in_range("transient_rev", p.transient_rev, 0.0, 1e6, "revolutions in [0, 1e6]");
    p.measure_rev = ph.in_range("measure_rev", p.measure_rev, 0.0, 1e6, "revolutions in [0, 1e6]");
    const bool accuracy = ph.choice("length", "fixed", {"fixed", "accuracy"}) == "accuracy";
    for (const char* key : {"transient_max_rev", "measure_max_rev"})
        if (!accuracy && ph.has(key))
            ph.fail(key, std::string("no ceiling in a run of fixed length (phases.length \"fixed\"); set "
                                     "phases.length to \"accuracy\" for a run that ends when its errors are reached"));
    if (accuracy) {
        // Defaults: room for a transient four times the floor, a measurement six times.
        p.transient_max_rev =
            ph.in_range("transient_max_rev", std::max(3.0, 4 * p.transient_rev), 0.0, 1e6, "revolutions in [0, 1e6]");
        p.measure_max_rev =
            ph.in_range("measure_max_rev", std::max(6.0, 6 * p.measure_rev), 0.0, 1e6, "revolutions in [0, 1e6]");
        if (p.transient_max_rev < p.transient_rev)
            ph.fail("transient_max_rev", "a ceiling at least phases.transient_rev = " + num(p.transient_rev) +
                                             " (the floor of an accuracy-driven transient)");
        if (p.measure_max_rev < p.measure_rev || p.measure_max_rev <= 0)
            ph.fail("measure_max_rev", "a ceiling above 0 and at least phases.measure_rev = " + num(p.measure_rev) +
                                           " (the floor of an accuracy-driven measurement)");
    }
    ph.reject_unknown_keys();
    return accuracy;
}

// The errors an accuracy-driven run stops on (the preset supplies them where the scene does not).
void parse_targets(const JsonReader& an, const JsonReader& ph, bool accuracy, AnalysisSpec& a) {
    for (const char* key : {"target_error_deg", "target_error_endcap_deg", "target_error_zeta_rel"})
        if (!accuracy && an.has(key))
            an.fail(key, std::string("no target in a run of fixed length; set ") + ph.path_of("length") +
                             " to \"accuracy\" for a run that ends when its errors are reached");
    if (!accuracy) return;
    if (!a.enabled) an.fail("enabled", "the analysis on in an accuracy-driven run (its errors decide its length)");
    a.target_error_deg = an.in_range("target_error_deg", 0.3, 1e-3, 45.0, "an error in degrees in [0.001, 45]");
    a.target_error_endcap_deg = an.in_range("target_error_endcap_deg", 0.0, 0.0, 45.0,
                                            "an error in degrees in [0, 45] (0: analysis.target_error_deg)");
    if (a.target_error_endcap_deg > 0 && a.target_error_endcap_deg < 1e-3)
        an.fail("target_error_endcap_deg", "0 (the angles' target) or an error in degrees in [0.001, 45]");
    a.target_error_zeta_rel =
        an.in_range("target_error_zeta_rel", 0.0, 0.0, 10.0, "a relative error in [0, 10] (0: zeta not targeted)");
}

void check_analysis(const Scene& s) {
    double d = s.grains.diameter_m;
    if (s.explicit_particles()) {
        d = 0;
        for (const auto& p : s.particles) d += p.diameter_m / double(s.particles.size());
    }
    const AnalysisSpec& a = s.analysis;
    const double w =
        a.slice_width_m > 0
            ? a.slice_width_m
            : default_slice_width_m(d, s.drum.length_m, least_slices(s.drum.mirror_axis, s.drum.periodic_axis));
    check_slice_width("analysis.slice_width_m", w, d, s);
    for (std::size_t k = 0; k < a.windows.size(); ++k)
        if (a.windows[k].slice_width_m > 0)
            check_slice_width("analysis.windows[" + std::to_string(k) + "].slice_width_m", a.windows[k].slice_width_m,
                              d, s);
    const double c = a.column_width_m > 0 ? a.column_width_m : default_column_width_m(d);
    const double widest = 2 * s.drum.radius_m / 5;
    if (c < 0.25 * d || c > widest)
        throw ConfigError("analysis.column_width_m = " + num(c) + ": expected a column at least a quarter of a mean " +
                          "grain diameter wide (" + num(0.25 * d) + " m) and at most 2 R / 5 (" + num(widest) +
                          " m: a surface line needs at least 5 columns across the drum)");
}

}  // namespace

Scene parse_scene(const nlohmann::json& given) {
    Scene s;
    nlohmann::json document = given;
    s.preset = apply_preset(document);
    s.material = apply_material(document);
    JsonReader top(document, "");
    top.string("$schema", "");  // an editor's pointer to configs/schema/scene.schema.json
    top.string("preset", s.preset);
    top.string("material", s.material);
    s.name = top.string("name", s.name);
    s.seed = top.unsigned_integer("seed", s.seed);
    const std::string axial_boundary = parse_drum(top.object("drum"), s.drum);
    parse_grains(top.object("grains"), s.grains);
    parse_contact(top.object("contact"), s.contact);
    // A vector, or a magnitude pointing down (-y): what a sweep over g wants to say.
    if (top.has("gravity_m_s2") && top.raw("gravity_m_s2").is_number())
        s.gravity_m_s2 = {0.0, -top.in_range("gravity_m_s2", 0.0, 0.0, 1e5, "a magnitude in m/s^2 in [0, 1e5]"), 0.0};
    else
        s.gravity_m_s2 = top.vec3("gravity_m_s2", s.gravity_m_s2);
    if (!(std::abs(s.gravity_m_s2.x) <= 1e5 && std::abs(s.gravity_m_s2.y) <= 1e5 && std::abs(s.gravity_m_s2.z) <= 1e5))
        top.fail("gravity_m_s2", "components in m/s^2 in [-1e5, 1e5]");
    parse_time(top.object("time"), s.time);

    bool has_particles = top.has("particles");
    if (has_particles) {
        if (top.has("fill")) top.fail("fill", "no fill settings in a scene that lists its particles");
        parse_particles(top, s.particles);
        s.phases.settle_max_s = 0.0;  // explicit scenes start as given
    } else {
        JsonReader f = top.object("fill");
        s.fill.fraction = f.in_range("fraction", s.fill.fraction, 1e-6, 1.0, "a fill fraction in (0, 1]");
        s.fill.packing_fraction =
            f.in_range("packing_fraction", s.fill.packing_fraction, 0.05, 0.74, "a solid fraction in [0.05, 0.74]");
        s.fill.from_bed = f.string("from_bed", "");
        f.reject_unknown_keys();
    }

    const JsonReader ph = top.object("phases");
    const bool accuracy = parse_phases(ph, s.phases);

    JsonReader out = top.object("output");
    s.output.snapshot_interval_s =
        out.in_range("snapshot_interval_s", s.output.snapshot_interval_s, 0.0, 1e6, "seconds in [0, 1e6]");
    s.output.snapshots = out.boolean("snapshots", s.output.snapshots);
    s.output.settled_bed = out.boolean("settled_bed", s.output.settled_bed);
    if (out.has("renders")) parse_renders(out, s.output.renders);
    out.reject_unknown_keys();

    JsonReader an = top.object("analysis");
    s.analysis.slice_width_m = an.non_negative("slice_width_m", s.analysis.slice_width_m);
    s.analysis.column_width_m = an.non_negative("column_width_m", s.analysis.column_width_m);
    s.analysis.chord_fraction = an.in_range("chord_fraction", s.analysis.chord_fraction, 0.1, 1.0,
                                            "a fraction of the surface chord in [0.1, 1]");
    s.analysis.s_shape_threshold_deg = an.in_range("s_shape_threshold_deg", s.analysis.s_shape_threshold_deg, 0.1, 45.0,
                                                   "a slope difference in degrees in [0.1, 45]");
    s.analysis.enabled = an.boolean("enabled", s.analysis.enabled);
    const bool needs_given = parse_needs(an, s.analysis);
    if (an.has("windows")) parse_windows(an, s.phases, s.analysis.windows);
    parse_targets(an, ph, accuracy, s.analysis);
    an.reject_unknown_keys();

    top.reject_unknown_keys();

    resolve_axial_boundary(s, axial_boundary, needs_given);

    check_geometry(s);
    check_analysis(s);
    return s;
}

std::pair<std::string, nlohmann::json> parse_assignment(const std::string& assignment) {
    auto eq = assignment.find('=');
    if (eq == std::string::npos || eq == 0)
        throw ConfigError("--set " + assignment + ": expected KEY.PATH=VALUE, e.g. phases.measure_rev=0.5");
    const std::string text = assignment.substr(eq + 1);
    nlohmann::json value;
    if (!text.empty() && (text[0] == '[' || text[0] == '{'))
        return {assignment.substr(0, eq), parse_json_text(text, "--set " + assignment.substr(0, eq))};  // depth-capped
    try {
        value = nlohmann::json::parse(text);
    } catch (const nlohmann::json::parse_error&) {
        value = text;  // a bare word is a string
    } catch (const nlohmann::json::exception&) {
        throw ConfigError("--set " + assignment + ": expected a JSON value (a number within the range of a double)");
    }
    return {assignment.substr(0, eq), value};
}

void apply_override(nlohmann::json& document, const std::string& assignment) {
    const auto [path, value] = parse_assignment(assignment);
    try {
        set_path(document, path, value);
    } catch (const ConfigError& e) {
        throw ConfigError("--set " + assignment + ": " + e.what());
    }
}

nlohmann::json load_scene_document(const std::string& path, const std::vector<std::string>& overrides) {
    try {
        nlohmann::json document = read_json_file(path);
        for (const auto& o : overrides) apply_override(document, o);
        parse_scene(document);
        return document;
    } catch (const ConfigError& e) {
        std::string what = e.what();
        if (what.rfind(path, 0) == 0) throw;
        throw ConfigError(path + ": " + what);
    }
}

const char* axial_boundary_name(const DrumSpec& drum) {
    return drum.periodic_axis ? "periodic" : drum.mirror_axis ? "mirror" : "caps";
}

namespace {
// The paper's law echoes as it always has (no "law" key: its scenes keep their hashes).
nlohmann::json contact_json(const ContactSpec& contact) {
    nlohmann::json c = {{"restitution_pp", contact.restitution_pp},
                        {"restitution_pw", contact.restitution_pw},
                        {"friction_pp", contact.friction_pp},
                        {"friction_pw", contact.friction_pw}};
    if (contact.law == ContactLaw::hertz_mindlin) {
        const HertzMindlinSpec& h = contact.hertz;
        c["law"] = "hertz_mindlin";
        c["youngs_modulus_pa"] = h.youngs_modulus_pa;
        c["poisson_ratio"] = h.poisson_ratio;
        if (h.rolling != RollingModel::none)
            c["rolling_resistance"] = {{"model", h.rolling == RollingModel::constant ? "constant" : "epsd"},
                                       {"friction_pp", h.rolling_friction_pp},
                                       {"friction_pw", h.rolling_friction_pw},
                                       {"damping_ratio", h.rolling_damping_ratio}};
        return c;
    }
    c["tangential_damping_ratio"] = contact.tangential_damping_ratio;
    c["normal_to_wall_spring_ratio"] = contact.normal_to_wall_spring_ratio;
    if (contact.stiffness_n_m) c["stiffness_n_m"] = *contact.stiffness_n_m;
    if (contact.contact_time_s) c["contact_time_s"] = *contact.contact_time_s;
    return c;
}
}  // namespace

nlohmann::json scene_to_json(const Scene& s) {
    nlohmann::json j;
    j["name"] = s.name;
    j["preset"] = s.preset;
    if (!s.material.empty()) j["material"] = s.material;  // its values are echoed below, as resolved
    j["seed"] = s.seed;
    // The boundary as modelled ("auto" resolved), so that the resolved scene reads back the same.
    j["drum"] = {{"radius_m", s.drum.radius_m},
                 {"length_m", s.drum.length_m},
                 {"omega_rpm", s.drum.omega_rpm},
                 {"axial_boundary", axial_boundary_name(s.drum)}};
    nlohmann::json spread = {{"type", "none"}};
    if (s.grains.spread == SpreadType::uniform) spread = {{"type", "uniform"}, {"half_width_m", s.grains.half_width_m}};
    if (s.grains.spread == SpreadType::normal)
        spread = {{"type", "normal"}, {"std_m", s.grains.std_m}, {"truncate_sigma", s.grains.truncate_sigma}};
    j["grains"] = {{"diameter_m", s.grains.diameter_m}, {"density_kg_m3", s.grains.density_kg_m3}, {"spread", spread}};
    j["contact"] = contact_json(s.contact);
    j["gravity_m_s2"] = vec_json(s.gravity_m_s2);
    nlohmann::json t = nlohmann::json::object();
    if (s.time.steps_per_contact) t["steps_per_contact"] = *s.time.steps_per_contact;
    if (s.time.dt_s) t["dt_s"] = *s.time.dt_s;
    j["time"] = t;
    if (s.explicit_particles()) {
        nlohmann::json list = nlohmann::json::array();
        for (const auto& p : s.particles)
            list.push_back({{"position_m", vec_json(p.position_m)},
                            {"velocity_m_s", vec_json(p.velocity_m_s)},
                            {"diameter_m", p.diameter_m}});
        j["particles"] = list;
    } else {
        j["fill"] = {{"fraction", s.fill.fraction},
                     {"packing_fraction", s.fill.packing_fraction},
                     {"from_bed", s.fill.from_bed}};
    }
    j["phases"] = {{"settle_max_s", s.phases.settle_max_s},
                   {"settle_rms_speed_m_s", s.phases.settle_rms_speed_m_s},
                   {"transient_rev", s.phases.transient_rev},
                   {"measure_rev", s.phases.measure_rev}};
    if (s.phases.accuracy_driven()) {  // absent at fixed lengths: older scenes keep their hashes
        j["phases"]["length"] = "accuracy";
        j["phases"]["transient_max_rev"] = s.phases.transient_max_rev;
        j["phases"]["measure_max_rev"] = s.phases.measure_max_rev;
    }
    j["analysis"] = {{"slice_width_m", s.analysis.slice_width_m},
                     {"column_width_m", s.analysis.column_width_m},
                     {"chord_fraction", s.analysis.chord_fraction},
                     {"s_shape_threshold_deg", s.analysis.s_shape_threshold_deg},
                     {"enabled", s.analysis.enabled}};
    nlohmann::json needs = nlohmann::json::array();
    if (s.analysis.needs_theta_middle) needs.push_back("theta_middle");
    if (s.analysis.needs_theta_endcap) needs.push_back("theta_endcap");
    if (s.analysis.needs_profile) needs.push_back("profile");
    if (s.analysis.needs_both_caps) needs.push_back("both_caps");
    if (!needs.empty()) j["analysis"]["needs"] = needs;
    if (s.phases.accuracy_driven()) {
        j["analysis"]["target_error_deg"] = s.analysis.target_error_deg;
        j["analysis"]["target_error_zeta_rel"] = s.analysis.target_error_zeta_rel;
        if (s.analysis.target_error_endcap_deg > 0)
            j["analysis"]["target_error_endcap_deg"] = s.analysis.target_error_endcap_deg;
    }
    if (!s.analysis.windows.empty()) {  // absent when empty: older scenes keep their hashes
        nlohmann::json list = nlohmann::json::array();
        for (const auto& w : s.analysis.windows)
            list.push_back({{"name", w.name},
                            {"skip_rev", w.skip_rev},
                            {"window_rev", w.window_rev},
                            {"slice_width_m", w.slice_width_m}});
        j["analysis"]["windows"] = list;
    }
    j["output"] = {{"snapshot_interval_s", s.output.snapshot_interval_s},
                   {"snapshots", s.output.snapshots},
                   {"settled_bed", s.output.settled_bed}};
    if (!s.output.renders.empty()) {
        nlohmann::json list = nlohmann::json::array();
        for (const auto& q : s.output.renders)
            list.push_back({{"view", q.view},
                            {"width_px", q.width_px},
                            {"height_px", q.height_px},
                            {"images", q.images},
                            {"video", q.video},
                            {"fps", q.fps},
                            {"caption", q.caption}});
        j["output"]["renders"] = list;
    }
    return j;
}

std::string hash_hex(const std::string& text) {
    std::uint64_t h = 1469598103934665603ULL;
    for (unsigned char ch : text) {
        h ^= ch;
        h *= 1099511628211ULL;
    }
    char buf[17];
    std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(h));
    return buf;
}

std::string scene_hash(const Scene& scene) { return hash_hex(scene_to_json(scene).dump()); }

}  // namespace repose
