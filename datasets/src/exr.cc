#include "glassbench/datasets/exr.h"

#include <algorithm>
#include <cstdint>
#include <cstring>
#include <exception>
#include <map>
#include <string>
#include <string_view>
#include <vector>

#include <OpenEXR/IexBaseExc.h>
#include <OpenEXR/ImfChannelList.h>
#include <OpenEXR/ImfFrameBuffer.h>
#include <OpenEXR/ImfHeader.h>
#include <OpenEXR/ImfIO.h>
#include <OpenEXR/ImfInputFile.h>
#include <OpenEXR/ImfOutputFile.h>

#include "glassbench/datasets/atomic_file.h"
#include "glassbench/datasets/error.h"

namespace glassbench::datasets {
namespace {

// A corrupt header can claim any data window; refuse images above this many pixels before
// allocating.
constexpr std::int64_t kMaxPixels = std::int64_t{1} << 28;
constexpr std::int64_t kMaxSide = 16384;

// Collects what OpenEXR writes, so that the finished file can go through WriteFileAtomically (fsync
// and rename, like every other output) instead of OpenEXR writing the target path in place.
class MemoryOStream : public Imf::OStream {
 public:
  MemoryOStream() : Imf::OStream("memory") {}

  void write(const char c[], int n) override {
    if (pos_ + static_cast<std::size_t>(n) > data_.size())
      data_.resize(pos_ + static_cast<std::size_t>(n));
    std::memcpy(data_.data() + pos_, c, static_cast<std::size_t>(n));
    pos_ += static_cast<std::size_t>(n);
  }
  uint64_t tellp() override { return pos_; }
  void seekp(uint64_t pos) override { pos_ = static_cast<std::size_t>(pos); }

  const std::string& data() const { return data_; }

 private:
  std::string data_;
  std::size_t pos_ = 0;
};

// The file's bytes as an OpenEXR input stream (the file is read once, checked, then parsed).
class MemoryIStream : public Imf::IStream {
 public:
  MemoryIStream(const std::string& data, const std::string& name)
      : Imf::IStream(name.c_str()), data_(data) {}

  bool read(char c[], int n) override {
    if (n < 0 || pos_ + static_cast<std::size_t>(n) > data_.size()) {
      throw Iex::InputExc("unexpected end of file");
    }
    std::memcpy(c, data_.data() + pos_, static_cast<std::size_t>(n));
    pos_ += static_cast<std::size_t>(n);
    return pos_ < data_.size();
  }
  uint64_t tellg() override { return pos_; }
  void seekg(uint64_t pos) override {
    pos_ = static_cast<std::size_t>(std::min<uint64_t>(pos, data_.size()));
  }

