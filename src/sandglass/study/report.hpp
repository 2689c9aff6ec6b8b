#pragma once
// Outputs of a study in OUT: results.csv (every run), levels.csv (per level), study.json (every
// number; keys include alpha, beta, a, b, r2), fig_*.png (drawn by scripts/plot_study.py, which
// is compiled in: run/plot.hpp), and report.html, self-contained (figures as base64 data URIs).
// io-like: writes, never runs physics.
#include <string>

#include "sandglass/study/report_kit.hpp"
#include "sandglass/study/study.hpp"

namespace sg::study {

// Write every output; returns whether the figures could be drawn (python3 + matplotlib).
// figures = false leaves the PNGs out (tests of the numbers).
ReportFiles write_report(const StudyResults& r, const std::string& out_dir, bool figures = true);

// The plain-text summary printed at the end of a study.
std::string summary_text(const StudyResults& r, const std::string& out_dir);

}  // namespace sg::study
