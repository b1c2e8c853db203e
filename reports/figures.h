// The report's figures: one per figure of the paper (Figs. 10, 12, 13, 14, 17, 18, 19, 20) with the
// same panels, and the figures the paper could not show (constraint violation, energy balance,
// latitude against the cone's limit, 5-s cost). Built from saved results only.
#pragma once
#include <string>
#include <vector>

#include "reports/run_data.h"
#include "reports/svg_plot.h"

namespace talus::reports {

// at most this many points per plotted series (see svg::decimate)
inline constexpr std::size_t kMaxPlotPoints = 2000;

struct FigureSpec {
  svg::Figure fig;
  std::string number;   // "10" for the paper's Fig. 10, "" beyond the paper
  std::string section;  // free-motion | range-of-motion | cost | link-length | beyond
  std::string heading;  // short title
  std::string caption;  // full caption (plain text)
  bool decimated = false;
  std::vector<std::string> notes;  // missing or failed cases
};

std::vector<FigureSpec> build_figures(const RunData& run);

}  // namespace talus::reports
