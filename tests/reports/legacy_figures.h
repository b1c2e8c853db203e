// The paper's figures as built in C++ before they became data (see legacy_figures.cpp).
#pragma once
#include <vector>

#include "reports/figures.h"

namespace talus::reports::legacy {
std::vector<FigureSpec> build_figures(const RunData& run);
}  // namespace talus::reports::legacy
