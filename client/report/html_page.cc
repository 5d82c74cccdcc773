#include "client/report/html_page.h"

#include <algorithm>
#include <cstdio>
#include <sstream>
#include <type_traits>
#include <variant>

namespace graindem::client::report {

std::string Short(double v, int digits) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.*g", digits, v);
  return buf;
}

std::string Html(const std::string& s) {
  std::string out;
  for (char c : s) {
    switch (c) {
      case '<':
        out += "&lt;";
        break;
      case '>':
        out += "&gt;";
        break;
      case '&':
        out += "&amp;";
        break;
      case '"':
        out += "&quot;";
        break;
      default:
        out += c;
    }
  }
  return out;
}

Table AttributeTable(const std::string& title, const FileAttributes& attributes,
                     const std::vector<std::string>& skip) {
  Table t{title, {"parameter (unit in the name)", "value"}, {}};
  for (const FileAttribute& a : attributes) {
    if (std::find(skip.begin(), skip.end(), a.name) != skip.end()) continue;
    const std::string value = std::visit(
        [](const auto& v) -> std::string {
          using T = std::decay_t<decltype(v)>;
          if constexpr (std::is_same_v<T, std::string>) {
            return v;
          } else if constexpr (std::is_same_v<T, double>) {
            return Short(v, 6);
          } else {
            return std::to_string(v);
          }
        },
        a.value);
    t.rows.push_back({a.name, value});
  }
  return t;
}

std::string IndexHtml(const Report& rep) {
  std::ostringstream o;
  o << "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n<title>"
    << Html(rep.title)
    << "</title>\n<style>\nbody{font-family:sans-serif;max-width:1000px;margin:2em auto;padding:0 "
       "1em;color:#222}\n"
       "figure{margin:2em 0}figure img{max-width:100%;border:1px solid #ddd}\n"
       "figcaption{font-size:0.95em;color:#444}table{border-collapse:collapse;margin:1em "
       "0;font-size:0.9em}\n"
       "td,th{border:1px solid #ccc;padding:3px 8px;text-align:left}th{background:#f2f2f2}\n"
       "pre{white-space:pre-wrap;font-size:0.85em;background:#f8f8f8;padding:0.5em}\n</style>\n</"
       "head>\n"
    << "<body>\n<h1>" << Html(rep.title) << "</h1>\n<p>" << rep.subtitle << "</p>\n";
  o << "<h2>Figures</h2>\n";
  for (const Figure& fig : rep.figures) {
    o << "<figure id=\"" << fig.name << "\"><img src=\"" << fig.name << ".svg\" alt=\"" << fig.name
      << "\"><figcaption>" << fig.caption << " <a href=\"" << fig.name
      << ".png\">PNG</a> · <a href=\"" << fig.name << ".svg\">SVG</a></figcaption></figure>\n";
  }
  o << "<h2>Parameters and results</h2>\n";
  for (const Table& t : rep.tables) {
    o << "<h3>" << Html(t.title) << "</h3>\n<table>\n<tr>";
    for (const std::string& h : t.header) o << "<th>" << Html(h) << "</th>";
    o << "</tr>\n";
    for (const auto& row : t.rows) {
      o << "<tr>";
      for (const std::string& c : row) o << "<td>" << Html(c) << "</td>";
      o << "</tr>\n";
    }
    o << "</table>\n";
  }
  for (const std::string& n : rep.notes) o << n << "\n";
  o << "<h2>Data files</h2>\n<p>Each figure is drawn by gnuplot (<code>report.gp</code>) from "
       "these "
       "columns (SI units, full precision; the header line names each column and its "
       "unit):</p>\n<ul>\n";
  for (const std::string& d : rep.data_files)
    o << "<li><a href=\"" << d << "\">" << d << "</a></li>\n";
  o << "</ul>\n"
       "<script>\nwindow.addEventListener('load', function () {\n"
       "  var images = document.querySelectorAll('figure img'), loaded = 0;\n"
       "  images.forEach(function (im) {\n"
       "    if (im.complete && im.naturalWidth > 0) loaded++;\n"
       "    else console.error('figure did not load: ' + im.getAttribute('src'));\n"
       "  });\n"
       "  document.body.setAttribute('data-figures-loaded', loaded + '/' + images.length);\n"
       "});\n</script>\n</body>\n</html>\n";
  return o.str();
}

}  // namespace graindem::client::report
