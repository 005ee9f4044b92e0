// DrawList -> cairo PDF/SVG surface. cairo's user space is set to the DrawList's pixels
// (cairo_scale by 72 / dpi: cairo's device units are points), so every coordinate, width, dash
// and clip of the list is used as it is.
//
// Text: a PlacedGlyph holds the top-left of its glyph's bitmap; FreeType put that bitmap at
// (pen + bearing_x, baseline - bearing_y) with the pen on an integer pixel, so the pen is
// (x - bearing_x, y + bearing_y). cairo shows the glyph's outline (unhinted) from that pen at
// the atlas's pixel size (em = pixel_size px, as FT_Set_Pixel_Sizes set it for the layout), with
// one cluster per glyph carrying its character, so the PDF maps every glyph back to its text.
// Vertical text is the same glyphs under a rotation by -90 degrees about the text origin, which
// maps layout (gx, gy) to (x + gy, y - gx) as TextCmd says.
//
// Dense markers: the points are drawn into an ARGB image whose pixels are the figure's pixels
// (the clip rectangle, rounded outwards, or the points' bounding box), each disc blended on its
// own as the GL backend does, and that image is painted at its place under the same clip, with
// nearest filtering so that at the figure's dpi each image pixel is one device pixel.
#include "plot/vector_plot.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <ctime>
#include <map>
#include <mutex>
#include <numbers>
#include <ostream>
#include <string>
#include <utility>
#include <vector>

#include <cairo-ft.h>
#include <cairo-pdf.h>
#include <cairo-svg.h>
#include <cairo.h>
#include <ft2build.h>
#include FT_FREETYPE_H

#include "io/atomic_file.hpp"

