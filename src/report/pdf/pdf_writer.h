#pragma once
/// PDF design reports: a mustache template rendered against JSON data into report markup,
/// laid out on A4 pages and written with libharu (embedded DejaVu fonts, UTF-8 text, vector
/// plots, 8-bit RGB images). Markup syntax: report_templates/README.md.
#include <filesystem>
#include <map>
#include <nlohmann/json_fwd.hpp>
#include <string>

#include "report/pdf/markup.h"
#include "report/plot/line_plot.h"

namespace skinbot::report {

/// Options of the PDF writer.
struct PdfOptions {
  /// Running header title; empty: the cover title, else the first "# " heading.
  std::string title;
  /// Footer text on the left of every page; empty: "skinbot <version>".
  std::string footer;
  /// Body font size in points, in [7, 14].
  double body_font_size_pt = 10.0;
  /// Number "##" and "###" headings (1, 1.1, ...).
  bool number_sections = true;
  /// Images are downsampled to at most this resolution at the size they are placed
  /// (dots per inch, >= 50); 0 keeps every pixel.
  int max_image_dpi = 200;
};

/// Renders `template_file` (mustache) against `data` and writes the report to `out_pdf`.
///
/// data: any JSON object; the key "skinbot_version" is added (the build's version) when
///   absent. plots: LinePlots referenced by [[plot:NAME]]. base_dir: image paths in the
///   markup are relative to it. The PDF is written atomically (temporary sibling file,
///   renamed when complete): after any error no partial or temporary file is left and an
///   existing out_pdf is untouched.
/// Throws Error(kIo) when the template cannot be read or the PDF not written (libharu errors
/// carry libharu's code); Error(kBadInput) naming the template and line for template or
/// markup errors, a missing or unreadable image (with the path looked for), an unknown plot
/// name (with the names available) and invalid plots.
void writeReportPdf(const std::filesystem::path& template_file, const nlohmann::json& data,
                    const std::map<std::string, LinePlot>& plots,
                    const std::filesystem::path& base_dir, const std::filesystem::path& out_pdf,
                    const PdfOptions& options = {});

/// Lower level: writes already parsed markup (see writeReportPdf for the rest).
void writeMarkupPdf(const Markup& markup, const std::map<std::string, LinePlot>& plots,
                    const std::filesystem::path& base_dir, const std::filesystem::path& out_pdf,
                    const PdfOptions& options = {});

}  // namespace skinbot::report
