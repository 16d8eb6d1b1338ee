#pragma once
// Typed DataWriter / DataReader wrappers whose QoS comes from a named XML
// profile (deploy/profiles/loopback.xml lists them; docs/topics.md says which
// topic uses which).
#include "flexmdo/dds/participant.hpp"

#include <fastdds/dds/core/status/PublicationMatchedStatus.hpp>
#include <fastdds/dds/core/status/SubscriptionMatchedStatus.hpp>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/DataReaderListener.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>

#include <algorithm>
#include <chrono>
#include <functional>
#include <optional>
#include <string>
#include <thread>

namespace flexmdo::dds {

/// QoS profile names of deploy/profiles/*.xml.
namespace profile {
inline constexpr const char* kRequestWriter = "flexmdo_request_writer";
inline constexpr const char* kRequestReader = "flexmdo_request_reader";
inline constexpr const char* kStateWriter = "flexmdo_state_writer";
inline constexpr const char* kStateReader = "flexmdo_state_reader";
inline constexpr const char* kStatusWriter = "flexmdo_status_writer";
inline constexpr const char* kStatusReader = "flexmdo_status_reader";
}  // namespace profile

eprosima::fastrtps::Duration_t to_duration(double seconds);

/// Polls `done` every 10 ms until it is true (true) or timeout_s passed (false).
template <class Predicate>
bool wait_until(Predicate done, double timeout_s) {
  const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
  while (!done()) {
    if (std::chrono::steady_clock::now() > end) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  return true;
}

/// A typed DataWriter. PubSubType is the fastddsgen type support class,
/// e.g. flexmdo::EchoRequestPubSubType; T its data type.
template <class PubSubType>
class Writer {
 public:
  using T = typename PubSubType::type;

  Writer(Participant& participant, const std::string& topic_name, const std::string& qos_profile)
      : topic_name_(topic_name) {
    auto* topic = participant.topic<PubSubType>(topic_name);
    writer_ = participant.publisher()->create_datawriter_with_profile(topic, qos_profile);
    if (writer_ == nullptr) {
      throw DdsError("could not create a writer on topic '" + topic_name + "' with QoS profile '" +
                     qos_profile + "'");
    }
    publisher_ = participant.publisher();
  }
  ~Writer() {
    if (writer_ != nullptr) publisher_->delete_datawriter(writer_);
  }
  Writer(const Writer&) = delete;
  Writer& operator=(const Writer&) = delete;

  /// Publishes one sample; throws DdsError when DDS refuses it (e.g. the
  /// history stays full for longer than the reliability max_blocking_time).
  void write(const T& sample) {
    if (!writer_->write(const_cast<T*>(&sample))) {
      throw DdsError("writing a sample on topic '" + topic_name_ +
                     "' failed (history full and readers not acknowledging?)");
    }
  }
  /// Marks the instance of `sample` (keyed types) as disposed.
  void dispose(const T& sample) {
    writer_->dispose(const_cast<T*>(&sample), eprosima::fastrtps::rtps::c_InstanceHandle_Unknown);
  }
  /// Number of matched readers.
  int matched() const {
    eprosima::fastdds::dds::PublicationMatchedStatus status;
    writer_->get_publication_matched_status(status);
    return status.current_count;
  }
  /// Waits until at least `count` readers matched; false on timeout.
  bool wait_for_matched(int count, double timeout_s) const {
    return wait_until([&] { return matched() >= count; }, timeout_s);
  }
  /// Blocks until every matched reliable reader acknowledged all samples.
  bool wait_for_acknowledgments(double timeout_s) {
    return writer_->wait_for_acknowledgments(to_duration(timeout_s)) == ReturnCode_t::RETCODE_OK;
  }
  eprosima::fastdds::dds::DataWriter* get() const { return writer_; }
  const std::string& topic_name() const { return topic_name_; }

 private:
  std::string topic_name_;
  eprosima::fastdds::dds::Publisher* publisher_ = nullptr;
  eprosima::fastdds::dds::DataWriter* writer_ = nullptr;
};

/// A typed DataReader, polled (take) or, for the request/reply protocol,
/// listened to (listen: a callback on the DDS receive thread).
template <class PubSubType>
class Reader {
 public:
  using T = typename PubSubType::type;

  Reader(Participant& participant, const std::string& topic_name, const std::string& qos_profile)
      : topic_name_(topic_name) {
    auto* topic = participant.topic<PubSubType>(topic_name);
    reader_ = participant.subscriber()->create_datareader_with_profile(topic, qos_profile);
    if (reader_ == nullptr) {
      throw DdsError("could not create a reader on topic '" + topic_name + "' with QoS profile '" +
                     qos_profile + "'");
    }
    subscriber_ = participant.subscriber();
  }
  /// Deleting the DataReader detaches the listener and removes the reader
  /// from the receive threads, so no callback runs after the destructor.
  ~Reader() {
    if (reader_ != nullptr) {
      reader_->set_listener(nullptr);
      subscriber_->delete_datareader(reader_);
    }
  }
  Reader(const Reader&) = delete;
  Reader& operator=(const Reader&) = delete;

  /// Takes the next sample (valid or not) within timeout_s; false when none came.
  bool take(T& sample, eprosima::fastdds::dds::SampleInfo& info, double timeout_s) {
    if (reader_->get_unread_count() == 0 &&
        !reader_->wait_for_unread_message(to_duration(timeout_s))) {
      return false;
    }
    return reader_->take_next_sample(&sample, &info) == ReturnCode_t::RETCODE_OK;
  }
  /// Takes the next sample already received (valid or not); false when none.
  bool take_now(T& sample, eprosima::fastdds::dds::SampleInfo& info) {
    return reader_->take_next_sample(&sample, &info) == ReturnCode_t::RETCODE_OK;
  }
  /// Calls `on_data` on the DDS thread that received a sample, each time
  /// samples come; it should take them all with take_now, briefly (that
  /// thread also carries the participant's other traffic, acknowledgements
  /// included), and write nothing itself. A reply then reaches the thread
  /// that waits for it in one thread hop instead of two: a hop costs
  /// 80-140 us on this VM (docs/dds-layer.md, "Listeners"). Set it once,
  /// when every member the callback touches is ready: it is also called
  /// once here, on the calling thread, for samples that came before (the
  /// listener fires for new ones only). The owner declares the Reader after
  /// those members, so the Reader goes first.
  void listen(std::function<void()> on_data) {
    listener_.on_data = std::move(on_data);
    reader_->set_listener(&listener_, eprosima::fastdds::dds::StatusMask::data_available());
    listener_.on_data();
  }
  /// Takes the next sample carrying data within timeout_s (skips disposals);
  /// with timeout_s = 0 only what has already arrived.
  std::optional<T> take_data(double timeout_s) {
    const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
    T sample;
    eprosima::fastdds::dds::SampleInfo info;
    while (true) {
      const double left =
          std::chrono::duration<double>(end - std::chrono::steady_clock::now()).count();
      const bool got = take(sample, info, std::max(left, 0.0));
      if (got && info.valid_data) return sample;
      if (!got && left <= 0) return std::nullopt;
    }
  }
  int matched() const {
    eprosima::fastdds::dds::SubscriptionMatchedStatus status;
    reader_->get_subscription_matched_status(status);
    return status.current_count;
  }
  bool wait_for_matched(int count, double timeout_s) const {
    return wait_until([&] { return matched() >= count; }, timeout_s);
  }
  eprosima::fastdds::dds::DataReader* get() const { return reader_; }
  const std::string& topic_name() const { return topic_name_; }

 private:
  struct DataListener : eprosima::fastdds::dds::DataReaderListener {
    std::function<void()> on_data;
    void on_data_available(eprosima::fastdds::dds::DataReader*) override {
      if (on_data) on_data();
    }
  };

  std::string topic_name_;
  eprosima::fastdds::dds::Subscriber* subscriber_ = nullptr;
  eprosima::fastdds::dds::DataReader* reader_ = nullptr;
  DataListener listener_;
};

}  // namespace flexmdo::dds