namespace cardan::plot {

namespace {

const char* format_name(VectorFormat f) { return f == VectorFormat::pdf ? "PDF" : "SVG"; }

// The cairo font face of a font file, made once per process and kept: cairo's font caches may
// hold a face past any one figure, so the faces (and the FreeType library under them) live on.
cairo_font_face_t* font_face(const std::filesystem::path& file) {
  static std::mutex mutex;
  static FT_Library library = nullptr;
  static std::map<std::filesystem::path, cairo_font_face_t*> faces;
  std::lock_guard lock(mutex);
  if (auto it = faces.find(file); it != faces.end()) return it->second;
  if (!library && FT_Init_FreeType(&library) != 0) throw VectorError("cannot start FreeType for vector text");
  FT_Face ft = nullptr;
  if (FT_Error e = FT_New_Face(library, file.c_str(), 0, &ft)) {
    const char* why = FT_Error_String(e);
    throw VectorError("cannot open font " + file.string() + ": " + (why ? why : "FreeType error"));
  }
  cairo_font_face_t* face = cairo_ft_font_face_create_for_ft_face(ft, FT_LOAD_NO_HINTING);
  if (cairo_status_t s = cairo_font_face_status(face)) {
    cairo_font_face_destroy(face);
    FT_Done_Face(ft);
    throw VectorError("cannot use font " + file.string() + " with cairo: " + cairo_status_to_string(s));
  }
  faces.emplace(file, face);
  return face;
}

void set_color(cairo_t* cr, const Color& c) { cairo_set_source_rgba(cr, c.r, c.g, c.b, c.a); }

void clip_to(cairo_t* cr, const std::optional<Rect>& clip) {
  if (!clip) return;
  cairo_rectangle(cr, clip->x0, clip->y0, clip->x1 - clip->x0, clip->y1 - clip->y0);
  cairo_clip(cr);
}

// Owning handles, so that an exception leaves nothing behind.
struct SurfaceHandle {
  cairo_surface_t* s;
  ~SurfaceHandle() { cairo_surface_destroy(s); }
};
struct ContextHandle {
  cairo_t* cr;
  ~ContextHandle() { cairo_destroy(cr); }
};

// One disc per point, each filled (and so blended) on its own.
void fill_discs(cairo_t* cr, const std::vector<float>& xy, double radius) {
  for (std::size_t k = 0; k + 1 < xy.size(); k += 2) {
    if (!std::isfinite(xy[k]) || !std::isfinite(xy[k + 1])) continue;
    cairo_arc(cr, xy[k], xy[k + 1], radius, 0, 2 * std::numbers::pi);
    cairo_fill(cr);
  }
}

void draw_fill(cairo_t* cr, const FillCmd& f) {
  set_color(cr, f.color);
  cairo_rectangle(cr, f.rect.x0, f.rect.y0, f.rect.x1 - f.rect.x0, f.rect.y1 - f.rect.y0);
  cairo_fill(cr);
}

void draw_stroke(cairo_t* cr, const StrokeCmd& s) {
  if (s.width <= 0) return;
  cairo_save(cr);
  clip_to(cr, s.clip);
  bool open = false;
  for (std::size_t k = 0; k + 1 < s.xy.size(); k += 2) {
    float x = s.xy[k], y = s.xy[k + 1];
    if (!std::isfinite(x) || !std::isfinite(y)) {
      open = false;
      continue;
    }
    if (open) cairo_line_to(cr, x, y);
    else cairo_move_to(cr, x, y);
    open = true;
  }
  set_color(cr, s.color);
  cairo_set_line_width(cr, s.width);
  cairo_set_line_join(cr, CAIRO_LINE_JOIN_ROUND);
  cairo_set_line_cap(cr, CAIRO_LINE_CAP_ROUND);
  double total = 0;
  bool valid = true;
  for (float d : s.dash) {
    total += d;
    valid = valid && d >= 0;
  }
  if (!s.dash.empty() && valid && total > 0) {
    // Dashes end flat at their lengths, as the GL backend cuts them (round caps would lengthen
    // every dash by the line width).
    std::vector<double> dash(s.dash.begin(), s.dash.end());
    cairo_set_dash(cr, dash.data(), static_cast<int>(dash.size()), 0);
    cairo_set_line_cap(cr, CAIRO_LINE_CAP_BUTT);
  }
  cairo_stroke(cr);
  cairo_restore(cr);
}

// The points as one image of figure pixels, painted under the clip.
void draw_markers_raster(cairo_t* cr, const MarkersCmd& m, int width, int height) {
  const double r = 0.5 * m.diameter;
  double x0 = 0, y0 = 0, x1 = width, y1 = height;
  if (m.clip) {
    x0 = m.clip->x0, y0 = m.clip->y0, x1 = m.clip->x1, y1 = m.clip->y1;
  } else {
    double bx0 = 1e300, by0 = 1e300, bx1 = -1e300, by1 = -1e300;
    for (std::size_t k = 0; k + 1 < m.xy.size(); k += 2) {
      if (!std::isfinite(m.xy[k]) || !std::isfinite(m.xy[k + 1])) continue;
      bx0 = std::min(bx0, m.xy[k] - r), bx1 = std::max(bx1, m.xy[k] + r);
      by0 = std::min(by0, m.xy[k + 1] - r), by1 = std::max(by1, m.xy[k + 1] + r);
    }
    x0 = std::max(x0, bx0), y0 = std::max(y0, by0), x1 = std::min(x1, bx1), y1 = std::min(y1, by1);
  }
  const int ix0 = std::max(0, static_cast<int>(std::floor(x0))), iy0 = std::max(0, static_cast<int>(std::floor(y0)));
  const int ix1 = std::min(width, static_cast<int>(std::ceil(x1))), iy1 = std::min(height, static_cast<int>(std::ceil(y1)));
  if (ix1 <= ix0 || iy1 <= iy0) return;
  SurfaceHandle image{cairo_image_surface_create(CAIRO_FORMAT_ARGB32, ix1 - ix0, iy1 - iy0)};
  if (cairo_status_t s = cairo_surface_status(image.s))
    throw VectorError(std::string("cannot make the image of a scatter layer: ") + cairo_status_to_string(s));
  {
    ContextHandle icr{cairo_create(image.s)};
    cairo_translate(icr.cr, -ix0, -iy0);
    clip_to(icr.cr, m.clip);
    set_color(icr.cr, m.color);
    fill_discs(icr.cr, m.xy, r);
  }
  cairo_surface_flush(image.s);
  cairo_save(cr);
  clip_to(cr, m.clip);
  cairo_set_source_surface(cr, image.s, ix0, iy0);
  cairo_pattern_set_filter(cairo_get_source(cr), CAIRO_FILTER_NEAREST);
  cairo_paint(cr);
  cairo_restore(cr);
}

void draw_markers(cairo_t* cr, const MarkersCmd& m, int width, int height, const VectorOptions& options) {
  if (m.xy.size() < 2 || m.diameter <= 0) return;
  if (m.xy.size() / 2 > options.raster_threshold) {
    draw_markers_raster(cr, m, width, height);
    return;
  }
  cairo_save(cr);
  clip_to(cr, m.clip);
  set_color(cr, m.color);
  fill_discs(cr, m.xy, 0.5 * m.diameter);
  cairo_restore(cr);
}

// A stretched image at its draw size, one pixel per figure pixel: each the texel under the
// pixel's centre, floor((k + 0.5) / shown * texels), as GL samples it.
ImageCmd one_for_one(const ImageCmd& m) {
  ImageCmd out;
  out.x = m.x;
  out.y = m.y;
  out.width = m.shown_width();
  out.height = m.shown_height();
  out.rgba.resize(static_cast<std::size_t>(out.width) * out.height * 4);
  for (int j = 0; j < out.height; ++j) {
    const int tj = std::min(m.height - 1, static_cast<int>((j + 0.5) / out.height * m.height));
    for (int k = 0; k < out.width; ++k) {
      const int tk = std::min(m.width - 1, static_cast<int>((k + 0.5) / out.width * m.width));
      std::copy_n(&m.rgba[(static_cast<std::size_t>(tj) * m.width + tk) * 4], 4,
                  &out.rgba[(static_cast<std::size_t>(j) * out.width + k) * 4]);
    }
  }
  return out;
}

// The pixels as an image surface (premultiplied ARGB32) painted at their place, one image pixel
// to one figure pixel (or stretched over the draw size), unfiltered. SVG says nothing of the
// filter (cairo writes no image-rendering), so viewers would smooth a stretched image: it gets
// the image at the figure's pixels instead.
void draw_image(cairo_t* cr, const ImageCmd& m) {
  if (m.width <= 0 || m.height <= 0) return;
  if ((m.shown_width() != m.width || m.shown_height() != m.height) &&
      cairo_surface_get_type(cairo_get_target(cr)) == CAIRO_SURFACE_TYPE_SVG)
    return draw_image(cr, one_for_one(m));
  SurfaceHandle image{cairo_image_surface_create(CAIRO_FORMAT_ARGB32, m.width, m.height)};
  if (cairo_status_t s = cairo_surface_status(image.s))
    throw VectorError(std::string("cannot make an image of ") + std::to_string(m.width) + "x" + std::to_string(m.height) +
                      ": " + cairo_status_to_string(s));
  cairo_surface_flush(image.s);
  unsigned char* data = cairo_image_surface_get_data(image.s);
  const int stride = cairo_image_surface_get_stride(image.s);
  for (int y = 0; y < m.height; ++y) {
    auto* row = reinterpret_cast<std::uint32_t*>(data + static_cast<std::ptrdiff_t>(y) * stride);
    for (int x = 0; x < m.width; ++x) {
      const std::uint8_t* p = &m.rgba[(static_cast<std::size_t>(y) * m.width + x) * 4];
      const std::uint32_t a = p[3];
      auto pre = [a](std::uint32_t c) { return (c * a + 127) / 255; };
      row[x] = a << 24 | pre(p[0]) << 16 | pre(p[1]) << 8 | pre(p[2]);
    }
  }
  cairo_surface_mark_dirty(image.s);
  cairo_save(cr);
  cairo_rectangle(cr, m.x, m.y, m.shown_width(), m.shown_height());
  // A stretched image is scaled by the page, not resampled: the file holds its texels.
  cairo_translate(cr, m.x, m.y);
  cairo_scale(cr, static_cast<double>(m.shown_width()) / m.width, static_cast<double>(m.shown_height()) / m.height);
  cairo_set_source_surface(cr, image.s, 0, 0);
  cairo_pattern_set_filter(cairo_get_source(cr), CAIRO_FILTER_NEAREST);
  cairo_fill(cr);
  cairo_restore(cr);
}

void draw_text(cairo_t* cr, const TextCmd& t) {
  const auto& glyphs = t.layout.glyphs;
  cairo_save(cr);
  cairo_translate(cr, t.x, t.y);
  if (t.vertical) cairo_rotate(cr, -0.5 * std::numbers::pi);
  set_color(cr, t.color);
  std::vector<cairo_glyph_t> run;
  std::vector<cairo_text_cluster_t> clusters;
  std::string utf8;
  // One show per stretch of glyphs from the same atlas (a subscript is another size).
  for (std::size_t begin = 0; begin < glyphs.size();) {
    const GlyphAtlas* atlas = glyphs[begin].atlas;
    std::size_t end = begin;
    run.clear();
    clusters.clear();
    utf8.clear();
    for (; end < glyphs.size() && glyphs[end].atlas == atlas; ++end) {
      const PlacedGlyph& p = glyphs[end];
      run.push_back({p.glyph->index, static_cast<double>(p.x - p.glyph->bearing_x),
                     static_cast<double>(p.y + p.glyph->bearing_y)});
      std::string ch = text::encode_utf8(std::u32string(1, p.glyph->code));
      clusters.push_back({static_cast<int>(ch.size()), 1});
      utf8 += ch;
    }
    cairo_set_font_face(cr, font_face(font_file(atlas->face)));
    cairo_set_font_size(cr, atlas->pixel_size);
    cairo_show_text_glyphs(cr, utf8.data(), static_cast<int>(utf8.size()), run.data(), static_cast<int>(run.size()),
                           clusters.data(), static_cast<int>(clusters.size()), cairo_text_cluster_flags_t{});
    begin = end;
  }
  cairo_restore(cr);
}

// SOURCE_DATE_EPOCH (seconds since 1970, the reproducible-builds convention) as the PDF's
// creation date, so that a rerun writes the same bytes; unset: cairo takes the current time.
void set_pdf_date(cairo_surface_t* surface) {
  const char* env = std::getenv("SOURCE_DATE_EPOCH");
  if (!env || !*env) return;
  long long seconds = 0;
  const char* end = env + std::strlen(env);
  auto [ptr, ec] = std::from_chars(env, end, seconds);
  std::tm tm{};
  const std::time_t t = static_cast<std::time_t>(seconds);
  if (ec != std::errc{} || ptr != end || seconds < 0 || !gmtime_r(&t, &tm))
    throw VectorError(std::string("SOURCE_DATE_EPOCH = \"") + env + "\" is not a number of seconds since 1970");
  char date[32];
  std::strftime(date, sizeof date, "%Y-%m-%dT%H:%M:%SZ", &tm);
  cairo_pdf_surface_set_metadata(surface, CAIRO_PDF_METADATA_CREATE_DATE, date);
}

// &, < and > as XML character references.
std::string xml_text(const std::string& text) {
  std::string out;
  for (char c : text) {
    if (c == '&') out += "&amp;";
    else if (c == '<') out += "&lt;";
    else if (c == '>') out += "&gt;";
    else out += c;
  }
  return out;
}

// The SVG elements of the metadata (VectorMetadata), each on its own line.
std::string svg_metadata(const VectorMetadata& m) {
  std::string out;
  if (!m.title.empty()) out += "<title>" + xml_text(m.title) + "</title>\n";
  if (!m.subject.empty()) out += "<desc>" + xml_text(m.subject) + "</desc>\n";
  if (!m.record.empty()) out += "<metadata id=\"cardan-record\">\n" + xml_text(m.record) + "</metadata>\n";
  return out;
}

// Where cairo's output goes: the temporary file's stream and, for SVG, the metadata elements
// after the root element's start tag (the first '>' after "<svg"; cairo writes the XML
// declaration and that tag first, and no attribute value of it holds a '>').
struct OutputStream {
  std::ostream& out;
  std::string insert;      // still to be inserted ("" once done, or for PDF)
  std::string pending;     // bytes held until the root start tag is complete

