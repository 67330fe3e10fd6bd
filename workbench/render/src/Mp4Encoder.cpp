#include "Mp4Encoder.h"

extern "C" {
#include <libavcodec/avcodec.h>
#include <libavformat/avformat.h>
#include <libavutil/opt.h>
#include <libswscale/swscale.h>
}

#include <algorithm>
#include <cmath>
#include <string>

namespace segue::render {
namespace {

std::string avMessage(int code) {
  char text[AV_ERROR_MAX_STRING_SIZE] = {};
  av_strerror(code, text, sizeof text);
  return text;
}

}  // namespace

struct Mp4Encoder::Impl {
  std::string file;  // as messages name it
  AVFormatContext* format = nullptr;
  AVCodecContext* codec = nullptr;
  AVStream* stream = nullptr;
  AVFrame* frame = nullptr;
  AVPacket* packet = nullptr;
  SwsContext* scale = nullptr;
  std::int64_t next = 0;
  bool headerWritten = false;
  bool finished = false;

  ~Impl() {
    sws_freeContext(scale);
    av_packet_free(&packet);
    av_frame_free(&frame);
    avcodec_free_context(&codec);
    if (format != nullptr) {
      if (format->pb != nullptr) avio_closep(&format->pb);
      avformat_free_context(format);
    }
  }

  Status failure(const std::string& what, int code) const {
    return Status(StatusCode::IoError, what + ": " + avMessage(code), {.file = file});
  }

  // Sends a frame (null: the end) and writes every packet the encoder has ready.
  Status send(const AVFrame* input) {
    if (const int sent = avcodec_send_frame(codec, input); sent < 0)
      return failure("cannot encode a video frame", sent);
    while (true) {
      const int received = avcodec_receive_packet(codec, packet);
      if (received == AVERROR(EAGAIN) || received == AVERROR_EOF) return Status::ok();
      if (received < 0) return failure("cannot encode a video frame", received);
      av_packet_rescale_ts(packet, codec->time_base, stream->time_base);
      packet->stream_index = stream->index;
      if (const int written = av_interleaved_write_frame(format, packet); written < 0)
        return failure("cannot write the video", written);
    }
  }
};

Result<std::unique_ptr<Mp4Encoder>> Mp4Encoder::open(const std::filesystem::path& file, int width,
                                                     int height, double fps,
                                                     const std::string& shownName) {
  const Location where{.file = shownName.empty() ? file.string() : shownName};
  if (width <= 0 || height <= 0 || width % 2 != 0 || height % 2 != 0) {
    return Status(StatusCode::InvalidArgument,
                  "an MP4 video needs even sizes, got " + std::to_string(width) + " x " +
                      std::to_string(height),
                  where);
  }
  std::unique_ptr<Mp4Encoder> encoder(new Mp4Encoder());
  encoder->impl_ = std::make_unique<Impl>();
  Impl& impl = *encoder->impl_;
  impl.file = where.file;
  if (const int made = avformat_alloc_output_context2(&impl.format, nullptr, "mp4", file.c_str());
      made < 0) {
    return impl.failure("cannot make an MP4 container", made);
  }
  const AVCodec* h264 = avcodec_find_encoder_by_name("libx264");
  if (h264 == nullptr) h264 = avcodec_find_encoder(AV_CODEC_ID_H264);
  if (h264 == nullptr) {
    return Status(StatusCode::Unsupported,
                  "this FFmpeg has no H.264 encoder (Debian's libavcodec59 has libx264); write "
                  ".ogv instead",
                  where);
  }
  impl.stream = avformat_new_stream(impl.format, nullptr);
  impl.codec = avcodec_alloc_context3(h264);
  impl.frame = av_frame_alloc();
  impl.packet = av_packet_alloc();
  if (impl.stream == nullptr || impl.codec == nullptr || impl.frame == nullptr ||
      impl.packet == nullptr) {
    return Status(StatusCode::Internal, "no memory for the video encoder", where);
  }
  const AVRational rate = av_d2q(fps, 100000);
  impl.codec->width = width;
  impl.codec->height = height;
  impl.codec->framerate = rate;
  impl.codec->time_base = av_inv_q(rate);
  impl.codec->pix_fmt = AV_PIX_FMT_YUV420P;
  impl.codec->gop_size = std::max(1, static_cast<int>(std::lround(fps)));  // a key frame a second
  if ((impl.format->oformat->flags & AVFMT_GLOBALHEADER) != 0)
    impl.codec->flags |= AV_CODEC_FLAG_GLOBAL_HEADER;
  // Visually lossless for figures of a skeleton on a plain background, and small.
  av_opt_set(impl.codec->priv_data, "crf", "18", 0);
  av_opt_set(impl.codec->priv_data, "preset", "medium", 0);
  if (const int opened = avcodec_open2(impl.codec, h264, nullptr); opened < 0)
    return impl.failure("cannot start the H.264 encoder", opened);
  if (const int copied = avcodec_parameters_from_context(impl.stream->codecpar, impl.codec);
      copied < 0) {
    return impl.failure("cannot describe the video stream", copied);
  }
  impl.stream->time_base = impl.codec->time_base;
  impl.stream->avg_frame_rate = rate;
  if (const int opened = avio_open(&impl.format->pb, file.c_str(), AVIO_FLAG_WRITE); opened < 0)
    return impl.failure("cannot create the video", opened);
  if (const int written = avformat_write_header(impl.format, nullptr); written < 0)
    return impl.failure("cannot write the video's header", written);
  impl.headerWritten = true;
  impl.frame->format = AV_PIX_FMT_YUV420P;
  impl.frame->width = width;
  impl.frame->height = height;
  if (const int got = av_frame_get_buffer(impl.frame, 0); got < 0)
    return impl.failure("no memory for a video frame", got);
  impl.scale = sws_getContext(width, height, AV_PIX_FMT_RGB24, width, height, AV_PIX_FMT_YUV420P,
                              SWS_BICUBIC, nullptr, nullptr, nullptr);
  if (impl.scale == nullptr) {
    return Status(StatusCode::Unsupported, "cannot convert RGB frames to YUV 4:2:0", where);
  }
  return encoder;
}

Mp4Encoder::~Mp4Encoder() = default;

Status Mp4Encoder::encode(const std::uint8_t* firstRow, std::ptrdiff_t rowBytes) {
  Impl& impl = *impl_;
  if (impl.finished) return Status(StatusCode::InvalidArgument, "the video is finished");
  if (const int writable = av_frame_make_writable(impl.frame); writable < 0)
    return impl.failure("cannot reuse the video frame", writable);
  const std::uint8_t* const planes[1] = {firstRow};
  const int strides[1] = {static_cast<int>(rowBytes)};
  sws_scale(impl.scale, planes, strides, 0, impl.codec->height, impl.frame->data,
            impl.frame->linesize);
  impl.frame->pts = impl.next++;
  return impl.send(impl.frame);
}

Status Mp4Encoder::finish() {
  Impl& impl = *impl_;
  if (impl.finished) return Status(StatusCode::InvalidArgument, "the video is finished");
  impl.finished = true;
  SEGUE_RETURN_IF_ERROR(impl.send(nullptr));
  if (const int written = av_write_trailer(impl.format); written < 0)
    return impl.failure("cannot finish the video", written);
  if (const int closed = avio_closep(&impl.format->pb); closed < 0)
    return impl.failure("cannot close the video", closed);
  return Status::ok();
}

}  // namespace segue::render
