#pragma once
/// Mustache report templates rendered against JSON data into report markup
/// (report_templates/README.md describes both).
#include <nlohmann/json_fwd.hpp>
#include <string>
#include <string_view>
#include <vector>

namespace skinbot::report {

/// One line of rendered markup and the template line (1-based) that produced it; 0 when it
/// cannot be told (templates that change the mustache delimiters).
struct MarkupLine {
  std::string text;
  int template_line = 0;
};

/// Renders a mustache template (kainjow mustache) against `data` and splits the result into
/// lines, each tagged with its template line so that later errors (a missing image, an
/// unknown plot) can name the line the user has to edit.
///
/// Data mapping: objects and arrays as in mustache; strings as they are; integers and whole
/// floats in decimal (14152); other numbers to 4 significant digits without trailing zeros
/// (3.9, 11.06, 0.001424, 1.5 × 10⁻⁷: a safety net; callers format the numbers they show with
/// report/format_quantity.h and pass strings);
/// true/false as booleans; null and NaN as false, so an inverted section
/// ({{^weight_kg}}not yet computed{{/weight_kg}}) renders for missing data. A number 0 is
/// data and renders. For every array member "xs" of an object a boolean "has_xs" (true when
/// the array is not empty) is added unless the object already has that key, so a template
/// can write a table header once: {{#has_xs}}| header |...{{#xs}}| row |{{/xs}}{{/has_xs}}.
/// Escaping ({{x}}) protects the markup instead of HTML: see escapeMarkup;
/// {{{x}}} inserts markup as it is.
/// Throws Error(kBadInput) naming `template_name` and the line for a template that does not
/// parse (unclosed or unopened section, unclosed tag).
std::vector<MarkupLine> renderTemplateLines(std::string_view template_text,
                                            const nlohmann::json& data,
                                            std::string_view template_name = "template");

/// renderTemplateLines joined with '\n' (for tests and for looking at the markup).
std::string renderTemplate(std::string_view template_text, const nlohmann::json& data,
                           std::string_view template_name = "template");

/// The escape used for {{x}}: backslash before '\\', '|', '*' and '`' anywhere, before the
/// first character when the value would otherwise start a block ("# ", "- ", "![", "[[",
/// ":::"), and before the colon of a leading "Table:"; each line of a multi-line value is
/// treated so. The markup parser removes the backslashes.
std::string escapeMarkup(std::string_view value);

}  // namespace skinbot::report
