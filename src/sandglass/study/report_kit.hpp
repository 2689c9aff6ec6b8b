#pragma once
// What every study kind's outputs are made with: JSON, CSV and HTML quoting, the figures drawn
// by a compiled-in python script (run/plot.hpp), a self-contained HTML page (figures as data URIs) whose end
// marks the page for the browser test (data-images, data-tables, data-ready). io-like: writes,
// never runs physics.
#include <string>

#include "sandglass/io/json.hpp"

namespace sg::study {

using sg::json_number;  // io/json.hpp
using sg::json_string;
std::string csv_quote(const std::string& s);
std::string html_escape(const std::string& s);

// Base64 of bytes (RFC 4648, with padding).
std::string base64(const std::string& bytes);

struct ReportFiles {
  bool figures = false;        // the PNGs were drawn
  std::string figure_message;  // why not, when not
};

// Run the plotting script scripts/<script_name> (compiled in) on OUT through run_plot
// (run/plot.hpp: SANDGLASS_PYTHON, else /usr/bin/python3, then python3). Fails soft: the reason
// comes back in figure_message.
ReportFiles draw_figures(const std::string& out, const std::string& script_name);

// <figure> with OUT/file embedded, or a line saying it was not drawn.
std::string figure_html(const std::string& out, const std::string& file, const std::string& alt);

// The page's head (title, style) up to <body>, and its end (the browser test's marks).
std::string html_head(const std::string& title);
std::string html_tail();

}  // namespace sg::study
