// A figure kind: what its figures draw against, what they need of their points, and how they
// draw their series, fits and the paper's overlay. Each kind is one file in figures/kinds/,
// registered by one row in figures/figure_kinds.cpp; nothing else names a kind.
#pragma once
#include <set>
#include <string>
#include <vector>

#include "scene/json_reader.hpp"

namespace repose {

struct FigureSpec;
struct FigureSet;
struct FigureData;
struct FigureSeries;
struct Plan;
struct PlannedPoint;
struct PointOutcome;

// What a kind draws from: the figure, the plan, every point's outcome and the points of the
// figure that finished.
struct FigureInput {
    const FigureSpec& figure;
    const Plan& plan;
    const std::vector<PointOutcome>& outcomes;
    const std::vector<std::size_t>& finished;
};

// What a kind's points must measure: the angle meter's angles, zeta from an end-cap profile, or
// nothing (images).
enum class FigureNeeds { angles, zeta, nothing };

struct FigureKind {
    const char* name = "";  // as a figure set names it ("theta_omega")
    const char* x = "";     // what it draws against: a scene key path, "d/R" or "|g|" ("" for none)
    const char* x_title = "";
    const char* y_title = "";
    const char* title = "";  // the default title
    bool x_log = false;      // a logarithmic x axis (g spans decades)
    FigureNeeds needs = FigureNeeds::angles;
    bool tabulates = false;         // its table rows join the report's summary (the tradeoff)
    bool copies_images = false;     // the report copies its images beside it
    std::vector<const char*> keys;  // its own keys in a figure set, beyond the common ones
    // A point's x (NaN where the kind draws against no scene value).
    double (*x_of)(const PlannedPoint&) = nullptr;
    // Its own keys read from the figure's object (nullptr: none).
    void (*parse)(const JsonReader& figure, const std::string& base_dir, FigureSpec& f) = nullptr;
    // Checks before anything runs beyond the common ones; returns warnings (nullptr: none).
    std::vector<std::string> (*check)(const FigureSpec& f, const Plan& plan, const std::string& where,
                                      std::set<std::string>& missing_files) = nullptr;
    // What its points need beyond their sweeps (images: renders), before the plan's keys.
    void (*amend)(const FigureSpec& f, const FigureSet& set, Plan& plan) = nullptr;
    // Its figure from the finished points: series, images, notes, fits, the paper's points.
    void (*draw)(const FigureInput& in, FigureData& d) = nullptr;
};

// Every kind, in the order figure sets list them; nullptr for an unknown name.
const std::vector<const FigureKind*>& figure_kinds();
const FigureKind* find_figure_kind(const std::string& name);

}  // namespace repose
