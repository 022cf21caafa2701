#include "figure_plot.hpp"

#include <cmath>

#include "render/chart_file.hpp"
#include "render/offscreen_canvas.hpp"
#include "render/math_text.hpp"

namespace repose {

namespace {

// Legend entries a plot holds inside it; a longer legend goes under the plot.
constexpr std::size_t kLegendInsideMax = 5;

std::size_t legend_entries(const ChartSpec& spec) {
    std::size_t n = 0;
    for (const ChartSeries& s : spec.series) n += !s.name.empty();
    return n;
}

}  // namespace

ChartSpec figure_chart(const FigureData& f, bool math) {
    auto text = [math](const std::string& ascii) { return math ? math_text(ascii) : ascii; };
    ChartSpec spec;
    spec.title = text(f.empty ? "NO SIMULATED DATA (see the report): " + f.title : f.title);
    spec.x_title = text(f.x_title);
    spec.x_log = f.x_log;
    // Angles and ranges mostly rise with x: the legend goes top left, with room above the
    // data that grows with its entries (about 8 % of the plot per line).
    spec.legend_left = true;
    spec.marker_scale = 0.7;
    spec.y_title = text(f.y_title);
    for (const FigureSeries& s : f.series) {
        ChartSeries c;
        c.name = text(s.name);
        c.line = s.line;
        c.colour = {s.colour[0], s.colour[1], s.colour[2]};
        c.width_px = s.role == "paper" ? 1.5 : s.role == "simulation" ? 2.5 : 2.0;
        c.diamond = s.role == "paper";  // the paper's points differ from ours in shape, not only colour
        // Points left out of the fits (no dynamic angle of repose: ill-defined, centrifugal,
        // slipping) are drawn apart, paler and as diamonds, with their own legend entry, so
        // that the figure does not pass them off as the series' data.
        ChartSeries left_out = c;
        left_out.name = c.name + ": no dynamic angle, left out of fits";
        left_out.colour = {0.4 * c.colour[0] + 0.6, 0.4 * c.colour[1] + 0.6, 0.4 * c.colour[2] + 0.6};
        left_out.diamond = true;
        for (std::size_t k = 0; k < s.x.size(); ++k) {
            const bool kept = s.in_fit.empty() || k >= s.in_fit.size() || s.in_fit[k];
            ChartSeries& to = kept ? c : left_out;
            to.x.push_back(s.x[k]);
            to.y.push_back(s.y[k]);
            if (k < s.err.size()) to.err.push_back(s.err[k]);
        }
        const bool any_left_out = !left_out.x.empty();
        if (!c.x.empty() || !any_left_out) spec.series.push_back(std::move(c));
        if (any_left_out) spec.series.push_back(std::move(left_out));
    }
    // The legend's size from its entries as drawn (left-out points have one of their own).
    const std::size_t entries = legend_entries(spec);
    const double legend = std::min(0.6, 0.085 * double(entries + 1));
    spec.legend_room = legend / (1.0 - legend);
    // A long legend inside the plot would squeeze the data into its lower part: it goes
    // under the plot instead, and the canvas grows to hold it (fit_legend).
    spec.legend_below = entries > kLegendInsideMax;
    return spec;
}

int fit_legend(ChartSpec& spec, int height_px) {
    if (!spec.legend_below) return height_px;
    spec.font_px = font_px_for(height_px);
    return height_px + int(std::lround(1.45 * spec.font_px * double(legend_entries(spec)))) + 20;
}

std::vector<std::string> write_figure_files(const FigureData& f, int width_px, int height_px, const std::string& dir) {
    ChartSpec spec = figure_chart(f);
    OffscreenCanvas canvas(width_px, fit_legend(spec, height_px));
    write_png(render_chart(canvas, spec, dir + "/" + f.id + ".svg"), dir + "/" + f.id + ".png");
    // VTK 9.1's PDF exporter writes text in the PDF standard encoding, which has no Greek: the
    // PDF keeps the ASCII names (its text stays text, searchable and selectable).
    ChartSpec ascii = figure_chart(f, false);
    fit_legend(ascii, height_px);
    render_chart(canvas, ascii, "", dir + "/" + f.id + ".pdf");
    return {f.id + ".png", f.id + ".svg", f.id + ".pdf"};
}

}  // namespace repose
