#include "report/pdf/page_layout.h"

#include <algorithm>
#include <cmath>
#include <regex>

#include "core/error.h"
#include "report/pdf/table_columns.h"
#include "report/pdf/text_wrap.h"

namespace skinbot::report {
namespace {

constexpr Rgb kInk{33, 37, 41};
constexpr Rgb kAccent{23, 67, 120};
constexpr Rgb kMuted{98, 106, 116};
constexpr Rgb kRule{150, 158, 170};
constexpr Rgb kHeaderFill{224, 231, 241};
constexpr Rgb kZebra{246, 248, 250};

/// Text style of a wrapped block.
struct Face {
  double size = 10.0;
  bool bold = false;
  Rgb colour = kInk;
};

class Layouter {
 public:
  Layouter(const Markup& m, const std::map<std::string, ImageSize>& images,
           const std::map<std::string, LinePlot>& plots, const TextMeasure& measure,
           const PageStyle& st)
      : m_(m), images_(images), plots_(plots), measure_(measure), st_(st) {
    left_ = st.margin_left;
    width_ = st.page_width - st.margin_left - st.margin_right;
    top_ = st.margin_top;
    bottom_ = st.page_height - st.margin_bottom;
    lh_ = st.body_size * st.line_spacing;
  }

  std::vector<LaidOutPage> run() {
    title_ = st_.header_title.empty() ? documentTitle(m_) : st_.header_title;
    for (size_t i = 0; i < m_.blocks.size(); ++i) {
      next_ = i + 1 < m_.blocks.size() ? &m_.blocks[i + 1] : nullptr;
      block(m_.blocks[i]);
    }
    if (pages_.empty()) newPage();
    addHeadersAndFooters();
    return std::move(pages_);
  }

 private:
  // ---- pages ---------------------------------------------------------------------------
  void newPage() {
    pages_.emplace_back();
    page_sections_.push_back(section_);
    y_ = top_;
  }
  std::vector<PageOp>& ops() {
    if (pages_.empty()) newPage();
    return pages_.back().ops;
  }
  [[nodiscard]] bool atPageTop() const { return pages_.empty() || y_ <= top_ + 0.01; }
  /// Starts a new page unless `h` points still fit (or the page is empty).
  void ensure(double h) {
    if (pages_.empty()) newPage();
    if (force_new_page_) {
      force_new_page_ = false;
      if (!atPageTop() || pages_.back().cover) newPage();
    }
    if (y_ + h > bottom_ + 0.01 && !atPageTop()) newPage();
  }

  // ---- text ----------------------------------------------------------------------------
  [[nodiscard]] double w(std::string_view s, PdfFont f, double size) const {
    return measure_.width(s, f, size);
  }

  std::vector<InlineWord> words(std::string_view markup, const Face& face) const {
    return inlineWords(markup, face.bold, face.size, measure_);
  }
  std::vector<TextLine> wrap(std::string_view markup, const Face& face, double max_w) const {
    return wrapInline(markup, face.bold, face.size, max_w, measure_);
  }

  /// Emits one wrapped line with its top at `line_top`; `centre_in` > 0 centres it in that
  /// width (or right-aligns it there when `right`).
  void emitLine(const TextLine& L, double x0, double line_top, const Face& face, double lh,
                double centre_in = 0.0, bool right = false) {
    double dx = 0.0;
    if (centre_in > 0.0) dx = right ? centre_in - L.width : (centre_in - L.width) / 2;
    const double baseline = line_top + 0.5 * (lh - face.size) + 0.80 * face.size;
    for (const TextRun& r : L.runs)
      ops().push_back(TextOp{{x0 + dx + r.x, baseline}, r.text, r.font, face.size, face.colour});
  }

  /// Flows wrapped text at the cursor, breaking pages between lines.
  void flow(std::string_view markup, const Face& face, double indent, double lh) {
    for (const TextLine& L : wrap(markup, face, width_ - indent)) {
      ensure(lh);
      emitLine(L, left_ + indent, y_, face, lh);
      y_ += lh;
    }
  }

