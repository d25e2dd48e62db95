#pragma once
/// The report markup: a small block language produced by the mustache templates and laid
/// out into PDF pages (syntax in report_templates/README.md).
#include <optional>
#include <string>
#include <string_view>
#include <variant>
#include <vector>

#include "report/pdf/template_render.h"

namespace skinbot::report {

/// A run of inline text with one look. Backslash escapes are already removed.
struct Span {
  std::string text;
  bool bold = false;  ///< **bold**
  bool mono = false;  ///< `mono`
};

/// Splits inline markup into spans: **bold**, `mono`, backslash escapes (\* \| \` \\ and a
/// backslash before any ASCII punctuation). An unclosed ** or ` is kept as literal text.
std::vector<Span> parseInline(std::string_view text);

/// Inline text with the markup removed (escapes resolved, ** and ` dropped).
std::string plainText(std::string_view text);

struct Heading {
  int level = 1;     ///< 1: "# ", 2: "## ", 3: "### "
  std::string text;  ///< inline markup
};
struct Paragraph {
  std::string text;  ///< inline markup, source lines joined by spaces
};
struct BulletItem {
  int level = 0;     ///< 0 for "- ", 1 for "  - "
  std::string text;  ///< inline markup
};
struct BulletList {
  std::vector<BulletItem> items;
};
/// Column alignment from the separator row (":--" left, "--:" right, ":-:" centre) or kAuto:
/// right for columns whose body cells are all numbers, else left.
enum class ColumnAlign { kAuto, kLeft, kCenter, kRight };
struct Table {
  std::string caption;  ///< from a "Table: ..." line right before the table; may be empty
  std::vector<std::string> header;
  std::vector<ColumnAlign> align;              ///< one per column
  std::vector<std::vector<std::string>> rows;  ///< each has header.size() cells
};
struct ImageRef {
  std::string caption;  ///< inline markup
  std::string path;     ///< relative to the base directory given at render time
  double width = 0.5;   ///< fraction of the text width, in (0, 1]
};
/// Image lines that follow each other without a blank line: placed side by side.
struct FigureRow {
  std::vector<ImageRef> images;
};
struct PlotRef {
  std::string name;     ///< key into the caller's plots
  std::string caption;  ///< "[[plot:NAME|caption]]"; empty: the plot title is the caption
  double width = 1.0;   ///< fraction of the text width, in (0, 1]
};
struct PageBreak {};
struct Cover {
  std::string title, subtitle, date;
  std::vector<std::string> lines;  ///< "line:" entries, in order
  std::optional<std::string> image;
};

/// One block and where it came from.
struct Block {
  std::variant<Heading, Paragraph, BulletList, Table, FigureRow, PlotRef, PageBreak, Cover> content;
  int template_line = 0;  ///< 1-based template line of the block's first line; 0: unknown
  int markup_line = 0;    ///< 1-based line in the rendered markup
};

/// A parsed document.
struct Markup {
  std::string source_name;  ///< the template's name, for messages
  std::vector<Block> blocks;
};

/// Parses rendered markup. Throws Error(kBadInput) naming `source_name`, the template line
/// (or markup line) and what was expected: a heading deeper than ###, an image or plot line
/// with bad syntax or a width outside (0, 1], a table row with more cells than the header, a
/// table without header, an unterminated or unknown ::: block, an unknown cover key.
Markup parseMarkup(const std::vector<MarkupLine>& lines, std::string_view source_name);

/// "template 'X' line N" (or "... markup line M" when the template line is unknown): the
/// prefix used in messages about `block`.
std::string describeLocation(const Markup& markup, const Block& block);

}  // namespace skinbot::report
