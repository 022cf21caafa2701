#include "chart.hpp"

#include <vtkAxis.h>
#include <vtkBrush.h>
#include <vtkChartLegend.h>
#include <vtkChartXY.h>
#include <vtkContextActor.h>
#include <vtkContextScene.h>
#include <vtkDoubleArray.h>
#include <vtkNew.h>
#include <vtkPen.h>
#include <vtkPlot.h>
#include <vtkPlotLine.h>
#include <vtkPlotPoints.h>
#include <vtkRect.h>
#include <vtkRenderer.h>
#include <vtkTable.h>
#include <vtkTextProperty.h>

#include <fstream>

#include <algorithm>
#include <cmath>
#include <limits>

namespace repose {

namespace {

vtkSmartPointer<vtkTable> table_of(const std::vector<double>& x, const std::vector<double>& y) {
    auto table = vtkSmartPointer<vtkTable>::New();
    vtkNew<vtkDoubleArray> xs, ys;
    xs->SetName("x");
    ys->SetName("y");
    for (std::size_t k = 0; k < x.size(); ++k) {
        xs->InsertNextValue(x[k]);
        ys->InsertNextValue(y[k]);
    }
    table->AddColumn(xs);
    table->AddColumn(ys);
    return table;
}

// VTK's embedded Arial has no Theta, Omega, zeta, alpha or beta: the charts draw their text in
// DejaVu Sans (fonts-dejavu-core, which scripts/setup.sh installs) where it is there.
constexpr const char* kChartFont = "/usr/share/fonts/truetype/dejavu/DejaVuSans.ttf";

void style_text(vtkTextProperty* t, int px) {
    t->SetFontSize(px);
    t->SetColor(0.1, 0.1, 0.1);
    static const bool have_font = std::ifstream(kChartFont).good();
    if (have_font) {
        t->SetFontFamily(VTK_FONT_FILE);
        t->SetFontFile(kChartFont);
    } else {
        t->SetFontFamilyToArial();
    }
    t->BoldOff();
}

unsigned char byte(double v) { return static_cast<unsigned char>(std::lround(255 * std::clamp(v, 0.0, 1.0))); }

// Error bars end in caps 1.6 % of the x span wide (of the span's decades on a log axis).
struct ErrorCaps {
    bool log = false;
    double half_width = 0, factor = 1;
    explicit ErrorCaps(const ChartSpec& spec) : log(spec.x_log) {
        double lo = std::numeric_limits<double>::infinity(), hi = -lo;
        for (const ChartSeries& ser : spec.series)
            for (double v : ser.x)
                if (std::isfinite(v)) lo = std::min(lo, v), hi = std::max(hi, v);
        half_width = hi > lo ? 0.008 * (hi - lo) : 0.008 * std::max(std::abs(hi), 1.0);
        factor = log && lo > 0 && hi > lo ? std::pow(10.0, 0.008 * std::log10(hi / lo)) : 1.02;
    }
    std::pair<double, double> ends(double x) const {
        return log ? std::make_pair(x / factor, x * factor) : std::make_pair(x - half_width, x + half_width);
    }
};

// A series' error bars: a segment and two caps for each point (bx, by hold segments' ends).
void add_error_bars(vtkChartXY* chart, const ChartSeries& ser, const std::vector<double>& bx,
                    const std::vector<double>& by) {
    vtkPlotLine* bars = vtkPlotLine::SafeDownCast(chart->AddPlot(vtkChart::LINE));
    bars->SetInputData(table_of(bx, by), 0, 1);
    bars->PolyLineOff();  // pairs of points: one segment each
    bars->SetColor(byte(ser.colour[0]), byte(ser.colour[1]), byte(ser.colour[2]), 255);
    bars->SetWidth(float(std::max(1.0, ser.width_px * 0.6)));
    bars->SetLegendVisibility(false);
    bars->SetMarkerStyle(vtkPlotPoints::NONE);
}

}  // namespace

void draw_chart(vtkRenderer* renderer, const ChartSpec& spec, int width_px, int height_px, int font_px,
                int bottom_margin_px) {
    vtkNew<vtkChartXY> chart;
    chart->SetAutoSize(false);
    chart->SetSize(vtkRectf(0, float(bottom_margin_px), float(width_px), float(height_px - bottom_margin_px)));
    chart->SetTitle(spec.title);
    style_text(chart->GetTitleProperties(), int(font_px * 1.1));
    chart->SetShowLegend(true);
    style_text(chart->GetLegend()->GetLabelProperties(), font_px);
    if (spec.legend_below) {
        // Not inline: the chart's layout makes room for it under the x axis.
        chart->GetLegend()->SetInline(false);
        chart->GetLegend()->SetHorizontalAlignment(vtkChartLegend::CENTER);
        chart->GetLegend()->SetVerticalAlignment(vtkChartLegend::BOTTOM);
    } else {
        chart->GetLegend()->SetHorizontalAlignment(spec.legend_left ? vtkChartLegend::LEFT : vtkChartLegend::RIGHT);
        chart->GetLegend()->SetVerticalAlignment(vtkChartLegend::TOP);
    }
    double y_lo = std::numeric_limits<double>::infinity(), y_hi = -y_lo;
    double x_lo = y_lo, x_hi = -y_lo;
    const ErrorCaps caps(spec);
    for (const ChartSeries& ser : spec.series) {
        std::vector<double> x, y, bx, by;
        for (std::size_t k = 0; k < ser.x.size(); ++k) {
            if (!std::isfinite(ser.x[k]) || !std::isfinite(ser.y[k])) continue;
            x.push_back(ser.x[k]);
            y.push_back(ser.y[k]);
            const double e = k < ser.err.size() && std::isfinite(ser.err[k]) ? ser.err[k] : 0.0;
            x_lo = std::min(x_lo, ser.x[k]), x_hi = std::max(x_hi, ser.x[k]);
            y_lo = std::min(y_lo, ser.y[k] - e), y_hi = std::max(y_hi, ser.y[k] + e);
            if (e > 0) {
                const auto [left, right] = caps.ends(ser.x[k]);
                bx.insert(bx.end(), {ser.x[k], ser.x[k], left, right, left, right});
                by.insert(by.end(),
                          {ser.y[k] - e, ser.y[k] + e, ser.y[k] - e, ser.y[k] - e, ser.y[k] + e, ser.y[k] + e});
            }
        }
        if (x.empty()) continue;
        if (!bx.empty()) add_error_bars(chart.Get(), ser, bx, by);
        vtkPlot* plot = chart->AddPlot(ser.line ? vtkChart::LINE : vtkChart::POINTS);
        plot->SetInputData(table_of(x, y), 0, 1);
        plot->SetColor(byte(ser.colour[0]), byte(ser.colour[1]), byte(ser.colour[2]), 255);
        plot->SetWidth(float(ser.width_px));
        plot->SetLabel(ser.name);
        plot->SetLegendVisibility(!ser.name.empty());
        if (auto* points = vtkPlotPoints::SafeDownCast(plot)) {
            if (ser.line)
                points->SetMarkerStyle(vtkPlotPoints::NONE);
            else {
                points->SetMarkerStyle(ser.diamond ? vtkPlotPoints::DIAMOND : vtkPlotPoints::CIRCLE);
                points->SetMarkerSize(float(std::max(5.0, font_px * spec.marker_scale)));
            }
        }
    }
    // Room above the data for the legend.
    auto set_axis = [&](vtkAxis* axis, const std::string& title, std::optional<std::pair<double, double>> range,
                        double lo, double hi, double top_pad, bool log = false) {
        axis->SetTitle(title);
        style_text(axis->GetTitleProperties(), font_px);
        style_text(axis->GetLabelProperties(), int(font_px * 0.9));
        axis->GetGridPen()->SetColor(220, 220, 220, 255);
        if (log && lo > 0) {
            // The same margins as a linear axis, as factors: the axis is linear in log10 x.
            if (!range && std::isfinite(lo) && std::isfinite(hi)) {
                const double decades = hi > lo ? std::log10(hi / lo) : 0.1;
                range = std::make_pair(lo / std::pow(10.0, 0.06 * decades), hi * std::pow(10.0, top_pad * decades));
            }
            axis->SetLogScale(true);
            if (range) {
                axis->SetBehavior(vtkAxis::FIXED);
                axis->SetUnscaledRange(range->first, range->second);
            }
            return;
        }
        if (!range && std::isfinite(lo) && std::isfinite(hi)) {
            const double span = hi > lo ? hi - lo : std::max(1.0, std::abs(lo) * 0.05);
            range = std::make_pair(lo - 0.06 * span, hi + top_pad * span);
        }
        if (range) {
            axis->SetBehavior(vtkAxis::FIXED);
            axis->SetRange(range->first, range->second);
        }
    };
    set_axis(chart->GetAxis(vtkAxis::BOTTOM), spec.x_title, spec.x_range, x_lo, x_hi, 0.06, spec.x_log);
    set_axis(chart->GetAxis(vtkAxis::LEFT), spec.y_title, spec.y_range, y_lo, y_hi,
             spec.legend_below ? 0.06 : spec.legend_room);
    vtkNew<vtkContextActor> actor;
    actor->GetScene()->AddItem(chart);
    renderer->AddActor(actor);
}

}  // namespace repose
