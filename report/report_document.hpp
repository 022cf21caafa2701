// A report as one document (sections of paragraphs, lists, tables, figures and code), written
// out as Markdown and as self-contained HTML from the same model, so that the two cannot
// drift apart. The calibration report and the figure-set report are built on it.
#pragma once
#include <string>
#include <vector>

#include "figures/comma_list.hpp"  // its tables name lists too

namespace repose {

struct DocTable {
    std::vector<std::string> columns;
    std::vector<std::vector<std::string>> rows;
};

struct DocBlock {
    enum Kind { paragraph, bullets, table, figure, code } kind = paragraph;
    std::string text;                              // paragraph; figure: caption; code: its summary line
    std::vector<std::string> items;                // bullets
    DocTable rows;                                 // table
    std::string image, vector_image, print_image;  // figure: PNG, SVG and PDF, paths relative to the report
    std::string code_text, language;               // code: the text, shown as is (HTML: folded under its summary)
    bool alert = false;  // paragraph, bullets: what the reader must not miss (a failure, a warning)
};

struct DocSection {
    std::string title;   // "": no heading (the text under the title)
    int level = 2;       // 2: a section, 3: a subsection
    std::string anchor;  // HTML id, optional
    std::vector<DocBlock> blocks;
    DocSection& paragraph(std::string text, bool alert = false);
    DocSection& bullets(std::vector<std::string> items, bool alert = false);
    DocSection& table(DocTable t);
    DocSection& figure(std::string caption, std::string png, std::string svg = "", std::string pdf = "");
    DocSection& code_block(std::string summary, std::string code, std::string language = "");
};

struct ReportDocument {
    std::string title, provenance;
    std::vector<DocSection> sections;
    DocSection& section(std::string title);
    DocSection& subsection(std::string title, std::string anchor = "");
};

std::string to_markdown(const ReportDocument& doc);
std::string to_html(const ReportDocument& doc);

// The text of report cells, shared by every report: a number by a printf format ("-" when
// not finite), value +- error, HTML and Markdown-table escaping, the time of writing.
std::string number_text(double v, const char* format);
std::string plus_minus_text(double v, double e, const char* format);
// A measurement as it is quoted: the error to 2 significant digits and the value to the same
// decimal place ("-0.36 ± 0.43", "33.8 ± 3.6"); "%.4g" for both when the error is not finite
// or not positive. `sign`: a + before a positive value (a bias, a difference).
std::string measured_text(double v, double e, bool sign = false);
std::string html_escape(const std::string& s);
std::string markdown_cell(const std::string& s);
std::string utc_now();

}  // namespace repose
