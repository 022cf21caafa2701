#include "angle_meter.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>
#include <stdexcept>

#include "analysis/profile_fit.hpp"
#include "analysis/statistics.hpp"
#include "analysis/wall_slip.hpp"

namespace repose {

void AngleMeter::ensure_slices(const Snapshot& s) {
    if (slices_ > 0) return;
    length_m_ = s.drum_length_m;
    radius_m_ = s.drum_radius_m;
    slices_ = std::max(1, int(std::floor(length_m_ / spec_.slice_width_m + 1e-9)));
    series_.assign(slices_, {});
    members_.assign(slices_, {});
    profile_bin_m_ = spec_.slice.column_width_m;
    profile_bins_ = int(std::ceil(2 * radius_m_ / profile_bin_m_));
}

void AngleMeter::on_snapshot(const Snapshot& s) {
    ensure_slices(s);
    times_.push_back(s.time_s);
    // One pass sorts the grains into slices; grains touching (or pressed into) a cap
    // belong to the end slice.
    for (auto& m : members_) m.clear();
    const double per_slice = slices_ / length_m_;
    double cx = 0, cy = 0, mass = 0;
    for (std::size_t i = 0; i < s.size(); ++i) {
        int k = std::clamp(int(std::floor(s.position_m[i].z * per_slice)), 0, slices_ - 1);
        members_[k].push_back(std::uint32_t(i));
        const double m = s.diameter_m[i] * s.diameter_m[i] * s.diameter_m[i];
        cx += m * s.position_m[i].x, cy += m * s.position_m[i].y, mass += m;
    }
    bed_centroid_over_r_.push_back(mass > 0 ? std::hypot(cx, cy) / mass / radius_m_ : 0.0);
    wall_speed_ratio_.push_back(wall_speed_ratio(s).ratio);
    for (int k = 0; k < slices_; ++k) {
        SliceAngle a = measure_slice(s, members_[k], spec_.slice);
        SliceSeries& ser = series_[k];
        ++ser.seen;
        if (ser.surface_sum.empty())
            ser.surface_sum.assign(profile_bins_, 0.0), ser.surface_count.assign(profile_bins_, 0.0);
        for (const auto& [across, height] : a.surface) {
            int bin = int(std::floor((across + radius_m_) / profile_bin_m_));
            if (bin >= 0 && bin < profile_bins_) {
                ser.surface_sum[bin] += height;
                ser.surface_count[bin] += 1;
            }
        }
        if (!a.valid) continue;
        ++ser.valid;
        ser.s_shaped += a.s_shaped;
        ser.theta.push_back(a.theta_deg);
        ser.theta_err.push_back(a.theta_err_deg);
        ser.centroid.push_back(a.theta_centroid_deg);
        ser.steeper.push_back(a.theta_steeper_deg);
    }
}

namespace {

struct Estimate {
    double value = NAN, error = NAN;
    int samples = 0;
};

// Mean over a group of slices per snapshot first (they are correlated), then blocking.
Estimate group_average(const std::vector<std::vector<double>>& per_slice,
                       const std::vector<std::vector<double>>& fit_err) {
    std::size_t n = per_slice.empty() ? 0 : per_slice[0].size();
    for (const auto& v : per_slice) n = std::min(n, v.size());
    Estimate e;
    if (n == 0) return e;
    std::vector<double> combined(n, 0.0);
    double fit_error = 0;
    for (std::size_t k = 0; k < per_slice.size(); ++k)
        for (std::size_t t = 0; t < n; ++t) {
            combined[t] += per_slice[k][t] / double(per_slice.size());
            fit_error += fit_err[k][t] * fit_err[k][t];
        }
    BlockAverage b = block_average(combined);
    e.value = b.mean;
    e.samples = int(n);
    // One snapshot has no time spread: fall back to the line fits' own errors.
    e.error = n >= 2 ? b.error : std::sqrt(fit_error) / double(per_slice.size());
    return e;
}

nlohmann::json estimate_json(const Estimate& e) {
    return {{"value", std::isfinite(e.value) ? nlohmann::json(e.value) : nlohmann::json(nullptr)},
            {"err", std::isfinite(e.error) ? nlohmann::json(e.error) : nlohmann::json(nullptr)},
            {"samples", e.samples}};
}

// The mean of a series' finite samples with its blocking error (none from one sample): the
// wall speed, which a run resumed from an older build's checkpoint has for its later
// snapshots only.
Estimate finite_average(const std::vector<double>& series) {
    std::vector<double> measured;
    for (double r : series)
        if (std::isfinite(r)) measured.push_back(r);
    Estimate e;
    if (measured.empty()) return e;
    const BlockAverage b = block_average(measured);
    e.value = b.mean, e.samples = b.samples;
    e.error = measured.size() >= 2 ? b.error : NAN;
    return e;
}

nlohmann::json wall_slip_json(const Estimate& speed, std::size_t snapshots) {
    nlohmann::json out = {{"speed_ratio", estimate_json(speed)},
                          {"snapshots", snapshots},
                          {"definition",
                           "the grains touching the cylinder wall: their speed along the drum's rotation over the "
                           "speed they would have turning rigidly with it (1: carried by the wall; 0: at rest)"}};
    if (std::size_t(speed.samples) < snapshots)
        out["note"] = std::to_string(snapshots - std::size_t(speed.samples)) + " of " + std::to_string(snapshots) +
                      " snapshots have no wall speed (no grain at the wall, a drum at rest, or a checkpoint of an "
                      "earlier build)";
    return out;
}

}  // namespace

// The middle: the slices whose centres lie within 1.5 slice widths of L/2 (of the mirror
// plane for half a drum), never an end cap's own slice, except in a periodic slab (no caps).
bool AngleMeter::in_middle(int k, double z, double middle_z, double width) const {
    const bool cap = !spec_.periodic && ((k == 0 && slices_ >= (spec_.mirror ? 2 : 3)) ||
                                         (!spec_.mirror && k == slices_ - 1 && slices_ >= 3));
    return !cap && (std::abs(z - middle_z) <= 1.5 * width || slices_ <= 2);
}

// The per-snapshot mean of some slices' angles, as group_average combines them.
std::vector<double> AngleMeter::mean_series(const std::vector<int>& slices) const {
    std::size_t n = slices.empty() ? 0 : series_[slices.front()].theta.size();
    for (int k : slices) n = std::min(n, series_[k].theta.size());
    std::vector<double> out(n, 0.0);
    for (int k : slices)
        for (std::size_t t = 0; t < n; ++t) out[t] += series_[k].theta[t] / double(slices.size());
    return out;
}

std::vector<double> AngleMeter::middle_series() const {
    if (slices_ == 0) return {};
    const double width = length_m_ / slices_;
    const double middle_z = spec_.mirror ? length_m_ : 0.5 * length_m_;
    std::vector<int> mid;
    for (int k = 0; k < slices_; ++k)
        if (in_middle(k, (k + 0.5) * width, middle_z, width)) mid.push_back(k);
    return mean_series(mid);
}

std::vector<double> AngleMeter::endcap_series() const {
    if (slices_ == 0) return {};
    if (slices_ > 1 && !spec_.mirror) return mean_series({0, slices_ - 1});
    return mean_series({0});
}

namespace {

// The regime of a bed: centrifugal (no free surface), ill-defined (too few surface columns or
// too noisy a line), slipping (the wall does not carry the bed), S-shaped or flat; each but
// the last two with its warning.
std::string regime_of(double centroid_r, double mid_valid, double median_fit_err, double slip_ratio, int mid_seen,
                      int mid_s_shaped, nlohmann::json& warnings) {
    std::string regime = "flat";
    if (centroid_r < 0.2) {
        regime = "centrifugal";
        char buf[240];
        std::snprintf(buf, sizeof buf,
                      "the bed is carried round the wall (its centroid is %.2f R from the axis): there is no "
                      "free surface, and the angles mean nothing",
                      centroid_r);
        warnings.push_back(buf);
    } else if (mid_valid < 0.5) {
        regime = "ill-defined";
        warnings.push_back(
            "fewer than half the middle-slice snapshots had 5 surface columns: the angle is ill-defined "
            "(too few grains across the drum, or no free surface)");
    } else if (median_fit_err > 5.0) {
        // A line through a handful of columns of big grains: its own error says it is noise.
        regime = "ill-defined";
        char buf[240];
        std::snprintf(buf, sizeof buf,
                      "the middle slices' surface lines have a median error of %.1f degrees (> 5): too few "
                      "grains across the drum to define an angle",
                      median_fit_err);
        warnings.push_back(buf);
    } else if (slip_ratio < kSlippingSpeedRatio) {
        // The wall does not carry the bed: it slides back against the wall, and the angle it
        // stands at is set by the wall's friction, not the dynamic angle of a bed in rotation.
        regime = "slipping";
        char buf[240];
        std::snprintf(buf, sizeof buf,
                      "the bed slips at the cylinder wall (its grains there move at %.2f of the wall's speed, "
                      "under %.1f): the angle is that of a slipping bed, not a dynamic angle of repose",
                      slip_ratio, kSlippingSpeedRatio);
        warnings.push_back(buf);
    } else if (mid_seen > 0 && 2 * mid_s_shaped > mid_seen) {
        regime = "S-shaped";
    }
    return regime;
}

}  // namespace

AngleMeter::SliceProfile AngleMeter::slice_profile(double width) const {
    SliceProfile p;
    for (int k = 0; k < slices_; ++k) {
        const SliceSeries& s = series_[k];
        p.z.push_back((k + 0.5) * width);
        p.valid_fraction.push_back(double(s.valid) / std::max(1, s.seen));
        if (s.theta.empty()) {
            p.theta.push_back(NAN), p.err.push_back(NAN), p.centroid.push_back(NAN), p.centroid_err.push_back(NAN);
            continue;
        }
        Estimate t = group_average({s.theta}, {s.theta_err});
        Estimate c = group_average({s.centroid}, {std::vector<double>(s.centroid.size(), 0.0)});
        p.theta.push_back(t.value);
        p.err.push_back(t.error);
        p.centroid.push_back(c.value);
        p.centroid_err.push_back(c.error);
        if (p.valid_fraction.back() >= 0.5 && t.error > 0) p.fit_points.push_back({p.z.back(), t.value, t.error});
    }
    return p;
}

nlohmann::json AngleMeter::profile_json(const SliceProfile& p) const {
    std::vector<double> smooth, smooth_err;
    smooth_neighbours(p.theta, p.err, smooth, smooth_err);
    nlohmann::json raw = nlohmann::json::array(), smoothed = nlohmann::json::array();
    auto num = [](double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr); };
    for (int k = 0; k < slices_; ++k) {
        raw.push_back({{"z_m", p.z[k]},
                       {"theta_deg", num(p.theta[k])},
                       {"err_deg", num(p.err[k])},
                       {"theta_centroid_deg", num(p.centroid[k])},
                       {"err_centroid_deg", num(p.centroid_err[k])},
                       {"valid_fraction", p.valid_fraction[k]}});
        smoothed.push_back({{"z_m", p.z[k]}, {"theta_deg", num(smooth[k])}, {"err_deg", num(smooth_err[k])}});
    }
    return {{"raw", raw}, {"smoothed", smoothed}};
}

