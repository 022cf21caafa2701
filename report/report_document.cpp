#include "report_document.hpp"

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

DocSection& DocSection::paragraph(std::string text) {
    DocBlock b;
    b.kind = DocBlock::paragraph;
    b.text = std::move(text);
    blocks.push_back(std::move(b));
    return *this;
}
DocSection& DocSection::bullets(std::vector<std::string> items) {
    DocBlock b;
    b.kind = DocBlock::bullets;
    b.items = std::move(items);
    if (!b.items.empty()) blocks.push_back(std::move(b));
    return *this;
}
DocSection& DocSection::table(DocTable t) {
    DocBlock b;
    b.kind = DocBlock::table;
    b.rows = std::move(t);
    blocks.push_back(std::move(b));
    return *this;
}
DocSection& DocSection::figure(std::string caption, std::string png, std::string svg) {
    DocBlock b;
    b.kind = DocBlock::figure;
    b.text = std::move(caption);
    b.image = std::move(png);
    b.vector_image = std::move(svg);
    blocks.push_back(std::move(b));
    return *this;
}
DocSection& ReportDocument::section(std::string title) {
    sections.push_back({std::move(title), {}});
    return sections.back();
}

std::string to_markdown(const ReportDocument& doc) {
    std::ostringstream m;
    m << "# " << doc.title << "\n\n" << doc.provenance << "\n\n";
    for (const auto& s : doc.sections) {
        m << "## " << s.title << "\n\n";
        for (const auto& b : s.blocks) {
            switch (b.kind) {
                case DocBlock::paragraph: m << b.text << "\n\n"; break;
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
                    if (!b.vector_image.empty()) m << " (vector: [" << b.vector_image << "](" << b.vector_image << "))";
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
         "th{background:#eee}img{max-width:100%}figure{margin:1em 0}figcaption{color:#555}</style></head><body>\n"
      << "<h1>" << html_escape(doc.title) << "</h1>\n<p>" << html_escape(doc.provenance) << "</p>\n";
    for (const auto& s : doc.sections) {
        h << "<h2>" << html_escape(s.title) << "</h2>\n";
        for (const auto& b : s.blocks) {
            switch (b.kind) {
                case DocBlock::paragraph: h << "<p>" << html_escape(b.text) << "</p>\n"; break;
                case DocBlock::bullets:
                    h << "<ul>\n";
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
                    if (!b.vector_image.empty()) h << " (<a href=\"" << html_escape(b.vector_image) << "\">vector</a>)";
                    h << "</figcaption></figure>\n";
                    break;
            }
        }
    }
    h << "</body></html>\n";
    return h.str();
}

}  // namespace repose
