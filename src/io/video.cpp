#include "io/video.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cctype>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <optional>

extern "C" {
#include <libavcodec/avcodec.h>
#include <libavformat/avformat.h>
#include <libavutil/dict.h>
#include <libavutil/error.h>
#include <libavutil/frame.h>
#include <libavutil/log.h>
#include <libswscale/swscale.h>
}

namespace flowsculpt::io {

namespace {

constexpr int kMaxSize = 16384;

std::string av_error(int err) {
  char buf[AV_ERROR_MAX_STRING_SIZE] = {};
  av_strerror(err, buf, sizeof(buf));
  return buf;
}

struct FormatDeleter {
  void operator()(AVFormatContext* f) const {
    if (f->pb != nullptr) {
      avio_closep(&f->pb);
    }
    avformat_free_context(f);
  }
};
struct CodecDeleter {
  void operator()(AVCodecContext* c) const { avcodec_free_context(&c); }
};
struct FrameDeleter {
  void operator()(AVFrame* f) const { av_frame_free(&f); }
};
struct PacketDeleter {
  void operator()(AVPacket* p) const { av_packet_free(&p); }
};
struct SwsDeleter {
  void operator()(SwsContext* s) const { sws_freeContext(s); }
};

/// Owns an AVDictionary that libav calls may replace (they take AVDictionary**).
class Dict : core::NonCopyable {
 public:
  Dict() = default;
  ~Dict() { av_dict_free(&d_); }
  void set(const char* k, const char* v) { av_dict_set(&d_, k, v, 0); }
  AVDictionary** ptr() { return &d_; }

 private:
  AVDictionary* d_ = nullptr;
};

/// What differs between the formats.
struct FormatSpec {
  const char* label;    ///< starts every error message ("MP4", "MOV")
  const char* codec;    ///< libavcodec encoder
  const char* muxer;    ///< libavformat container
  AVPixelFormat pix_fmt;
  bool even_size;       ///< chroma subsampled in both directions
  const char* missing;  ///< advice when the encoder is missing
};

FormatSpec spec_of(VideoFormat f) {
  if (f == VideoFormat::kProRes4444Mov)
    return {"MOV", "prores_ks", "mov", AV_PIX_FMT_YUVA444P10LE, false,
            "this libavcodec has no prores_ks ProRes encoder"};
  return {"MP4", "libx264", "mp4", AV_PIX_FMT_YUV420P, true,
          "this libavcodec has no libx264 H.264 encoder (install libavcodec59 built with libx264)"};
}

}  // namespace

VideoFormat video_format_for(const std::string& path) {
  std::string ext = std::filesystem::path(path).extension().string();
  for (char& c : ext) c = char(std::tolower(static_cast<unsigned char>(c)));
  return ext == ".mov" ? VideoFormat::kProRes4444Mov : VideoFormat::kH264Mp4;
}

struct VideoWriter::Av {
  std::string path;  ///< final file name
  std::string tmp;   ///< temporary file written until finish()
  int w = 0, h = 0, fps = 0;
  FormatSpec spec = spec_of(VideoFormat::kH264Mp4);
  std::unique_ptr<AVFormatContext, FormatDeleter> fmt;
  std::unique_ptr<AVCodecContext, CodecDeleter> enc;
  std::unique_ptr<AVFrame, FrameDeleter> frame;
  std::unique_ptr<AVPacket, PacketDeleter> packet;
  std::unique_ptr<SwsContext, SwsDeleter> sws;
  AVStream* stream = nullptr;  ///< owned by fmt
  std::int64_t next_pts = 0;
  std::optional<std::string> failed;  ///< first error; the writer refuses work after it
  std::optional<core::Status> finished;

