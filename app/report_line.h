// The line `report`, `run`, `sweep` and `gate` print when they have written a report.
#pragma once

#include "report/report_writer.h"

namespace fxt::app {

void printReportWritten(const report::ReportSummary& summary);

}  // namespace fxt::app
