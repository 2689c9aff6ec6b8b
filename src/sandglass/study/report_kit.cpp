#include "sandglass/study/report_kit.hpp"

#include <fmt/format.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "sandglass/run/plot.hpp"

namespace fs = std::filesystem;

namespace sg::study {
namespace {

std::string read_bytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

}  // namespace

std::string csv_quote(const std::string& s) {
  std::string o = "\"";
  for (char ch : s) {
    if (ch == '"') o += '"';
    if (ch != '\n') o += ch;
  }
  return o + "\"";
}
std::string html_escape(const std::string& s) {
  std::string o;
  for (char ch : s) {
    switch (ch) {
      case '<':
        o += "&lt;";
        break;
      case '>':
        o += "&gt;";
        break;
      case '&':
        o += "&amp;";
        break;
      case '"':
        o += "&quot;";
        break;
      default:
        o += ch;
    }
  }
  return o;
}
std::string base64(const std::string& s) {
  static const char* t = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string o;
  o.reserve((s.size() + 2) / 3 * 4);
  size_t k = 0;
  for (; k + 2 < s.size(); k += 3) {
    const unsigned v = (static_cast<unsigned char>(s[k]) << 16) |
                       (static_cast<unsigned char>(s[k + 1]) << 8) |
                       static_cast<unsigned char>(s[k + 2]);
    o += t[(v >> 18) & 63];
    o += t[(v >> 12) & 63];
    o += t[(v >> 6) & 63];
    o += t[v & 63];
  }
  if (k + 1 == s.size()) {
    const unsigned v = static_cast<unsigned char>(s[k]) << 16;
    o += t[(v >> 18) & 63];
    o += t[(v >> 12) & 63];
    o += "==";
  } else if (k + 2 == s.size()) {
    const unsigned v =
        (static_cast<unsigned char>(s[k]) << 16) | (static_cast<unsigned char>(s[k + 1]) << 8);
    o += t[(v >> 18) & 63];
    o += t[(v >> 12) & 63];
    o += t[(v >> 6) & 63];
    o += '=';
  }
  return o;
}

ReportFiles draw_figures(const std::string& out, const std::string& script_name) {
  const PlotOutcome p = run_plot(script_name, out);
  ReportFiles rf;
  rf.figures = p.drawn;
  if (!p.drawn)
    rf.figure_message =
        script_name + ": " + p.message + "; the numbers are in the CSV files and study.json";
  return rf;
}

std::string figure_html(const std::string& out, const std::string& file, const std::string& alt) {
  const std::string path = out + "/" + file;
  if (!fs::exists(path)) return fmt::format("<p class=\"missing\">figure {} not drawn</p>", file);
  return fmt::format(
      "<figure><img src=\"data:image/png;base64,{}\" alt=\"{}\"><figcaption>{}"
      "</figcaption></figure>",
      base64(read_bytes(path)), html_escape(alt), html_escape(alt));
}

std::string html_head(const std::string& title) {
  return R"(<!DOCTYPE html>
<html lang="en"><head><meta charset="utf-8"><title>)" +
         html_escape(title) + R"(</title>
<style>
body{font-family:sans-serif;max-width:1000px;margin:2em auto;padding:0 1em;color:#222}
table{border-collapse:collapse;margin:1em 0;font-size:0.9em}
td,th{border:1px solid #bbb;padding:3px 7px;text-align:right}
th{background:#eee} td.l,th.l{text-align:left}
figure{display:inline-block;margin:0.5em;width:46%;vertical-align:top}
figure img{width:100%} figcaption{font-size:0.85em;color:#555}
.missing,.failed{color:#a00} code{background:#f4f4f4;padding:0 3px}
</style></head><body>
)";
}

std::string html_tail() {
  return R"(<script>
window.addEventListener('load', function () {
  var imgs = document.images, ok = 0;
  for (var i = 0; i < imgs.length; i++) if (imgs[i].complete && imgs[i].naturalWidth > 0) ok++;
  document.body.setAttribute('data-images', ok + '/' + imgs.length);
  document.body.setAttribute('data-tables', String(document.getElementsByTagName('table').length));
  document.body.setAttribute('data-ready', 'yes');
});
</script>
</body></html>
)";
}

}  // namespace sg::study