// End caps: the slice at each cap, and their per-snapshot mean.
nlohmann::json AngleMeter::endcap_json() const {
    const SliceSeries &first = series_.front(), &last = series_.back();
    Estimate cap0 = group_average({first.theta}, {first.theta_err});
    Estimate cap1 = group_average({last.theta}, {last.theta_err});
    Estimate caps = slices_ > 1 && !spec_.mirror
                        ? group_average({first.theta, last.theta}, {first.theta_err, last.theta_err})
                        : cap0;
    nlohmann::json endcap = estimate_json(caps);
    endcap["cap_z0"] = estimate_json(cap0);
    endcap["cap_zL"] = spec_.mirror ? nlohmann::json(nullptr) : estimate_json(cap1);
    return endcap;
}

nlohmann::json AngleMeter::results() const {
    nlohmann::json out;
    out["snapshots"] = times_.size();
    out["slices"] = slices_;
    out["slice_width_m"] = slices_ ? length_m_ / slices_ : 0.0;
    nlohmann::json warnings = nlohmann::json::array();
    if (times_.empty()) {
        out["regime"] = "no data";
        warnings.push_back("no snapshots were measured");
        out["warnings"] = warnings;
        return out;
    }
    const double width = length_m_ / slices_;

    const SliceProfile profile = slice_profile(width);
    const std::vector<double>& z = profile.z;
    const std::vector<double>& valid_fraction = profile.valid_fraction;
    const std::vector<double>& centroid = profile.centroid;
    const std::vector<ProfilePoint>& fit_points = profile.fit_points;
    out["theta_profile"] = profile_json(profile);

    const SliceSeries &first = series_.front(), &last = series_.back();
    out["theta_endcap_deg"] = endcap_json();
    // Middle: in_middle's slices.
    const double middle_z = spec_.mirror ? length_m_ : 0.5 * length_m_;
    std::vector<std::vector<double>> mid, mid_err, mid_centroid, mid_zero;
    int mid_s_shaped = 0, mid_seen = 0;
    double mid_valid = 0;
    for (int k = 0; k < slices_; ++k) {
        if (!in_middle(k, z[k], middle_z, width)) continue;
        mid.push_back(series_[k].theta);
        mid_err.push_back(series_[k].theta_err);
        mid_centroid.push_back(series_[k].centroid);
        mid_zero.push_back(std::vector<double>(series_[k].centroid.size(), 0.0));
        mid_s_shaped += series_[k].s_shaped;
        mid_seen += series_[k].valid;
        mid_valid += valid_fraction[k];
    }
    Estimate middle = group_average(mid, mid_err);
    nlohmann::json middle_json = estimate_json(middle);
    middle_json["slices"] = mid.size();
    middle_json["centroid"] = estimate_json(group_average(mid_centroid, mid_zero));
    out["theta_middle_deg"] = middle_json;

    // Regime. A bed carried round the wall by the drum (the centrifugal regime) has its
    // centroid near the axis; a half-filled bed that avalanches has it near 4R/(3 pi) = 0.42 R.
    mid_valid /= std::max<std::size_t>(1, mid.size());
    double centroid_r = 0;
    for (double c : bed_centroid_over_r_) centroid_r += c / double(bed_centroid_over_r_.size());
    out["bed_centroid_over_r"] = centroid_r;
    const Estimate wall_speed = finite_average(wall_speed_ratio_);
    out["wall_slip"] = wall_slip_json(wall_speed, times_.size());
    const double slip_ratio = wall_speed.value;  // NaN (not measured) compares false below
    std::vector<double> mid_fit_err;
    for (const auto& v : mid_err) mid_fit_err.insert(mid_fit_err.end(), v.begin(), v.end());
    double median_fit_err = NAN;
    if (!mid_fit_err.empty()) {
        std::nth_element(mid_fit_err.begin(), mid_fit_err.begin() + mid_fit_err.size() / 2, mid_fit_err.end());
        median_fit_err = mid_fit_err[mid_fit_err.size() / 2];
    }
    out["middle_line_fit_err_deg"] =
        std::isfinite(median_fit_err) ? nlohmann::json(median_fit_err) : nlohmann::json(nullptr);
    const std::string regime =
        regime_of(centroid_r, mid_valid, median_fit_err, slip_ratio, mid_seen, mid_s_shaped, warnings);
    out["regime"] = regime;
    if (regime == "S-shaped") {
        std::vector<std::vector<double>> st;
        for (int k = 0; k < slices_; ++k)
            if (in_middle(k, z[k], middle_z, width)) st.push_back(series_[k].steeper);
        out["theta_middle_steeper_deg"] = estimate_json(group_average(st, mid_zero));
    }
    if (std::isfinite(middle.value) && std::isfinite(centroid[slices_ / 2]) &&
        std::abs(middle.value - centroid[slices_ / 2]) > 3.0)
        warnings.push_back(
            "the surface-line and centroid estimates disagree by more than 3 degrees in the middle "
            "(a curved surface, or a fill level far from the surface line's assumptions)");

    // The profile fit (raw points: smoothing would correlate them).
    const double fit_length = spec_.mirror ? 2 * length_m_ : length_m_;
    ProfileFit f = fit_profile(fit_points, fit_length);
    nlohmann::json fit = profile_fit_json(f);
    fit["length_m"] = fit_length;  // of the whole drum the law describes
    if (spec_.mirror) fit["mirror"] = true;
    if (f.zeta_m) fit["zeta_over_r"] = *f.zeta_m / radius_m_;
    out["fit"] = fit;

    // Mean surface shape of the end and middle slices (lab frame: across, up; metres).
    auto surface = [&](const SliceSeries& s) {
        nlohmann::json pts = nlohmann::json::array();
        for (int b = 0; b < profile_bins_; ++b)
            if (s.surface_count.size() && s.surface_count[b] * 2 >= double(s.seen))
                pts.push_back({-radius_m_ + (b + 0.5) * profile_bin_m_, s.surface_sum[b] / s.surface_count[b]});
        return pts;
    };
    out["surface_profile"] = {
        {"endcap_z0", surface(first)}, {"middle", surface(series_[slices_ / 2])}, {"endcap_zL", surface(last)}};
    out["warnings"] = warnings;
    return out;
}

