#include "analysis/window_meter.hpp"

#include <stdexcept>

namespace repose {

WindowMeter::WindowMeter(std::string name, RevolutionWindow window, AngleMeterSpec spec, double period_s,
                         double interval_s)
    : name_(std::move(name)),
      window_(window),
      spec_(spec),
      period_s_(period_s),
      tolerance_s_(0.25 * interval_s),
      meter_(spec) {}

void WindowMeter::on_snapshot(const Snapshot& s) {
    if (seen_++ == 0) first_seen_s_ = s.time_s;
    const double open = first_seen_s_ + window_.skip_rev * period_s_ - tolerance_s_;
    const double close = window_.length_rev > 0
                             ? first_seen_s_ + (window_.skip_rev + window_.length_rev) * period_s_ + tolerance_s_
                             : INFINITY;
    if (s.time_s < open || s.time_s > close) return;
    if (kept_++ == 0) first_kept_s_ = s.time_s;
    last_kept_s_ = s.time_s;
    last_kept_step_ = s.step;
    meter_.on_snapshot(s);
}

nlohmann::json WindowMeter::results(std::size_t particles) const {
    nlohmann::json r = meter_.results();
    r["source"] = "analysis.windows " + name_;
    r["derived"] = {{"particles", particles}};
    r["observed"] = {{"steps", last_kept_step_}, {"simulated_s", last_kept_s_}};
    r["window"] = window_json(window_, kept_, seen_, first_kept_s_, last_kept_s_);
    r["analysis"] = analysis_json(spec_);
    return r;
}

nlohmann::json WindowMeter::state() const {
    return {{"name", name_},
            {"seen", seen_},
            {"kept", kept_},
            {"first_seen_s", first_seen_s_},
            {"first_kept_s", first_kept_s_},
            {"last_kept_s", last_kept_s_},
            {"last_kept_step", last_kept_step_},
            {"meter", meter_.state()}};
}

void WindowMeter::restore(const nlohmann::json& j) {
    try {
        if (j.at("name").get<std::string>() != name_)
            throw std::runtime_error("the saved window is " + j.at("name").get<std::string>());
        seen_ = j.at("seen").get<std::size_t>();
        kept_ = j.at("kept").get<std::size_t>();
        first_seen_s_ = j.at("first_seen_s").get<double>();
        first_kept_s_ = j.at("first_kept_s").get<double>();
        last_kept_s_ = j.at("last_kept_s").get<double>();
        last_kept_step_ = j.at("last_kept_step").get<std::uint64_t>();
        meter_.restore(j.at("meter"));
    } catch (const nlohmann::json::exception& e) {
        throw std::runtime_error("window " + name_ + ": the saved state is malformed (" + e.what() + ")");
    }
}

nlohmann::json window_json(const RevolutionWindow& w, std::size_t kept, std::size_t of, double first_s, double last_s) {
    return {{"skip_rev", w.skip_rev},
            {"length_rev", w.length_rev == 0 ? nlohmann::json("to the last snapshot") : nlohmann::json(w.length_rev)},
            {"snapshots", kept},
            {"of_snapshots", of},
            {"first_time_s", first_s},
            {"last_time_s", last_s}};
}

nlohmann::json analysis_json(const AngleMeterSpec& spec) {
    return {{"slice_width_m", spec.slice_width_m},
            {"column_width_m", spec.slice.column_width_m},
            {"chord_fraction", spec.slice.chord_fraction},
            {"s_shape_threshold_deg", spec.slice.s_shape_threshold_deg}};
}

}  // namespace repose
