#include "report/pdf/markup.h"

#include <cctype>
#include <cstdlib>
#include <regex>

#include "core/error.h"

namespace skinbot::report {
namespace {

std::string_view trim(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t' || s.back() == '\r'))
    s.remove_suffix(1);
  return s;
}

bool startsWith(std::string_view s, std::string_view p) { return s.substr(0, p.size()) == p; }

bool isPunct(char c) { return std::ispunct(static_cast<unsigned char>(c)) != 0; }

/// Index of the first unescaped occurrence of `needle` at or after `from`, or npos.
size_t findUnescaped(std::string_view s, std::string_view needle, size_t from = 0) {
  for (size_t i = from; i < s.size(); ++i) {
    if (s[i] == '\\' && i + 1 < s.size()) {
      ++i;
      continue;
    }
    if (s.substr(i, needle.size()) == needle) return i;
  }
  return std::string_view::npos;
}

/// Removes backslash escapes (for paths and plot names, which have no inline markup).
std::string unescape(std::string_view s) {
  std::string out;
  for (size_t i = 0; i < s.size(); ++i) {
    if (s[i] == '\\' && i + 1 < s.size() && isPunct(s[i + 1])) ++i;
    out += s[i];
  }
  return out;
}

class Parser {
 public:
  Parser(const std::vector<MarkupLine>& lines, std::string_view name) : lines_(lines) {
    doc_.source_name = std::string(name);
  }

  Markup run() {
    for (i_ = 0; i_ < lines_.size(); ++i_) line(lines_[i_].text);
    flush();
    return std::move(doc_);
  }

 private:
  [[noreturn]] void fail(size_t line_index, const std::string& what) const {
    Block b;
    b.template_line = lines_[line_index].template_line;
    b.markup_line = static_cast<int>(line_index) + 1;
    throwBadInput(describeLocation(doc_, b) + ": " + what + " (line: '" +
                  std::string(trim(lines_[line_index].text)) + "')");
  }

  Block& add(size_t line_index) {
    Block b;
    b.template_line = lines_[line_index].template_line;
    b.markup_line = static_cast<int>(line_index) + 1;
    doc_.blocks.push_back(std::move(b));
    return doc_.blocks.back();
  }

  void flush() {
    if (!para_.empty()) {
      add(para_start_).content = Paragraph{para_};
      para_.clear();
    }
    if (!bullets_.items.empty()) {
      add(bullets_start_).content = std::move(bullets_);
      bullets_ = {};
    }
    if (!figures_.images.empty()) {
      add(figures_start_).content = std::move(figures_);
      figures_ = {};
    }
    if (!caption_.empty()) fail(caption_line_, "a 'Table:' caption must be followed by a table");
  }

  void line(const std::string& raw) {
    const std::string_view s = trim(raw);
    if (s.empty()) {
      flush();
      return;
    }
    if (!caption_.empty() && s[0] != '|') flush();  // throws
    if (s == "\\pagebreak") {
      flush();
      add(i_).content = PageBreak{};
      return;
    }
    if (startsWith(s, ":::")) return fence(s);
    if (s[0] == '#') return heading(s);
    if (startsWith(s, "Table:")) {
      flush();
      caption_ = std::string(trim(s.substr(6)));
      if (caption_.empty()) caption_ = " ";
      caption_line_ = i_;
      return;
    }
    if (s[0] == '|') return table();
    if (startsWith(s, "![")) return image(s);
    if (startsWith(s, "[[plot:")) return plot(s);
    static const std::regex kBullet(R"(^( *)- (.*)$)");
    std::smatch m;
    if (std::regex_match(raw, m, kBullet)) {
      if (!para_.empty() || !figures_.images.empty()) flush();
      if (bullets_.items.empty()) bullets_start_ = i_;
      const int indent = static_cast<int>(m[1].length());
      bullets_.items.push_back({indent >= 2 ? 1 : 0, std::string(trim(m[2].str()))});
      return;
    }
    if (!bullets_.items.empty() && raw.size() > 1 && raw[0] == ' ' && raw[1] == ' ') {
      bullets_.items.back().text += " " + std::string(s);  // continuation of an item
      return;
    }
    paragraphLine(s);
  }

  void paragraphLine(std::string_view s) {
    if (!bullets_.items.empty() || !figures_.images.empty()) flush();
    if (para_.empty())
      para_start_ = i_;
    else
      para_ += ' ';
    para_ += std::string(s);
  }