  core::Error error(const std::string& what) const {
    return core::Error{std::string(spec.label) + " '" + path + "': " + what};
  }
  core::Error fail(const std::string& what) {
    if (!failed) {
      failed = what;
    }
    return error(*failed);
  }
  /// Sends `f` (nullptr flushes) and writes every packet the encoder has ready.
  core::Status encode(const AVFrame* f) {
    int rc = avcodec_send_frame(enc.get(), f);
    if (rc < 0) {
      return fail("encoder rejected a frame (" + av_error(rc) + ")");
    }
    for (;;) {
      rc = avcodec_receive_packet(enc.get(), packet.get());
      if (rc == AVERROR(EAGAIN) || rc == AVERROR_EOF) {
        return {};
      }
      if (rc < 0) {
        return fail("encoding failed (" + av_error(rc) + ")");
      }
      av_packet_rescale_ts(packet.get(), enc->time_base, stream->time_base);
      packet->stream_index = stream->index;
      rc = av_interleaved_write_frame(fmt.get(), packet.get());  // unrefs the packet
      if (rc < 0) {
        return fail("cannot write to '" + tmp + "' (" + av_error(rc) + ")");
      }
    }
  }
  void remove_tmp() {
    if (fmt && fmt->pb != nullptr) {
      avio_closep(&fmt->pb);
    }
    if (!tmp.empty()) {
      ::unlink(tmp.c_str());
    }
  }
};

VideoWriter::VideoWriter(std::unique_ptr<Av> av) : av_(std::move(av)) {}

VideoWriter::~VideoWriter() {
  if (av_ && !av_->finished) {
    (void)finish();
  }
}

int VideoWriter::width() const { return av_->w; }
int VideoWriter::height() const { return av_->h; }
std::int64_t VideoWriter::frames() const { return av_->next_pts; }

namespace {

/// Sets the encoder's format, colour tags and codec options, and opens it.
int open_encoder(AVCodecContext* enc, const AVCodec* codec, VideoFormat format, int w, int h,
                 int fps, bool global_header) {
  enc->width = w;
  enc->height = h;
  enc->pix_fmt = spec_of(format).pix_fmt;
  enc->time_base = AVRational{1, fps};
  enc->framerate = AVRational{fps, 1};
  enc->sample_aspect_ratio = AVRational{1, 1};
  enc->thread_count = 0;  // as many as useful; neither encoder's output depends on it
  enc->color_range = AVCOL_RANGE_MPEG;
  enc->colorspace = AVCOL_SPC_BT709;
  enc->color_primaries = AVCOL_PRI_BT709;
  enc->color_trc = AVCOL_TRC_BT709;
  if (global_header) {
    enc->flags |= AV_CODEC_FLAG_GLOBAL_HEADER;
  }
  Dict opts;
  if (format == VideoFormat::kProRes4444Mov) {
    opts.set("profile", "4444");    // ProRes 4444: full chroma and an alpha plane
    opts.set("alpha_bits", "16");   // the alpha plane at full precision
    opts.set("vendor", "apl0");     // the vendor tag Apple's own decoders expect
  } else {
    enc->gop_size = 2 * fps;  // a keyframe every 2 s keeps seeking quick
    opts.set("preset", "medium");
    opts.set("crf", "18");
    opts.set("profile", "high");
    opts.set("x264-params", "log=1");  // x264 warnings and errors only, without global state
  }
  return avcodec_open2(enc, codec, opts.ptr());
}

}  // namespace

core::Result<std::unique_ptr<VideoWriter>> VideoWriter::open(const std::string& path, int w,
                                                             int h, int fps, VideoFormat format) {
  // The encoders and the muxer log option dumps at info level; keep the terminal for warnings.
  if (av_log_get_level() > AV_LOG_WARNING) av_log_set_level(AV_LOG_WARNING);
  auto av = std::make_unique<Av>();
  av->path = path;
  av->w = w;
  av->h = h;
  av->fps = fps;
  av->spec = spec_of(format);
  const FormatSpec& spec = av->spec;
  const std::string size = std::to_string(w) + "x" + std::to_string(h);
  if (w < 2 || h < 2 || w > kMaxSize || h > kMaxSize) {
    return av->error("frame size " + size + " out of range (2.." + std::to_string(kMaxSize) +
                     " per side)");
  }
  if (spec.even_size && (w % 2 != 0 || h % 2 != 0)) {
    return av->error("frame size " + size + " must be even in both directions for H.264 yuv420p");
  }
  if (fps < 1 || fps > 240) {
    return av->error("frame rate " + std::to_string(fps) + " out of range (1..240)");
  }
  const AVCodec* codec = avcodec_find_encoder_by_name(spec.codec);
  if (codec == nullptr) {
    return av->error(spec.missing);
  }

  // Reserve a unique temporary name in the target folder (so the final rename is atomic).
  av->tmp = path + ".tmp.XXXXXX";
  const int fd = ::mkstemp(av->tmp.data());
  if (fd < 0) {
    const int err = errno;
    av->tmp.clear();
    return av->error(std::string("cannot create a file in its folder (") + std::strerror(err) +
                     ")");
  }
  ::fchmod(fd, 0644);
  ::close(fd);
  // From here on every error removes the temporary file.
  auto bail = [&](const std::string& what) {
    av->remove_tmp();
    return av->error(what);
  };

  AVFormatContext* fmt_raw = nullptr;
  int rc = avformat_alloc_output_context2(&fmt_raw, nullptr, spec.muxer, av->tmp.c_str());
  if (rc < 0 || fmt_raw == nullptr) {
    return bail(std::string("no ") + spec.label + " muxer (" + av_error(rc) + ")");
  }
  av->fmt.reset(fmt_raw);

  av->enc.reset(avcodec_alloc_context3(codec));
  av->frame.reset(av_frame_alloc());
  av->packet.reset(av_packet_alloc());
  if (!av->enc || !av->frame || !av->packet) {
    return bail("out of memory");
  }
  AVCodecContext* enc = av->enc.get();
  rc = open_encoder(enc, codec, format, w, h, fps,
                    (av->fmt->oformat->flags & AVFMT_GLOBALHEADER) != 0);
  if (rc < 0) {
    return bail(std::string("cannot open the ") + spec.codec + " encoder (" + av_error(rc) + ")");
  }

  av->stream = avformat_new_stream(av->fmt.get(), nullptr);
  if (av->stream == nullptr) {
    return bail("cannot add a video stream");
  }
  rc = avcodec_parameters_from_context(av->stream->codecpar, enc);
  if (rc < 0) {
    return bail("cannot set stream parameters (" + av_error(rc) + ")");
  }
  av->stream->time_base = enc->time_base;
  av->stream->avg_frame_rate = enc->framerate;

  rc = avio_open(&av->fmt->pb, av->tmp.c_str(), AVIO_FLAG_WRITE);
  if (rc < 0) {
    return bail("cannot open '" + av->tmp + "' for writing (" + av_error(rc) + ")");
  }
  {
    Dict opts;
    opts.set("movflags", "+faststart");
    rc = avformat_write_header(av->fmt.get(), opts.ptr());
    if (rc < 0) {
      return bail(std::string("cannot write the ") + spec.label + " header (" + av_error(rc) + ")");
    }
  }

  av->frame->format = spec.pix_fmt;
  av->frame->width = w;
  av->frame->height = h;
  av->frame->color_range = AVCOL_RANGE_MPEG;
  av->frame->colorspace = AVCOL_SPC_BT709;
  av->frame->color_primaries = AVCOL_PRI_BT709;
  av->frame->color_trc = AVCOL_TRC_BT709;
  rc = av_frame_get_buffer(av->frame.get(), 0);
  if (rc < 0) {
    return bail("cannot allocate a frame (" + av_error(rc) + ")");
  }

  av->sws.reset(sws_getContext(w, h, AV_PIX_FMT_RGBA, w, h, spec.pix_fmt,
                               SWS_BICUBIC | SWS_ACCURATE_RND | SWS_FULL_CHR_H_INP, nullptr,
                               nullptr, nullptr));
  if (!av->sws) {
    return bail("cannot create the RGBA to YUV converter");
  }
  // Full-range sRGB in, BT.709 limited range out, matching the stream's colour tags (alpha
  // stays full range).
  const int* bt709 = sws_getCoefficients(SWS_CS_ITU709);
  sws_setColorspaceDetails(av->sws.get(), bt709, 1, bt709, 0, 0, 1 << 16, 1 << 16);

  return std::unique_ptr<VideoWriter>(new VideoWriter(std::move(av)));
}

core::Status VideoWriter::add_frame(std::span<const std::uint8_t> rgba) {
  Av& av = *av_;
  if (av.finished) {
    return av.error("add_frame after finish()");
  }
  if (av.failed) {
    return av.error(*av.failed);
  }
  const std::size_t expected = std::size_t(av.w) * std::size_t(av.h) * 4;
  if (rgba.size() != expected) {
    return av.error("frame has " + std::to_string(rgba.size()) + " bytes, expected " +
                    std::to_string(expected) + " for " + std::to_string(av.w) + "x" +
                    std::to_string(av.h) + " RGBA");
  }
  // The encoder may still hold the previous frame's buffer: get a writable one.
  int rc = av_frame_make_writable(av.frame.get());
  if (rc < 0) {
    return av.fail("cannot get a frame buffer (" + av_error(rc) + ")");
  }
  const std::uint8_t* src[1] = {rgba.data()};
  const int src_stride[1] = {av.w * 4};
  sws_scale(av.sws.get(), src, src_stride, 0, av.h, av.frame->data, av.frame->linesize);
  av.frame->pts = av.next_pts;
  if (core::Status st = av.encode(av.frame.get()); !st.ok()) {
    return st;
  }
  ++av.next_pts;
  return {};
}

core::Status VideoWriter::finish() {
  Av& av = *av_;
  if (av.finished) {
    return *av.finished;
  }
  auto done = [&](core::Status st) {
    if (!st.ok()) {
      av.remove_tmp();
    }
    av.finished = st;
    return st;
  };
  if (av.failed) {
    return done(av.error(*av.failed + "; nothing written"));
  }
  if (av.next_pts == 0) {
    return done(av.error("no frames were added; nothing written"));
  }
  if (core::Status st = av.encode(nullptr); !st.ok()) {
    return done(st);
  }
  int rc = av_write_trailer(av.fmt.get());
  if (rc < 0) {
    return done(av.error("cannot finish '" + av.tmp + "' (" + av_error(rc) + ")"));
  }
  rc = avio_closep(&av.fmt->pb);
  if (rc < 0) {
    return done(av.error("cannot close '" + av.tmp + "' (" + av_error(rc) + ")"));
  }
  // Flush to disk before the rename so that the final name never points at a partial file.
  if (const int fd = ::open(av.tmp.c_str(), O_RDONLY); fd >= 0) {
    const int sync_rc = ::fsync(fd);
    const int err = errno;
    ::close(fd);
    if (sync_rc != 0) {
      return done(av.error(std::string("cannot flush to disk (") + std::strerror(err) + ")"));
    }
  }
  if (::rename(av.tmp.c_str(), av.path.c_str()) != 0) {
    return done(av.error(std::string("cannot rename the temporary file into place (") +
                         std::strerror(errno) + ")"));
  }
  av.tmp.clear();
  return done({});
}

}  // namespace flowsculpt::io