namespace {

// JSON has no NaN: a non-finite value is written as null and read back as NaN.
nlohmann::json numbers_json(const std::vector<double>& v) {
    nlohmann::json a = nlohmann::json::array();
    for (double x : v) a.push_back(std::isfinite(x) ? nlohmann::json(x) : nlohmann::json(nullptr));
    return a;
}

std::vector<double> numbers_from(const nlohmann::json& a) {
    std::vector<double> v;
    v.reserve(a.size());
    for (const auto& x : a) v.push_back(x.is_null() ? NAN : x.get<double>());
    return v;
}

nlohmann::json spec_json(const AngleMeterSpec& s) {
    nlohmann::json j = {{"slice_width_m", s.slice_width_m},
                        {"column_width_m", s.slice.column_width_m},
                        {"chord_fraction", s.slice.chord_fraction},
                        {"s_shape_threshold_deg", s.slice.s_shape_threshold_deg},
                        {"mirror", s.mirror}};
    if (s.periodic) j["periodic"] = true;  // absent in checkpoints from before it was known
    return j;
}

}  // namespace

AngleMeter AngleMeter::from_state(const nlohmann::json& j) {
    AngleMeterSpec spec;
    try {
        const auto& s = j.at("spec");
        spec.slice_width_m = s.at("slice_width_m").get<double>();
        spec.slice.column_width_m = s.at("column_width_m").get<double>();
        spec.slice.chord_fraction = s.at("chord_fraction").get<double>();
        spec.slice.s_shape_threshold_deg = s.at("s_shape_threshold_deg").get<double>();
        spec.mirror = s.at("mirror").get<bool>();
        spec.periodic = s.value("periodic", false);
    } catch (const nlohmann::json::exception& e) {
        throw std::runtime_error(std::string("the saved angle meter is malformed (") + e.what() + ")");
    }
    AngleMeter m(spec);
    m.restore(j);
    return m;
}

