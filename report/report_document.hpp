// A report as one document (sections of paragraphs, lists, tables and figures), written
// out as Markdown and as self-contained HTML from the same model, so that the two cannot
// drift apart. The calibration report is built on it; the figure-set report still writes
// its two forms by hand (report_writer.cpp) and is to move here.
#pragma once
#include <string>
#include <vector>

namespace repose {

struct DocTable {
    std::vector<std::string> columns;
    std::vector<std::vector<std::string>> rows;
};

struct DocBlock {
    enum Kind { paragraph, bullets, table, figure } kind = paragraph;
    std::string text;                 // paragraph; figure: caption
    std::vector<std::string> items;   // bullets
    DocTable rows;                    // table
    std::string image, vector_image;  // figure: paths relative to the report
};

struct DocSection {
    std::string title;
    std::vector<DocBlock> blocks;
    DocSection& paragraph(std::string text);
    DocSection& bullets(std::vector<std::string> items);
    DocSection& table(DocTable t);
    DocSection& figure(std::string caption, std::string png, std::string svg = "");
};

struct ReportDocument {
    std::string title, provenance;
    std::vector<DocSection> sections;
    DocSection& section(std::string title);
};

std::string to_markdown(const ReportDocument& doc);
std::string to_html(const ReportDocument& doc);

// The text of report cells, shared by every report: a number by a printf format ("-" when
// not finite), value +- error, HTML and Markdown-table escaping, the time of writing.
std::string number_text(double v, const char* format);
std::string plus_minus_text(double v, double e, const char* format);
std::string html_escape(const std::string& s);
std::string markdown_cell(const std::string& s);
std::string utc_now();

}  // namespace repose
