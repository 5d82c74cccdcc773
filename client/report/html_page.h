// The report page: what a report holds (figures, tables, notes, data files) and the
// self-contained index.html written from it (docs/report.md).
#pragma once

#include <string>
#include <vector>

#include "engine/io/file_info.h"

namespace graindem::client::report {

struct Figure {
  std::string name;     // name.png, name.svg, name.gp body
  std::string caption;  // HTML
  std::string body;     // gnuplot commands after the terminal is set
  bool square = false;
};

struct Table {
  std::string title;
  std::vector<std::string> header;
  std::vector<std::vector<std::string>> rows;
};

struct Report {
  std::string title, subtitle;
  std::vector<Figure> figures;
  std::vector<Table> tables;
  std::vector<std::string> notes;  // HTML paragraphs
  std::vector<std::string> data_files;
};

// `v` with `digits` significant digits (%g).
std::string Short(double v, int digits = 4);

// `s` with <, >, & and " escaped for HTML text and attribute values.
std::string Html(const std::string& s);

// A table of a file's scalar attributes (name, value; numbers with 6 significant digits),
// leaving out the names in `skip`.
Table AttributeTable(const std::string& title, const FileAttributes& attributes,
                     const std::vector<std::string>& skip = {});

// The page: title, figures (SVG, with links to SVG and PNG), tables, notes and the list of
// data files; a script marks the body with data-figures-loaded="loaded/total".
std::string IndexHtml(const Report& rep);

}  // namespace graindem::client::report