nlohmann::json AngleMeter::state() const {
    nlohmann::json slices = nlohmann::json::array();
    for (const SliceSeries& s : series_)
        slices.push_back({{"theta", numbers_json(s.theta)},
                          {"theta_err", numbers_json(s.theta_err)},
                          {"centroid", numbers_json(s.centroid)},
                          {"steeper", numbers_json(s.steeper)},
                          {"valid", s.valid},
                          {"s_shaped", s.s_shaped},
                          {"seen", s.seen},
                          {"surface_sum", numbers_json(s.surface_sum)},
                          {"surface_count", numbers_json(s.surface_count)}});
    return {{"spec", spec_json(spec_)},
            {"length_m", length_m_},
            {"radius_m", radius_m_},
            {"times_s", numbers_json(times_)},
            {"bed_centroid_over_r", numbers_json(bed_centroid_over_r_)},
            {"wall_speed_ratio", numbers_json(wall_speed_ratio_)},
            {"slices", slices}};
}

void AngleMeter::restore(const nlohmann::json& j) {
    try {
        if (j.at("spec") != spec_json(spec_)) throw std::runtime_error("the saved meter read its slices otherwise");
        times_ = numbers_from(j.at("times_s"));
        bed_centroid_over_r_ = numbers_from(j.at("bed_centroid_over_r"));
        // A checkpoint of a build before the wall speed was measured: its snapshots have none.
        wall_speed_ratio_ = j.contains("wall_speed_ratio") ? numbers_from(j["wall_speed_ratio"])
                                                           : std::vector<double>(times_.size(), NAN);
        if (wall_speed_ratio_.size() != times_.size())
            throw std::runtime_error("the saved meter has another number of wall speeds than of snapshots");
        slices_ = 0;
        series_.clear();
        if (times_.empty()) return;
        Snapshot geometry;
        geometry.drum_length_m = j.at("length_m").get<double>();
        geometry.drum_radius_m = j.at("radius_m").get<double>();
        ensure_slices(geometry);
        const auto& slices = j.at("slices");
        if (slices.size() != std::size_t(slices_))
            throw std::runtime_error("the saved meter has another number of slices");
        for (int k = 0; k < slices_; ++k) {
            const auto& in = slices[k];
            SliceSeries& s = series_[k];
            s.theta = numbers_from(in.at("theta"));
            s.theta_err = numbers_from(in.at("theta_err"));
            s.centroid = numbers_from(in.at("centroid"));
            s.steeper = numbers_from(in.at("steeper"));
            s.valid = in.at("valid").get<int>();
            s.s_shaped = in.at("s_shaped").get<int>();
            s.seen = in.at("seen").get<int>();
            s.surface_sum = numbers_from(in.at("surface_sum"));
            s.surface_count = numbers_from(in.at("surface_count"));
        }
    } catch (const nlohmann::json::exception& e) {
        throw std::runtime_error(std::string("the saved angle meter is malformed (") + e.what() + ")");
    }
}

std::string AngleMeter::profile_csv(const nlohmann::json& r) {
    std::ostringstream o;
    o << "z_m,theta_deg,err_deg,theta_smoothed_deg,err_smoothed_deg,theta_centroid_deg,err_centroid_deg,valid_"
         "fraction\n";
    if (!r.contains("theta_profile")) return o.str();
    const auto &raw = r["theta_profile"]["raw"], &sm = r["theta_profile"]["smoothed"];
    auto cell = [](const nlohmann::json& v) {
        if (v.is_null()) return std::string();
        char buf[32];
        std::snprintf(buf, sizeof buf, "%.6g", v.get<double>());
        return std::string(buf);
    };
    for (std::size_t k = 0; k < raw.size(); ++k)
        o << cell(raw[k]["z_m"]) << ',' << cell(raw[k]["theta_deg"]) << ',' << cell(raw[k]["err_deg"]) << ','
          << cell(sm[k]["theta_deg"]) << ',' << cell(sm[k]["err_deg"]) << ',' << cell(raw[k]["theta_centroid_deg"])
          << ',' << cell(raw[k]["err_centroid_deg"]) << ',' << cell(raw[k]["valid_fraction"]) << '\n';
    return o.str();
}

}  // namespace repose