  // ---- blocks --------------------------------------------------------------------------
  void block(const Block& b) {
    std::visit([&](const auto& c) { place(c, b); }, b.content);
  }

  /// A rough minimum height of the start of a block, to keep headings with what follows.
  double startHeight(const Block* b) const {
    if (!b) return 0.0;
    if (std::holds_alternative<Paragraph>(b->content) ||
        std::holds_alternative<BulletList>(b->content))
      return 2 * lh_;
    if (std::holds_alternative<Table>(b->content)) return 4 * lh_;
    if (std::holds_alternative<Heading>(b->content)) return 4 * lh_;
    if (const auto* f = std::get_if<FigureRow>(&b->content)) return figureRowHeight(*f);
    if (const auto* p = std::get_if<PlotRef>(&b->content)) return plotHeight(*p) + 2 * lh_;
    return 0.0;
  }

  void place(const Heading& h, const Block&) {
    std::string text = h.text;
    Face face{st_.body_size, true, kAccent};
    double before = 0, after = 0;
    if (h.level == 1) {
      face.size = st_.body_size * 2.0;
      before = 6;
      after = 10;
    } else if (h.level == 2) {
      face.size = st_.body_size * 1.4;
      before = 16;
      after = 6;
      ++h2_;
      h3_ = 0;
      if (st_.number_sections) text = std::to_string(h2_) + "\u2002" + text;
    } else {
      face.size = st_.body_size * 1.15;
      face.colour = kInk;
      before = 10;
      after = 4;
      ++h3_;
      if (st_.number_sections && h2_ > 0)
        text = std::to_string(h2_) + "." + std::to_string(h3_) + "\u2002" + text;
    }
    const double lh = face.size * 1.25;
    const std::vector<TextLine> lines = wrap(text, face, width_);
    const double h_total = before + lh * static_cast<double>(lines.size()) + after;
    ensure(h_total + startHeight(next_));
    if (!atPageTop()) y_ += before;
    if (h.level >= 2) pages_.back().outline.push_back({h.level, plainText(text), y_});
    if (h.level == 2) {
      section_ = plainText(h.text);
      if (page_sections_.back().empty() || atPageTop()) page_sections_.back() = section_;
    }
    for (const TextLine& L : lines) {
      emitLine(L, left_, y_, face, lh);
      y_ += lh;
    }
    if (h.level == 1) {
      ops().push_back(LineOp{{left_, y_ + 2}, {left_ + width_, y_ + 2}, 1.2, kAccent});
      y_ += 4;
    }
    y_ += after;
  }

  void place(const Paragraph& p, const Block&) {
    flow(p.text, Face{st_.body_size, false, kInk}, 0.0, lh_);
    y_ += 0.55 * lh_;
  }

  void place(const BulletList& list, const Block&) {
    const Face face{st_.body_size, false, kInk};
    for (const BulletItem& it : list.items) {
      const double indent = 14.0 * (it.level + 1);
      bool first = true;
      for (const TextLine& L : wrap(it.text, face, width_ - indent)) {
        ensure(lh_);
        if (first) {
          const char* mark = it.level == 0 ? "\u2022" : "\u2013";
          const double baseline = y_ + 0.5 * (lh_ - face.size) + 0.80 * face.size;
          ops().push_back(TextOp{
              {left_ + indent - 9.0, baseline}, mark, PdfFont::kRegular, face.size, kAccent});
          first = false;
        }
        emitLine(L, left_ + indent, y_, face, lh_);
        y_ += lh_;
      }
      y_ += 1.5;
    }
    y_ += 0.45 * lh_;
  }

  void place(const PageBreak&, const Block&) {
    if (!atPageTop()) newPage();
  }

  // ---- tables --------------------------------------------------------------------------
  static bool numeric(const std::string& s) {
    static const std::regex kNum(
        R"(^(\+|-|\xE2\x88\x92|\xC2\xB1)?[0-9][0-9,]*(\.[0-9]+)?([eE][+-]?[0-9]+)?$)");
    return std::regex_match(s, kNum);
  }

