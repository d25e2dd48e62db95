#include "report/pdf/pdf_writer.h"

#include <hpdf.h>

#include <cmath>
#include <cstdio>
#include <cstring>
#include <nlohmann/json.hpp>
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include "core/build_config.h"
#include "core/data_dir.h"
#include "core/error.h"
#include "io/atomic_file.h"
#include "report/image.h"
#include "report/pdf/haru_canvas.h"
#include "report/pdf/haru_to_unicode.h"
#include "report/pdf/page_layout.h"
#include "report/pdf/template_render.h"

namespace skinbot::report {
namespace fs = std::filesystem;
namespace {

const char* haruErrorText(HPDF_STATUS e) {
  switch (e) {
    case HPDF_FILE_OPEN_ERROR:
      return "cannot open file";
    case HPDF_FILE_IO_ERROR:
      return "file I/O error";
    case HPDF_FAILD_TO_ALLOC_MEM:
      return "out of memory";
    case HPDF_TTF_CANNOT_EMBEDDING_FONT:
      return "font cannot be embedded";
    case HPDF_TTF_INVALID_CMAP:
      return "font has an invalid cmap";
    case HPDF_TTF_INVALID_FOMAT:
      return "not a TrueType font";
    case HPDF_TTF_MISSING_TABLE:
      return "font misses a table";
    case HPDF_INVALID_IMAGE:
      return "invalid image";
    case HPDF_INVALID_ENCODER:
      return "invalid encoder";
    case HPDF_INVALID_FONT_NAME:
      return "invalid font name";
    case HPDF_PAGE_INVALID_GMODE:
      return "drawing operation in the wrong graphics mode";
    case HPDF_PAGE_OUT_OF_RANGE:
      return "value out of range";
    case HPDF_PAGE_INVALID_PARAM_COUNT:
      return "invalid parameter count";
    default:
      return "see libharu's error codes (hpdf_error.h)";
  }
}

/// A libharu document and its error state. libharu reports errors by calling a handler;
/// the handler only records the error in this object (its user_data) and the next check()
/// throws. Throwing from the handler itself would unwind through libharu's C frames and skip
/// its own bookkeeping, leaving the document half-updated before HPDF_Free runs.
class PdfDocument {
 public:
  PdfDocument() {
    doc_ = HPDF_New(&PdfDocument::onError, this);
    if (!doc_) throwIo("libharu: cannot create a PDF document (out of memory)");
    check("creating the document");
    HPDF_SetCompressionMode(doc_, HPDF_COMP_ALL);
    HPDF_UseUTFEncodings(doc_);
    HPDF_SetCurrentEncoder(doc_, "UTF-8");
    check("selecting the UTF-8 encoder");
  }
  ~PdfDocument() { HPDF_Free(doc_); }
  PdfDocument(const PdfDocument&) = delete;
  PdfDocument& operator=(const PdfDocument&) = delete;

  [[nodiscard]] HPDF_Doc doc() const { return doc_; }

  /// Throws Error(kIo) with libharu's error code if an error was recorded.
  void check(const std::string& what) {
    if (error_ == HPDF_OK) return;
    char code[64];
    std::snprintf(code, sizeof code, "0x%04X, detail %u", static_cast<unsigned>(error_),
                  static_cast<unsigned>(detail_));
    const std::string msg =
        "libharu error " + std::string(code) + " (" + haruErrorText(error_) + ") while " + what;
    error_ = HPDF_OK;
    HPDF_ResetError(doc_);
    throwIo(msg);
  }

  /// The font (UTF-8 encoded, embedded, with a valid ToUnicode CMap) for `f`, loaded on
  /// first use so unused fonts are not embedded.
  HPDF_Font font(PdfFont f) {
    HPDF_Font& slot = fonts_[static_cast<int>(f)];
    if (slot) return slot;
    const std::string path = fontFile(f == PdfFont::kBold   ? FontFace::kBold
                                      : f == PdfFont::kMono ? FontFace::kMono
                                                            : FontFace::kRegular)
                                 .string();
    if (!fs::exists(path))
      throwIo(std::string("font file '") + path + "' not found (package fonts-dejavu-core)");
    const char* name = HPDF_LoadTTFontFromFile(doc_, path.c_str(), HPDF_TRUE);
    check(std::string("loading font '") + path + "'");
    slot = HPDF_GetFont(doc_, name, "UTF-8");
    check(std::string("selecting font '") + path + "'");
    fixUtf8ToUnicode(slot);  // libharu's own ToUnicode CMap is invalid (poppler warns)
    check(std::string("writing the ToUnicode CMap of font '") + path + "'");
    return slot;
  }

