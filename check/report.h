// Reports of the regression checker: the terminal summary, check.json and check.html.
#pragma once
#include <iosfwd>

#include "check/checker.h"

namespace talus::check {
// one line per case (pass/warn/fail, worst item), then every failure and warning
void print_summary(const Result& r, const Options& o, std::ostream& out);
// RUN/check.json and RUN/check.html (the image triplets are already under RUN/check/)
void write_reports(const Result& r, const Options& o);
std::string html_report(const Result& r, const Options& o);
}  // namespace talus::check
