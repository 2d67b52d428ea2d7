#include <bccvol/io/atomic_file.h>
#include <bccvol/io/image_file.h>
#include <bccvol/util/error.h>

#include <OpenEXR/ImfChannelList.h>
#include <OpenEXR/ImfFrameBuffer.h>
#include <OpenEXR/ImfHeader.h>
#include <OpenEXR/ImfInputFile.h>
#include <OpenEXR/ImfOutputFile.h>
#include <png.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <cmath>
#include <cstdio>
#include <memory>

namespace bcc {

std::vector<float>& Image::channel(const std::string& name) {
    auto& c = channels[name];
    if (c.empty()) c.assign(std::size_t(width) * height, 0.0f);
    return c;
}

const std::vector<float>& Image::channel(const std::string& name) const {
    auto it = channels.find(name);
    if (it == channels.end()) throw Error("image has no channel '" + name + "'");
    return it->second;
}

void flip_rows(std::vector<float>& data, int width, int height, int components) {
    const std::size_t row = std::size_t(width) * components;
    for (int y = 0; y < height / 2; ++y)
        std::swap_ranges(data.begin() + y * row, data.begin() + (y + 1) * row, data.begin() + (height - 1 - y) * row);
}

static void check_size(const Image& img, const std::string& path) {
    if (img.width <= 0 || img.height <= 0)
        throw Error("image '" + path + "': expected a positive size, given " + std::to_string(img.width) + "x" +
                    std::to_string(img.height));
    for (const auto& [name, c] : img.channels)
        if (c.size() != std::size_t(img.width) * img.height)
            throw Error("image '" + path + "': channel '" + name + "' has the wrong size");
}

void write_exr(const Image& img, const std::string& path) {
    check_size(img, path);
    AtomicFile out(path);
    try {
        Imf::Header header(img.width, img.height);
        Imf::FrameBuffer fb;
        for (const auto& [name, c] : img.channels) {
            header.channels().insert(name, Imf::Channel(Imf::FLOAT));
            fb.insert(name, Imf::Slice(Imf::FLOAT, (char*)c.data(), sizeof(float), sizeof(float) * img.width));
        }
        Imf::OutputFile file(out.path().c_str(), header);
        file.setFrameBuffer(fb);
        file.writePixels(img.height);
    } catch (const std::exception& e) {
        throw Error("cannot write '" + path + "': " + e.what());
    }
    out.commit();
}

Image read_exr(const std::string& path) {
    try {
        Imf::InputFile file(path.c_str());
        const Imath::Box2i dw = file.header().dataWindow();
        Image img(dw.max.x - dw.min.x + 1, dw.max.y - dw.min.y + 1);
        Imf::FrameBuffer fb;
        for (auto it = file.header().channels().begin(); it != file.header().channels().end(); ++it) {
            auto& c = img.channel(it.name());
            fb.insert(it.name(), Imf::Slice(Imf::FLOAT, (char*)(c.data() - dw.min.x - dw.min.y * img.width),
                                            sizeof(float), sizeof(float) * img.width));
        }
        file.setFrameBuffer(fb);
        file.readPixels(dw.min.y, dw.max.y);
        return img;
    } catch (const std::exception& e) {
        throw Error("cannot read EXR '" + path + "': " + e.what());
    }
}

namespace {

unsigned char to_srgb8(float linear) {
    const float c = std::clamp(linear, 0.0f, 1.0f);
    const float s = c <= 0.0031308f ? 12.92f * c : 1.055f * std::pow(c, 1.0f / 2.4f) - 0.055f;
    return (unsigned char)std::lround(s * 255.0f);
}

// libpng's default handlers print to stderr ("libpng error: Write Error") and say nothing
// of why; these keep its message and the write's errno for the one line we throw.
struct PngSink {
    std::FILE* file = nullptr;
    int err = 0;          // errno of the failed write or flush
    std::string message;  // libpng's, for its own errors
};

[[noreturn]] void png_fail(png_structp png, png_const_charp msg) {
    static_cast<PngSink*>(png_get_error_ptr(png))->message = msg;
    png_longjmp(png, 1);
}

void png_quiet(png_structp, png_const_charp) {}

void png_write(png_structp png, png_bytep data, png_size_t n) {
    auto* sink = static_cast<PngSink*>(png_get_io_ptr(png));
    if (std::fwrite(data, 1, n, sink->file) != n) {
        sink->err = errno ? errno : EIO;
        png_error(png, "write failed");
    }
}

void png_flush(png_structp png) {
    auto* sink = static_cast<PngSink*>(png_get_io_ptr(png));
    if (std::fflush(sink->file) != 0) {
        sink->err = errno ? errno : EIO;
        png_error(png, "flush failed");
    }
}

void write_png_bytes(const std::vector<unsigned char>& bytes, int w, int h, int comps, const std::string& path) {
    AtomicFile out(path);
    // On the heap: what the callbacks change after setjmp must not be a local of this frame.
    const auto owned = std::make_unique<PngSink>();
    PngSink& sink = *owned;
    sink.file = std::fopen(out.path().c_str(), "wb");
    if (!sink.file) throw Error("cannot write '" + path + "': " + std::strerror(errno));
    png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, &sink, png_fail, png_quiet);
    png_infop info = png ? png_create_info_struct(png) : nullptr;
    if (!png || !info || setjmp(png_jmpbuf(png))) {
        png_destroy_write_struct(&png, &info);
        std::fclose(sink.file);
        const std::string why = sink.err ? std::strerror(sink.err) : !sink.message.empty() ? "libpng: " + sink.message
                                                                                           : std::string("libpng failed");
        throw Error("cannot write '" + path + "': " + why);
    }
    png_set_write_fn(png, &sink, png_write, png_flush);
    const int type = comps == 1 ? PNG_COLOR_TYPE_GRAY : comps == 3 ? PNG_COLOR_TYPE_RGB : PNG_COLOR_TYPE_RGBA;
    png_set_IHDR(png, info, w, h, 8, type, PNG_INTERLACE_NONE, PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
    if (comps != 1) png_set_sRGB(png, info, PNG_sRGB_INTENT_PERCEPTUAL);
    png_write_info(png, info);
    for (int y = 0; y < h; ++y) png_write_row(png, const_cast<unsigned char*>(&bytes[std::size_t(y) * w * comps]));
    png_write_end(png, nullptr);
    png_destroy_write_struct(&png, &info);
    // The last buffered bytes reach the file only here: a full disk shows up now.
    errno = 0;
    if (std::fclose(sink.file) != 0) throw Error("cannot write '" + path + "': " + std::strerror(errno ? errno : EIO));
    out.commit();
}

}  // namespace

void write_png_8bit(const std::vector<unsigned char>& bytes, int width, int height, int components,
                    const std::string& path) {
    if (width <= 0 || height <= 0 || (components != 1 && components != 3 && components != 4) ||
        bytes.size() != std::size_t(width) * height * components)
        throw Error("cannot write '" + path + "': expected " + std::to_string(width) + "x" + std::to_string(height) +
                    " pixels of 1, 3 or 4 bytes, given " + std::to_string(bytes.size()) + " bytes");
    write_png_bytes(bytes, width, height, components, path);
}

void write_png_rgb(const Image& img, const std::string& path) {
    check_size(img, path);
    const bool alpha = img.has("A");
    const int comps = alpha ? 4 : 3;
    const char* names[4] = {"R", "G", "B", "A"};
    std::vector<unsigned char> bytes(std::size_t(img.width) * img.height * comps);
    for (int c = 0; c < comps; ++c) {
        const auto& ch = img.channel(names[c]);
        for (std::size_t i = 0; i < ch.size(); ++i)
            bytes[i * comps + c] = c == 3 ? (unsigned char)std::lround(std::clamp(ch[i], 0.0f, 1.0f) * 255.0f)
                                          : to_srgb8(ch[i]);
    }
    write_png_bytes(bytes, img.width, img.height, comps, path);
}

void write_png_gray(const Image& img, const std::string& channel, float lo, float hi, const std::string& path) {
    check_size(img, path);
    const auto& ch = img.channel(channel);
    std::vector<unsigned char> bytes(ch.size());
    for (std::size_t i = 0; i < ch.size(); ++i)
        bytes[i] = (unsigned char)std::lround(std::clamp((ch[i] - lo) / (hi - lo), 0.0f, 1.0f) * 255.0f);
    write_png_bytes(bytes, img.width, img.height, 1, path);
}

std::vector<unsigned char> read_png(const std::string& path, int* width, int* height, int* components) {
    std::FILE* f = std::fopen(path.c_str(), "rb");
    if (!f) throw Error("cannot read '" + path + "'");
    png_structp png = png_create_read_struct(PNG_LIBPNG_VER_STRING, nullptr, nullptr, nullptr);
    png_infop info = png ? png_create_info_struct(png) : nullptr;
    if (!png || !info || setjmp(png_jmpbuf(png))) {
        png_destroy_read_struct(&png, &info, nullptr);
        std::fclose(f);
        throw Error("cannot read PNG '" + path + "'");
    }
    png_init_io(png, f);
    png_read_info(png, info);
    const int w = png_get_image_width(png, info), h = png_get_image_height(png, info);
    const int comps = png_get_channels(png, info);
    std::vector<unsigned char> bytes(std::size_t(w) * h * comps);
    for (int y = 0; y < h; ++y) png_read_row(png, &bytes[std::size_t(y) * w * comps], nullptr);
    png_destroy_read_struct(&png, &info, nullptr);
    std::fclose(f);
    *width = w;
    *height = h;
    *components = comps;
    return bytes;
}

}  // namespace bcc
