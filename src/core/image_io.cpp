#include "core/image_io.h"

#include <OpenEXR/ImfHeader.h>
#include <OpenImageIO/imageio.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <mutex>

#include "core/atomic_file.h"
#include "core/error.h"
#include "core/input_file.h"

namespace fs = std::filesystem;
OIIO_NAMESPACE_USING

namespace terra {

std::string imageExtension(const std::string& path) {
  std::string ext = fs::path(path).extension().string();
  if (!ext.empty() && ext[0] == '.') ext.erase(0, 1);
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return char(std::tolower(c)); });
  return ext;
}

namespace {

// Some OIIO readers (libpng's) print their complaints straight to stderr. While a file
// is read, stderr goes to a temporary file instead, so that the user sees one error
// line from us, which quotes what the decoder said.
class StderrCapture {
 public:
  StderrCapture() {
    std::fflush(stderr);
    file_ = std::tmpfile();
    saved_ = file_ ? dup(STDERR_FILENO) : -1;
    if (saved_ >= 0) dup2(fileno(file_), STDERR_FILENO);
  }
  ~StderrCapture() { restore(); }
  std::string restore() {
    std::string text;
    if (saved_ >= 0) {
      std::fflush(stderr);
      dup2(saved_, STDERR_FILENO);
      close(saved_);
      saved_ = -1;
      std::rewind(file_);
      char buf[512];
      size_t n = std::fread(buf, 1, sizeof buf - 1, file_);
      text.assign(buf, n);
      while (!text.empty() && (text.back() == '\n' || text.back() == ' ')) text.pop_back();
    }
    if (file_) {
      std::fclose(file_);
      file_ = nullptr;
    }
    return text;
  }

 private:
  std::FILE* file_ = nullptr;
  int saved_ = -1;
};

std::string decoderMessage(std::string oiio, const std::string& captured) {
  std::string msg = oiio.empty() ? captured : oiio;
  if (!oiio.empty() && !captured.empty() && oiio.find(captured) == std::string::npos)
    msg = captured + "; " + oiio;
  // Decoders repeat themselves ("libpng error: IDAT: Read error: hit end of file; Read
  // error: hit end of file PNG read error: ..."): the first clause says it.
  msg = msg.substr(0, msg.find_first_of(";\n"));
  while (!msg.empty() && msg.back() == ' ') msg.pop_back();
  return msg.empty() ? std::string() : ": " + msg;
}

// Walks an OpenEXR file's header(s) (magic, version, then per part name\0 type\0
// int32 size and value, until an empty name; multi-part files end with an empty header)
// and throws InputError if an attribute declares more bytes than the file holds. Files
// that are not EXR pass untouched.
void checkExrHeader(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  unsigned char magic[8] = {};
  if (!in.read(reinterpret_cast<char*>(magic), 8) || magic[0] != 0x76 || magic[1] != 0x2f ||
      magic[2] != 0x31 || magic[3] != 0x01)
    return;
  const bool multipart = (magic[5] & 0x10) != 0;  // version bit 12
  in.seekg(0, std::ios::end);
  const std::streamoff fileSize = in.tellg();
  in.seekg(8);
  auto readName = [&](std::string& out) {
    out.clear();
    for (char c; in.get(c);) {
      if (c == '\0') return true;
      if (out.size() >= 255) return false;
      out.push_back(c);
    }
    return false;
  };
  for (int part = 0; part < 1 << 16; ++part) {
    std::string name, type;
    int attributes = 0;
    for (;; ++attributes) {
      if (!readName(name)) throw InputError(path, "corrupt EXR header: an attribute name runs off");
      if (name.empty()) break;
      unsigned char sizeBytes[4];
      if (!readName(type) || !in.read(reinterpret_cast<char*>(sizeBytes), 4))
        throw InputError(path, "corrupt EXR header: attribute '" + name + "' is cut off");
      const int32_t size = int32_t(uint32_t(sizeBytes[0]) | uint32_t(sizeBytes[1]) << 8 |
                                   uint32_t(sizeBytes[2]) << 16 | uint32_t(sizeBytes[3]) << 24);
      const std::streamoff at = in.tellg();
      if (size < 0 || at + std::streamoff(size) > fileSize)
        throw InputError(path, "corrupt EXR header: attribute '" + name + "' declares " +
                                   std::to_string(size) + " bytes, the file has " +
                                   std::to_string(fileSize - at) + " left");
      in.seekg(at + std::streamoff(size));
    }
    if (!multipart || attributes == 0) return;  // one header, or the empty one that ends them
  }
}

}  // namespace

Image readImage(const std::string& path, ImageFileInfo* info) {
  std::error_code ec;
  checkInputFile(path, "image file", kMaxImageFileBytes, "no such file");
  // OpenEXR 3.1 believes a header before it reads a pixel: its sizes for tables, and
  // each attribute's declared size (a 300-byte file whose string attribute declares
  // 2 GB took 7 s and 2 GB of memory to refuse; found by fuzz_image). The attributes are
  // checked against the file's size first, and OpenEXR's own image-size limit (shared
  // with OpenImageIO, which reads EXR through it) refuses an absurd data window.
  checkExrHeader(path);
  static std::once_flag exrLimits;
  std::call_once(exrLimits, [] {
    Imf::Header::setMaxImageSize(kMaxImageSide, kMaxImageSide);
    Imf::Header::setMaxTileSize(kMaxImageSide, kMaxImageSide);
  });
  StderrCapture capture;
  auto in = ImageInput::open(path);
  if (!in) {
    std::string err = OIIO::geterror();
    throw InputError(path, "cannot read image" + decoderMessage(err, capture.restore()));
  }
  const ImageSpec& spec = in->spec();
  if (spec.width <= 0 || spec.height <= 0 || spec.nchannels <= 0)
    throw InputError(path, "image has zero size");
  if (spec.width > kMaxImageSide || spec.height > kMaxImageSide)
    throw InputError(path, "image of " + std::to_string(spec.width) + "x" +
                               std::to_string(spec.height) + " pixels is larger than the " +
                               std::to_string(kMaxImageSide) + " a side accepted");
  Image img = makeImage(spec.width, spec.height, spec.nchannels);
  if (!in->read_image(0, 0, 0, img.channels, TypeDesc::FLOAT, img.pixels.data())) {
    std::string err = in->geterror();
    throw InputError(path, "corrupt image" + decoderMessage(err, capture.restore()));
  }
  if (info) {
    info->width = spec.width;
    info->height = spec.height;
    info->channels = spec.nchannels;
    info->isFloat = spec.format.is_floating_point();
    info->bitsPerSample = int(spec.format.size() * 8);
    info->formatName = in->format_name();
  }
  in->close();
  return img;
}