 private:
  const std::string& data_;
  std::size_t pos_ = 0;
};

// Walks the header's attributes (name, type, int32 size, value) before OpenEXR does: an attribute
// claiming more bytes than the file holds made OpenEXR allocate (and under ASan clear) that much,
// 1.9 GB for a 754-byte file found by tests/fuzz/image_fuzz.cc. Every size is checked against the
// file, and the attributes OpenEXR parses by content must fill their size exactly. Refuses
// multi-part and deep files, which glassbench neither writes nor reads.
void CheckExrHeader(const std::string& data, const std::string& where) {
  constexpr std::uint32_t kMagic = 20000630;
  auto u32 = [&](std::size_t at) {
    std::uint32_t v = 0;
    std::memcpy(&v, data.data() + at, 4);
    return v;
  };
  if (data.size() < 8 || u32(0) != kMagic)
    throw Error(where, "not an OpenEXR file (bad magic number)");
  const std::uint32_t flags = u32(4);
  if ((flags & 0xff) != 2)
    throw Error(where, "unsupported OpenEXR version " + std::to_string(flags & 0xff));
  if (flags & 0x1800) throw Error(where, "multi-part and deep OpenEXR files are not supported");
  std::size_t at = 8;
  auto name = [&](const char* what) {
    const std::size_t end = data.find('\0', at);
    if (end == std::string::npos || end - at > 255) {
      throw Error(where, std::string("truncated or overlong attribute ") + what + " in the header");
    }
    const std::string text = data.substr(at, end - at);
    at = end + 1;
    return text;
  };
  for (;;) {
    const std::string attribute = name("name");
    if (attribute.empty()) return;  // the end of the header
    const std::string type = name("type");
    if (at + 4 > data.size()) {
      throw Error(where, "truncated header at attribute '" + attribute + "'");
    }
    const std::uint32_t size = u32(at);
    at += 4;
    if (size > data.size() - at) {
      throw Error(where, "header attribute '" + attribute + "' claims " + std::to_string(size) +
                             " bytes, more than the file holds");
    }
    // OpenEXR reads a typed attribute by its type, not by its size: a box2i declared 122 bytes
    // long was read as 16 and the rest taken for the next attribute (which then claimed 1.8 GB).
    static const std::map<std::string, std::uint32_t> kFixedSizes = {{"box2i", 16},
                                                                     {"box2f", 16},
                                                                     {"v2i", 8},
                                                                     {"v2f", 8},
                                                                     {"v2d", 16},
                                                                     {"v3i", 12},
                                                                     {"v3f", 12},
                                                                     {"v3d", 24},
                                                                     {"m33f", 36},
                                                                     {"m33d", 72},
                                                                     {"m44f", 64},
                                                                     {"m44d", 128},
                                                                     {"int", 4},
                                                                     {"float", 4},
                                                                     {"double", 8},
                                                                     {"rational", 8},
                                                                     {"timecode", 8},
                                                                     {"keycode", 28},
                                                                     {"tiledesc", 9},
                                                                     {"envmap", 1},
                                                                     {"lineOrder", 1},
                                                                     {"compression", 1},
                                                                     {"chromaticities", 32},
                                                                     {"deepImageState", 1}};
    if (const auto fixed = kFixedSizes.find(type);
        fixed != kFixedSizes.end() && fixed->second != size) {
      throw Error(where, "header attribute '" + attribute + "' of type " + type + " is " +
                             std::to_string(size) + " bytes (a " + type + " is " +
                             std::to_string(fixed->second) + ")");
    }
    // These two have a size of their own, but OpenEXR reads them by their content: a channel list
    // whose end is not where its size says (a fuzzed file then had OpenEXR read a 1.8 GB attribute
    // from the middle of it), and a preview image whose pixels are not its size, are refused here.
    const std::string_view value(data.data() + at, size);
    if (type == "chlist") {
      std::size_t c = 0;
      int count = 0;
      while (c < value.size() && value[c] != '\0') {
        // OpenEXR sizes its line buffers by channels x width before reading a pixel.
        if (++count > 4) {
          throw Error(where, "more than 4 channels in attribute '" + attribute +
                                 "' (glassbench reads R, G, B or a single channel)");
        }
        const std::size_t end = value.find('\0', c);
        if (end == std::string_view::npos || end + 1 + 16 > value.size()) {
          throw Error(where, "malformed channel list in attribute '" + attribute + "'");
        }
        c = end + 1 + 16;  // name, pixel type, pLinear + reserved, x and y sampling
      }
      if (c + 1 != value.size()) {
        throw Error(where, "channel list of attribute '" + attribute + "' does not end where its " +
                               std::to_string(size) + " bytes do");
      }
    } else if (attribute == "dataWindow" && type == "box2i") {
      // The decompressor's buffers are sized by the width before the pixel check of
      // ReadExrUnchecked (a fuzzed 754-byte file had OpenEXR allocate 520 MB).
      std::int32_t box[4];
      std::memcpy(box, value.data(), 16);
      const std::int64_t width = std::int64_t{box[2]} - box[0] + 1;
      const std::int64_t height = std::int64_t{box[3]} - box[1] + 1;
      if (width <= 0 || height <= 0 || width > kMaxSide || height > kMaxSide) {
        throw Error(where, "implausible data window " + std::to_string(width) + "x" +
                               std::to_string(height) + " (at most " + std::to_string(kMaxSide) +
                               " pixels a side)");
      }
    } else if (type == "preview") {
      const std::uint64_t w = size >= 8 ? u32(at) : 0, h = size >= 8 ? u32(at + 4) : 0;
      if (size < 8 || 8 + 4 * w * h != size) {
        throw Error(where, "preview image of attribute '" + attribute + "' does not fill its " +
                               std::to_string(size) + " bytes");
      }
    }
    at += size;
  }
}

std::string ChannelNames(const Imf::ChannelList& channels) {
  std::string names;
  for (auto it = channels.begin(); it != channels.end(); ++it) {
    names += (names.empty() ? "" : ", ") + std::string(it.name());
  }
  return names.empty() ? "none" : names;
}

cv::Mat ReadExrUnchecked(const std::filesystem::path& path) {
  const std::string where = path.string();
  const std::string data = ReadFileToString(path);
  CheckExrHeader(data, where);
  MemoryIStream stream(data, where);
  Imf::InputFile file(stream);
  const Imf::Header& header = file.header();
  const Imath::Box2i window = header.dataWindow();
  const std::int64_t width = std::int64_t{window.max.x} - window.min.x + 1;
  const std::int64_t height = std::int64_t{window.max.y} - window.min.y + 1;
  if (width <= 0 || height <= 0 || width * height > kMaxPixels) {
    throw Error(where,
                "implausible data window " + std::to_string(width) + "x" + std::to_string(height));
  }
  const Imf::ChannelList& channels = header.channels();
  std::vector<std::string> names;
  for (auto it = channels.begin(); it != channels.end(); ++it) {
    if (it.channel().xSampling != 1 || it.channel().ySampling != 1) {
      throw Error(where, "channel '" + std::string(it.name()) + "' is subsampled; not supported");
    }
    names.emplace_back(it.name());
  }
  const bool rgb = names.size() == 3 && channels.findChannel("R") && channels.findChannel("G") &&
                   channels.findChannel("B");
  if (!rgb && names.size() != 1) {
    throw Error(where, "unsupported channel layout: expected R, G, B or a single channel (got " +
                           ChannelNames(channels) + ")");
  }

  const int rows = static_cast<int>(height);
  const int cols = static_cast<int>(width);
  cv::Mat image(rows, cols, rgb ? CV_32FC3 : CV_32FC1);
  const std::size_t pixel_bytes = image.elemSize();
  Imf::FrameBuffer frame_buffer;
  auto add = [&](const std::string& name, int channel_in_mat) {
    // The library converts HALF and UINT samples to the FLOAT slice type.
    frame_buffer.insert(name, Imf::Slice::Make(Imf::FLOAT, image.ptr<float>() + channel_in_mat,
                                               window, pixel_bytes, image.step[0]));
  };
  if (rgb) {
    add("B", 0);  // cv::Mat order is B, G, R, as cv::imread returns it
    add("G", 1);
    add("R", 2);
  } else {
    add(names[0], 0);
  }
  file.setFrameBuffer(frame_buffer);
  file.readPixels(window.min.y, window.max.y);
  return image;
}

}  // namespace

cv::Mat ReadExr(const std::filesystem::path& path) {
  const std::string where = path.string();
  // A missing or non-regular file is ReadFileToString's error (inside ReadExrUnchecked).
  // OpenEXR reports everything by exception (Iex::BaseExc derives from std::exception); none may
  // escape as anything but glassbench::Error.
  try {
    return ReadExrUnchecked(path);
  } catch (const Error&) {
    throw;
  } catch (const Iex::BaseExc& e) {
    throw Error(where, std::string("cannot read EXR: ") + e.what());
  } catch (const std::exception& e) {
    throw Error(where, std::string("cannot read EXR: ") + e.what());
  }
}

void WriteExr(const std::filesystem::path& path, const cv::Mat& image) {
  const std::string where = path.string();
  if (image.empty()) throw Error(where, "cannot write an empty image");
  if (image.type() != CV_32FC1 && image.type() != CV_32FC3) {
    throw Error(where, "WriteExr takes CV_32FC1 or CV_32FC3 (got type " +
                           std::to_string(image.type()) + ")");
  }
  const bool rgb = image.channels() == 3;
  MemoryOStream stream;
  try {
    Imf::Header header(image.cols, image.rows);
    header.compression() = Imf::ZIP_COMPRESSION;
    Imf::FrameBuffer frame_buffer;
    const std::size_t pixel_bytes = image.elemSize();
    // OpenEXR's Slice takes a mutable pointer, but an OutputFile only reads through it.
    char* base = const_cast<char*>(reinterpret_cast<const char*>(image.data));
    auto add = [&](const char* name, int channel_in_mat) {
      header.channels().insert(name, Imf::Channel(Imf::FLOAT));
      frame_buffer.insert(name, Imf::Slice(Imf::FLOAT, base + channel_in_mat * sizeof(float),
                                           pixel_bytes, image.step[0]));
    };
    if (rgb) {
      add("R", 2);
      add("G", 1);
      add("B", 0);
    } else {
      add("Y", 0);
    }
    Imf::OutputFile file(stream, header);
    file.setFrameBuffer(frame_buffer);
    file.writePixels(image.rows);
  } catch (const Iex::BaseExc& e) {
    throw Error(where, std::string("cannot write EXR: ") + e.what());
  } catch (const std::exception& e) {
    throw Error(where, std::string("cannot write EXR: ") + e.what());
  }
  WriteFileAtomically(path, stream.data());
}

}  // namespace glassbench::datasets