  void place(const Table& t, const Block&) {
    const size_t nc = t.header.size();
    const double fs = st_.body_size * 0.9, clh = fs * 1.3, px = 5.0, py = 3.2;
    const Face head_face{fs, true, kInk}, body_face{fs, false, kInk};
    std::vector<ColumnExtent> ext(nc);
    auto measureCell = [&](const std::string& cell, const Face& f, size_t c, double* natural) {
      double total = 0.0;
      for (const InlineWord& wd : words(cell, f)) {
        ext[c].word = std::max(ext[c].word, wd.w + 2 * px);
        total += wd.w + (wd.space_before ? w(" ", wd.font, f.size) : 0.0);
      }
      *natural = std::max(*natural, total + 2 * px);
    };
    for (size_t c = 0; c < nc; ++c) measureCell(t.header[c], head_face, c, &ext[c].header);
    for (const auto& row : t.rows)
      for (size_t c = 0; c < nc; ++c) measureCell(row[c], body_face, c, &ext[c].body);
    for (size_t c = 0; c < nc; ++c) {
      // Narrowest width that keeps the header on two lines (bisection on the wrap).
      double lo = ext[c].word, hi = std::max(ext[c].word, ext[c].header);
      for (int it = 0; it < 24 && hi - lo > 0.25; ++it) {
        const double mid = 0.5 * (lo + hi);
        (wrap(t.header[c], head_face, mid - 2 * px).size() <= 2 ? hi : lo) = mid;
      }
      ext[c].header_two_lines = hi;
    }
    const std::vector<double> cw = tableColumnWidths(ext, width_);
    std::vector<ColumnAlign> align = t.align;
    align.resize(nc, ColumnAlign::kAuto);
    for (size_t c = 0; c < nc; ++c) {
      if (align[c] != ColumnAlign::kAuto) continue;
      bool num = !t.rows.empty(), any = false;
      for (const auto& row : t.rows) {
        const std::string s = plainText(row[c]);
        if (s.empty()) continue;
        any = true;
        num = num && numeric(s);
      }
      align[c] = num && any ? ColumnAlign::kRight : ColumnAlign::kLeft;
    }
    double table_w = 0;
    for (double v : cw) table_w += v;

    struct Row {
      std::vector<std::vector<TextLine>> cells;
      double h = 0;
    };
    auto makeRow = [&](const std::vector<std::string>& cells, const Face& f) {
      Row r;
      size_t most = 1;
      for (size_t c = 0; c < nc; ++c) {
        r.cells.push_back(wrap(cells[c], f, cw[c] - 2 * px));
        most = std::max(most, r.cells.back().size());
      }
      r.h = static_cast<double>(most) * clh + 2 * py;
      return r;
    };
    const Row header = makeRow(t.header, head_face);
    std::vector<Row> rows;
    for (const auto& cells : t.rows) rows.push_back(makeRow(cells, body_face));

    // Header cells sit on the bottom line of the header row, body cells at the top.
    auto drawRow = [&](const Row& r, const Face& f, std::optional<Rgb> fill, bool bottom_align) {
      if (fill) ops().push_back(RectOp{{left_, y_, table_w, r.h}, fill, std::nullopt, 0});
      double x = left_;
      for (size_t c = 0; c < nc; ++c) {
        double ly = y_ + py;
        if (bottom_align) ly = y_ + r.h - py - static_cast<double>(r.cells[c].size()) * clh;
        for (const TextLine& L : r.cells[c]) {
          const double inner = cw[c] - 2 * px;
          if (align[c] == ColumnAlign::kLeft)
            emitLine(L, x + px, ly, f, clh);
          else
            emitLine(L, x + px, ly, f, clh, inner, align[c] == ColumnAlign::kRight);
          ly += clh;
        }
        x += cw[c];
      }
      y_ += r.h;
    };
    auto rule = [&](double width) {
      ops().push_back(LineOp{{left_, y_}, {left_ + table_w, y_}, width, kRule});
    };
    auto drawHeader = [&]() {
      rule(0.9);
      drawRow(header, head_face, kHeaderFill, true);
      rule(0.5);
    };

    std::vector<TextLine> caption_lines;
    const Face cap_face{fs, false, kMuted};
    if (!t.caption.empty()) {
      ++tables_;
      caption_lines =
          wrap("**Table " + std::to_string(tables_) + ".** " + t.caption, cap_face, width_);
    }
    // No lone row at a page break: the first two rows start the table together and the
    // last one does not go over alone.
    constexpr size_t kKeep = 2;
    double first_rows = 0.0;
    for (size_t i = 0; i < std::min(kKeep, rows.size()); ++i) first_rows += rows[i].h;
    ensure(static_cast<double>(caption_lines.size()) * clh + (caption_lines.empty() ? 0 : 3) +
           header.h + first_rows + 2);
    for (const TextLine& L : caption_lines) {
      emitLine(L, left_, y_, cap_face, clh);
      y_ += clh;
    }
    if (!caption_lines.empty()) y_ += 3;
    drawHeader();
    size_t on_page = 0;  // body rows drawn on the current page
    for (size_t i = 0; i < rows.size(); ++i) {
      const bool overflows = y_ + rows[i].h > bottom_ + 0.01;
      const bool last_would_go_alone = i + 2 == rows.size() && on_page >= kKeep &&
                                       y_ + rows[i].h + rows[i + 1].h > bottom_ + 0.01;
      if (overflows || last_would_go_alone) {
        rule(0.5);
        newPage();
        drawHeader();
        on_page = 0;
      }
      ++on_page;
      drawRow(rows[i], body_face, i % 2 == 1 ? std::optional<Rgb>(kZebra) : std::nullopt, false);
    }
    rule(0.9);
    y_ += 0.9 * lh_;
  }