  void heading(std::string_view s) {
    size_t n = 0;
    while (n < s.size() && s[n] == '#') ++n;
    if (n >= s.size() || s[n] != ' ') {
      paragraphLine(s);  // "#foo" is text, not a heading
      return;
    }
    if (n > 3) fail(i_, "headings go down to ### (found " + std::to_string(n) + " #)");
    flush();
    add(i_).content = Heading{static_cast<int>(n), std::string(trim(s.substr(n)))};
  }

  static std::vector<std::string> cells(std::string_view s) {
    std::vector<std::string> out;
    size_t start = 0;
    if (!s.empty() && s[0] == '|') start = 1;
    while (start <= s.size()) {
      size_t bar = findUnescaped(s, "|", start);
      const bool last = bar == std::string_view::npos;
      if (last) bar = s.size();
      const std::string_view cell = trim(s.substr(start, bar - start));
      if (!(last && cell.empty())) out.emplace_back(cell);
      if (last) break;
      start = bar + 1;
    }
    return out;
  }

  static bool separatorCell(const std::string& c, ColumnAlign* a) {
    static const std::regex kSep(R"(^(:?)-+(:?)$)");
    std::smatch m;
    if (!std::regex_match(c, m, kSep)) return false;
    const bool l = m[1].length() > 0, r = m[2].length() > 0;
    *a = l && r ? ColumnAlign::kCenter
         : r    ? ColumnAlign::kRight
         : l    ? ColumnAlign::kLeft
                : ColumnAlign::kAuto;
    return true;
  }

  void table() {
    flush_except_caption();
    Table t;
    t.caption = std::string(trim(caption_));
    caption_.clear();
    const size_t first = i_;
    bool have_header = false;
    for (; i_ < lines_.size(); ++i_) {
      const std::string_view s = trim(lines_[i_].text);
      if (s.empty() || s[0] != '|') break;
      std::vector<std::string> row = cells(s);
      std::vector<ColumnAlign> align(row.size());
      bool sep = !row.empty();
      for (size_t k = 0; k < row.size() && sep; ++k) sep = separatorCell(row[k], &align[k]);
      if (sep) {
        if (!have_header || !t.rows.empty())
          fail(i_, "a |---| separator row must directly follow the table's header row");
        if (row.size() != t.header.size())
          fail(i_, "separator row has " + std::to_string(row.size()) + " cells, header has " +
                       std::to_string(t.header.size()));
        t.align = align;
        continue;
      }
      if (!have_header) {
        if (row.empty()) fail(i_, "table header row has no cells");
        t.header = row;
        t.align.assign(row.size(), ColumnAlign::kAuto);
        have_header = true;
        continue;
      }
      if (row.size() > t.header.size())
        fail(i_, "table row has " + std::to_string(row.size()) + " cells but the header has " +
                     std::to_string(t.header.size()));
      row.resize(t.header.size());
      t.rows.push_back(std::move(row));
    }
    --i_;  // the loop in run() advances
    add(first).content = std::move(t);
  }

  void flush_except_caption() {
    const std::string c = caption_;
    caption_.clear();
    flush();
    caption_ = c;
  }

  double widthAttr(std::string_view rest, double fallback) const {
    rest = trim(rest);
    if (rest.empty()) return fallback;
    static const std::regex kAttr(R"(^\{\s*width\s*=\s*([^}\s]+)\s*\}$)");
    std::match_results<std::string_view::const_iterator> m;
    if (!std::regex_match(rest.begin(), rest.end(), m, kAttr))
      fail(i_, "expected '{width=F}' after the closing bracket, found '" + std::string(rest) + "'");
    const std::string v = m[1].str();
    char* end = nullptr;
    const double w = std::strtod(v.c_str(), &end);
    if (end != v.c_str() + v.size() || !(w > 0.0 && w <= 1.0))
      fail(i_, "width must be a fraction of the text width in (0, 1], found '" + v + "'");
    return w;
  }

