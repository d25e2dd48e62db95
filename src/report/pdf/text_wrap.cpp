#include "report/pdf/text_wrap.h"

#include <algorithm>

#include "report/pdf/markup.h"

namespace skinbot::report {
namespace {

size_t utf8Len(unsigned char c) {
  return c < 0x80 ? 1 : (c >> 5) == 0x6 ? 2 : (c >> 4) == 0xE ? 3 : (c >> 3) == 0x1E ? 4 : 1;
}

}  // namespace

std::vector<InlineWord> inlineWords(std::string_view markup, bool bold, double size,
                                    const TextMeasure& measure) {
  std::vector<InlineWord> out;
  bool space = false;
  for (const Span& sp : parseInline(markup)) {
    const PdfFont f = sp.mono             ? PdfFont::kMono
                      : (sp.bold || bold) ? PdfFont::kBold
                                          : PdfFont::kRegular;
    std::string cur;
    auto finish = [&]() {
      if (cur.empty()) return;
      out.push_back({cur, f, measure.width(cur, f, size), space && !out.empty()});
      cur.clear();
      space = false;
    };
    for (char c : sp.text) {
      if (c == ' ' || c == '\t' || c == '\n') {
        finish();
        space = true;
      } else {
        cur += c;
      }
    }
    finish();
  }
  return out;
}

std::vector<TextLine> wrapInline(std::string_view markup, bool bold, double size, double max_w,
                                 const TextMeasure& measure) {
  auto w = [&](std::string_view s, PdfFont f) { return measure.width(s, f, size); };
  std::vector<InlineWord> ws = inlineWords(markup, bold, size, measure);
  // Words wider than a line are cut between characters. Widths compare with a slack: a table
  // column sized to a word's width plus padding gives back max_w = (w + pad) - pad, which
  // rounding can make a hair less than w ("skeletal_line" cut into "skeletal_lin" + "e").
  constexpr double kSlack = 1e-6;  // points
  std::vector<InlineWord> fitted;
  for (InlineWord& wd : ws) {
    if (wd.w <= max_w + kSlack) {
      fitted.push_back(std::move(wd));
      continue;
    }
    std::string piece;
    bool first = true;
    for (size_t i = 0; i < wd.text.size();) {
      const size_t n =
          std::min(utf8Len(static_cast<unsigned char>(wd.text[i])), wd.text.size() - i);
      const std::string next = piece + wd.text.substr(i, n);
      if (!piece.empty() && w(next, wd.font) > max_w + kSlack) {
        fitted.push_back({piece, wd.font, w(piece, wd.font), first && wd.space_before, !first});
        first = false;
        piece = wd.text.substr(i, n);
      } else {
        piece = next;
      }
      i += n;
    }
    fitted.push_back({piece, wd.font, w(piece, wd.font), first && wd.space_before, !first});
  }
  std::vector<TextLine> lines(1);
  double x = 0.0;
  for (size_t i = 0; i < fitted.size();) {
    // A group: a word and the words glued to it without a space ("**bold**,").
    size_t j = i + 1;
    double gw = fitted[i].w;
    while (j < fitted.size() && !fitted[j].space_before && !fitted[j].cut_before)
      gw += fitted[j++].w;
    if (gw > max_w + kSlack) j = i + 1;  // a glued group wider than a line breaks between its words
    const double space = w(" ", fitted[i].font);
    if (!lines.back().runs.empty() && x + space + gw > max_w + kSlack) {
      lines.emplace_back();
      x = 0.0;
    }
    for (size_t k = i; k < j; ++k) {
      const InlineWord& wd = fitted[k];
      TextLine& L = lines.back();
      const bool sep = wd.space_before && !L.runs.empty();
      if (sep) x += w(" ", wd.font);
      if (!L.runs.empty() && L.runs.back().font == wd.font) {
        L.runs.back().text += (sep ? " " : "") + wd.text;
      } else {
        L.runs.push_back({wd.text, wd.font, x});
      }
      x += wd.w;
      L.width = x;
    }
    i = j;
  }
  return lines;
}

}  // namespace skinbot::report