  // ---- figures -------------------------------------------------------------------------
  [[nodiscard]] const ImageSize& imageSize(const std::string& path) const {
    const auto it = images_.find(path);
    if (it == images_.end() || it->second.width <= 0 || it->second.height <= 0)
      throwInternal("layoutPages: no size for image '" + path + "'");
    return it->second;
  }

  /// Widths (points) of the images of a row, scaled to fit the text width and a height cap.
  std::vector<double> rowWidths(const FigureRow& f) const {
    const double gap = 12.0, max_h = 0.55 * (bottom_ - top_);
    std::vector<double> ws;
    double total = gap * static_cast<double>(f.images.size() - 1);
    for (const ImageRef& im : f.images) {
      const ImageSize& s = imageSize(im.path);
      double wd = im.width * width_;
      const double h = wd * s.height / s.width;
      if (h > max_h) wd *= max_h / h;
      ws.push_back(wd);
      total += wd;
    }
    if (total > width_) {
      const double f_scale = (width_ - gap * static_cast<double>(f.images.size() - 1)) /
                             (total - gap * static_cast<double>(f.images.size() - 1));
      for (double& v : ws) v *= f_scale;
    }
    return ws;
  }

  [[nodiscard]] double captionFs() const { return st_.body_size * 0.85; }

  double figureRowHeight(const FigureRow& f) const {
    const std::vector<double> ws = rowWidths(f);
    double h = 0;
    for (size_t i = 0; i < f.images.size(); ++i) {
      const ImageSize& s = imageSize(f.images[i].path);
      const size_t cap_lines =
          wrap("**Figure 00.** " + f.images[i].caption, Face{captionFs(), false, kInk}, ws[i])
              .size();
      h = std::max(
          h, ws[i] * s.height / s.width + 4 + static_cast<double>(cap_lines) * captionFs() * 1.3);
    }
    return h + 0.9 * lh_;
  }

