#include "report_document.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <sstream>

namespace repose {

std::string number_text(double v, const char* format) {
    if (!std::isfinite(v)) return "-";
    char buf[64];
    std::snprintf(buf, sizeof buf, format, v);
    return buf;
}

std::string plus_minus_text(double v, double e, const char* format) {
    if (!std::isfinite(v)) return "-";
    return number_text(v, format) + (std::isfinite(e) ? " ± " + number_text(e, format) : std::string());
}

std::string measured_text(double v, double e, bool sign) {
    if (!std::isfinite(v)) return "-";
    if (!std::isfinite(e) || e <= 0) return plus_minus_text(v, e, sign ? "%+.4g" : "%.4g");
    // The decimal place of the error's second significant digit, kept within printf's range.
    const int decimals = std::clamp(1 - int(std::floor(std::log10(e))), 0, 12);
    char value[64], error[64];
    // A value that rounds to zero prints without a sign ("0.00", not "-0.00").
    const bool zero = std::abs(v) < 0.5 * std::pow(10.0, -decimals);
    std::snprintf(value, sizeof value, sign && !zero ? "%+.*f" : "%.*f", decimals, zero ? 0.0 : v);
    std::snprintf(error, sizeof error, "%.*f", decimals, e);
    return std::string(value) + " ± " + error;
}

std::string html_escape(const std::string& s) {
    std::string o;
    for (char c : s) {
        switch (c) {
            case '&': o += "&amp;"; break;
            case '<': o += "&lt;"; break;
            case '>': o += "&gt;"; break;
            case '"': o += "&quot;"; break;
            default: o += c;
        }
    }
    return o;
}

std::string markdown_cell(const std::string& s) {
    std::string o;
    for (char c : s) {
        if (c == '|')
            o += "\\|";
        else if (c == '\n')
            o += ' ';
        else
            o += c;
    }
    return o;
}

std::string utc_now() {
    std::time_t t = std::time(nullptr);
    char buf[64];
    std::strftime(buf, sizeof buf, "%Y-%m-%d %H:%M:%S UTC", std::gmtime(&t));
    return buf;
}

DocSection& DocSection::paragraph(std::string text, bool alert) {
    DocBlock b;
    b.kind = DocBlock::paragraph;
    b.text = std::move(text);
    b.alert = alert;
    blocks.push_back(std::move(b));
    return *this;
}
DocSection& DocSection::bullets(std::vector<std::string> items, bool alert) {
    DocBlock b;
    b.kind = DocBlock::bullets;
    b.items = std::move(items);
    b.alert = alert;
    if (!b.items.empty()) blocks.push_back(std::move(b));
    return *this;
}
DocSection& DocSection::code_block(std::string summary, std::string code, std::string language) {
    DocBlock b;
    b.kind = DocBlock::code;
    b.text = std::move(summary);
    b.code_text = std::move(code);
    b.language = std::move(language);
    blocks.push_back(std::move(b));
    return *this;
}
DocSection& DocSection::table(DocTable t) {
    DocBlock b;
    b.kind = DocBlock::table;
    b.rows = std::move(t);
    blocks.push_back(std::move(b));
    return *this;
}
DocSection& DocSection::figure(std::string caption, std::string png, std::string svg, std::string pdf) {
    DocBlock b;
    b.kind = DocBlock::figure;
    b.text = std::move(caption);
    b.image = std::move(png);
    b.vector_image = std::move(svg);
    b.print_image = std::move(pdf);
    blocks.push_back(std::move(b));
    return *this;
}
DocSection& ReportDocument::section(std::string title) {
    DocSection s;
    s.title = std::move(title);
    sections.push_back(std::move(s));
    return sections.back();
}
DocSection& ReportDocument::subsection(std::string title, std::string anchor) {
    DocSection s;
    s.title = std::move(title);
    s.level = 3;
    s.anchor = std::move(anchor);
    sections.push_back(std::move(s));
    return sections.back();
}

std::string to_markdown(const ReportDocument& doc) {
    std::ostringstream m;
    m << "# " << doc.title << "\n\n" << doc.provenance << "\n\n";
    for (const auto& s : doc.sections) {
        if (!s.title.empty()) m << std::string(s.level, '#') << " " << s.title << "\n\n";
        for (const auto& b : s.blocks) {
            switch (b.kind) {
                case DocBlock::paragraph: m << (b.alert ? "**" + b.text + "**" : b.text) << "\n\n"; break;
                case DocBlock::code:
                    m << b.text << "\n\n```" << b.language << "\n" << b.code_text << "\n```\n\n";
                    break;
                case DocBlock::bullets:
                    for (const auto& i : b.items) m << "- " << i << "\n";
                    m << "\n";
                    break;
                case DocBlock::table:
                    for (const auto& c : b.rows.columns) m << "| " << markdown_cell(c) << " ";
                    m << "|\n";
                    for (std::size_t c = 0; c < b.rows.columns.size(); ++c) m << "|---";
                    m << "|\n";
                    for (const auto& row : b.rows.rows) {
                        for (const auto& cell : row) m << "| " << markdown_cell(cell) << " ";
                        m << "|\n";
                    }
                    m << "\n";
                    break;
                case DocBlock::figure:
                    m << "![" << markdown_cell(b.text) << "](" << b.image << ")  \n" << b.text;
                    if (!b.vector_image.empty()) m << " (vector: [" << b.vector_image << "](" << b.vector_image << ")";
                    if (!b.print_image.empty()) m << ", for print: [" << b.print_image << "](" << b.print_image << ")";
                    if (!b.vector_image.empty()) m << ")";
                    m << "\n\n";
                    break;
            }
        }
    }
    return m.str();
}

std::string to_html(const ReportDocument& doc) {
    std::ostringstream h;
    h << "<!DOCTYPE html>\n<html><head><meta charset=\"utf-8\"><title>" << html_escape(doc.title) << "</title>\n"
      << "<style>body{font-family:sans-serif;max-width:1100px;margin:2em auto;padding:0 1em;color:#222}"
         "table{border-collapse:collapse;margin:1em 0}td,th{border:1px solid #bbb;padding:3px 8px;text-align:left}"
         "th{background:#eee}img{max-width:100%}figure{margin:1em 0}figcaption{color:#555}.alert{color:#a40}"
         "pre{background:#f7f7f7;padding:8px;overflow:auto;font-size:85%}</style></head><body>\n"
      << "<h1>" << html_escape(doc.title) << "</h1>\n<p>" << html_escape(doc.provenance) << "</p>\n";
    for (const auto& s : doc.sections) {
        if (!s.title.empty())
            h << "<h" << s.level << (s.anchor.empty() ? "" : " id=\"" + html_escape(s.anchor) + "\"") << ">"
              << html_escape(s.title) << "</h" << s.level << ">\n";
        for (const auto& b : s.blocks) {
            switch (b.kind) {
                case DocBlock::paragraph:
                    h << (b.alert ? "<p class=\"alert\">" : "<p>") << html_escape(b.text) << "</p>\n";
                    break;
                case DocBlock::code:
                    h << "<details><summary>" << html_escape(b.text) << "</summary><pre>" << html_escape(b.code_text)
                      << "</pre></details>\n";
                    break;
                case DocBlock::bullets:
                    h << (b.alert ? "<ul class=\"alert\">\n" : "<ul>\n");
                    for (const auto& i : b.items) h << "<li>" << html_escape(i) << "</li>\n";
                    h << "</ul>\n";
                    break;
                case DocBlock::table:
                    h << "<table><tr>";
                    for (const auto& c : b.rows.columns) h << "<th>" << html_escape(c) << "</th>";
                    h << "</tr>\n";
                    for (const auto& row : b.rows.rows) {
                        h << "<tr>";
                        for (const auto& cell : row) h << "<td>" << html_escape(cell) << "</td>";
                        h << "</tr>\n";
                    }
                    h << "</table>\n";
                    break;
                case DocBlock::figure:
                    h << "<figure><img src=\"" << html_escape(b.image) << "\" alt=\"" << html_escape(b.text)
                      << "\"><figcaption>" << html_escape(b.text);
                    if (!b.vector_image.empty()) h << " (<a href=\"" << html_escape(b.vector_image) << "\">vector</a>";
                    if (!b.print_image.empty()) h << ", <a href=\"" << html_escape(b.print_image) << "\">PDF</a>";
                    if (!b.vector_image.empty()) h << ")";
                    h << "</figcaption></figure>\n";
                    break;
            }
        }
    }
    h << "</body></html>\n";
    return h.str();
}

}  // namespace repose
