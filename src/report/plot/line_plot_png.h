#pragma once
/// Raster back-end of the line plot: an 8-bit RGB image drawn with OpenCV (anti-aliased lines,
/// Hershey fonts). Geometry comes from layoutLinePlot, as in the PDF.
#include "report/image.h"
#include "report/plot/line_plot.h"

namespace skinbot::report {

/// Renders `plot` into a width x height RGB image (white background). Font size and line
/// widths scale with the image size. If `layout_out` is given it receives the layout used
/// (device units = pixels, y down), e.g. to locate a limit line.
///
/// Text: OpenCV's Hershey font covers ASCII only, so "·" becomes ".", "±" "+/-", "°" " deg",
/// "²" "^2", "µ" "u", "−" "-"; other non-ASCII characters become "?". (The PDF back-end draws
/// the real characters with DejaVu.)
/// Throws Error(kBadInput) for an invalid plot (see validateLinePlot) or a size below 64 x 48.
Image renderLinePlotPng(const LinePlot& plot, int width, int height,
                        LinePlotLayout* layout_out = nullptr);

}  // namespace skinbot::report