  void place(const FigureRow& f, const Block&) {
    const std::vector<double> ws = rowWidths(f);
    const double gap = 12.0;
    ensure(figureRowHeight(f));
    double total = gap * static_cast<double>(f.images.size() - 1);
    for (double v : ws) total += v;
    double x = left_ + (width_ - total) / 2;
    double row_h = 0;
    const Face cap{captionFs(), false, kMuted};
    const double clh = cap.size * 1.3;
    for (size_t i = 0; i < f.images.size(); ++i) {
      const ImageRef& im = f.images[i];
      const ImageSize& s = imageSize(im.path);
      const double h = ws[i] * s.height / s.width;
      ops().push_back(ImageOp{im.path, {x, y_, ws[i], h}});
      ops().push_back(RectOp{{x, y_, ws[i], h}, std::nullopt, Rgb{205, 210, 216}, 0.4});
      ++figures_;
      double cy = y_ + h + 4;
      const std::string text = "**Figure " + std::to_string(figures_) + ".** " + im.caption;
      const std::vector<TextLine> lines = wrap(text, cap, ws[i]);
      for (const TextLine& L : lines) {
        emitLine(L, x, cy, cap, clh, lines.size() == 1 ? ws[i] : 0.0);
        cy += clh;
      }
      row_h = std::max(row_h, cy - y_);
      x += ws[i] + gap;
    }
    y_ += row_h + 0.9 * lh_;
  }

  [[nodiscard]] const LinePlot& plotOf(const std::string& name) const {
    const auto it = plots_.find(name);
    if (it == plots_.end()) throwInternal("layoutPages: no plot named '" + name + "'");
    return it->second;
  }

  double plotHeight(const PlotRef& p) const {
    return std::min(p.width * width_ * 0.5, 0.45 * (bottom_ - top_));
  }

  void place(const PlotRef& p, const Block&) {
    const LinePlot& plot = plotOf(p.name);
    validateLinePlot(plot);
    const double pw = p.width * width_, ph = plotHeight(p);
    const std::string caption = p.caption.empty() ? plot.title : p.caption;
    const Face cap{captionFs(), false, kMuted};
    const double clh = cap.size * 1.3;
    const std::string text = "**Figure " + std::to_string(figures_ + 1) + ".** " + caption;
    const std::vector<TextLine> lines = wrap(text, cap, pw);
    ensure(ph + 4 + static_cast<double>(lines.size()) * clh + 0.9 * lh_);
    ++figures_;
    const double x = left_ + (width_ - pw) / 2;
    // The caption carries the title; drawing it in the figure too would say it twice.
    ops().push_back(PlotOp{p.name, {x, y_, pw, ph}, false});
    y_ += ph + 4;
    for (const TextLine& L : lines) {
      emitLine(L, x, y_, cap, clh, lines.size() == 1 ? pw : 0.0);
      y_ += clh;
    }
    y_ += 0.9 * lh_;
  }

  // ---- cover ---------------------------------------------------------------------------
  void place(const Cover& c, const Block&) {
    if (!pages_.empty() && !(atPageTop() && pages_.back().ops.empty())) newPage();
    if (pages_.empty()) newPage();
    pages_.back().cover = true;
    const double pw = st_.page_width;
    ops().push_back(RectOp{{0, 0, pw, 14}, kAccent, std::nullopt, 0});
    y_ = st_.page_height * 0.16;
    const Face title{st_.body_size * 2.8, true, kAccent};
    for (const TextLine& L : wrap(c.title, title, width_)) {
      emitLine(L, left_, y_, title, title.size * 1.2);
      y_ += title.size * 1.2;
    }
    if (!c.subtitle.empty()) {
      const Face sub{st_.body_size * 1.45, false, kMuted};
      y_ += 4;
      for (const TextLine& L : wrap(c.subtitle, sub, width_)) {
        emitLine(L, left_, y_, sub, sub.size * 1.3);
        y_ += sub.size * 1.3;
      }
    }
    y_ += 10;
    ops().push_back(LineOp{{left_, y_}, {left_ + 72, y_}, 2.5, kAccent});
    y_ += 14;
    const Face meta{st_.body_size * 1.1, false, kInk};
    if (!c.date.empty()) {
      for (const TextLine& L : wrap(c.date, meta, width_)) {
        emitLine(L, left_, y_, meta, meta.size * 1.45);
        y_ += meta.size * 1.45;
      }
    }
    for (const std::string& l : c.lines)
      for (const TextLine& L : wrap(l, meta, width_)) {
        emitLine(L, left_, y_, meta, meta.size * 1.45);
        y_ += meta.size * 1.45;
      }
    if (c.image) {
      const ImageSize& s = imageSize(*c.image);
      y_ += 24;
      const double avail_h = bottom_ - 30 - y_;
      double wd = 0.85 * width_, h = wd * s.height / s.width;
      if (h > avail_h) {
        wd *= avail_h / h;
        h = avail_h;
      }
      if (h > 40) {
        const double x = left_ + (width_ - wd) / 2;
        ops().push_back(ImageOp{*c.image, {x, y_, wd, h}});
        y_ += h;
      }
    }
    if (!st_.footer_left.empty()) {
      const Face small{st_.body_size * 0.85, false, kMuted};
      ops().push_back(TextOp{{left_, st_.page_height - st_.margin_bottom + 30},
                             st_.footer_left,
                             PdfFont::kRegular,
                             small.size,
                             kMuted});
    }
    force_new_page_ = true;
  }

