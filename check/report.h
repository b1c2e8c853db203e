// Reports of the regression checker: the terminal summary, check.json and check.html.
#pragma once
#include <iosfwd>

#include "check/checker.h"

namespace talus::check {
// one line per case (regression, missing, extra, input changed, pass*, pass; worst first) with its worst
// quantity, then the details sorted by severity
void print_summary(const Result& r, const Options& o, std::ostream& out);
// RUN/.check/check.json and RUN/.check/check.html (the image triplets are already under RUN/.check/)
void write_reports(const Result& r, const Options& o);
std::string html_report(const Result& r, const Options& o);
}  // namespace talus::check
