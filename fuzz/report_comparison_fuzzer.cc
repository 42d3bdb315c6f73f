// Harness reports as `handloop compare` and `suite --baseline` read them
// (sim/report_comparison.h): report.json and, after the first NUL byte of the input,
// the scenario's frames.jsonl with its timings. The report is then compared with
// itself and written as text and markdown.
#include <cstddef>
#include <cstdint>
#include <cstring>

#include "fuzz/fuzz_files.h"
#include "sim/input_error.h"
#include "sim/report_comparison.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  namespace sim = handloop::sim;
  namespace fuzz = handloop::fuzz;
  fuzz::ClearScratchDirectory();
  const auto* separator = static_cast<const std::uint8_t*>(std::memchr(data, 0, size));
  const std::size_t report_size = separator ? separator - data : size;
  fuzz::WriteScratchFile("report/report.json", data, report_size);
  if (separator) {
    fuzz::WriteScratchFile("report/frames.jsonl", separator + 1, size - report_size - 1);
  }
  try {
    const sim::ComparedReport report = sim::LoadComparedReport(fuzz::ScratchDirectory() / "report");
    const sim::ReportComparison comparison =
        sim::CompareReports(report, report, sim::ComparisonTolerances());
    sim::ComparisonText(comparison);
    sim::ComparisonMarkdown(comparison);
  } catch (const sim::InputError&) {
  }
  return 0;
}