  // ---- running header and footer -------------------------------------------------------
  void addHeadersAndFooters() {
    const size_t n = pages_.size();
    const double fs = st_.body_size * 0.8;
    const double right = st_.page_width - st_.margin_right;
    for (size_t i = 0; i < n; ++i) {
      LaidOutPage& p = pages_[i];
      if (p.cover) continue;
      const double hy = st_.margin_top - 26;
      if (!title_.empty())
        p.ops.push_back(TextOp{{left_, hy}, title_, PdfFont::kRegular, fs, kMuted});
      const double title_w = w(title_, PdfFont::kRegular, fs);
      if (!page_sections_[i].empty() &&
          title_w + w(page_sections_[i], PdfFont::kRegular, fs) + 24 <= width_) {
        const std::string& s = page_sections_[i];
        p.ops.push_back(
            TextOp{{right - w(s, PdfFont::kRegular, fs), hy}, s, PdfFont::kRegular, fs, kMuted});
      }
      p.ops.push_back(LineOp{{left_, hy + 5}, {right, hy + 5}, 0.4, kRule});
      const double fy = st_.page_height - st_.margin_bottom + 30;
      if (!st_.footer_left.empty())
        p.ops.push_back(TextOp{{left_, fy}, st_.footer_left, PdfFont::kRegular, fs, kMuted});
      const std::string pn = "page " + std::to_string(i + 1) + " of " + std::to_string(n);
      p.ops.push_back(
          TextOp{{right - w(pn, PdfFont::kRegular, fs), fy}, pn, PdfFont::kRegular, fs, kMuted});
    }
  }

  const Markup& m_;
  const std::map<std::string, ImageSize>& images_;
  const std::map<std::string, LinePlot>& plots_;
  const TextMeasure& measure_;
  const PageStyle& st_;
  double left_ = 0, width_ = 0, top_ = 0, bottom_ = 0, lh_ = 0;
  double y_ = 0;
  std::vector<LaidOutPage> pages_;
  std::vector<std::string> page_sections_;
  std::string section_, title_;
  const Block* next_ = nullptr;
  bool force_new_page_ = false;
  int h2_ = 0, h3_ = 0, figures_ = 0, tables_ = 0;
};

}  // namespace

std::string documentTitle(const Markup& markup) {
  for (const Block& b : markup.blocks)
    if (const auto* c = std::get_if<Cover>(&b.content); c && !c->title.empty())
      return plainText(c->title);
  for (const Block& b : markup.blocks)
    if (const auto* h = std::get_if<Heading>(&b.content); h && h->level == 1)
      return plainText(h->text);
  return "";
}

std::vector<LaidOutPage> layoutPages(const Markup& markup,
                                     const std::map<std::string, ImageSize>& images,
                                     const std::map<std::string, LinePlot>& plots,
                                     const TextMeasure& measure, const PageStyle& style) {
  return Layouter(markup, images, plots, measure, style).run();
}

}  // namespace skinbot::report
