#include "render/video_writer.hpp"

extern "C" {
#include <libavcodec/avcodec.h>
#include <libavformat/avformat.h>
#include <libavutil/imgutils.h>
#include <libavutil/opt.h>
#include <libswscale/swscale.h>
}

#include <stdexcept>

namespace pancake::render {

namespace {
std::string av_error(int code) {
  char buf[AV_ERROR_MAX_STRING_SIZE] = {0};
  av_strerror(code, buf, sizeof buf);
  return buf;
}
}  // namespace

struct VideoWriter::Impl {
  std::filesystem::path file;
  AVFormatContext* format = nullptr;
  AVCodecContext* codec = nullptr;
  AVStream* stream = nullptr;
  AVFrame* frame = nullptr;
  AVPacket* packet = nullptr;
  SwsContext* sws = nullptr;
  std::int64_t next_pts = 0;
  bool finished = false;
  int width = 0, height = 0;

  [[noreturn]] void fail(const std::string& what, int code) const {
    throw std::runtime_error(file.string() + ": " + what + (code ? ": " + av_error(code) : std::string()));
  }

  void drain() {
    while (true) {
      const int r = avcodec_receive_packet(codec, packet);
      if (r == AVERROR(EAGAIN) || r == AVERROR_EOF) return;
      if (r < 0) fail("encoding failed", r);
      av_packet_rescale_ts(packet, codec->time_base, stream->time_base);
      packet->stream_index = stream->index;
      const int w = av_interleaved_write_frame(format, packet);
      if (w < 0) fail("cannot write a video packet", w);
    }
  }

  ~Impl() {
    sws_freeContext(sws);
    av_frame_free(&frame);
    av_packet_free(&packet);
    avcodec_free_context(&codec);
    if (format) {
      if (format->pb) avio_closep(&format->pb);
      avformat_free_context(format);
    }
  }
};

VideoWriter::VideoWriter(const std::filesystem::path& file, int width, int height, int fps, int crf)
    : impl_(std::make_unique<Impl>()) {
  Impl& m = *impl_;
  m.file = file;
  av_log_set_level(AV_LOG_ERROR);  // libx264's statistics are noise on a terminal; errors still show
  m.width = width;
  m.height = height;
  if (width % 2 || height % 2 || width <= 0 || height <= 0) m.fail("video frames must have even sizes", 0);
  if (fps <= 0) m.fail("frames per second must be positive", 0);
  int r = avformat_alloc_output_context2(&m.format, nullptr, "mp4", file.c_str());
  if (r < 0 || !m.format) m.fail("cannot start an MP4 file", r);

  const AVCodec* enc = avcodec_find_encoder_by_name("libx264");
  if (!enc) enc = avcodec_find_encoder(AV_CODEC_ID_MPEG4);
  if (!enc) m.fail("this libavcodec has neither libx264 nor an MPEG-4 Part 2 encoder", 0);
  codec_name_ = enc->name;

  m.stream = avformat_new_stream(m.format, nullptr);
  m.codec = avcodec_alloc_context3(enc);
  if (!m.stream || !m.codec) m.fail("out of memory", 0);
  m.codec->width = width;
  m.codec->height = height;
  m.codec->time_base = AVRational{1, fps};
  m.codec->framerate = AVRational{fps, 1};
  m.codec->pix_fmt = AV_PIX_FMT_YUV420P;
  m.codec->gop_size = 2 * fps;
  m.codec->color_range = AVCOL_RANGE_MPEG;
  m.codec->colorspace = AVCOL_SPC_SMPTE170M;  // swscale's default RGB -> YUV matrix (BT.601)
  m.codec->color_primaries = AVCOL_PRI_BT709;
  m.codec->color_trc = AVCOL_TRC_IEC61966_2_1;
  if (codec_name_ == "libx264") {
    av_opt_set(m.codec->priv_data, "crf", std::to_string(crf).c_str(), 0);
    av_opt_set(m.codec->priv_data, "preset", "veryfast", 0);
  } else {  // constant quantiser: MPEG-4 Part 2's constant quality
    m.codec->flags |= AV_CODEC_FLAG_QSCALE;
    m.codec->global_quality = FF_QP2LAMBDA * 3;
  }
  if (m.format->oformat->flags & AVFMT_GLOBALHEADER) m.codec->flags |= AV_CODEC_FLAG_GLOBAL_HEADER;
  r = avcodec_open2(m.codec, enc, nullptr);
  if (r < 0) m.fail("cannot open the " + codec_name_ + " encoder", r);
  r = avcodec_parameters_from_context(m.stream->codecpar, m.codec);
  if (r < 0) m.fail("cannot set the stream parameters", r);
  m.stream->time_base = m.codec->time_base;

  r = avio_open(&m.format->pb, file.c_str(), AVIO_FLAG_WRITE);
  if (r < 0) m.fail("cannot write", r);
  AVDictionary* options = nullptr;
  av_dict_set(&options, "movflags", "+faststart", 0);
  r = avformat_write_header(m.format, &options);
  av_dict_free(&options);
  if (r < 0) m.fail("cannot write the MP4 header", r);

  m.frame = av_frame_alloc();
  m.packet = av_packet_alloc();
  if (!m.frame || !m.packet) m.fail("out of memory", 0);
  m.frame->format = AV_PIX_FMT_YUV420P;
  m.frame->width = width;
  m.frame->height = height;
  r = av_frame_get_buffer(m.frame, 0);
  if (r < 0) m.fail("cannot allocate a video frame", r);
  m.sws = sws_getContext(width, height, AV_PIX_FMT_RGBA, width, height, AV_PIX_FMT_YUV420P, SWS_BILINEAR,
                         nullptr, nullptr, nullptr);
  if (!m.sws) m.fail("cannot set up RGBA -> yuv420p conversion", 0);
}

VideoWriter::~VideoWriter() {
  if (impl_ && !impl_->finished) {
    try {
      finish();
    } catch (...) {  // a destructor must not throw; finish() reports errors when called
    }
  }
}

void VideoWriter::add(const Image& image) {
  Impl& m = *impl_;
  if (image.width != m.width || image.height != m.height) m.fail("frame size differs from the video's", 0);
  int r = av_frame_make_writable(m.frame);
  if (r < 0) m.fail("video frame not writable", r);
  const std::uint8_t* src[1] = {image.rgba.data()};
  const int stride[1] = {4 * image.width};
  sws_scale(m.sws, src, stride, 0, image.height, m.frame->data, m.frame->linesize);
  m.frame->pts = m.next_pts++;
  r = avcodec_send_frame(m.codec, m.frame);
  if (r < 0) m.fail("encoding failed", r);
  m.drain();
}

void VideoWriter::finish() {
  Impl& m = *impl_;
  if (m.finished) return;
  m.finished = true;
  const int r = avcodec_send_frame(m.codec, nullptr);
  if (r < 0 && r != AVERROR_EOF) m.fail("cannot flush the encoder", r);
  m.drain();
  const int t = av_write_trailer(m.format);
  if (t < 0) m.fail("cannot finish the MP4 file", t);
  avio_closep(&m.format->pb);
}

}  // namespace pancake::render