  void image(std::string_view s) {
    const size_t close = findUnescaped(s, "](", 2);
    const size_t end = close == std::string_view::npos ? close : findUnescaped(s, ")", close + 2);
    if (end == std::string_view::npos) fail(i_, "expected ![caption](path){width=F}");
    ImageRef img;
    img.caption = std::string(trim(s.substr(2, close - 2)));
    img.path = unescape(trim(s.substr(close + 2, end - close - 2)));
    if (img.path.empty()) fail(i_, "image path is empty");
    img.width = widthAttr(s.substr(end + 1), 0.5);
    if (!para_.empty() || !bullets_.items.empty()) flush();
    if (figures_.images.empty()) figures_start_ = i_;
    figures_.images.push_back(std::move(img));
  }

  void plot(std::string_view s) {
    const size_t end = findUnescaped(s, "]]", 7);
    if (end == std::string_view::npos) fail(i_, "expected [[plot:NAME]] or [[plot:NAME|caption]]");
    const std::string_view inner = s.substr(7, end - 7);
    const size_t bar = findUnescaped(inner, "|");
    PlotRef p;
    p.name = unescape(trim(inner.substr(0, bar)));
    if (bar != std::string_view::npos) p.caption = std::string(trim(inner.substr(bar + 1)));
    if (p.name.empty()) fail(i_, "plot name is empty");
    p.width = widthAttr(s.substr(end + 2), 1.0);
    flush();
    add(i_).content = std::move(p);
  }

  void fence(std::string_view s) {
    flush();
    const std::string_view kind = trim(s.substr(3));
    if (kind != "cover") fail(i_, "unknown ::: block '" + std::string(kind) + "' (known: cover)");
    const size_t first = i_;
    Cover c;
    for (++i_; i_ < lines_.size(); ++i_) {
      const std::string_view l = trim(lines_[i_].text);
      if (l == ":::") {
        add(first).content = std::move(c);
        return;
      }
      if (l.empty()) continue;
      const size_t colon = l.find(':');
      if (colon == std::string_view::npos) fail(i_, "expected 'key: value' inside ::: cover");
      const std::string_view key = trim(l.substr(0, colon));
      const std::string value(trim(l.substr(colon + 1)));
      if (key == "title")
        c.title = value;
      else if (key == "subtitle")
        c.subtitle = value;
      else if (key == "date")
        c.date = value;
      else if (key == "line") {
        if (!value.empty()) c.lines.push_back(value);
      } else if (key == "image") {
        if (!value.empty()) c.image = unescape(value);
      } else {
        fail(i_, "unknown cover key '" + std::string(key) +
                     "' (known: title, subtitle, date, line, image)");
      }
    }
    fail(first, "'::: cover' block is not closed by a ':::' line");
  }

  const std::vector<MarkupLine>& lines_;
  Markup doc_;
  size_t i_ = 0;
  std::string para_;
  size_t para_start_ = 0;
  BulletList bullets_;
  size_t bullets_start_ = 0;
  FigureRow figures_;
  size_t figures_start_ = 0;
  std::string caption_;
  size_t caption_line_ = 0;
};

}  // namespace

std::vector<Span> parseInline(std::string_view text) {
  std::vector<Span> out;
  Span cur;
  auto push = [&]() {
    if (!cur.text.empty()) out.push_back(cur);
    cur.text.clear();
  };
  for (size_t i = 0; i < text.size(); ++i) {
    const char c = text[i];
    if (c == '\\' && i + 1 < text.size() && isPunct(text[i + 1])) {
      cur.text += text[++i];
      continue;
    }
    if (!cur.mono && text.substr(i, 2) == "**") {
      if (cur.bold || findUnescaped(text, "**", i + 2) != std::string_view::npos) {
        push();
        cur.bold = !cur.bold;
        ++i;
        continue;
      }
    }
    if (c == '`' && (cur.mono || findUnescaped(text, "`", i + 1) != std::string_view::npos)) {
      push();
      cur.mono = !cur.mono;
      continue;
    }
    cur.text += c;
  }
  push();
  return out;
}

std::string plainText(std::string_view text) {
  std::string out;
  for (const Span& s : parseInline(text)) out += s.text;
  return out;
}

Markup parseMarkup(const std::vector<MarkupLine>& lines, std::string_view source_name) {
  return Parser(lines, source_name).run();
}

std::string describeLocation(const Markup& markup, const Block& block) {
  std::string s = "template '" + markup.source_name + "'";
  if (block.template_line > 0) return s + " line " + std::to_string(block.template_line);
  return s + " markup line " + std::to_string(block.markup_line);
}

}  // namespace skinbot::report
