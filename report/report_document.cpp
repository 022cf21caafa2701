#include "report_document.hpp"

#include <sstream>

namespace repose {

namespace {

std::string html_text(const std::string& s) {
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

std::string md_cell(const std::string& s) {
    std::string o;
    for (char c : s) {
        if (c == '|') o += "\\|";
        else if (c == '\n') o += ' ';
        else o += c;
    }
    return o;
}

}  // namespace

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
                    for (const auto& c : b.rows.columns) m << "| " << md_cell(c) << " ";
                    m << "|\n";
                    for (std::size_t c = 0; c < b.rows.columns.size(); ++c) m << "|---";
                    m << "|\n";
                    for (const auto& row : b.rows.rows) {
                        for (const auto& cell : row) m << "| " << md_cell(cell) << " ";
                        m << "|\n";
                    }
                    m << "\n";
                    break;
                case DocBlock::figure:
                    m << "![" << md_cell(b.text) << "](" << b.image << ")  \n" << b.text;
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
    h << "<!DOCTYPE html>\n<html><head><meta charset=\"utf-8\"><title>" << html_text(doc.title) << "</title>\n"
      << "<style>body{font-family:sans-serif;max-width:1100px;margin:2em auto;padding:0 1em;color:#222}"
         "table{border-collapse:collapse;margin:1em 0}td,th{border:1px solid #bbb;padding:3px 8px;text-align:left}"
         "th{background:#eee}img{max-width:100%}figure{margin:1em 0}figcaption{color:#555}</style></head><body>\n"
      << "<h1>" << html_text(doc.title) << "</h1>\n<p>" << html_text(doc.provenance) << "</p>\n";
    for (const auto& s : doc.sections) {
        h << "<h2>" << html_text(s.title) << "</h2>\n";
        for (const auto& b : s.blocks) {
            switch (b.kind) {
                case DocBlock::paragraph: h << "<p>" << html_text(b.text) << "</p>\n"; break;
                case DocBlock::bullets:
                    h << "<ul>\n";
                    for (const auto& i : b.items) h << "<li>" << html_text(i) << "</li>\n";
                    h << "</ul>\n";
                    break;
                case DocBlock::table:
                    h << "<table><tr>";
                    for (const auto& c : b.rows.columns) h << "<th>" << html_text(c) << "</th>";
                    h << "</tr>\n";
                    for (const auto& row : b.rows.rows) {
                        h << "<tr>";
                        for (const auto& cell : row) h << "<td>" << html_text(cell) << "</td>";
                        h << "</tr>\n";
                    }
                    h << "</table>\n";
                    break;
                case DocBlock::figure:
                    h << "<figure><img src=\"" << html_text(b.image) << "\" alt=\"" << html_text(b.text) << "\"><figcaption>" << html_text(b.text);
                    if (!b.vector_image.empty()) h << " (<a href=\"" << html_text(b.vector_image) << "\">vector</a>)";
                    h << "</figcaption></figure>\n";
                    break;
            }
        }
    }
    h << "</body></html>\n";
    return h.str();
}

}  // namespace repose