 private:
  static void HPDF_STDCALL onError(HPDF_STATUS error_no, HPDF_STATUS detail_no, void* user_data) {
    auto* self = static_cast<PdfDocument*>(user_data);
    if (self->error_ == HPDF_OK) {  // keep the first error; later ones are consequences
      self->error_ = error_no;
      self->detail_ = detail_no;
    }
  }

  HPDF_Doc doc_ = nullptr;
  HPDF_STATUS error_ = HPDF_OK;
  HPDF_STATUS detail_ = 0;
  HPDF_Font fonts_[3] = {nullptr, nullptr, nullptr};
};

class HaruMeasure final : public TextMeasure {
 public:
  explicit HaruMeasure(PdfDocument& d) : d_(d) {}
  [[nodiscard]] double width(std::string_view text, PdfFont font, double size) const override {
    return haruTextWidth(d_.font(font), text, size);
  }

 private:
  PdfDocument& d_;
};

struct LoadedImage {
  Image pixels;
  double max_placed_width_pt = 0.0;
  HPDF_Image handle = nullptr;
};

/// Every image path the markup uses, with the block that uses it first.
std::vector<std::pair<std::string, const Block*>> imageUses(const Markup& m) {
  std::vector<std::pair<std::string, const Block*>> out;
  for (const Block& b : m.blocks) {
    if (const auto* f = std::get_if<FigureRow>(&b.content))
      for (const ImageRef& im : f->images) out.emplace_back(im.path, &b);
    if (const auto* c = std::get_if<Cover>(&b.content); c && c->image)
      out.emplace_back(*c->image, &b);
  }
  return out;
}

void rgbFill(HPDF_Page page, Rgb c) {
  HPDF_Page_SetRGBFill(page, c.r / 255.0f, c.g / 255.0f, c.b / 255.0f);
}
void rgbStroke(HPDF_Page page, Rgb c) {
  HPDF_Page_SetRGBStroke(page, c.r / 255.0f, c.g / 255.0f, c.b / 255.0f);
}

}  // namespace

void writeMarkupPdf(const Markup& markup, const std::map<std::string, LinePlot>& plots,
                    const fs::path& base_dir, const fs::path& out_pdf, const PdfOptions& options) {
  if (!(options.body_font_size_pt >= 7.0 && options.body_font_size_pt <= 14.0))
    throwBadInput("PdfOptions.body_font_size_pt must be in [7, 14] points, got " +
                  std::to_string(options.body_font_size_pt));
  if (options.max_image_dpi != 0 && options.max_image_dpi < 50)
    throwBadInput("PdfOptions.max_image_dpi must be 0 or >= 50, got " +
                  std::to_string(options.max_image_dpi));

  // Check every reference before anything is drawn.
  for (const Block& b : markup.blocks)
    if (const auto* p = std::get_if<PlotRef>(&b.content)) {
      const auto it = plots.find(p->name);
      if (it == plots.end()) {
        std::string names;
        for (const auto& [k, v] : plots) names += (names.empty() ? "" : ", ") + k;
        throwBadInput(describeLocation(markup, b) + ": unknown plot '" + p->name +
                      "' (available: " + (names.empty() ? "none" : names) + ")");
      }
      try {
        validateLinePlot(it->second);
      } catch (const Error& e) {
        throwBadInput(describeLocation(markup, b) + ": plot '" + p->name + "': " + e.what());
      }
    }
  std::map<std::string, LoadedImage> images;
  std::map<std::string, ImageSize> sizes;
  for (const auto& [rel, block] : imageUses(markup)) {
    if (images.count(rel)) continue;
    const fs::path full = base_dir / rel;
    if (!fs::is_regular_file(full))
      throwBadInput(describeLocation(markup, *block) + ": image '" + rel +
                    "' not found (looked for '" + full.string() + "')");
    LoadedImage li;
    try {
      li.pixels = readImage(full);
    } catch (const Error& e) {
      throwBadInput(describeLocation(markup, *block) + ": image '" + rel + "': " + e.what());
    }
    sizes[rel] = ImageSize{li.pixels.width, li.pixels.height};
    images.emplace(rel, std::move(li));
  }

  PdfDocument pdf;
  HaruMeasure measure(pdf);
  PageStyle style;
  style.body_size = options.body_font_size_pt;
  style.number_sections = options.number_sections;
  style.header_title = options.title;
  style.footer_left =
      options.footer.empty() ? std::string("skinbot ") + build::kVersion : options.footer;
  const std::vector<LaidOutPage> pages = layoutPages(markup, sizes, plots, measure, style);

  // Images: downsample to the resolution needed where they are placed, 8-bit RGB, no alpha.
  for (const LaidOutPage& p : pages)
    for (const PageOp& op : p.ops)
      if (const auto* im = std::get_if<ImageOp>(&op)) {
        LoadedImage& li = images.at(im->path);
        li.max_placed_width_pt = std::max(li.max_placed_width_pt, im->rect.width);
      }
  for (auto& [rel, li] : images) {
    if (li.max_placed_width_pt <= 0.0) continue;
    Image& px = li.pixels;
    const int want =
        static_cast<int>(std::ceil(li.max_placed_width_pt / 72.0 * options.max_image_dpi));
    if (options.max_image_dpi > 0 && want < px.width) {
      const int h = std::max(
          1, static_cast<int>(std::lround(static_cast<double>(px.height) * want / px.width)));
      cv::Mat src(px.height, px.width, CV_8UC3, px.rgb.data()), dst;
      cv::resize(src, dst, cv::Size(want, h), 0, 0, cv::INTER_AREA);
      Image small(want, h);
      for (int y = 0; y < h; ++y)
        std::memcpy(small.at(0, y), dst.ptr<std::uint8_t>(y), static_cast<size_t>(want) * 3);
      px = std::move(small);
    }
    li.handle = HPDF_LoadRawImageFromMem(pdf.doc(), px.rgb.data(), static_cast<HPDF_UINT>(px.width),
                                         static_cast<HPDF_UINT>(px.height), HPDF_CS_DEVICE_RGB, 8);
    pdf.check("embedding image '" + rel + "'");
  }

  const double H = style.page_height;
  HPDF_Outline section_outline = nullptr;
  bool any_outline = false;
  for (size_t pi = 0; pi < pages.size(); ++pi) {
    HPDF_Page page = HPDF_AddPage(pdf.doc());
    HPDF_Page_SetWidth(page, static_cast<HPDF_REAL>(style.page_width));
    HPDF_Page_SetHeight(page, static_cast<HPDF_REAL>(H));
    pdf.check("adding page " + std::to_string(pi + 1));
    // Bookmarks: sections at the root, subsections under their section.
    for (const OutlineEntry& e : pages[pi].outline) {
      HPDF_Outline parent = e.level == 3 && section_outline ? section_outline : nullptr;
      HPDF_Outline o =
          HPDF_CreateOutline(pdf.doc(), parent, e.text.c_str(), HPDF_GetCurrentEncoder(pdf.doc()));
      HPDF_Destination dst = HPDF_Page_CreateDestination(page);
      HPDF_Destination_SetFitH(dst, static_cast<HPDF_REAL>(H - e.y + 12));
      HPDF_Outline_SetDestination(o, dst);
      if (e.level == 2) section_outline = o;
      any_outline = true;
      pdf.check("adding the bookmark '" + e.text + "'");
    }
    for (const PageOp& op : pages[pi].ops) {
      if (const auto* t = std::get_if<TextOp>(&op)) {
        HPDF_Page_BeginText(page);
        HPDF_Page_SetFontAndSize(page, pdf.font(t->font), static_cast<HPDF_REAL>(t->size));
        rgbFill(page, t->colour);
        HPDF_Page_TextOut(page, static_cast<HPDF_REAL>(t->baseline_start.x),
                          static_cast<HPDF_REAL>(H - t->baseline_start.y), t->text.c_str());
        HPDF_Page_EndText(page);
      } else if (const auto* l = std::get_if<LineOp>(&op)) {
        rgbStroke(page, l->colour);
        HPDF_Page_SetLineWidth(page, static_cast<HPDF_REAL>(l->width));
        HPDF_Page_SetDash(page, nullptr, 0, 0);
        HPDF_Page_MoveTo(page, static_cast<HPDF_REAL>(l->from.x),
                         static_cast<HPDF_REAL>(H - l->from.y));
        HPDF_Page_LineTo(page, static_cast<HPDF_REAL>(l->to.x),
                         static_cast<HPDF_REAL>(H - l->to.y));
        HPDF_Page_Stroke(page);
      } else if (const auto* r = std::get_if<RectOp>(&op)) {
        std::optional<Stroke> s;
        if (r->stroke) s = Stroke{*r->stroke, r->stroke_width, false};
        HaruCanvas(page, nullptr, nullptr, H).rect(r->rect, r->fill, s);
      } else if (const auto* im = std::get_if<ImageOp>(&op)) {
        const DeviceRect& d = im->rect;
        HPDF_Page_DrawImage(page, images.at(im->path).handle, static_cast<HPDF_REAL>(d.left),
                            static_cast<HPDF_REAL>(H - d.bottom()), static_cast<HPDF_REAL>(d.width),
                            static_cast<HPDF_REAL>(d.height));
      } else if (const auto* po = std::get_if<PlotOp>(&op)) {
        HaruCanvas canvas(page, pdf.font(PdfFont::kRegular), pdf.font(PdfFont::kBold), H);
        PlotStyle ps;
        ps.font_size = 0.75 * style.body_size;
        ps.line_width = 1.0;
        ps.pad = 3.5;
        ps.draw_title = po->draw_title;
        const LinePlot& plot = plots.at(po->name);
        drawLinePlot(plot, layoutLinePlot(plot, po->rect, canvas, ps), canvas);
      }
      pdf.check("drawing page " + std::to_string(pi + 1));
    }
  }
  if (any_outline) HPDF_SetPageMode(pdf.doc(), HPDF_PAGE_MODE_USE_OUTLINE);
  // Document information (libharu writes it as UTF-16BE through the UTF-8 encoder).
  const std::string title = options.title.empty() ? documentTitle(markup) : options.title;
  if (!title.empty()) HPDF_SetInfoAttr(pdf.doc(), HPDF_INFO_TITLE, title.c_str());
  const std::string creator = std::string("skinbot ") + build::kVersion;
  HPDF_SetInfoAttr(pdf.doc(), HPDF_INFO_CREATOR, creator.c_str());
  pdf.check("setting document information");

  io::writeViaTempFile(out_pdf, [&](const fs::path& tmp) {
    HPDF_SaveToFile(pdf.doc(), tmp.c_str());
    pdf.check("saving '" + out_pdf.string() + "' (temporary file '" + tmp.string() + "')");
  });
}

void writeReportPdf(const fs::path& template_file, const nlohmann::json& data,
                    const std::map<std::string, LinePlot>& plots, const fs::path& base_dir,
                    const fs::path& out_pdf, const PdfOptions& options) {
  if (!data.is_object())
    throwBadInput("report data for '" + template_file.string() + "' must be a JSON object");
  const std::string text = io::readFile(template_file);
  nlohmann::json d = data;
  if (!d.contains("skinbot_version")) d["skinbot_version"] = build::kVersion;
  const std::string name = template_file.filename().string();
  const Markup markup = parseMarkup(renderTemplateLines(text, d, name), name);
  writeMarkupPdf(markup, plots, base_dir, out_pdf, options);
}

}  // namespace skinbot::report