  bool write(const char* data, std::size_t length) {
    if (insert.empty()) {
      out.write(data, static_cast<std::streamsize>(length));
      return static_cast<bool>(out);
    }
    pending.append(data, length);
    const std::size_t root = pending.find("<svg");
    const std::size_t end = root == std::string::npos ? root : pending.find('>', root);
    if (end == std::string::npos) return pending.size() < (1u << 20);
    out.write(pending.data(), static_cast<std::streamsize>(end + 1));
    out << '\n' << insert;
    out.write(pending.data() + end + 1, static_cast<std::streamsize>(pending.size() - end - 1));
    insert.clear();
    pending.clear();
    return static_cast<bool>(out);
  }
};

// cairo's write callback.
cairo_status_t write_to_stream(void* closure, const unsigned char* data, unsigned int length) {
  auto& stream = *static_cast<OutputStream*>(closure);
  return stream.write(reinterpret_cast<const char*>(data), length) ? CAIRO_STATUS_SUCCESS : CAIRO_STATUS_WRITE_ERROR;
}

void set_pdf_metadata(cairo_surface_t* surface, const VectorMetadata& m) {
  const std::pair<cairo_pdf_metadata_t, const std::string*> entries[] = {{CAIRO_PDF_METADATA_TITLE, &m.title},
                                                                          {CAIRO_PDF_METADATA_CREATOR, &m.creator},
                                                                          {CAIRO_PDF_METADATA_SUBJECT, &m.subject},
                                                                          {CAIRO_PDF_METADATA_KEYWORDS, &m.record}};
  for (const auto& [key, value] : entries)
    if (!value->empty()) cairo_pdf_surface_set_metadata(surface, key, value->c_str());
}

}  // namespace

void write_vector_figure(const DrawList& list, double dpi, VectorFormat format, const std::filesystem::path& path,
                         const VectorOptions& options) {
  if (list.width <= 0 || list.height <= 0)
    throw std::invalid_argument("vector figure " + path.string() + ": the draw list has no size");
  if (!(dpi > 0)) throw std::invalid_argument("vector figure " + path.string() + ": dpi must be > 0");
  const double pt_per_px = 72.0 / dpi;
  const double w_pt = list.width * pt_per_px, h_pt = list.height * pt_per_px;
  const std::string what = std::string(format_name(format)) + " " + path.string();
  try {
    io::AtomicFile file(path, true);
    OutputStream stream{file.stream(), format == VectorFormat::svg ? svg_metadata(options.metadata) : "", ""};
    {
      SurfaceHandle surface{format == VectorFormat::pdf
                                ? cairo_pdf_surface_create_for_stream(write_to_stream, &stream, w_pt, h_pt)
                                : cairo_svg_surface_create_for_stream(write_to_stream, &stream, w_pt, h_pt)};
      if (format == VectorFormat::pdf) {
        set_pdf_metadata(surface.s, options.metadata);
        set_pdf_date(surface.s);
      } else {
        cairo_svg_surface_set_document_unit(surface.s, CAIRO_SVG_UNIT_PT);
      }
      ContextHandle cr{cairo_create(surface.s)};
      cairo_scale(cr.cr, pt_per_px, pt_per_px);
      cairo_font_options_t* fo = cairo_font_options_create();
      cairo_font_options_set_hint_style(fo, CAIRO_HINT_STYLE_NONE);
      cairo_font_options_set_hint_metrics(fo, CAIRO_HINT_METRICS_OFF);
      cairo_set_font_options(cr.cr, fo);
      cairo_font_options_destroy(fo);
      if (list.background.a > 0) {
        set_color(cr.cr, list.background);
        cairo_paint(cr.cr);
      }
      for (const DrawCmd& c : list.commands) {
        if (auto* f = std::get_if<FillCmd>(&c)) draw_fill(cr.cr, *f);
        else if (auto* s = std::get_if<StrokeCmd>(&c)) draw_stroke(cr.cr, *s);
        else if (auto* m = std::get_if<MarkersCmd>(&c)) draw_markers(cr.cr, *m, list.width, list.height, options);
        else if (auto* t = std::get_if<TextCmd>(&c)) draw_text(cr.cr, *t);
        else if (auto* i = std::get_if<ImageCmd>(&c)) draw_image(cr.cr, *i);
      }
      cairo_surface_finish(surface.s);
      cairo_status_t status = cairo_status(cr.cr);
      if (!status) status = cairo_surface_status(surface.s);
      if (status) throw VectorError(cairo_status_to_string(status));
    }
    if (!stream.insert.empty()) throw VectorError("cairo wrote no <svg> element to put the metadata in");
    file.commit();
  } catch (const std::runtime_error& e) {
    throw VectorError("cannot write " + what + ": " + e.what());
  }
}

}  // namespace cardan::plot
