// libdeform_image_io.so: the image I/O plugin (raster/image_io_plugin.hpp) over OpenImageIO. Only
// OpenImageIO calls live here; checks, messages and conversions stay in the host (raster, diff).
#include <OpenImageIO/imagebuf.h>
#include <OpenImageIO/imagebufalgo.h>
#include <OpenImageIO/imageio.h>

#include <exception>

#include "raster/image_io_plugin.hpp"

namespace {

using deform::ExrLayout;
using deform::ExrRows;
using deform::ImageIoStatus;
using deform::StoredImage;

void take_spec(const OIIO::ImageSpec& s, StoredImage& out) {
  out.width = s.width;
  out.height = s.height;
  out.channels = s.nchannels;
  out.x = s.x;
  out.y = s.y;
  out.full_width = s.full_width;
  out.full_height = s.full_height;
  out.full_x = s.full_x;
  out.full_y = s.full_y;
  out.alpha_channel = s.alpha_channel;
  out.channel_names = s.channelnames;
  out.deep = s.deep;
  out.unassociated = s.get_int_attribute("oiio:UnassociatedAlpha", 0) != 0;
}

ImageIoStatus read_stored(const std::string& path, StoredImage& out, std::string& why) try {
  // Ask for the stored (unassociated) values: the host premultiplies, once.
  OIIO::ImageSpec config;
  config.attribute("oiio:UnassociatedAlpha", 1);
  auto in = OIIO::ImageInput::open(path, &config);
  if (!in) {
    why = OIIO::geterror();
    return ImageIoStatus::kOpenFailed;
  }
  take_spec(in->spec(), out);
  if (out.deep || out.width <= 0 || out.height <= 0 || out.channels <= 0 || out.full_width <= 0 || out.full_height <= 0)
    return ImageIoStatus::kOk;  // the host refuses it
  out.data.resize(static_cast<size_t>(out.width) * out.height * out.channels);
  if (!in->read_image(0, 0, 0, out.channels, OIIO::TypeDesc::FLOAT, out.data.data())) {
    why = in->geterror();
    return ImageIoStatus::kReadFailed;
  }
  return ImageIoStatus::kOk;
} catch (const std::exception& e) {
  why = e.what();
  return ImageIoStatus::kReadFailed;
}

ImageIoStatus read_buffer(const std::string& path, StoredImage& out, std::string& why) try {
  OIIO::ImageBuf buf(path);
  if (!buf.read(0, 0, /*force=*/true, OIIO::TypeDesc::FLOAT)) {
    why = buf.geterror();
    return ImageIoStatus::kOpenFailed;
  }
  take_spec(buf.spec(), out);
  out.data.resize(static_cast<size_t>(out.width) * out.height * out.channels);
  if (!buf.get_pixels(buf.roi(), OIIO::TypeDesc::FLOAT, out.data.data())) {
    why = buf.geterror();
    return ImageIoStatus::kReadFailed;
  }
  return ImageIoStatus::kOk;
} catch (const std::exception& e) {
  why = e.what();
  return ImageIoStatus::kReadFailed;
}

std::string write_exr(const std::string& path, const ExrLayout& layout, int exr_threads, int block_rows,
                      const std::function<ExrRows(int, int)>& rows) try {
  OIIO::ImageSpec spec(layout.width, layout.height, static_cast<int>(layout.channels.size()),
                       layout.half ? OIIO::TypeDesc::HALF : OIIO::TypeDesc::FLOAT);
  spec.x = layout.x;
  spec.y = layout.y;
  spec.full_x = 0;
  spec.full_y = 0;
  spec.full_width = layout.display_width;
  spec.full_height = layout.display_height;
  spec.channelnames = layout.channels;
  spec.alpha_channel = layout.alpha_channel;
  spec.attribute("compression", layout.compression);
  // Reproducible bytes (docs/DESIGN.md section 5): a fixed DateTime, nothing naming the host or the version.
  spec.attribute("DateTime", "1970:01:01 00:00:00");
  spec.erase_attribute("Software");
  spec.erase_attribute("HostComputer");
  spec.erase_attribute("Artist");
  OIIO::attribute("exr_threads", exr_threads);
  auto out = OIIO::ImageOutput::create("openexr");
  if (!out) return "no OpenEXR writer: " + OIIO::geterror();
  if (!out->open(path, spec)) return out->geterror();
  bool ok = true;
  for (int r = 0; r < layout.height && ok; r += block_rows) {
    const int e = std::min(layout.height, r + block_rows);
    const ExrRows b = rows(r, e);
    ok = b.half ? out->write_scanlines(layout.y + r, layout.y + e, 0, OIIO::TypeDesc::HALF, b.data)
                : out->write_scanlines(layout.y + r, layout.y + e, 0, OIIO::TypeDesc::FLOAT, b.data, b.xstride, b.ystride);
  }
  const std::string why = ok ? std::string() : out->geterror();
  const bool closed = out->close();
  if (ok && closed) return "";
  const std::string more = why.empty() ? out->geterror() : why;
  return more.empty() ? "the OpenEXR write failed" : more;
} catch (const std::exception& e) {
  return e.what();
}

std::string write_png(const std::string& path, int width, int height, int channels, const std::uint8_t* rgba,
                      int level) try {
  OIIO::ImageSpec spec(width, height, channels, OIIO::TypeDesc::UINT8);
  spec.alpha_channel = channels == 4 ? 3 : -1;
  // Fixed zlib level and filter: the bytes depend on the pixels only (docs/DESIGN.md section 5).
  spec.attribute("png:compressionLevel", level);
  spec.attribute("png:filter", 8);  // PNG_FILTER_NONE (0 would leave libpng its adaptive choice, 5 trials a row)
  spec.erase_attribute("DateTime");
  spec.erase_attribute("Software");
  auto out = OIIO::ImageOutput::create("png");
  if (!out) return "no PNG writer: " + OIIO::geterror();
  if (!out->open(path, spec)) return out->geterror();
  const bool ok = out->write_image(OIIO::TypeDesc::UINT8, rgba);
  const std::string why = ok ? std::string() : out->geterror();
  const bool closed = out->close();
  if (ok && closed) return "";
  const std::string more = why.empty() ? out->geterror() : why;
  return more.empty() ? "the PNG write failed" : more;
} catch (const std::exception& e) {
  return e.what();
}

std::string render_text(std::uint8_t* rgba, int width, int height, int x, int y, const std::string& text, int font_size,
                        const std::string& font_file, const float* colour) try {
  OIIO::ImageSpec spec(width, height, 4, OIIO::TypeDesc::UINT8);
  spec.alpha_channel = 3;
  OIIO::ImageBuf buf(spec, rgba);  // wraps the host's pixels: drawn in place
  if (!OIIO::ImageBufAlgo::render_text(buf, x, y, text, font_size, font_file, {colour, 4}, OIIO::ImageBufAlgo::TextAlignX::Left,
                                       OIIO::ImageBufAlgo::TextAlignY::Baseline, 0, {}, /*nthreads=*/1)) {
    const std::string why = buf.geterror();
    return why.empty() ? "render_text failed" : why;
  }
  return "";
} catch (const std::exception& e) {
  return e.what();
}

const deform::ImageIoPlugin kPlugin{deform::kImageIoPluginVersion, read_stored, read_buffer, write_exr, write_png,
                                    render_text};

}  // namespace

extern "C" __attribute__((visibility("default"))) const deform::ImageIoPlugin* deform_image_io_plugin() {
  return &kPlugin;
}
