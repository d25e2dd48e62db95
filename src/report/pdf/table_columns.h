#pragma once
/// Column widths of a report table from its content.
#include <vector>

namespace skinbot::report {

/// What one column needs, in points, cell padding included.
struct ColumnExtent {
  double header = 0.0;            ///< header text on one line
  double body = 0.0;              ///< widest body cell on one line
  double word = 0.0;              ///< widest single word in the column (header or body)
  double header_two_lines = 0.0;  ///< narrowest width at which the header takes <= 2 lines
};

/// Widths (points) for columns sharing `available` points:
/// 1. every cell on one line if that fits; the table then stretches to `available` unless
///    it needs less than half of it (small tables keep their natural width);
/// 2. else body cells on one line; the spare width puts as many headers as possible on one
///    line (smallest need first), the others get their two-line width (a balanced break,
///    no dangling last word), and what is left stretches the other columns;
/// 3. else every column between its widest word and its one-line body width, scaled
///    alike; 4. else widths proportional to the widest words (words get cut).
/// The sum never exceeds `available`.
std::vector<double> tableColumnWidths(const std::vector<ColumnExtent>& columns, double available);

}  // namespace skinbot::report