namespace {

void writeWithSpec(const std::string& tmp, const std::string& finalPath, const ImageSpec& spec,
                   TypeDesc srcType, const void* data) {
  auto out = ImageOutput::create(imageExtension(finalPath));
  if (!out) throw InternalError("no OpenImageIO writer for " + finalPath + ": " + OIIO::geterror());
  if (!out->open(tmp, spec)) throw InputError(finalPath, "cannot write output: " + out->geterror());
  if (!out->write_image(srcType, data)) {
    std::string err = out->geterror();
    out->close();
    throw InternalError("writing " + finalPath + " failed: " + err);
  }
  if (!out->close()) throw InternalError("closing " + finalPath + " failed: " + out->geterror());
}

}  // namespace

void checkFiniteImage(const Image& img, const std::string& path, const std::string& noun) {
  for (size_t i = 0; i < img.pixels.size(); ++i)
    if (!std::isfinite(img.pixels[i])) {
      const size_t px = i / size_t(img.channels);
      throw InputError(path, noun + " " + std::to_string(px % size_t(img.width)) + "," +
                                 std::to_string(px / size_t(img.width)) + " channel " +
                                 std::to_string(i % size_t(img.channels)) +
                                 " is not a finite number");
    }
}

void writePng8(const std::string& path, const Image& display) {
  TM_CHECK(display.width > 0 && display.height > 0 && display.channels > 0);
  std::vector<unsigned char> bytes(display.pixels.size());
  for (size_t i = 0; i < bytes.size(); ++i) {
    float v = display.pixels[i];
    v = std::isfinite(v) ? std::clamp(v, 0.0f, 1.0f) : 0.0f;
    bytes[i] = static_cast<unsigned char>(std::lround(v * 255.0f));
  }
  ImageSpec spec(display.width, display.height, display.channels, TypeDesc::UINT8);
  spec.attribute("Software", "terramarch");
  // zlib level 3, not the default 6: a 1920x1080 render encodes in 214 ms instead of 584
  // and its file is 11% larger (1.87 against 1.69 MB, the hero). A batch of shots pays
  // the encode once a shot; a smaller file is one `optipng` away.
  spec.attribute("png:compressionLevel", 3);
  writeFileAtomically(path, [&](const std::string& tmp) {
    writeWithSpec(tmp, path, spec, TypeDesc::UINT8, bytes.data());
  });
}

void writePng16(const std::string& path, const Image& values) {
  TM_CHECK(values.width > 0 && values.height > 0 && values.channels > 0);
  std::vector<uint16_t> words(values.pixels.size());
  for (size_t i = 0; i < words.size(); ++i) {
    float v = values.pixels[i];
    v = std::isfinite(v) ? std::clamp(v, 0.0f, 1.0f) : 0.0f;
    words[i] = static_cast<uint16_t>(std::lround(v * 65535.0f));
  }
  ImageSpec spec(values.width, values.height, values.channels, TypeDesc::UINT16);
  spec.attribute("Software", "terramarch");
  writeFileAtomically(path, [&](const std::string& tmp) {
    writeWithSpec(tmp, path, spec, TypeDesc::UINT16, words.data());
  });
}

void writeExr(const std::string& path, const Image& linear, const ImageMetadata& meta,
              ExrPixelType type, const std::vector<std::string>& channelNames) {
  TM_CHECK(linear.width > 0 && linear.height > 0 && linear.channels > 0);
  TM_CHECK(channelNames.empty() || int(channelNames.size()) == linear.channels);
  ImageSpec spec(linear.width, linear.height, linear.channels,
                 type == ExrPixelType::Half ? TypeDesc::HALF : TypeDesc::FLOAT);
  if (!channelNames.empty()) {
    spec.channelnames = channelNames;
    spec.alpha_channel = -1;
    spec.z_channel = -1;
    for (size_t i = 0; i < channelNames.size(); ++i)
      if (channelNames[i] == "Z") spec.z_channel = int(i);
  }
  spec.attribute("Software", "terramarch");
  spec.attribute("compression", "zip");
  for (const auto& [k, v] : meta.strings) spec.attribute(k, v);
  for (const auto& [k, v] : meta.floats)
    spec.attribute(k, TypeDesc(TypeDesc::FLOAT, int(v.size())), v.data());
  if (meta.hasWorldToCamera)
    spec.attribute("worldToCamera", TypeDesc::TypeMatrix44, meta.worldToCamera.data());
  writeFileAtomically(path, [&](const std::string& tmp) {
    writeWithSpec(tmp, path, spec, TypeDesc::FLOAT, linear.pixels.data());
  });
}

}  // namespace terra
