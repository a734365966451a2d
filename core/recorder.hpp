// SPDX-License-Identifier: Apache-2.0
// The recorder (DESIGN §4): producers push (log time, message) into a per-topic SPSC channel —
// lock-free, never blocking, drops counted — and a low-priority task drains every topic, encodes
// the messages as JSON (core/msg_codec) and writes them to an MCAP file. Real-time tasks never
// wait on it; chunks are flushed on a timer so a killed process loses at most that much.
#pragma once
#include <cstdint>
#include <cstring>
#include <memory>
#include <string>
#include <vector>

#include "core/channel.hpp"
#include "core/frame_pool.hpp"
#include "core/mcap/mcap_writer.hpp"
#include "core/msg_codec.hpp"

namespace swiftlet {

template <class T>
struct Recorded {
  int64_t log_time_ns = 0;
  T msg;
};

class Recorder {
 public:
  class TopicBase {
   public:
    virtual ~TopicBase() = default;
    virtual const ChannelBase& channel() const = 0;
    // Pops everything queued, appending (log time, channel id, JSON) to `out`.
    struct Pending {
      int64_t log_time_ns;
      uint16_t channel_id;
      uint32_t sequence;
      std::string data;
    };
    virtual void drain(std::vector<Pending>& out) = 0;
  };

  // The producer's handle: push() is the only call on the real-time path.
  template <class T>
  class Topic final : public TopicBase {
   public:
    Topic(const std::string& name, size_t capacity, uint16_t channel_id) : ch_(name, capacity), channel_id_(channel_id) {}
    void push(int64_t log_time_ns, const T& m) { ch_.push(Recorded<T>{log_time_ns, m}); }
    const ChannelBase& channel() const override { return ch_; }
    void drain(std::vector<Pending>& out) override {
      Recorded<T> r;
      while (ch_.pop(r)) {
        out.push_back({r.log_time_ns, channel_id_, sequence_, codec::Codec<T>::encode(r.msg).dump()});
        if (mirror_encode_ != nullptr) out.push_back({r.log_time_ns, mirror_id_, sequence_, mirror_encode_(r.msg).dump()});
        ++sequence_;
      }
    }
    // Also writes every message on a second channel in a standard schema (Foxglove's), encoded by
    // `encode`: the same data for tools that only know those schemas. Wiring only.
    void mirror(uint16_t channel_id, nlohmann::json (*encode)(const T&)) {
      mirror_id_ = channel_id;
      mirror_encode_ = encode;
    }

   private:
    Channel<Recorded<T>> ch_;
    uint16_t channel_id_;
    uint32_t sequence_ = 0;
    uint16_t mirror_id_ = 0;
    nlohmann::json (*mirror_encode_)(const T&) = nullptr;
  };

  // Camera frames: push() copies the pixels into one of a few buffers allocated at wiring (a
  // memcpy on the producer's thread, no allocation; no free buffer drops the frame, counted), the
  // drain encodes them as foxglove.RawImage and frees the buffer.
  class FrameTopic final : public TopicBase {
   public:
    FrameTopic(const std::string& name, int width, int height, uint16_t channel_id)
        : pool_(width, height), queued_(name, FramePool::kSlots), channel_id_(channel_id) {}
    void push(int64_t log_time_ns, const msg::CameraFrame& f, const uint8_t* pixels) {
      uint32_t slot = 0;
      if (f.width != pool_.width() || f.height != pool_.height() || !pool_.acquire(slot)) {
        queued_.note_dropped();
        return;
      }
      uint8_t* dst = pool_.data(slot);
      for (int r = 0; r < f.height; ++r) {
        std::memcpy(dst + static_cast<size_t>(r) * static_cast<size_t>(f.width),
                    pixels + static_cast<size_t>(r) * static_cast<size_t>(f.stride), static_cast<size_t>(f.width));
      }
      msg::CameraFrame copy = f;
      copy.slot = slot;
      copy.stride = f.width;
      queued_.push(Recorded<msg::CameraFrame>{log_time_ns, copy});
    }
    const ChannelBase& channel() const override { return queued_; }
    void drain(std::vector<Pending>& out) override {
      Recorded<msg::CameraFrame> r;
      while (queued_.pop(r)) {
        out.push_back({r.log_time_ns, channel_id_, sequence_++, codec::ImageCodec::encode(r.msg, pool_.data(r.msg.slot)).dump()});
        pool_.release(r.msg.slot);
      }
    }

   private:
    FramePool pool_;
    Channel<Recorded<msg::CameraFrame>> queued_;
    uint16_t channel_id_;
    uint32_t sequence_ = 0;
  };

  // Start-up: false with a message if the file cannot be created.
  bool open(const std::string& path, std::string& error);
  bool is_open() const { return open_; }

  // Wiring: one topic per recorded stream (e.g. "/imu"); `capacity` covers one drain period.
  template <class T>
  Topic<T>& add_topic(const std::string& topic, size_t capacity) {
    const uint16_t schema = schema_for(codec::Codec<T>::schema_name(), codec::Codec<T>::json_schema());
    const uint16_t channel = writer_.add_channel(schema, topic, "json");
    auto t = std::make_unique<Topic<T>>("record:" + topic, capacity, channel);
    Topic<T>& ref = *t;
    topics_.push_back(std::move(t));
    return ref;
  }
  // A topic recorded twice: in our schema on `topic` and in a standard one on `mirror_topic`.
  template <class T>
  Topic<T>& add_topic(const std::string& topic, size_t capacity, const std::string& mirror_topic,
                      const char* mirror_schema_name, const std::string& mirror_schema,
                      nlohmann::json (*encode)(const T&)) {
    Topic<T>& t = add_topic<T>(topic, capacity);
    t.mirror(writer_.add_channel(schema_for(mirror_schema_name, mirror_schema), mirror_topic, "json"), encode);
    return t;
  }
  FrameTopic& add_frame_topic(const std::string& topic, int width, int height) {
    const uint16_t schema = schema_for(codec::ImageCodec::schema_name(), codec::ImageCodec::json_schema());
    const uint16_t channel = writer_.add_channel(schema, topic, "json");
    auto t = std::make_unique<FrameTopic>("record:" + topic, width, height, channel);
    FrameTopic& ref = *t;
    topics_.push_back(std::move(t));
    return ref;
  }
  // A one-off message written at once (e.g. the run's configuration on "/config").
  void write_now(const std::string& topic, const std::string& schema_name, const std::string& schema_json,
                 int64_t log_time_ns, const std::string& json);

  // Non-real-time side: drain all topics into the file (messages ordered by log time).
  void drain();
  // Closes the open chunk so a crash after this point loses nothing before it.
  void flush();
  // Final drain, summary and footer; false with a message on I/O failure.
  bool close(std::string& error);

  std::vector<const ChannelBase*> channels() const;
  uint64_t messages_written() const { return writer_.message_count(); }
  uint64_t write_errors() const { return write_errors_; }

 private:
  uint16_t schema_for(const std::string& name, const std::string& json_schema);
  mcap::Writer writer_;
  bool open_ = false;
  std::vector<std::unique_ptr<TopicBase>> topics_;
  std::vector<std::pair<std::string, uint16_t>> schemas_;
  std::vector<TopicBase::Pending> pending_;
  uint64_t write_errors_ = 0;
};

}  // namespace swiftlet
