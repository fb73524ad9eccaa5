#pragma once
// The evaluation report: report.md (tables in the layout of the paper's Table I, robustness,
// speed, sample frames), report.json (every number), stability.svg (the paper's Fig. 5).
#include <string>

#include "eval/evaluation.h"

namespace sixpack::eval {

struct ReportText {
  std::string markdown, json, stability_svg;
};

// `context` is a line for the report's header (config, command).
ReportText format_report(const EvalResults& results, const std::string& context);
// format_report's three files into out_dir (created if need be), each written atomically.
void write_report(const EvalResults& results, const std::string& out_dir,
                  const std::string& context);

}  // namespace sixpack::eval
